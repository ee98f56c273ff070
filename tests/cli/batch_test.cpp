// isoz encode / decode on batches of files (apps/isoz/batch.h).
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <nlohmann/json.hpp>

#include "support/run_cli.h"
#include "support/shared_data.h"

namespace {

namespace fs = std::filesystem;
using isoz::test::Run;
Run run(const std::string& args) { return isoz::test::runIsoz(args); }

std::string data(const std::string& rel) { return isoz::test::sharedDataPath(rel); }

std::string freshDir(const std::string& name) {
  const fs::path d = isoz::test::scratchPath("isoz_batch_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

std::string contents(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  REQUIRE(f);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

std::size_t lines(const std::string& s) { return std::size_t(std::count(s.begin(), s.end(), '\n')); }

}  // namespace

TEST_CASE("a batch encodes and decodes every file as single runs do", "[cli][batch]") {
  const std::string dir = freshDir("frames"), out = dir + "/out", meshes = dir + "/meshes";
  // Three frames: two level sets and a copy under another name.
  fs::copy_file(data("vdb/eight_ls_128.vdb"), dir + "/frame_a.vdb");
  fs::copy_file(data("vdb/sphere.vdb"), dir + "/frame_b.vdb");
  fs::copy_file(data("vdb/eight_ls_128.vdb"), dir + "/frame_c.vdb");

  const Run enc = run("encode " + dir + "/frame_a.vdb " + dir + "/frame_b.vdb " + dir + "/frame_c.vdb -o " + out + "/");
  CAPTURE(enc.out);
  REQUIRE(enc.status == 0);
  CHECK(lines(enc.out) == 4);  // one line per file and the summary
  CHECK(enc.out.find("[1/3] " + dir + "/frame_a.vdb -> " + out + "/frame_a.isoz  ") != std::string::npos);
  CHECK(enc.out.find("encoded 3 of 3 files: ") != std::string::npos);
  for (const char* f : {"frame_a", "frame_b", "frame_c"}) {
    const std::string single = dir + "/" + f + "_single.isoz";
    REQUIRE(run("encode " + dir + "/" + f + ".vdb -q -o " + single).status == 0);
    CHECK(contents(out + "/" + f + ".isoz") == contents(single));
  }

  // The quoted pattern is expanded by isoz; --json reports every file.
  const Run json = run("encode '" + dir + "/frame_[ab].vdb' -o " + dir + "/out2 --json");
  CAPTURE(json.out);
  REQUIRE(json.status == 0);
  const nlohmann::json j = nlohmann::json::parse(json.out);
  REQUIRE(j["files"].size() == 2);
  CHECK(j["files"][1]["output"] == dir + "/out2/frame_b.isoz");
  CHECK(j["files"][1]["bytes_out"].get<std::size_t>() == contents(out + "/frame_b.isoz").size());
  CHECK(j["bytes_in"].get<std::size_t>() == fs::file_size(dir + "/frame_a.vdb") + fs::file_size(dir + "/frame_b.vdb"));

  const Run dec = run("decode '" + out + "/*.isoz' -o " + meshes + " --format obj");
  CAPTURE(dec.out);
  REQUIRE(dec.status == 0);
  CHECK(dec.out.find("decoded 3 of 3 files: ") != std::string::npos);
  REQUIRE(run("decode " + out + "/frame_b.isoz -q -o " + dir + "/single.obj").status == 0);
  CHECK(contents(meshes + "/frame_b.obj") == contents(dir + "/single.obj"));
}

TEST_CASE("a batch goes on after a failing file and reports it", "[cli][batch]") {
  const std::string dir = freshDir("failing");
  fs::copy_file(data("vdb/eight_ls_128.vdb"), dir + "/good.vdb");
  std::ofstream(dir + "/bad.vdb") << "not a vdb file";
  const Run r = run("encode " + dir + "/bad.vdb " + dir + "/good.vdb -o " + dir + "/out/");
  CAPTURE(r.out);
  CHECK(r.status == 1);
  CHECK(r.out.find("isoz: error: " + dir + "/bad.vdb: ") != std::string::npos);
  CHECK(r.out.find("encoded 1 of 2 files: ") != std::string::npos);
  CHECK(r.out.find("; 1 failed") != std::string::npos);
  CHECK(fs::file_size(dir + "/out/good.isoz") > 100);

  // Two inputs with one output name are refused before anything runs.
  fs::create_directories(dir + "/other");
  fs::copy_file(data("vdb/eight_ls_128.vdb"), dir + "/other/good.vdb");
  const Run clash = run("encode " + dir + "/good.vdb " + dir + "/other/good.vdb -o " + dir + "/clash/");
  CAPTURE(clash.out);
  CHECK(clash.status == 1);
  CHECK(clash.out.find("would both write " + dir + "/clash/good.isoz") != std::string::npos);
  CHECK(!fs::exists(dir + "/clash/good.isoz"));

  const Run none = run("encode '" + dir + "/*.nothing' -o " + dir + "/none/");
  CHECK(none.status == 1);
  CHECK(none.out == "isoz: error: no file matches " + dir + "/*.nothing\n");
}
