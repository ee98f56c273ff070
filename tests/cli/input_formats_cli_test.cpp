// `isoz encode` on inputs as users have them: the meshes of tests/data/meshes
// (STL, CR and CRLF line endings), bad mesh files, and a simulation cache
// (.vdb with a velocity, a density fog volume and a level set).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include <openvdb/openvdb.h>
#include <openvdb/tools/LevelSetSphere.h>
#include <openvdb/tools/LevelSetUtil.h>
#include <nlohmann/json.hpp>

#include "support/run_cli.h"

namespace {

using isoz::test::Run;
Run run(const std::string& args) { return isoz::test::runIsoz(args); }

std::string meshData(const std::string& rel) { return std::string(ISOZ_SOURCE_DIR) + "/tests/data/meshes/" + rel; }

// A scratch folder of this test program, emptied first.
std::string scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("isoz_cli_input_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

std::vector<char> fileBytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

using isoz::test::requireOneErrorLine;

void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary);
  f << bytes;
}

std::string cacheVdb(const std::string& dir) {
  openvdb::initialize();
  auto vel = openvdb::Vec3SGrid::create();
  vel->setName("vel");
  vel->tree().setValueOn(openvdb::Coord(0), openvdb::Vec3s(1, 0, 0));
  auto density = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(3.0f, openvdb::Vec3f(0), 0.5f);
  openvdb::tools::sdfToFogVolume(*density);
  density->setName("density");
  auto surface = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(4.0f, openvdb::Vec3f(1, 2, 3), 0.5f);
  surface->setName("surface");
  const std::string path = dir + "/cache.vdb";
  openvdb::io::File f(path);
  f.write({vel, density, surface});
  f.close();
  return path;
}

}  // namespace

TEST_CASE("the shipped test meshes encode, each to the bytes of the CR ascii PLY", "[cli][input][formats]") {
  const std::string dir = scratch("formats");
  const std::string reference = dir + "/reference.isoz";
  Run ref = run("encode " + meshData("cr/octahedron.ply") + " --resolution 32 -q -o " + reference);
  CAPTURE(ref.out);
  REQUIRE(ref.status == 0);
  REQUIRE(fileBytes(reference).size() > 20);
  for (const char* file : {"cr-binary/octahedron.ply", "crlf/octahedron.obj", "cr/octahedron.off",
                           "ascii/octahedron.stl", "binary/octahedron.stl", "solid-header/octahedron.stl"}) {
    CAPTURE(file);
    const std::string out = dir + "/out.isoz";
    Run r = run("encode " + meshData(file) + " --resolution 32 -o " + out);
    CAPTURE(r.out);
    REQUIRE(r.status == 0);
    CHECK(r.out.find("6 vertices, 8 triangles") != std::string::npos);  // STL corners welded into 6 vertices
    CHECK(fileBytes(out) == fileBytes(reference));
  }
}

