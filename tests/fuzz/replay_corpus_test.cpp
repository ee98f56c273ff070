// Replays every file of tests/fuzz/corpus/TARGET (the seeds, in format 3.0,
// and the crash-* inputs fuzzing found, their versions made 3.0) through the
// check of the libFuzzer target TARGET (TARGET_check.h, the same code), in an
// ordinary build: the decoder's promise (a closed manifold, a watertight
// prefix, or one FormatError) and the input parsers' (an InputError or an
// encodable grid). A broken promise aborts, as under libFuzzer, after the
// name of the file (printed first) and what broke.
//
// The crash-* streams were found by a fuzzing build, which skips CRCs
// (ISOZ_FUZZING_SKIP_CRC); here their CRCs are checked, so most end at the
// first wrong one. The hostile .vdb files of tests/fuzz/regressions are read
// by tests/input/bad_input_test.cpp, with their limits.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz/fuzz_decode_check.h"
#include "fuzz/fuzz_decode_prefix_check.h"
#include "fuzz/fuzz_headers_check.h"
#include "fuzz/fuzz_mesh_check.h"
#include "fuzz/fuzz_raw_volume_check.h"
#include "fuzz/fuzz_sequence_check.h"
#include "fuzz/fuzz_stream_decoder_check.h"
#include "fuzz/fuzz_vdb_check.h"

namespace {

using Target = int (*)(const std::uint8_t*, std::size_t);

// Every file of tests/fuzz/corpus/`name`, sorted, through `target`; returns
// how many there were.
std::size_t replay(const std::string& name, Target target) {
  const std::filesystem::path dir = std::filesystem::path(ISOZ_SOURCE_DIR) / "tests/fuzz/corpus" / name;
  REQUIRE(std::filesystem::is_directory(dir));
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.is_regular_file()) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  for (const auto& file : files) {
    std::ifstream in(file, std::ios::binary);
    REQUIRE(in);
    const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::printf("%s: %s (%zu B)\n", name.c_str(), file.filename().string().c_str(), bytes.size());
    std::fflush(stdout);
    // A copy the exact size of the input, so that AddressSanitizer sees a read past its end.
    std::vector<std::uint8_t> exact(bytes);
    target(exact.data(), exact.size());
  }
  return files.size();
}

}  // namespace

// The seeds that tests/fuzz/make_corpus.sh writes, at least, and the findings.
TEST_CASE("fuzz corpus replay: fuzz_decode", "[fuzz]") { CHECK(replay("fuzz_decode", isoz::fuzz::decodeTarget) >= 12); }
TEST_CASE("fuzz corpus replay: fuzz_decode_prefix", "[fuzz]") {
  CHECK(replay("fuzz_decode_prefix", isoz::fuzz::decodePrefixTarget) >= 7);
}
TEST_CASE("fuzz corpus replay: fuzz_stream_decoder", "[fuzz]") {
  CHECK(replay("fuzz_stream_decoder", isoz::fuzz::streamDecoderTarget) >= 7);
}
TEST_CASE("fuzz corpus replay: fuzz_sequence", "[fuzz]") {
  CHECK(replay("fuzz_sequence", isoz::fuzz::sequenceTarget) >= 6);
}
TEST_CASE("fuzz corpus replay: fuzz_headers", "[fuzz]") {
  CHECK(replay("fuzz_headers", isoz::fuzz::headersTarget) >= 11);
}
TEST_CASE("fuzz corpus replay: fuzz_raw_volume", "[fuzz]") {
  CHECK(replay("fuzz_raw_volume", isoz::fuzz::rawVolumeTarget) >= 2);
}
TEST_CASE("fuzz corpus replay: fuzz_mesh", "[fuzz]") { CHECK(replay("fuzz_mesh", isoz::fuzz::meshTarget) >= 4); }
TEST_CASE("fuzz corpus replay: fuzz_vdb", "[fuzz]") { CHECK(replay("fuzz_vdb", isoz::fuzz::vdbTarget) >= 2); }
