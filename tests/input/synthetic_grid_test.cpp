// buildOctree on grids made in code, checked against a brute-force octree
// built from the grid's own values over the same domain.
#include <catch2/catch.hpp>

#include <algorithm>
#include <climits>

#include "input_test_support.h"
#include "isoz/codec.h"
#include "isoz/core/codec/surface_vertices.h"
#include "isoz/core/mesh/dual_contour.h"
#include "isoz/input/vertex_placement.h"
#include "support/shapes.h"

using namespace isoz;
using namespace isoz::test;
using openvdb::Coord;

namespace {

struct Shape {
  const char* name;
  int n;  // lattice points 0..n per axis are written into the grid
  InsideFn inside;
};

std::vector<Shape> shapes() {
  return {
      {"sphere", 64, sphere(31.3, 32.1, 30.7, 20.2)},
      {"torus", 64, torus(32, 32, 32, 18, 6.5)},
      {"nested shells", 64, nestedShells(32.2, 6, 14, 24)},
      {"gyroid", 64, gyroid(32, 29, 16)},
      {"box touching the volume boundary", 32, box(0, 0, 0, 20, 32, 9)},
      {"single voxel", 16, box(5, 9, 3, 5, 9, 3)},
      {"random signs", 16, randomSigns(11, 0.5, 16)},
  };
}

enum class Style {
  Dense,   // every written voxel active, two values
  Pruned,  // as Dense, then pruned: constant leaves become tiles, inside next to outside
  Mixed,   // varying values, some voxels inactive (their values still count)
};

InputGrid makeGrid(const Shape& s, Coord offset, Inside side, Style style) {
  const bool above = side == Inside::Above;
  const float in = above ? 1.0f : -1.0f, out = -in, background = above ? -3.0f : 3.0f;
  auto grid = openvdb::FloatGrid::create(background);
  auto acc = grid->getAccessor();
  for (int z = 0; z <= s.n; ++z)
    for (int y = 0; y <= s.n; ++y)
      for (int x = 0; x <= s.n; ++x) {
        const Coord ijk = offset + Coord(x, y, z);
        float v = s.inside(x, y, z) ? in : out;
        if (style == Style::Mixed) {
          v *= 0.25f + float((x + 2 * y + 3 * z) % 5);  // still the same side of 0
          if ((x * 7 + y * 3 + z) % 4 == 0) {
            acc.setValueOff(ijk, v);
            continue;
          }
        }
        acc.setValueOn(ijk, v);
      }
  if (style == Style::Pruned) grid->tree().prune();
  InputGrid g;
  g.grid = grid;
  g.iso = 0;
  g.inside = side;
  g.name = s.name;
  return g;
}

// Brute-force inside bbox over a region known to hold every inside point.
openvdb::CoordBBox insideBox(const InputGrid& in, const openvdb::CoordBBox& region) {
  GridSign sign(in);
  openvdb::CoordBBox box;
  for (auto it = region.beginZYX(); it; ++it)
    if (sign(*it)) box.expand(*it);
  return box;
}

void checkBuilt(const InputGrid& in, const openvdb::CoordBBox& region) {
  const BuiltOctree built = buildOctree(in);
  const Domain& d = built.octree.domain();
  REQUIRE(d == built.header.domain);

  // Domain: one outside point of margin below the inside bbox, smallest depth.
  const openvdb::CoordBBox box = insideBox(in, region);
  REQUIRE(!box.empty());
  CHECK(d.origin == std::array<int, 3>{box.min().x() - 1, box.min().y() - 1, box.min().z() - 1});
  CHECK(built.stats.insideMin == std::array<int, 3>{box.min().x(), box.min().y(), box.min().z()});
  CHECK(built.stats.insideMax == std::array<int, 3>{box.max().x(), box.max().y(), box.max().z()});
  const int span = std::max({box.dim().x(), box.dim().y(), box.dim().z()}) + 1;
  CHECK((1 << d.levels) >= span);
  CHECK((d.levels == 1 || (1 << (d.levels - 1)) < span));

  const SignOctree ref = referenceOctree(in, d);
  REQUIRE(built.octree == ref);
  CHECK(built.stats.surfaceCells == ref.surfaceCellCount());
  CHECK(built.octree.complete());

  // Every lattice point's sign is the grid's.
  GridSign sign(in);
  const int n = 1 << d.levels;
  std::size_t wrong = 0;
  for (int z = 0; z <= n; ++z)
    for (int y = 0; y <= n; ++y)
      for (int x = 0; x <= n; ++x)
        wrong += built.octree.pointSign(x, y, z) != int(sign(d.origin[0] + x, d.origin[1] + y, d.origin[2] + z));
  CHECK(wrong == 0);

  // Placing the vertices before the octree is built, from the surface cells
  // alone (the encoder's order at scale), gives the same octree and positions.
  for (const Placement placement : {Placement::Barycenter, Placement::Qef}) {
    CAPTURE(placementName(placement));
    const std::vector<Vec3> expected = placeVertices(in, built.octree, surfaceVertices(built.octree), placement);
    InputGrid copy = in;
    std::vector<Vec3> positions;
    const BuiltOctree both = buildOctreeAndPlace(copy, placement, positions);
    CHECK(!copy.grid);  // released in between
    CHECK(both.octree == built.octree);
    CHECK(both.stats.surfaceCells == built.stats.surfaceCells);
    CHECK(positions == expected);

    // ... and as bricks (the encoder at scale), the same stream.
    EncodeOptions opt;
    opt.brickSurfaceCells = std::max<std::size_t>(built.stats.surfaceCells / 16, 1);  // several bricks
    InputGrid again = in;
    std::vector<Vec3> brickPositions;
    BuiltBricks bricks =
        buildBricksAndPlace(again, placement, BrickChoice{-1, opt.brickSurfaceCells, 2}, brickPositions);
    CHECK(!again.grid);
    CHECK(brickPositions == expected);
    CHECK(bricks.meshVertices == meshVertexCount(built.octree));
    CHECK(bricks.stats.surfaceCells == built.stats.surfaceCells);
    const std::vector<std::uint8_t> whole = encodeStream(built.octree, built.header, opt, nullptr, &expected);
    CHECK(encodeStream(std::move(bricks.split), bricks.header, opt, nullptr, std::move(brickPositions)) == whole);
  }

  std::vector<std::uint8_t> bytes = encodeStream(built.octree, built.header);
  Decoded dec = decodeStream(bytes.data(), bytes.size());
  CHECK(dec.complete);
  CHECK(dec.octree == built.octree);
  CHECK(dec.header.gridName == in.name);
}

}  // namespace

