// decodeSurfaceToSink hands over the mesh of decodeSurfaceByBricks, piece by
// piece: every polygon once, at the same positions.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <mutex>
#include <vector>

#include <openvdb/tools/LevelSetSphere.h>

#include "isoz/codec.h"
#include "isoz/decoder.h"
#include "isoz/input.h"
#include "levelset/level_set_streams.h"
#include "support/implicit_octree.h"
#include "support/shapes.h"

using namespace isoz;
using isoz::test::gyroid;
using isoz::test::implicitOctree;

namespace {

// A polygon as its vertex positions, from its least one on (orientation kept).
using Polygon = std::vector<Vec3>;

void addPolygons(const PolygonMesh& m, std::vector<Polygon>& out) {
  for (std::size_t f = 0; f < m.faceCount(); ++f) {
    Polygon p;
    for (std::size_t k = 0; k < m.faceSize(f); ++k) p.push_back(m.positions[m.face(f)[k]]);
    std::rotate(p.begin(), std::min_element(p.begin(), p.end()), p.end());
    out.push_back(std::move(p));
  }
}

// A sphere in bricks, with geometry or without (Dual Contouring's own vertices).
std::vector<std::uint8_t> bricksStream(int brickLevel, bool geometry) {
  openvdb::initialize();
  const openvdb::FloatGrid::Ptr g =
      openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(27.4f, openvdb::Vec3f(0.3f, 2.1f, -5.6f), 1.0f);
  if (geometry) return test::encodeLevelSet(g, brickLevel);
  BuiltOctree built = buildOctree(inputFromGrid(g));
  EncodeOptions opt;
  opt.brickLevel = brickLevel;
  return encodeStream(built.octree, built.header, opt);
}

}  // namespace

// Shapes whose doubled dual edges lie on brick faces (brick_seam_test.cpp):
// the set-apart polygons, which use vertices of several bricks.
std::vector<std::uint8_t> doubledEdgesStream(int shape) {
  const SignOctree octree =
      shape ? implicitOctree(6,
                             [](double x, double y, double z) {
                               return std::fabs(std::fmod(x + 0.5 * y + 0.25 * z, 7.0) - 3.5) < 0.6 && x > 2 && y > 2 &&
                                      z > 2 && x < 62 && y < 62 && z < 62;
                             })
            : implicitOctree(6, gyroid(32, 29, 16));
  EncodeOptions opt;
  opt.brickLevel = 2;
  return encodeStream(octree, {}, opt);
}

TEST_CASE("decodeSurfaceToSink hands over every polygon of the whole decode once", "[levelset][sink]") {
  std::size_t doubled = 0;
  for (int input = 0; input < 4; ++input) {
    const std::vector<std::uint8_t> bytes = input < 2 ? bricksStream(2, input == 0) : doubledEdgesStream(input - 2);
    const DecodedSurface whole = decodeSurfaceByBricks(bytes.data(), bytes.size());
    std::vector<Polygon> expected, got;
    addPolygons(whole.mesh, expected);
    std::mutex lock;
    std::size_t pieces = 0;
    SparseBitGrid inside, wholeInside;
    const DecodedSurface s = decodeSurfaceToSink(
        bytes.data(), bytes.size(),
        [&](PolygonMesh&& piece) {
          for (std::uint32_t v : piece.faceVertices) REQUIRE(v < piece.vertexCount());
          std::lock_guard<std::mutex> g(lock);
          ++pieces;
          addPolygons(piece, got);
        },
        {}, &inside);
    decodeSurfaceByBricks(bytes.data(), bytes.size(), {}, nullptr, &wholeInside);
    REQUIRE(s.decoded.bricksDecoded > 1);
    CHECK(pieces == s.decoded.bricksDecoded + 1);
    CHECK(s.mesh.faceCount() == 0);
    CHECK(s.decoded.surfaceVertices + s.meshing.faceVertices == whole.mesh.vertexCount());
    doubled += s.meshing.faceVertices;
    std::sort(expected.begin(), expected.end());
    std::sort(got.begin(), got.end());
    CHECK(got.size() == expected.size());
    CHECK(got == expected);
    const std::uint32_t n = std::uint32_t(1) << s.decoded.header.domain.levels;
    std::size_t differ = 0;
    for (std::uint32_t z = 0; z < n; ++z)
      for (std::uint32_t y = 0; y < n; ++y)
        for (std::uint32_t x = 0; x < n; ++x) differ += inside.test(x, y, z) != wholeInside.test(x, y, z);
    CHECK(differ == 0);
  }
  CHECK(doubled > 0);  // the set-apart polygons were there
}

TEST_CASE("decodeSurfaceToSink refuses what decodeSurfaceByBricks refuses", "[levelset][sink]") {
  const std::vector<std::uint8_t> bytes = bricksStream(2, true);
  const SurfacePieceSink sink = [](PolygonMesh&&) {};
  DecodeOptions prefix;
  prefix.maxBytes = bytes.size() / 2;
  prefix.allowPrefix = true;
  CHECK_THROWS_AS(decodeSurfaceToSink(bytes.data(), bytes.size(), sink, prefix), std::invalid_argument);
  CHECK_THROWS_AS(decodeSurfaceToSink(bytes.data(), bytes.size() - 1, sink), FormatError);
}