TEST_CASE("a bad mesh file is one error line, for STL too", "[cli][input][formats][errors]") {
  const std::string dir = scratch("bad");
  writeBytes(dir + "/empty.stl", "");
  requireOneErrorLine(run("encode " + dir + "/empty.stl -q -o " + dir + "/x.isoz"));
  writeBytes(dir + "/words.stl", "this is not a mesh");
  requireOneErrorLine(run("encode " + dir + "/words.stl -q -o " + dir + "/x.isoz"));
  // The binary STL with a NaN coordinate.
  std::string stl = std::string(fileBytes(meshData("binary/octahedron.stl")).data(), 484);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(&stl[84 + 12 + 4], &nan, 4);  // the first triangle's first corner, y
  writeBytes(dir + "/nan.stl", stl);
  Run r = run("encode " + dir + "/nan.stl -q -o " + dir + "/x.isoz");
  requireOneErrorLine(r);
  CHECK(r.out.find("finite") != std::string::npos);
  writeBytes(dir + "/flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
  r = run("encode " + dir + "/flat.obj -q -o " + dir + "/x.isoz");
  requireOneErrorLine(r);
  CHECK(r.out.find("positive area") != std::string::npos);
}

TEST_CASE("encode takes a simulation cache's level set and says so, --list-grids lists the grids",
          "[cli][input][vdb][grids]") {
  const std::string dir = scratch("vdb");
  const std::string cache = cacheVdb(dir);
  Run enc = run("encode " + cache + " -o " + dir + "/cache.isoz");
  CAPTURE(enc.out);
  REQUIRE(enc.status == 0);
  CHECK(enc.out.find("isoz: grid 'surface' (level set, float) taken from cache.vdb") != std::string::npos);
  CHECK(enc.out.find("skipped 'density' (fog volume, float), 'vel' (unknown, vec3s)") != std::string::npos);
  Run quiet = run("encode " + cache + " -q -o " + dir + "/cache2.isoz");
  CHECK(quiet.out.find("taken from") == std::string::npos);
  CHECK(fileBytes(dir + "/cache.isoz") == fileBytes(dir + "/cache2.isoz"));

  // The fog volume, chosen by name, with its own defaults.
  Run fog = run("encode " + cache + " --grid density --json -o " + dir + "/fog.isoz");
  CAPTURE(fog.out);
  REQUIRE(fog.status == 0);
  // --json keeps stderr quiet: the notes are in the JSON.
  const nlohmann::json fogJson = nlohmann::json::parse(fog.out);
  REQUIRE(fogJson["notes"].size() == 1);
  CHECK(fogJson["notes"][0] == "grid 'density' is a fog volume: --iso 0.5 --inside above by default");
  Run fogText = run("encode " + cache + " --grid density -o " + dir + "/fog.isoz");
  CHECK(fogText.out.find("isoz: grid 'density' is a fog volume: --iso 0.5 --inside above by default") !=
        std::string::npos);

  // An error about the chosen grid lists the grids and names --grid.
  Run bad = run("encode " + cache + " --grid density --iso 0 --inside below -q -o " + dir + "/x.isoz");
  requireOneErrorLine(bad);
  CHECK(bad.out.find("'surface' (level set, float)") != std::string::npos);
  CHECK(bad.out.find("--grid NAME") != std::string::npos);

  Run list = run("encode " + cache + " --list-grids");
  CAPTURE(list.out);
  REQUIRE(list.status == 0);
  CHECK(list.out.find("3 grids") != std::string::npos);
  CHECK(list.out.find("* surface") != std::string::npos);
  CHECK(list.out.find("fog volume") != std::string::npos);
  CHECK(!std::filesystem::exists(dir + "/cache.vdb.isoz"));
  Run json = run("encode " + cache + " --list-grids --json");
  REQUIRE(json.status == 0);
  const nlohmann::json j = nlohmann::json::parse(json.out);
  REQUIRE(j.size() == 3);
  CHECK(j[1]["name"] == "surface");
  CHECK(j[1]["default"] == true);
  CHECK(j[1]["class"] == "level set");
  CHECK(j[2]["type"] == "vec3s");
  CHECK(j[2]["active_voxels"] == 1);
  requireOneErrorLine(run("encode " + meshData("cr/octahedron.ply") + " --list-grids"));
}

// A grid name is whatever the file says: here Latin-1 ("sphère" with 0xE8)
// and a stray 0xFF. Every JSON isoz prints is still valid (the bad bytes
// become U+FFFD), and the text output and the stream keep the name's bytes.
TEST_CASE("a grid name that is not UTF-8: encode, info and --list-grids print valid JSON", "[cli][input][vdb][json]") {
  const std::string dir = scratch("latin1");
  openvdb::initialize();
  auto surface = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(4.0f, openvdb::Vec3f(0), 0.5f);
  const std::string name = "sph\xe8re\xff";
  surface->setName(name);
  const std::string path = dir + "/latin1.vdb";
  {
    openvdb::io::File f(path);
    f.write({surface});
    f.close();
  }
  const std::string replaced = "sph\xef\xbf\xbdre\xef\xbf\xbd";  // U+FFFD for each bad byte
  Run enc = run("encode " + path + " --json -o " + dir + "/x.isoz");
  CAPTURE(enc.out);
  REQUIRE(enc.status == 0);
  CHECK(nlohmann::json::parse(enc.out).dump().find(replaced) != std::string::npos);
  Run info = run("info " + dir + "/x.isoz --json");
  CAPTURE(info.out);
  REQUIRE(info.status == 0);
  CHECK(nlohmann::json::parse(info.out).dump().find(replaced) != std::string::npos);
  Run text = run("info " + dir + "/x.isoz");
  REQUIRE(text.status == 0);
  CHECK(text.out.find(name) != std::string::npos);
  Run list = run("encode " + path + " --list-grids --json");
  CAPTURE(list.out);
  REQUIRE(list.status == 0);
  CHECK(nlohmann::json::parse(list.out)[0]["name"] == replaced);
}
