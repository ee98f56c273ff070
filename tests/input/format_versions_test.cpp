// Format versions (docs/FORMAT.md, "Versions"): this isoz writes 3.0, or 3.1
// for an inter frame with reference tangents, and reads every 3.x stream; a 1.x or 2.x stream (tests/data/refused/,
// written by isoz 2.0) is refused with one error naming its version. A 3.x minor version only adds: header fields
// appended by a later minor are skipped, unknown contexts values refused. The rate-distortion optimised tangent bins
// leave the normals' bytes as they are.
#include <catch2/catch.hpp>

#include "isoz/core/format/stream_format.h"

#include <fstream>
#include <iterator>
#include <string>

#include "isoz/codec.h"
#include "isoz/core/codec/surface_vertices.h"
#include "isoz/core/format/crc32.h"
#include "isoz/input.h"
#include "isoz/input/vertex_placement.h"
#include "support/shared_data.h"

using namespace isoz;

namespace {

std::vector<std::uint8_t> readFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  REQUIRE(f.good());
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

// The stream `isoz encode head_mr_vtk_48x62x42_uint8.raw.gz --iso 60` makes, with the tangent RDO asked for.
std::vector<std::uint8_t> encodeHeadMr(double rdoTangent = EncodeOptions().rdoTangent) {
  InputOptions in;
  in.iso = 60;
  const InputGrid grid = loadInput(test::sharedData("volumes/head_mr_vtk_48x62x42_uint8.raw.gz"), in);
  BuiltOctree built = buildOctree(grid);
  const std::vector<Vec3> positions =
      placeVertices(grid, built.octree, surfaceVertices(built.octree), defaultPlacement(grid));
  EncodeOptions options;
  options.rdoTangent = rdoTangent;
  return encodeStream(std::move(built.octree), built.header, options, nullptr, &positions);
}

// Where the header payload starts (after magic, version, length) and how long it is.
std::pair<std::size_t, std::size_t> headerPayload(const std::vector<std::uint8_t>& s) {
  std::size_t pos = 6, length = 0;
  for (int shift = 0;; shift += 7) {
    const std::uint8_t b = s[pos++];
    length |= std::size_t(b & 0x7F) << shift;
    if (!(b & 0x80)) break;
  }
  return {pos, length};
}

// `stream` with version major.minor, `extra` bytes appended to its header
// payload (a one-byte length, as these headers have) and the contexts byte
// set to `contexts` (if >= 0), its header CRC made right.
std::vector<std::uint8_t> rewritten(const std::vector<std::uint8_t>& stream, std::uint8_t major, std::uint8_t minor,
                                    const std::vector<std::uint8_t>& extra = {}, int contexts = -1) {
  const auto [pos, length] = headerPayload(stream);
  REQUIRE(pos == 7);  // one length byte
  std::vector<std::uint8_t> payload(stream.begin() + 7, stream.begin() + std::ptrdiff_t(7 + length));
  // The contexts byte follows depth, brick level and the three origin varints.
  std::size_t c = 2;
  for (int a = 0; a < 3; ++a)
    while (payload[c++] & 0x80) {}
  if (contexts >= 0) payload[c] = std::uint8_t(contexts);
  payload.insert(payload.end(), extra.begin(), extra.end());
  REQUIRE(payload.size() < 128);
  std::vector<std::uint8_t> out(stream.begin(), stream.begin() + 4);
  out.push_back(major);
  out.push_back(minor);
  out.push_back(std::uint8_t(payload.size()));
  const std::uint32_t crc = crc32(payload.data(), payload.size(), crc32(out.data(), out.size()));
  out.insert(out.end(), payload.begin(), payload.end());
  for (int i = 0; i < 4; ++i) out.push_back(std::uint8_t(crc >> (8 * i)));
  out.insert(out.end(), stream.begin() + std::ptrdiff_t(7 + length + 4), stream.end());
  return out;
}

std::string refusal(const std::vector<std::uint8_t>& bytes) {
  try {
    decodeStream(bytes.data(), bytes.size());
  } catch (const FormatError& e) { return e.what(); }
  FAIL("decoded");
  return {};
}

}  // namespace

