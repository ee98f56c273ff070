// addInPieces (levelset/mesh_pieces.h): a mesh banded a few faces at a time,
// as levelSetGrid bands a prefix's mesh, is the band of the mesh in one
// piece: the same active voxels, the same values, the same tiles.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstddef>

#include <openvdb/tools/LevelSetSphere.h>

#include "isoz/decoder.h"
#include "isoz/levelset/band_grid.h"
#include "isoz/levelset/mesh_pieces.h"
#include "levelset/level_set_streams.h"

using namespace isoz;

TEST_CASE("a mesh banded in pieces of any size is its band in one piece", "[levelset]") {
  openvdb::initialize();
  const std::vector<std::uint8_t> bytes = test::encodeLevelSet(
      openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(21.3f, openvdb::Vec3f(1.7f, -4.2f, 30.1f), 0.5f), 3,
      "ball");
  SparseBitGrid inside;
  const DecodedSurface s = decodeSurfaceByBricks(bytes.data(), bytes.size(), {}, nullptr, &inside);
  const std::size_t faces = s.mesh.faceCount();
  REQUIRE(faces > 1000);
  levelset::BandGrid whole(s.decoded.header, {});
  whole.add(s.mesh);
  const openvdb::FloatGrid::Ptr one = whole.finish(inside);
  REQUIRE(one->activeVoxelCount() > 10000);
  for (const std::size_t size : {std::size_t(7), std::size_t(97), faces - 1, faces}) {
    CAPTURE(size, faces);
    levelset::BandGrid band(s.decoded.header, {});
    levelset::addInPieces(band, s.mesh, size);
    const openvdb::FloatGrid::Ptr pieces = band.finish(inside);
    CHECK(pieces->activeVoxelCount() == one->activeVoxelCount());
    // Every voxel of the pieces' band is the one piece's, active and of the
    // same value (float rounding aside: each distance is to one feature,
    // found in the piece that holds it).
    auto acc = one->getConstAccessor();
    std::size_t missing = 0, differ = 0;
    for (auto it = pieces->cbeginValueOn(); it; ++it) {
      float v = 0;
      if (!acc.probeValue(it.getCoord(), v)) ++missing;
      differ += std::fabs(v - *it) > 1e-6f;
    }
    CHECK(missing == 0);
    CHECK(differ == 0);
    // The same inactive values and tiles (signed by the same inside points).
    auto mine = pieces->getConstAccessor();
    std::size_t otherValue = 0;
    const openvdb::CoordBBox box = one->evalActiveVoxelBoundingBox();
    for (int z = box.min().z() - 3; z <= box.max().z() + 3; z += 2)
      for (int y = box.min().y() - 3; y <= box.max().y() + 3; y += 2)
        for (int x = box.min().x() - 3; x <= box.max().x() + 3; x += 2) {
          const openvdb::Coord c(x, y, z);
          if (!mine.isValueOn(c)) otherValue += mine.getValue(c) != acc.getValue(c);
        }
    CHECK(otherValue == 0);
  }
  CHECK_THROWS_AS(levelset::addInPieces(whole, s.mesh, 0), std::invalid_argument);
}
