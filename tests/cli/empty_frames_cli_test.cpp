// Empty frames, as simulation caches have them (the liquid not yet emitted,
// or all drained): a .vdb whose level set has no active voxels, or whose
// values are all outside. isoz codes them as an empty surface (the smallest
// domain, its root a leaf: no format change) and says so in a note; they
// decode to empty meshes and to empty level sets.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <openvdb/openvdb.h>
#include <openvdb/tools/LevelSetSphere.h>
#include <nlohmann/json.hpp>

#include "support/run_cli.h"

namespace {

using isoz::test::Run;
Run run(const std::string& args) { return isoz::test::runIsoz(args); }

std::string scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("isoz_cli_empty_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

constexpr float kVoxel = 0.5f;

// A frame file: one level set "surface", voxel 0.5 (the frames share it).
// radius 0: an empty grid, as a solver writes before the liquid exists;
// radius < 0: a band of outside values only (a drained frame whose band was kept).
std::string writeFrame(const std::string& path, float radius) {
  openvdb::initialize();
  openvdb::FloatGrid::Ptr g;
  if (radius > 0) {
    g = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(radius, openvdb::Vec3f(1, 2, 3), kVoxel);
  } else {
    g = openvdb::FloatGrid::create(3 * kVoxel);
    g->setTransform(openvdb::math::Transform::createLinearTransform(kVoxel));
    g->setGridClass(openvdb::GRID_LEVEL_SET);
    if (radius < 0)
      for (int i = 0; i < 8; ++i) g->tree().setValueOn(openvdb::Coord(i, 2 * i, -i), 2 * kVoxel);
  }
  g->setName("surface");
  openvdb::io::File f(path);
  f.write({g});
  f.close();
  return path;
}

nlohmann::json statsOf(const std::string& mesh) {
  const Run r = run("stats --json " + mesh);
  CAPTURE(mesh, r.out);
  REQUIRE(r.status == 0);
  return nlohmann::json::parse(r.out);
}

// An empty mesh file as written: no vertex and no face. (`isoz stats`
// refuses a mesh without vertices, so the file is read here: a PLY's header
// counts, an OBJ's "v" and "f" lines.)
void requireEmptyMeshFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  REQUIRE(f);
  std::string line;
  std::size_t vertices = 0, faces = 0, lines = 0;
  const bool ply = path.size() > 4 && path.compare(path.size() - 4, 4, ".ply") == 0;
  while (std::getline(f, line) && ++lines < 1000) {
    if (ply) {
      if (line.rfind("element vertex ", 0) == 0) vertices += std::stoul(line.substr(15));
      if (line.rfind("element face ", 0) == 0) faces += std::stoul(line.substr(13));
      if (line.rfind("end_header", 0) == 0) break;
    } else {
      vertices += line.rfind("v ", 0) == 0;
      faces += line.rfind("f ", 0) == 0;
    }
  }
  CAPTURE(path, lines);
  CHECK(lines > (ply ? 3 : 0));  // a PLY header was there
  CHECK(vertices == 0);
  CHECK(faces == 0);
}

}  // namespace

TEST_CASE("a sequence with empty first, middle and last frames round-trips", "[cli][sequence][empty]") {
  const std::string dir = scratch("sequence");
  // Empty, sphere, drained (outside values only), sphere, empty.
  const std::vector<float> radii = {0.0f, 4.0f, -1.0f, 5.0f, 0.0f};
  std::string list;
  for (std::size_t k = 0; k < radii.size(); ++k)
    list += " " + writeFrame(dir + "/f" + std::to_string(k) + ".vdb", radii[k]);
  const std::string seq = dir + "/anim.isozs";
  for (const char* keys : {"30", "1"}) {  // inter frames against empty references, and every frame alone
    CAPTURE(keys);
    const Run enc = run("encode --sequence" + list + " --key-interval " + keys + " --json -o " + seq);
    CAPTURE(enc.out);
    REQUIRE(enc.status == 0);
    const nlohmann::json j = nlohmann::json::parse(enc.out.substr(enc.out.find('{')));
    REQUIRE(j["frames"].size() == radii.size());

    const Run info = run("info --json " + seq);
    REQUIRE(info.status == 0);
    const nlohmann::json in = nlohmann::json::parse(info.out);
    REQUIRE(in["frames"].size() == radii.size());

    const std::string folder = dir + "/frames/";
    std::filesystem::remove_all(folder);
    const Run all = run("decode " + seq + " --all -q -o " + folder);
    CAPTURE(all.out);
    REQUIRE(all.status == 0);
    for (std::size_t k = 0; k < radii.size(); ++k) {
      CAPTURE(k);
      const bool empty = radii[k] <= 0;
      CHECK(j["frames"][k]["empty"] == empty);
      CHECK((j["frames"][k]["vertices"].get<long>() == 0) == empty);
      CHECK(in["frames"][k]["vertices"] == j["frames"][k]["vertices"]);
      char name[32];
      std::snprintf(name, sizeof name, "frame_%04d.ply", int(k));
      if (empty) {
        requireEmptyMeshFile(folder + name);
      } else {
        const nlohmann::json s = statsOf(folder + name);
        CHECK(s["vertices"] == j["frames"][k]["vertices"]);
        // Each sphere its own frame: one closed surface of genus 0, its size.
        CHECK(s["components"] == 1);
        CHECK(s["genus"] == 0);
        CHECK(s["watertight"] == true);
        CHECK(s["manifold"] == true);
        const double side = s["bbox"]["max"][0].get<double>() - s["bbox"]["min"][0].get<double>();
        CHECK(side == Approx(2 * radii[k]).margin(2 * kVoxel));
      }
    }
  }
  // The decoded empty frame as a level set: no voxels, an outside background, no error.
  const Run vdb = run("decode " + seq + " --frame 2 -q -o " + dir + "/f2_out.vdb");
  CAPTURE(vdb.out);
  REQUIRE(vdb.status == 0);
  openvdb::io::File f(dir + "/f2_out.vdb");
  f.open();
  const openvdb::GridPtrVecPtr grids = f.getGrids();
  f.close();
  REQUIRE(grids->size() == 1);
  const auto g = openvdb::gridPtrCast<openvdb::FloatGrid>(grids->front());
  REQUIRE(g);
  CHECK(g->activeVoxelCount() == 0);
  CHECK(g->background() > 0);
}

TEST_CASE("one empty .vdb encodes to an empty surface, with a note saying so", "[cli][empty]") {
  const std::string dir = scratch("single");
  for (const float radius : {0.0f, -1.0f}) {
    CAPTURE(radius);
    const std::string in = writeFrame(dir + "/empty.vdb", radius), out = dir + "/empty.isoz";
    const Run enc = run("encode " + in + " -q -o " + out);
    CAPTURE(enc.out);
    REQUIRE(enc.status == 0);
    // -q keeps the note: a user who expected a surface must hear that there is none.
    CHECK(enc.out.find("isoz: note: ") != std::string::npos);
    CHECK(enc.out.find(radius == 0 ? "grid 'surface' is empty" : "no point of grid 'surface' is inside") !=
          std::string::npos);
    CHECK(enc.out.find("empty surface") != std::string::npos);
    for (const char* ext : {"ply", "obj"}) {
      const std::string mesh = dir + "/empty." + ext;
      const Run dec = run("decode " + out + " -q -o " + mesh);
      CAPTURE(dec.out);
      REQUIRE(dec.status == 0);
      requireEmptyMeshFile(mesh);
    }
    const Run info = run("info --json " + out);
    CAPTURE(info.out);
    REQUIRE(info.status == 0);
  }
}
