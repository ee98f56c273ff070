// isoz decode -o x.vdb from the command line: the options reach the grid,
// and the report names the path and the compression.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <string>

#include <openvdb/openvdb.h>

#include "support/run_cli.h"

namespace {

std::string tmp(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "isoz_levelset_cli";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

openvdb::FloatGrid::Ptr readGrid(const std::string& path) {
  openvdb::initialize();
  openvdb::io::File f(path);
  f.open(false);
  openvdb::FloatGrid::Ptr g = openvdb::gridPtrCast<openvdb::FloatGrid>(f.readGrid(f.beginName().gridName()));
  f.close();
  REQUIRE(g);
  return g;
}

float widestActive(const openvdb::FloatGrid& g) {
  float w = 0;
  for (auto it = g.cbeginValueOn(); it; ++it) w = std::max(w, std::fabs(*it));
  return w / float(g.voxelSize()[0]);
}

}  // namespace

TEST_CASE("decode -o x.vdb: half width, background and compression from the command line", "[levelset][cli]") {
  const std::string stream = tmp("eight.isoz");
  using isoz::test::runIsoz;
  REQUIRE(runIsoz("encode " + std::string(ISOZ_SHARED_DATA) + "/vdb/eight_ls_128.vdb -q -o " + stream).status == 0);

  const isoz::test::Run standard = runIsoz("decode " + stream + " -o " + tmp("standard.vdb"));
  CAPTURE(standard.out);
  REQUIRE(standard.status == 0);
  CHECK(standard.out.find("band brick by brick") != std::string::npos);
  const bool blosc = openvdb::io::Archive::hasBloscCompression();
  CHECK(standard.out.find(blosc ? "compression blosc" : "compression zip") != std::string::npos);
  const openvdb::FloatGrid::Ptr a = readGrid(tmp("standard.vdb"));
  CHECK(a->getName() == "ls_eight");
  CHECK(a->getGridClass() == openvdb::GRID_LEVEL_SET);
  CHECK(a->background() == Approx(3 * a->voxelSize()[0]));
  CHECK(widestActive(*a) < 3.0f);
  CHECK(widestActive(*a) > 2.8f);

  const isoz::test::Run thin =
      runIsoz("decode " + stream + " -o " + tmp("thin.vdb") + " --half-width 1.5 --background 0.25 --no-compress");
  CAPTURE(thin.out);
  REQUIRE(thin.status == 0);
  CHECK(thin.out.find("compression none") != std::string::npos);
  const openvdb::FloatGrid::Ptr b = readGrid(tmp("thin.vdb"));
  CHECK(b->background() == 0.25f);
  CHECK(widestActive(*b) < 1.5f);
  CHECK(b->activeVoxelCount() < a->activeVoxelCount() * 2 / 3);
  // Uncompressed, fewer voxels take more bytes.
  CHECK(std::filesystem::file_size(tmp("thin.vdb")) > std::filesystem::file_size(tmp("standard.vdb")));

  // A --bbox decode takes the options too: the local band of its mesh, signed by the mesh.
  const isoz::test::Run region =
      runIsoz("decode " + stream + " -o " + tmp("region.vdb") + " --bbox -10,-10,-10,10,10,10 --half-width 2");
  CAPTURE(region.out);
  REQUIRE(region.status == 0);
  CHECK(region.out.find("signed by its pseudo-normals") != std::string::npos);
  CHECK(widestActive(*readGrid(tmp("region.vdb"))) < 2.0f);
  // A prefix beyond the octree's levels is signed by the octree; within them, by the mesh.
  const isoz::test::Run late = runIsoz("decode " + stream + " -o " + tmp("late.vdb") + " --fraction 0.7");
  CAPTURE(late.out);
  REQUIRE(late.status == 0);
  CHECK(late.out.find("signed by the octree") != std::string::npos);
  const isoz::test::Run early = runIsoz("decode " + stream + " -o " + tmp("early.vdb") + " --level 4");
  CAPTURE(early.out);
  REQUIRE(early.status == 0);
  CHECK(early.out.find("signed by its pseudo-normals") != std::string::npos);
  CHECK(readGrid(tmp("early.vdb"))->activeVoxelCount() > 1000);

  const isoz::test::Run bad = runIsoz("decode " + stream + " -o " + tmp("bad.vdb") + " --half-width -1");
  CHECK(bad.status != 0);
}

TEST_CASE("decode --all --format vdb: sequence frames take the level set options", "[levelset][cli][sequence]") {
  using isoz::test::runIsoz;
  const std::string in = std::string(ISOZ_SHARED_DATA) + "/meshes/sphere_162v.off", seq = tmp("anim.isozs");
  REQUIRE(runIsoz("encode --sequence " + in + " " + in + " --resolution 32 -q -o " + seq).status == 0);
  std::filesystem::remove_all(tmp("frames"));
  const isoz::test::Run all =
      runIsoz("decode " + seq + " --all --format vdb --half-width 2 --background 0.5 -o " + tmp("frames/"));
  CAPTURE(all.out);
  REQUIRE(all.status == 0);
  for (const char* frame : {"frame_0000.vdb", "frame_0001.vdb"}) {
    const openvdb::FloatGrid::Ptr g = readGrid(tmp("frames/") + frame);
    CHECK(g->background() == 0.5f);
    CHECK(g->activeVoxelCount() > 1000);
    CHECK(widestActive(*g) < 2.0f);
  }
}
