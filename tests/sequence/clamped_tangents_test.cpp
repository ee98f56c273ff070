// Clamped reference tangents in sequences (format 3.4, features bit 0;
// codec/clamped_tangents.h, docs/FORMAT.md "Clamped reference tangents
// (3.4)"): frames coded with them decode to the encoder's vertices bit for
// bit from their key frame, keep the exact topology and a watertight mesh,
// and every vertex lies strictly inside its own cell where 3.3's placement
// lets referenced vertices leave it; the header refuses the feature where no
// encoder writes it, and a 3.3 reader refuses 3.4's streams.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>
#include <utility>

#include "dc/mesh_checks.h"
#include "isoz/core/codec/clamped_tangents.h"
#include "isoz/core/codec/surface_vertices.h"
#include "isoz/core/octree/cell_sheets.h"
#include "isoz/sequence.h"
#include "support/header_edit.h"
#include "support/implicit_octree.h"
#include "support/shapes.h"
#include "support/sphere_frames.h"

namespace isoz::test {
namespace {

// A sphere drifting by sub-voxel steps (many vertices cross a cell face from
// one frame to the next, so 3.3 gives them a neighbouring cell's tangents),
// its input vertices on the sphere and then kept 0.1 voxel inside their
// cells: a vertex coded with its own bins (nearest bins: within 0.0625 voxel
// on each tangent and 0.025 along the normal at --error 0.025, 0.092 in all)
// then stays inside its cell, and only one that takes its reference's
// tangents can leave it.
constexpr double kInputMargin = 0.1;
// Its frames: sphere_frames.h's drifting sphere, the input kept inside the cells.
void clampedFrame(int f, SignOctree& octree, std::vector<Vec3>& positions) {
  DriftingSphere{{0.45, 0.3, -0.2}}(f, octree, positions);
  const std::vector<SurfaceVertex> vertices = surfaceVertices(octree);
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const auto o = unpackKey(octree.level(octree.depth())[vertices[i].cell].key);
    for (int a = 0; a < 3; ++a)
      positions[i][a] = std::clamp(positions[i][a], o[a] + kInputMargin, o[a] + 1 - kInputMargin);
  }
}

using Coded = CodedFrames;
Coded encodeDrifting(int count, int keyInterval, bool clamped) {
  EncodeOptions o;
  o.normalError = 0.025;
  o.rdoTangent = 0;  // nearest tangent bins (see kInputMargin)
  SequenceOptions so;
  so.keyInterval = keyInterval;
  so.keepCheaper = false;
  so.clampedTangents = clamped;
  return encodeFrames(count, o, so, clampedFrame);
}

// The vertices of a decoded frame that are not strictly inside their own
// cell, and the least distance of any vertex from its cell's faces (negative
// outside).
struct CellPlacement {
  std::size_t outside = 0;
  double leastInside = 1;
};
CellPlacement cellPlacement(const SignOctree& octree, const std::vector<Vec3>& positions) {
  const std::vector<SurfaceVertex> vertices = surfaceVertices(octree);
  REQUIRE(vertices.size() == positions.size());
  CellPlacement out;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const auto o = unpackKey(octree.level(octree.depth())[vertices[i].cell].key);
    double least = 1;
    for (int a = 0; a < 3; ++a)
      least = std::min({least, positions[i][std::size_t(a)] - o[std::size_t(a)],
                        o[std::size_t(a)] + 1 - positions[i][std::size_t(a)]});
    out.leastInside = std::min(out.leastInside, least);
    if (!(least > 0)) ++out.outside;
  }
  return out;
}

}  // namespace

