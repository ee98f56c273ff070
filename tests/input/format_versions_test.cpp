// Streams of earlier format versions: a 2.0 stream written by the encoder of
// that version (tests/data/head_mr_format_2_0.isoz, `isoz encode
// head_mr_vtk_48x62x42_uint8.raw.gz --iso 60` at commit 446cac3) still
// decodes, the single geometry contexts still write it byte for byte, and the
// mixed geometry of 2.4 codes the same vertices in fewer bytes (with nearest
// bins; the default optimised tangent bins move some). The ranked bins of 2.5
// code the same bins again, in other bits.
#include <catch2/catch.hpp>

#include "isoz/core/format/stream_format.h"

#include <fstream>
#include <iterator>

#include "isoz/codec.h"
#include "isoz/core/codec/surface_vertices.h"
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

// The stream `isoz encode` makes of the source, with the geometry contexts asked for.
std::vector<std::uint8_t> encodeHeadMr(bool mixed, double rdoTangent = 0, bool ranked = false) {
  InputOptions in;
  in.iso = 60;
  const InputGrid grid = loadInput(test::sharedData("volumes/head_mr_vtk_48x62x42_uint8.raw.gz"), in);
  BuiltOctree built = buildOctree(grid);
  const std::vector<Vec3> positions =
      placeVertices(grid, built.octree, surfaceVertices(built.octree), defaultPlacement(grid));
  EncodeOptions options;
  options.mixedGeometry = mixed;
  options.rdoTangent = rdoTangent;
  options.rankedBins = ranked;
  return encodeStream(std::move(built.octree), built.header, options, nullptr, &positions);
}

}  // namespace

TEST_CASE("a format 2.0 stream still decodes, and mixed geometry codes its vertices in fewer bytes", "[format]") {
  const std::vector<std::uint8_t> old = readFile(std::string(ISOZ_SOURCE_DIR) + "/tests/data/head_mr_format_2_0.isoz");
  REQUIRE(old.size() > 6);
  CHECK(old[4] == 2);
  CHECK(old[5] == kFormatMinorUnmixed);

  const std::vector<std::uint8_t> single = encodeHeadMr(false);
  CHECK(single == old);  // the 2.0 writer is unchanged, byte for byte

  const std::vector<std::uint8_t> mixed = encodeHeadMr(true);  // nearest bins, as 2.0 had
  CHECK(mixed[5] == kFormatMinorMixed);
  const Decoded a = decodeStream(old.data(), old.size());
  const Decoded b = decodeStream(mixed.data(), mixed.size());
  CHECK(a.octree == b.octree);
  CHECK(a.vertexPositions == b.vertexPositions);  // same quantisation, other contexts
  CHECK_FALSE(a.header.mixedGeometry);
  CHECK(b.header.mixedGeometry);
  // Measured: 24,783 B against 22,403 B (-9.6%); the bound leaves room for model tuning.
  CHECK(mixed.size() * 100 < old.size() * 95);
  // The default rate-distortion optimised tangent bins: fewer bytes still,
  // the same octree, normals as before.
  const std::vector<std::uint8_t> optimised = encodeHeadMr(true, EncodeOptions().rdoTangent, false);
  CHECK(optimised.size() < mixed.size());
  const Decoded c = decodeStream(optimised.data(), optimised.size());
  CHECK(c.octree == a.octree);
  CHECK(c.vertexPositions != a.vertexPositions);
  // Normals as before: the normal bins are coded first (the 'N' chunk) with
  // contexts that see only normal bins, so the same bins are the same bytes.
  auto normalChunk = [](const std::vector<std::uint8_t>& bytes) {
    const ParsedStream p = parseStream(bytes.data(), bytes.size());
    for (const ChunkView& v : p.chunks)
      if (v.type == ChunkType::GeometryNormal)
        return std::vector<std::uint8_t>(bytes.begin() + std::ptrdiff_t(v.offset),
                                         bytes.begin() + std::ptrdiff_t(v.offset + v.length));
    FAIL("no normal chunk");
    return std::vector<std::uint8_t>{};
  };
  CHECK(normalChunk(optimised) == normalChunk(mixed));
}

TEST_CASE("ranked bins (format 2.5) code the bins of 2.4's mixed geometry, and a decoder reads both", "[format]") {
  const std::vector<std::uint8_t> digits = encodeHeadMr(true, 0, false);
  const std::vector<std::uint8_t> ranked = encodeHeadMr(true, 0, true);
  CHECK(digits[5] == kFormatMinorMixed);
  CHECK(ranked[5] == kFormatMinorRanked);
  const Decoded a = decodeStream(digits.data(), digits.size());
  const Decoded b = decodeStream(ranked.data(), ranked.size());
  CHECK_FALSE(a.header.rankedBins);
  CHECK(b.header.rankedBins);
  CHECK(b.header.mixedGeometry);
  CHECK(a.octree == b.octree);
  // Nearest bins both: the same quantised positions, from other bits.
  CHECK(a.vertexPositions == b.vertexPositions);
  CHECK(digits != ranked);
  // Every prefix of the ranked geometry decodes (positions of the vertices
  // not reached stay at their predictions).
  for (std::size_t cut = ranked.size() - 1; cut > ranked.size() * 9 / 10; cut -= 97) {
    DecodeOptions o;
    o.allowPrefix = true;
    o.maxBytes = cut;
    const Decoded p = decodeStream(ranked.data(), ranked.size(), o);
    CHECK(p.octree == b.octree);
    CHECK(p.normalsDecoded <= b.normalsDecoded);
  }
}