TEST_CASE("synthetic shapes give exactly the brute-force octree", "[input][octree]") {
  const Coord offsets[] = {Coord(0, 0, 0), Coord(-37, 5, 1003), Coord(-64, -64, -64)};
  int k = 0;
  for (const Shape& s : shapes())
    for (Style style : {Style::Dense, Style::Pruned, Style::Mixed}) {
      const Coord off = offsets[k % 3];
      const Inside side = (k % 2) ? Inside::Above : Inside::Below;
      ++k;
      CAPTURE(s.name, int(style), off, int(side));
      const InputGrid in = makeGrid(s, off, side, style);
      checkBuilt(in, openvdb::CoordBBox(off, off + Coord(s.n)));
    }
}

TEST_CASE("pruning leaves inside tiles next to outside tiles with no leaf between", "[input][octree][tiles]") {
  const Shape s{"aligned box", 47, box(8, 16, 8, 39, 31, 23)};  // points 0..47: whole leaves
  const InputGrid in = makeGrid(s, Coord(0), Inside::Below, Style::Pruned);
  REQUIRE(in.grid->tree().leafCount() == 0);  // only tiles are left
  checkBuilt(in, openvdb::CoordBBox(Coord(0), Coord(s.n)));
  // An axis-aligned box of a x b x c points has (a+1)(b+1)(c+1) - (a-1)(b-1)(c-1) surface cells.
  CHECK(buildOctree(in).stats.surfaceCells == std::size_t(33 * 17 * 17 - 31 * 15 * 15));
}

