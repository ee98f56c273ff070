// `isoz` on options it cannot honour: an option of another input kind
// (--sign with a .vdb), an inverted --bbox, a value CLI11's checks refuse.
// Each is one line "isoz: error: ..." naming the option, exit status 1 (never
// CLI11's own 105, never silence); the same options on their own kind of input
// still work.
#include <catch2/catch.hpp>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/run_cli.h"

namespace {

using isoz::test::Run;
Run run(const std::string& args) { return isoz::test::runIsoz(args); }

std::string scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("isoz_cli_option_errors_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

std::string mesh() { return std::string(ISOZ_SOURCE_DIR) + "/tests/data/meshes/ascii/octahedron.stl"; }

// A 16^3 u8 ball (inside above 128) named as raw volumes are.
std::string rawBall(const std::string& dir) {
  const std::string path = dir + "/ball_16x16x16_uint8.raw";
  std::vector<std::uint8_t> v(16 * 16 * 16);
  for (int z = 0; z < 16; ++z)
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 16; ++x) {
        const int r2 = (x - 8) * (x - 8) + (y - 8) * (y - 8) + (z - 8) * (z - 8);
        v[std::size_t((z * 16 + y) * 16 + x)] = r2 < 25 ? 200 : 20;
      }
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size()));
  return path;
}

// A .vdb name: the option check comes before the file is read, so no OpenVDB
// is needed here (input_formats_cli_test.cpp encodes real .vdb files).
std::string vdbName(const std::string& dir) { return dir + "/level_set.vdb"; }

// Exit status 1 and exactly one line, "isoz: error: ...", that names `option`.
void requireOptionError(const Run& r, const std::string& option) {
  CAPTURE(r.out);
  CHECK(r.status == 1);
  CHECK(r.out.rfind("isoz: error: ", 0) == 0);
  CHECK(r.out.find('\n') == r.out.size() - 1);
  CHECK(r.out.find(option) != std::string::npos);
}

}  // namespace

TEST_CASE("encode: an option of another input kind is an error naming it and its kind", "[cli][options]") {
  const std::string dir = scratch("kind");
  const std::string raw = rawBall(dir), vdb = vdbName(dir), out = " -q -o " + dir + "/out.isoz";
  struct Case {
    std::string input, args, option, kind;
  };
  const std::vector<Case> cases = {
      {vdb, "--sign closed", "--sign", "meshes"},         {vdb, "--shell 1", "--shell", "meshes"},
      {vdb, "--resolution 64", "--resolution", "meshes"}, {raw, "--iso 128 --sign auto", "--sign", "meshes"},
      {raw, "--iso 128 --shell 1", "--shell", "meshes"},  {raw, "--iso 128 --resolution 64", "--resolution", "meshes"},
      {mesh(), "--grid surface", "--grid", ".vdb"},       {raw, "--iso 128 --grid surface", "--grid", ".vdb"},
      {mesh(), "--dims 4,4,4", "--dims", "raw volumes"},  {vdb, "--type u8", "--type", "raw volumes"},
      {mesh(), "--list-grids", "--list-grids", ".vdb"},   {vdb, "--list-grids --sign auto", "--sign", "meshes"},
  };
  for (const Case& c : cases) {
    const Run r = run("encode " + c.input + " " + c.args + out);
    requireOptionError(r, c.option);
    CHECK(r.out.find(c.kind) != std::string::npos);
  }
  SECTION("in a batch and a sequence too") {
    requireOptionError(run("encode " + mesh() + " " + raw + " --resolution 32 -q -o " + dir + "/batch/"),
                       "--resolution");
    requireOptionError(
        run("encode --sequence " + raw + " " + raw + " --iso 128 --sign closed -q -o " + dir + "/a.isozs"), "--sign");
  }
  SECTION("the same options on their own kind of input still work") {
    CHECK(run("encode " + mesh() + " --resolution 32 --sign auto --shell 0.5" + out).status == 0);
    CHECK(run("encode " + raw + " --iso 128 --dims 16,16,16 --type u8" + out).status == 0);
  }
}