TEST_CASE(
    "clamped tangents: 3.4 frames decode to the encoder's vertices bit for bit from their key frame, every vertex "
    "strictly inside its cell, where 3.3 lets some leave it",
    "[sequence][clamped]") {
  const int count = 8, keyInterval = 4;  // frames 0 and 4 are key frames
  const Coded coded = encodeDrifting(count, keyInterval, true);
  int clampedFrames = 0;
  for (int f = 0; f < count; ++f) {
    const SequenceFrameStats& st = coded.stats[std::size_t(f)];
    INFO("frame " << f << " coded " << st.coding);
    // Any frame decodes from its key frame alone: a fresh decoder each time.
    SequenceDecoder dec(coded.bytes.data(), coded.bytes.size());
    const DecodedSurface& s = dec.frame(std::size_t(f));
    CHECK(s.decoded.octree == coded.octrees[std::size_t(f)]);  // exact topology
    CHECK(s.decoded.vertexPositions == coded.decoded[std::size_t(f)]);
    CHECK(s.mesh.faceCount() > 0);
    CHECK(analyze(s.mesh).watertight());
    const CellPlacement placed = cellPlacement(s.decoded.octree, s.decoded.vertexPositions);
    INFO("least distance inside a cell " << placed.leastInside);
    CHECK(placed.outside == 0);
    // The feature is on exactly where the frame takes reference tangents.
    CHECK(s.decoded.header.features.clampedTangents == s.decoded.header.features.referenceTangents);
    if (s.decoded.header.features.clampedTangents) {
      ++clampedFrames;
      CHECK(int(s.decoded.header.versionMinor) == 4);
    }
  }
  CHECK(clampedFrames >= 4);
  // The frames decode alike in any order with one decoder.
  SequenceDecoder dec(coded.bytes.data(), coded.bytes.size());
  for (int f = count - 1; f >= 0; --f)
    CHECK(dec.frame(std::size_t(f)).decoded.vertexPositions == coded.decoded[std::size_t(f)]);
  // Off: 3.3's placement, no frame 3.4, and referenced vertices do leave
  // their cells (what the feature is for, and what makes the check above
  // able to fail).
  const Coded off = encodeDrifting(count, keyInterval, false);
  SequenceDecoder offDec(off.bytes.data(), off.bytes.size());
  std::size_t outside = 0;
  for (int f = 0; f < count; ++f) {
    const DecodedSurface& s = offDec.frame(std::size_t(f));
    CHECK(int(s.decoded.header.versionMinor) <= 3);
    CHECK_FALSE(s.decoded.header.features.clampedTangents);
    outside += cellPlacement(s.decoded.octree, s.decoded.vertexPositions).outside;
  }
  INFO(outside << " vertices outside their cells with 3.3's placement");
  CHECK(outside > 0);
}

TEST_CASE("clamped tangents: any prefix of a 3.4 frame decodes watertight, with its exact topology",
          "[sequence][clamped]") {
  const Coded coded = encodeDrifting(3, 30, true);
  const ParsedSequence parsed = parseSequence(coded.bytes.data(), coded.bytes.size());
  REQUIRE(parseStreamHeader(coded.bytes.data() + parsed.frames[2].offset, parsed.frames[2].length)
              .features.clampedTangents);
  CHECK(checkPrefixesOf(coded, 2) > 10);
}

TEST_CASE("clamped tangents: a vertex is placed strictly inside its cell, its normal coordinate kept where it can be",
          "[sequence][clamped]") {
  std::mt19937 rng(33);
  std::uniform_real_distribution<double> wide(-2.5, 2.5), normal(-0.8, 0.8);
  int moved = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    // The frame of a random configuration's sign-changing edges.
    const std::uint8_t corners = std::uint8_t(1 + rng() % 254);
    const LocalFrame frame = computeSheetFrame(corners, changingEdges(corners));
    const Vec3 r{wide(rng), wide(rng), normal(rng)};
    const Vec3 p = clampIntoCell(frame, r);
    for (int a = 0; a < 3; ++a) {
      CHECK(p[std::size_t(a)] >= kCellClampMargin);
      CHECK(p[std::size_t(a)] <= 1 - kCellClampMargin);
    }
    const Vec3 unclamped = frame.toCell(r);
    bool inside = true;
    for (double v : unclamped) inside = inside && v >= kCellClampMargin && v <= 1 - kCellClampMargin;
    if (inside) {
      CHECK(p == unclamped);  // a vertex inside stays where its coordinates put it
      continue;
    }
    const Vec3 base = frame.toCell({0, 0, r[2]});
    bool baseInside = true;
    for (double v : base) baseInside = baseInside && v >= kCellClampMargin && v <= 1 - kCellClampMargin;
    if (!baseInside) continue;
    // It slid along its tangent plane: the normal coordinate its bin codes is kept.
    const Vec3 local = frame.toLocal(p);
    CHECK(local[2] == Approx(r[2]).margin(1e-12));
    ++moved;
  }
  CHECK(moved > 100);
  // NaN (a hostile stream's range) is placed too.
  const LocalFrame frame = computeSheetFrame(0x01, changingEdges(0x01));
  const Vec3 p = clampIntoCell(frame, {NAN, 0, 0});
  for (double v : p) CHECK((v >= kCellClampMargin && v <= 1 - kCellClampMargin));
}