TEST_CASE("tiles at every internal level count, active or not", "[input][octree][tiles]") {
  auto grid = openvdb::FloatGrid::create(1.0f);
  openvdb::FloatTree& tree = grid->tree();
  // A 128^3 inactive inside tile (level 2) touching an 8^3 active outside tile
  // and an 8^3 inactive inside tile, and two leaves with a few voxels.
  tree.addTile(2, Coord(0, 0, 0), -1.0f, false);
  tree.addTile(1, Coord(128, 0, 0), 0.5f, true);
  tree.addTile(1, Coord(128, 8, 0), -0.5f, false);
  auto acc = grid->getAccessor();
  acc.setValueOn(Coord(-1, 3, 4), -0.25f);
  acc.setValueOn(Coord(-2, 3, 4), 0.25f);
  acc.setValueOff(Coord(-3, 60, 70), 0.0f);  // iso itself is inside (value <= iso)
  REQUIRE(tree.leafCount() == 2);
  InputGrid in;
  in.grid = grid;
  in.name = "tiles";
  checkBuilt(in, openvdb::CoordBBox(Coord(-8, -8, -8), Coord(143, 135, 135)));
}

TEST_CASE("fill() regions: a hollow cube with a solid core", "[input][octree][tiles]") {
  auto grid = openvdb::FloatGrid::create(2.0f);
  grid->fill(openvdb::CoordBBox(Coord(-20, -21, -22), Coord(43, 44, 45)), -1.0f, true);
  grid->fill(openvdb::CoordBBox(Coord(-12, -12, -12), Coord(35, 35, 35)), 1.0f, false);
  grid->fill(openvdb::CoordBBox(Coord(0, 0, 0), Coord(23, 23, 23)), -1.0f, false);
  InputGrid in;
  in.grid = grid;
  in.name = "fill";
  checkBuilt(in, openvdb::CoordBBox(Coord(-24), Coord(48)));
}

TEST_CASE("the header carries the grid's affine transform", "[input][transform]") {
  auto grid = openvdb::FloatGrid::create(1.0f);
  grid->tree().setValueOn(Coord(3, -4, 5), -1.0f);
  openvdb::math::Mat4d m = openvdb::math::Mat4d::identity();
  m.preScale(openvdb::Vec3d(0.5, 0.25, 2.0));
  m.postRotate(openvdb::math::X_AXIS, 0.3);
  m.postRotate(openvdb::math::Z_AXIS, -1.1);
  m.postTranslate(openvdb::Vec3d(10, -20, 30));
  grid->setTransform(openvdb::math::Transform::createLinearTransform(m));
  InputGrid in;
  in.grid = grid;
  const BuiltOctree built = buildOctree(in);
  CHECK(!built.header.transform.isScaleTranslate());
  for (const Coord& ijk :
       {Coord(0, 0, 0), Coord(1, 0, 0), Coord(0, 1, 0), Coord(0, 0, 1), Coord(3, -4, 5), Coord(-70, 12, 9)}) {
    const openvdb::Vec3d w = grid->transform().indexToWorld(ijk);
    const auto a = built.header.transform.apply(ijk.x(), ijk.y(), ijk.z());
    for (int i = 0; i < 3; ++i) CHECK(a[i] == Approx(w[i]).margin(1e-12));
  }
  // Scale and translation only stay recognisable as such.
  grid->setTransform(openvdb::math::Transform::createLinearTransform(0.125));
  grid->transform().postTranslate(openvdb::Vec3d(1, 2, 3));
  const BuiltOctree b2 = buildOctree(in);
  CHECK(b2.header.transform.isScaleTranslate());
  CHECK(b2.header.transform.apply(8, 0, 0)[0] == Approx(2.0));
  CHECK(b2.header.transform.apply(0, 0, 0)[2] == Approx(3.0));
}