TEST_CASE("a format 2.x or 1.x stream is refused with one error naming its version", "[format]") {
  const std::vector<std::uint8_t> old =
      readFile(std::string(ISOZ_SOURCE_DIR) + "/tests/data/refused/sphere16_octree_v2_0.isoz");
  REQUIRE(old.size() > 6);
  CHECK(old[4] == 2);
  CHECK(refusal(old) == "isoz format 2.0 stream: this isoz reads format 3.x only; re-encode it from the source");
  const std::vector<std::uint8_t> now = encodeHeadMr();
  CHECK(now[4] == kFormatMajor);
  CHECK(now[5] == 0);  // a stream without 3.1's features keeps 3.0's bytes
  CHECK(decodeStream(now.data(), now.size()).complete);
  // The versions before 3.0, and a later major one, by name.
  CHECK(refusal(rewritten(now, 2, 5)) ==
        "isoz format 2.5 stream: this isoz reads format 3.x only; re-encode it from the source");
  CHECK(refusal(rewritten(now, 1, 0)) ==
        "isoz format 1.0 stream: this isoz reads format 3.x only; re-encode it from the source");
  CHECK(refusal(rewritten(now, 4, 0)).find("isoz format 4.0 stream: this isoz reads format 3.x only") == 0);
}

TEST_CASE("a 3.x minor version only adds: appended header fields are skipped, unknown contexts refused", "[format]") {
  const std::vector<std::uint8_t> now = encodeHeadMr();
  const Decoded plain = decodeStream(now.data(), now.size());
  // The bytes as written, rebuilt: the helper itself changes nothing.
  CHECK(rewritten(now, kFormatMajor, 0) == now);
  // A later 3.x header with a field this decoder does not know: the same surface.
  const std::vector<std::uint8_t> later = rewritten(now, kFormatMajor, 7, {0x2A, 0x00, 0x13});
  const Decoded d = decodeStream(later.data(), later.size());
  CHECK(d.header.versionMinor == 7);
  CHECK(d.octree == plain.octree);
  CHECK(d.vertexPositions == plain.vertexPositions);
  // The contexts byte: 0 paper, 1 isoz, bit 7 inter frame, bit 6 geometry
  // reference, bit 5 (3.1) reference tangents; other values are refused,
  // never guessed at.
  for (int contexts : {2, 3, 5, 0x0F})
    CHECK(refusal(rewritten(now, kFormatMajor, 1, {}, contexts)).find("unknown context scheme") != std::string::npos);
  CHECK(refusal(rewritten(now, kFormatMajor, 0, {}, 0x41)).find("no inter frame") != std::string::npos);
  CHECK(refusal(rewritten(now, kFormatMajor, 0, {}, 0x81)).find("inter frame of a sequence") != std::string::npos);
  // Bit 5 only with bit 6, and only from minor 1 on (a 3.0 decoder reads it
  // as part of the scheme, so a 3.0 stream cannot hold it).
  CHECK(refusal(rewritten(now, kFormatMajor, 1, {}, 0xA1)).find("does not refer to them") != std::string::npos);
  CHECK(refusal(rewritten(now, kFormatMajor, 0, {}, 0xE1)).find("(format 3.1) in a 3.0 stream") != std::string::npos);
  const std::vector<std::uint8_t> v31 = rewritten(now, kFormatMajor, 1, {}, 0xE1);
  CHECK(parseStreamHeader(v31.data(), v31.size()).features.referenceTangents);
  // Bit 4 (3.2, tangent flags) only with bit 5, and only from minor 2 on: a
  // 3.1 decoder reads it as part of the scheme (bits 0-4), an unknown one,
  // so a 3.1 stream cannot hold it.
  CHECK(refusal(rewritten(now, kFormatMajor, 2, {}, 0x11)).find("take no reference tangents") != std::string::npos);
  CHECK(refusal(rewritten(now, kFormatMajor, 2, {}, 0xD1)).find("take no reference tangents") != std::string::npos);
  CHECK(refusal(rewritten(now, kFormatMajor, 1, {}, 0xF1)).find("(format 3.2) in a 3.1 stream") != std::string::npos);
  CHECK(refusal(rewritten(now, kFormatMajor, 0, {}, 0xF1)).find("in a 3.0 stream") != std::string::npos);
  const std::vector<std::uint8_t> v32 = rewritten(now, kFormatMajor, 2, {}, 0xF1);
  CHECK(parseStreamHeader(v32.data(), v32.size()).features.tangentFlags);
  CHECK_FALSE(parseStreamHeader(v31.data(), v31.size()).features.tangentFlags);
  // Bit 3 (3.3, refined references) only with bit 5, and only from minor 3
  // on: a 3.2 decoder reads it as part of the scheme, an unknown one.
  CHECK(refusal(rewritten(now, kFormatMajor, 3, {}, 0xC9)).find("without reference tangents") != std::string::npos);
  CHECK(refusal(rewritten(now, kFormatMajor, 2, {}, 0xE9)).find("unknown context scheme 9") != std::string::npos);
  const std::vector<std::uint8_t> v33 = rewritten(now, kFormatMajor, 3, {}, 0xE9);
  CHECK(parseStreamHeader(v33.data(), v33.size()).features.refinedReferences);
  CHECK_FALSE(parseStreamHeader(v32.data(), v32.size()).features.refinedReferences);
}