// Also writes the golden stream tests/data/golden/clamped_tangents.isozs
// (ISOZ_WRITE_GOLDEN=FILE isoz_sequence_tests "[clamped][header]").
TEST_CASE("clamped tangents: the features field only from minor 4 and with bit 5, a 3.3 reader refuses it",
          "[sequence][clamped][header]") {
  const Coded coded = encodeDrifting(3, 30, true);
  const ParsedSequence parsed = parseSequence(coded.bytes.data(), coded.bytes.size());
  const SequenceFrameView& frame = parsed.frames[2];
  const std::uint8_t* stream = coded.bytes.data() + frame.offset;
  const std::vector<std::uint8_t> as(stream, stream + frame.length);
  const StreamHeader h = parseStreamHeader(as.data(), as.size());
  REQUIRE(h.features.clampedTangents);
  // As written: 3.4, the contexts byte's bit 1 set, the features varint 0x01 after it.
  CHECK(stream[5] == 4);
  const std::uint8_t contexts = h.features.refinedReferences ? 0xEF : 0xE7;  // with or without 3.3's bit 3
  CHECK(withContexts(as, 4, contexts) == as);
  // A 3.3 stream's bit 1 is part of the scheme: unknown (a 3.3 decoder refuses 3.4's streams alike).
  CHECK(headerRefusal(withContexts(as, 3, contexts)).find("unknown context scheme") != std::string::npos);
  // Without bit 5 (reference tangents): corrupt (bits 2 and 3 need it too, so those go as well).
  CHECK(headerRefusal(withContexts(as, 4, 0xC3)).find("clamped reference tangents") != std::string::npos);
  // The features varint: an unknown bit (a later minor's) and an empty field are refused.
  auto withFeatures = [&](std::uint8_t features) {
    std::vector<std::uint8_t> s = withContexts(as, 4, contexts);
    std::size_t c = 7 + 2;
    for (int a = 0; a < 3; ++a)
      while (s[c++] & 0x80) {}
    REQUIRE(s[c + 1] == 0x01);
    s[c + 1] = features;
    const std::size_t length = s[6];
    const std::uint32_t crc = crc32(s.data() + 7, length, crc32(s.data(), 7));
    for (int i = 0; i < 4; ++i) s[7 + length + std::size_t(i)] = std::uint8_t(crc >> (8 * i));
    return s;
  };
  CHECK(headerRefusal(withFeatures(0x01)).empty());
  CHECK(headerRefusal(withFeatures(0x02)).find("unknown format features 0x2") != std::string::npos);
  CHECK(headerRefusal(withFeatures(0x00)).find("sets no feature") != std::string::npos);
  if (const char* golden = std::getenv("ISOZ_WRITE_GOLDEN")) {  // tests/data/golden/clamped_tangents.isozs
    std::ofstream out(golden, std::ios::binary);
    out.write(reinterpret_cast<const char*>(coded.bytes.data()), std::streamsize(coded.bytes.size()));
  }
}

}  // namespace isoz::test

namespace isoz::test {

TEST_CASE("clamped tangents: the features field survives writing and parsing, with either scheme, minor 4",
          "[sequence][clamped][header]") {
  for (const ContextScheme scheme : {ContextScheme::Paper, ContextScheme::Isoz})
    for (int tangents = 0; tangents < 2; ++tangents)
      for (int refined = 0; refined < 2; ++refined) {
        StreamHeader h;
        h.domain.levels = 3;
        h.features.scheme = scheme;
        h.features.interFrame = h.features.geometryReference = true;
        h.features.referenceTangents = tangents != 0;
        h.features.refinedReferences = refined != 0;
        h.features.clampedTangents = true;
        const std::vector<std::uint8_t> bytes = writeStream(h, {});
        const StreamHeader read = parseStreamHeader(bytes.data(), bytes.size());
        const FormatFeatures f = read.features;
        CHECK(f.scheme == scheme);
        CHECK(f.clampedTangents == (tangents != 0));  // only with reference tangents
        CHECK(f.refinedReferences == (tangents != 0 && refined != 0));
        CHECK(int(read.versionMinor) == (f.clampedTangents ? 4 : 0));  // the lowest minor
      }
}

}  // namespace isoz::test
