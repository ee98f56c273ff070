// Meshes in, level sets out.
#include <catch2/catch.hpp>

#include <cmath>

#include "input_test_support.h"
#include "isoz/input/mesh_input.h"
#include "isoz/levelset/level_set_output.h"

using namespace isoz;
using namespace isoz::test;
using openvdb::Coord;

namespace {

// A unit cube as 6 outward quads.
std::string cubeOff() {
  return "OFF\n8 6 0\n"
         "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
         "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 2 3 7 6\n4 1 2 6 5\n4 0 4 7 3\n";
}

}  // namespace

TEST_CASE("OpenMesh faces: polygons are triangulated, refused and separated faces are counted", "[input][mesh]") {
  ScratchDir dir;
  writeText(dir.file("cube.off"), cubeOff());
  input::TriangleSoup cube = input::readMeshFile(dir.file("cube.off"));
  CHECK(cube.fileFaces == 6);
  CHECK(cube.triangles.size() == 12);
  CHECK(cube.rejectedFaces == 0);
  CHECK(cube.separatedFaces == 0);

  // Three triangles on one edge (the third makes it non-manifold) and one
  // with a repeated vertex.
  writeText(dir.file("fan.off"),
            "OFF\n5 4 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n3 0 0 2\n");
  input::TriangleSoup fan = input::readMeshFile(dir.file("fan.off"));
  CHECK(fan.fileFaces == 4);
  CHECK(fan.rejectedFaces == 1);
  CHECK(fan.separatedFaces == 1);
  CHECK(fan.triangles.size() == 3);  // the separated face is still there

  // The same through a .gz file with the inner extension.
  std::vector<std::uint8_t> bytes;
  for (char ch : cubeOff()) bytes.push_back(std::uint8_t(ch));
  writeGz(dir.file("cube.off.gz"), bytes);
  CHECK(input::readMeshFile(dir.file("cube.off.gz")).triangles.size() == 12);
}

TEST_CASE("a mesh becomes a level set whose inside fits the requested resolution", "[input][mesh]") {
  ScratchDir dir;
  writeText(dir.file("cube.off"), cubeOff());
  for (int res : {8, 16, 33}) {
    CAPTURE(res);
    InputOptions opt;
    opt.resolution = res;
    const InputGrid in = loadInput(dir.file("cube.off"), opt);
    CHECK(in.grid->voxelSize()[0] == Approx(1.0 / (res - 2)));
    CHECK(in.name == "cube");
    const BuiltOctree built = buildOctree(in);
    // A cube spans res - 2 voxels, so res - 2 lattice points lie strictly inside (half-voxel offset).
    for (int a = 0; a < 3; ++a) CHECK(built.stats.insideMax[a] - built.stats.insideMin[a] == res - 3);
    CHECK((1 << built.octree.depth()) <= res);
    CHECK(built.header.source == SourceKind::Mesh);
  }
}

TEST_CASE("writeLevelSetVdb scan-converts on the header's lattice", "[input][mesh][output]") {
  ScratchDir dir;
  // A box [0.3, 1.3] x [-0.2, 0.8] x [0.7, 1.7] from quads and triangles.
  PolygonMesh mesh;
  const double o[3] = {0.3, -0.2, 0.7};
  for (int k = 0; k < 8; ++k) mesh.addVertex({o[0] + (k & 1), o[1] + (k >> 1 & 1), o[2] + (k >> 2 & 1)});
  mesh.addFace({0, 2, 3, 1});
  mesh.addFace({4, 5, 7, 6});
  mesh.addFace({0, 1, 5, 4});
  mesh.addFace({2, 6, 7, 3});
  mesh.addFace({1, 3, 7});
  mesh.addFace({1, 7, 5});
  mesh.addFace({0, 4, 6, 2});

  StreamHeader header;
  header.gridName = "box";
  header.transform.affine = {0.05, 0, 0, 0.01, 0, 0.05, 0, 0.02, 0, 0, 0.05, 0.03};
  const std::string path = dir.file("box.vdb");
  writeLevelSetVdb(mesh, header, path);

  openvdb::io::File file(path);
  file.open();
  auto grids = file.getGrids();
  REQUIRE(grids->size() == 1);
  auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>((*grids)[0]);
  REQUIRE(grid);
  CHECK(grid->getName() == "box");
  CHECK(grid->getGridClass() == openvdb::GRID_LEVEL_SET);
  for (const Coord& ijk : {Coord(0), Coord(3, -7, 11)}) {
    const openvdb::Vec3d w = grid->transform().indexToWorld(ijk);
    const auto a = header.transform.apply(ijk.x(), ijk.y(), ijk.z());
    for (int i = 0; i < 3; ++i) CHECK(w[i] == Approx(a[i]));
  }
  auto acc = grid->getConstAccessor();
  auto valueAt = [&](double x, double y, double z) {
    return acc.getValue(grid->transform().worldToIndexCellCentered(openvdb::Vec3d(x, y, z)));
  };
  CHECK(valueAt(0.8, 0.3, 1.2) < 0);  // centre, deep inside
  CHECK(valueAt(2.5, 0.3, 1.2) > 0);  // far outside
  // Index x = 5 and 6 are world x = 0.26 and 0.31, either side of the face x = 0.3;
  // the values are their signed distances to it.
  CHECK(acc.getValue(Coord(5, 6, 23)) == Approx(0.04).margin(1e-5));
  CHECK(acc.getValue(Coord(6, 6, 23)) == Approx(-0.01).margin(1e-5));

  // Reading it back gives a level set input whose inside is the box's lattice points.
  const InputGrid in = loadInput(path);
  CHECK(in.source == SourceKind::LevelSet);
  const BuiltOctree built = buildOctree(in);
  // x index of the faces: (0.3 - 0.01) / 0.05 = 5.8 and 25.8, so points 6..25 are inside.
  CHECK(built.stats.insideMin[0] == 6);
  CHECK(built.stats.insideMax[0] == 25);

  header.gridName.clear();
  writeLevelSetVdb(mesh, header, path);
  CHECK(loadInput(path).name == "surface");
  CHECK_THROWS_AS(writeLevelSetVdb(mesh, header, dir.file("no/such/dir/x.vdb")), std::runtime_error);
  header.transform.affine = {0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
  CHECK_THROWS_AS(writeLevelSetVdb(mesh, header, path), std::invalid_argument);
}