TEST_CASE("FormatFeatures say what a header holds, and survive writing and parsing", "[format]") {
  for (const ContextScheme scheme : {ContextScheme::Paper, ContextScheme::Isoz})
    for (int inter = 0; inter < 2; ++inter)
      for (int geometryReference = 0; geometryReference < 2; ++geometryReference)
        for (int tangents = 0; tangents < 4; ++tangents) {  // 2: with tangent flags (3.2), 3: refined (3.3)
          StreamHeader h;
          h.domain.levels = 3;
          h.features.scheme = scheme;
          h.features.interFrame = inter != 0;
          h.features.geometryReference = geometryReference != 0;
          h.features.referenceTangents = tangents != 0;
          h.features.tangentFlags = tangents == 2;
          h.features.refinedReferences = tangents == 3;
          const std::vector<std::uint8_t> bytes = writeStream(h, {});
          const StreamHeader read = parseStreamHeader(bytes.data(), bytes.size());
          const FormatFeatures f = read.features;
          CHECK(f.scheme == scheme);
          CHECK(f.interFrame == (inter != 0));
          CHECK(f.geometryReference == (inter != 0 && geometryReference != 0));  // only an inter frame refers
          CHECK(f.referenceTangents == (f.geometryReference && tangents != 0));  // only with the vertex reference
          CHECK(f.tangentFlags == (f.referenceTangents && tangents == 2));       // only with reference tangents
          CHECK(f.refinedReferences == (f.referenceTangents && tangents == 3));  // only with reference tangents
          CHECK(int(read.versionMinor) ==
                (f.refinedReferences ? 3 : (f.tangentFlags ? 2 : (f.referenceTangents ? 1 : 0))));  // the lowest minor
        }
}

TEST_CASE("the optimised tangent bins leave the normals' bytes as they are", "[format]") {
  const std::vector<std::uint8_t> nearest = encodeHeadMr(0);
  const std::vector<std::uint8_t> optimised = encodeHeadMr();
  CHECK(optimised.size() < nearest.size());
  const Decoded a = decodeStream(nearest.data(), nearest.size());
  const Decoded c = decodeStream(optimised.data(), optimised.size());
  CHECK(c.octree == a.octree);
  CHECK(c.vertexPositions != a.vertexPositions);
  // The normal bins are coded first (the 'N' chunk) with contexts that see
  // only normal bins, so the same bins are the same bytes.
  auto normalChunk = [](const std::vector<std::uint8_t>& bytes) {
    const ParsedStream p = parseStream(bytes.data(), bytes.size());
    for (const ChunkView& v : p.chunks)
      if (v.type == ChunkType::GeometryNormal)
        return std::vector<std::uint8_t>(bytes.begin() + std::ptrdiff_t(v.offset),
                                         bytes.begin() + std::ptrdiff_t(v.offset + v.length));
    FAIL("no normal chunk");
    return std::vector<std::uint8_t>{};
  };
  CHECK(normalChunk(optimised) == normalChunk(nearest));
}