TEST_CASE("encode: a value out of range is refused with the encoder's own line (validate), not CLI11's",
          "[cli][options]") {
  const std::string dir = scratch("range");
  const std::string raw = rawBall(dir), out = " -q -o " + dir + "/out.isoz";
  // The messages are EncodeOptions::validate's and SequenceOptions::validate's
  // (tests/core/encode_options_test.cpp, tests/sequence/sequence_test.cpp), word for word.
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--bins-tangent 1", "--bins-tangent must be in 2..255 (got 1)"},
      {"--bins-normal 256", "--bins-normal must be in 2..255 (got 256)"},
      {"--brick-level -2", "--brick-level must be -1 (chosen from the surface) or 0..19 (got -2)"},
      {"--brick-level 20", "--brick-level must be -1 (chosen from the surface) or 0..19 (got 20)"},
      {"--threads -1", "--threads must be >= 0 (0: all cores; got -1)"},
      {"--error 5", "--error must be between 0.002 and 1.0 voxels (got 5)"},
  };
  for (const auto& [args, message] : cases) {
    const Run r = run("encode " + raw + " --iso 128 " + args + out);
    requireOptionError(r, args.substr(0, args.find(' ')));
    CHECK(r.out == "isoz: error: " + message + "\n");
  }
  // A batch says it once, before any file (not once a file).
  const Run batch = run("encode " + raw + " " + raw + " --iso 128 --bins-tangent 1 -q -o " + dir + "/batch/");
  CHECK(batch.out == "isoz: error: --bins-tangent must be in 2..255 (got 1)\n");
  CHECK(batch.status == 1);
  const std::vector<std::pair<std::string, std::string>> sequence = {
      {"--key-interval 0", "--key-interval must be at least 1 (got 0)"},
      {"--motion-block 21", "--motion-block must be -1 (about 16 voxels) or 0..20 (got 21)"},
  };
  for (const auto& [args, message] : sequence) {
    const Run r = run("encode --sequence " + raw + " " + raw + " --iso 128 " + args + " -q -o " + dir + "/a.isozs");
    requireOptionError(r, args.substr(0, args.find(' ')));
    CHECK(r.out == "isoz: error: " + message + "\n");
  }
  // The bounds themselves are accepted.
  CHECK(run("encode " + raw + " --iso 128 --bins-tangent 2 --bins-normal 255 --brick-level 19 --threads 0" + out)
            .status == 0);
  CHECK(run("encode --sequence " + raw + " " + raw + " --iso 128 --key-interval 1 --motion-block 20 -q -o " + dir +
            "/b.isozs")
            .status == 0);
}

TEST_CASE("decode --bbox: an inverted box is an error naming its axis", "[cli][options][bbox]") {
  const std::string dir = scratch("bbox");
  const std::string stream = dir + "/octahedron.isoz", out = " -q -o " + dir + "/part.obj";
  REQUIRE(run("encode " + mesh() + " --resolution 32 -q -o " + stream).status == 0);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"4,0,0,0,8,8", "along x"}, {"0,8,0,8,0,8", "along y"}, {"0,0,8,8,8,-1", "along z"}};
  for (const auto& [box, axis] : cases) {
    const Run r = run("decode " + stream + " --bbox " + box + out);
    requireOptionError(r, "--bbox");
    CHECK(r.out.find(axis) != std::string::npos);
  }
  CHECK(run("decode " + stream + " --bbox 0,0,0,8,8,8" + out).status == 0);
}

TEST_CASE("parse errors: one isoz: error line and status 1, --help and --version exit 0", "[cli][options]") {
  const std::string dir = scratch("parse");
  const std::string stream = dir + "/octahedron.isoz";
  REQUIRE(run("encode " + mesh() + " --resolution 32 -q -o " + stream).status == 0);
  const std::string out = " -o " + dir + "/x.obj";
  requireOptionError(run("decode " + stream + " --threads -1" + out), "--threads");
  requireOptionError(run("encode " + mesh() + " --resolution 4" + out), "--resolution");
  requireOptionError(run("encode " + mesh() + " --sign inside" + out), "--sign");
  requireOptionError(run("decode " + stream + " --no-such-option" + out), "--no-such-option");
  requireOptionError(run("decode"), "required");
  SECTION("an open range's bound is said in words, not as 309 digits") {
    const Run r = run("decode " + stream + " --threads -1" + out);
    CAPTURE(r.out);
    CHECK(r.out.find("at least 0") != std::string::npos);
    CHECK(r.out.size() < 200);
  }
  CHECK(run("decode --help").status == 0);
  CHECK(run("--version").status == 0);
  CHECK(run("decode " + stream + " --threads 1" + out).status == 0);
}
