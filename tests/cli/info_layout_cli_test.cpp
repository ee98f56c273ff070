// `isoz info --json` reports what each stream's header and chunk table say
// (for an .isoz file and each frame of an .isozs sequence), and `--headers`
// reads a cut file as far as it goes. The sequences are fuzz_sequence seeds
// whose frames take known codings (tests/fuzz/make_corpus.sh); the reported
// offsets and bytes are checked against the file's own bytes.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/run_cli.h"
#include "support/shared_data.h"

namespace {

using isoz::test::Run;
using Bytes = std::vector<std::uint8_t>;
Run run(const std::string& args) { return isoz::test::runIsoz(args); }
std::string tmp(const std::string& name) { return isoz::test::scratchPath("isoz_info_layout_test_" + name); }

Bytes readFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  REQUIRE(f);
  return Bytes(std::istreambuf_iterator<char>(f), {});
}

std::string writeFile(const std::string& name, const Bytes& b, std::size_t size) {
  const std::string path = tmp(name);
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), std::streamsize(size));
  return path;
}

// A fuzz_sequence seed without the target's mode byte: an .isozs file.
Bytes seedSequence(const std::string& seed) {
  Bytes b = readFile(std::string(ISOZ_SOURCE_DIR) + "/tests/fuzz/corpus/fuzz_sequence/" + seed);
  REQUIRE(b.size() > 1);
  b.erase(b.begin());
  return b;
}

nlohmann::json infoJson(const std::string& args) {
  const Run r = run("info --json " + args);
  CAPTURE(args, r.out);
  REQUIRE(r.status == 0);
  return nlohmann::json::parse(r.out);
}

std::uint64_t varint(const std::uint8_t* p, std::size_t* used) {
  std::uint64_t v = 0;
  std::size_t i = 0;
  for (int shift = 0;; shift += 7) {
    v |= std::uint64_t(p[i] & 0x7F) << shift;
    if (!(p[i++] & 0x80)) break;
  }
  *used = i;
  return v;
}

// The oracle: a stream's bytes, as docs/FORMAT.md ("Header", "Chunks") lays
// them out, agree with what info says of them (its minor, levels, brick
// level, contexts byte, features field, and each chunk's type and length at
// its offset).
void requireLayoutMatchesBytes(const nlohmann::json& f, const std::uint8_t* s, std::size_t present) {
  const nlohmann::json& h = f["header"];
  REQUIRE(present > 8);
  REQUIRE(std::string(s, s + 4) == "ISOZ");
  CHECK(s[5] == h["format_minor"].get<int>());
  std::size_t n;
  varint(s + 6, &n);
  const std::uint8_t* payload = s + 6 + n;
  CHECK(payload[0] == h["levels"].get<int>());
  CHECK(payload[1] == h["brick_level"].get<int>());
  std::size_t at = 2;
  for (int a = 0; a < 3; ++a) varint(payload + at, &n), at += n;
  CHECK(payload[at] == h["contexts_byte"].get<int>());
  const std::uint64_t features = (payload[at] & 0x02) && s[5] >= 4 ? varint(payload + at + 1, &n) : 0;
  CHECK(features == h["features_field"].get<std::uint64_t>());
  for (const auto& c : f["chunks"]) {
    const std::size_t offset = c["offset"].get<std::size_t>();
    REQUIRE(offset + 1 < present);
    CHECK(std::string(1, char(s[offset])) == c["type"].get<std::string>());
    CHECK(varint(s + offset + 1, &n) == c["bytes"].get<std::uint64_t>());
    CHECK(c["bytes_present"].get<std::size_t>() ==
          std::min(c["bytes"].get<std::size_t>(), present - offset - 1 - n - 4));
  }
}

std::vector<std::string> strings(const nlohmann::json& a) { return a.get<std::vector<std::string>>(); }

std::string chunkTypes(const nlohmann::json& f) {
  std::string t;
  for (const auto& c : f["chunks"]) t += c["type"].get<std::string>();
  return t;
}

// A frame's fields that only a decode gives.
nlohmann::json withoutDecodedFields(nlohmann::json f) {
  for (const char* k : {"vertices", "bits_per_vertex", "empty"}) f.erase(k);
  return f;
}

}  // namespace

TEST_CASE("info --json names each frame's coding: a key frame, inter frames with a field, an empty frame",
          "[cli][info]") {
  const Bytes seq = seedSequence("clamped");
  const std::string path = writeFile("clamped.isozs", seq, seq.size());
  const nlohmann::json j = infoJson(path);
  REQUIRE(j["complete"] == true);
  REQUIRE(j["frames"].size() == 3);
  const nlohmann::json& key = j["frames"][0];
  CHECK(key["kind"] == "key");
  CHECK(key["key"] == true);
  CHECK(key["header"]["format_version"] == "3.0");
  CHECK(key["header"]["contexts_bits"].empty());
  CHECK(key["header"]["features_bits"].empty());
  CHECK(key["header"]["scheme"] == "isoz");
  CHECK(chunkTypes(key) == "BBBBNT");  // L = 4, B = 0: four brick levels, normals, tangents
  CHECK(key["chunks"][0]["name"] == "brick level");
  CHECK(key["chunks"][4]["name"] == "geometry normals");
  CHECK(key["chunks"][5]["name"] == "geometry tangents");
  for (std::size_t k = 1; k < 3; ++k) {
    const nlohmann::json& f = j["frames"][k];
    CAPTURE(k, f.dump());
    CHECK(f["kind"] == "inter");
    CHECK(f["empty"] == false);
    CHECK(f["header"]["format_minor"] == 4);
    CHECK(strings(f["header"]["contexts_bits"]) == std::vector<std::string>{"inter frame", "inter-frame geometry",
                                                                            "reference tangents", "refined references",
                                                                            "smooth motion", "features field"});
    CHECK(strings(f["header"]["features_bits"]) == std::vector<std::string>{"clamped reference tangents"});
    CHECK(f["header"]["contexts_byte"] == 0xef);
    CHECK(f["header"]["features_field"] == 1);
    CHECK(f["motion_field_bytes"].get<int>() > 0);
    CHECK(f["motion_block_bytes"].get<int>() > 0);
    // The motion bytes: varint F, the block motion, the F bytes of the field.
    CHECK(f["motion_block_bytes"].get<int>() + f["motion_field_bytes"].get<int>() + 1 == f["motion_bytes"].get<int>());
  }
  for (const auto& f : j["frames"]) {
    CAPTURE(f.dump());
    const std::size_t record = f["offset"].get<std::size_t>(),
                      stream = record + f["bytes"].get<std::size_t>() - f["stream_bytes"].get<std::size_t>();
    CHECK(seq[record] == (f["key"] == true ? 0 : 1));  // the frame record's kind byte
    requireLayoutMatchesBytes(f, seq.data() + stream, f["stream_bytes"].get<std::size_t>());
  }
  // --headers: the same fields, but those of a decode.
  const nlohmann::json h = infoJson(path + " --headers");
  REQUIRE(h["frames"].size() == 3);
  for (std::size_t k = 0; k < 3; ++k) CHECK(h["frames"][k] == withoutDecodedFields(j["frames"][k]));
  CHECK(h["frames"][0].count("vertices") == 0);

  // An empty frame between two spheres: the smallest domain, no vertices.
  const Bytes empty = seedSequence("empty_frame");
  const nlohmann::json e = infoJson(writeFile("empty.isozs", empty, empty.size()));
  REQUIRE(e["frames"].size() == 3);
  CHECK(e["frames"][0]["empty"] == false);
  CHECK(e["frames"][1]["empty"] == true);
  CHECK(e["frames"][1]["vertices"] == 0);
  CHECK(e["frames"][1]["kind"] == "inter");
  CHECK(e["frames"][1]["header"]["levels"] == 1);
  CHECK(e["frames"][2]["empty"] == false);

  // Tangent flags, with a field in frame 1 and without one in frame 2.
  const Bytes flags = seedSequence("flags_field");
  const nlohmann::json g = infoJson(writeFile("flags.isozs", flags, flags.size()));
  REQUIRE(g["frames"].size() == 3);
  CHECK(strings(g["frames"][1]["header"]["contexts_bits"]) ==
        std::vector<std::string>{"inter frame", "inter-frame geometry", "reference tangents", "tangent flags",
                                 "smooth motion"});
  CHECK(g["frames"][1]["header"]["format_version"] == "3.2");
  CHECK(strings(g["frames"][2]["header"]["contexts_bits"]) ==
        std::vector<std::string>{"inter frame", "inter-frame geometry", "reference tangents", "tangent flags"});
  CHECK(g["frames"][2]["motion_field_bytes"] == 0);
  CHECK(g["frames"][2]["motion_block_bytes"] == g["frames"][2]["motion_bytes"]);
}

TEST_CASE("info --json of an .isoz file reports its header and chunks as a sequence's frame does", "[cli][info]") {
  const Bytes b = readFile(std::string(ISOZ_SOURCE_DIR) + "/tests/fuzz/corpus/fuzz_decode/sphere24_bricks");
  const std::string path = writeFile("bricks.isoz", b, b.size());
  const nlohmann::json j = infoJson(path);
  CHECK(j["header"]["brick_level"] == 1);
  CHECK(j["header"]["levels"] == j["levels"]);
  CHECK(j["header"]["bytes"] == j["bytes_header"]);
  CHECK(chunkTypes(j) == "OBBBBNT");  // L = 5, B = 1
  CHECK(j["chunks"][0]["name"] == "octree level");
  requireLayoutMatchesBytes(j, b.data(), b.size());
  const nlohmann::json h = infoJson(path + " --headers");
  CHECK(h["complete"] == true);
  CHECK(h["header"] == j["header"]);
  CHECK(h["chunks"] == j["chunks"]);
}

TEST_CASE("encode --json reports each stream's header and chunks as info --json does: an .isoz, a sequence's frames",
          "[cli][info]") {
  const std::string in = isoz::test::sharedDataPath("meshes/sphere_162v.off");
  const std::string file = tmp("encoded.isoz");
  const Run enc = run("encode " + in + " --resolution 32 --json -q -o " + file);
  CAPTURE(enc.out);
  REQUIRE(enc.status == 0);
  const nlohmann::json e = nlohmann::json::parse(enc.out);
  const nlohmann::json i = infoJson(file);
  REQUIRE(e.count("header") == 1);
  CHECK(e["header"] == i["header"]);
  CHECK(e["chunks"] == i["chunks"]);
  const Bytes b = readFile(file);
  requireLayoutMatchesBytes(e, b.data(), b.size());

  // A key frame and two inter frames (the same shape).
  const std::string seq = tmp("encoded.isozs");
  const Run encSeq = run("encode --sequence " + in + " " + in + " " + in + " --resolution 32 --json -q -o " + seq);
  CAPTURE(encSeq.out);
  REQUIRE(encSeq.status == 0);
  const nlohmann::json es = nlohmann::json::parse(encSeq.out);
  const nlohmann::json is = infoJson(seq);
  REQUIRE(es["frames"].size() == 3);
  REQUIRE(is["frames"].size() == 3);
  const Bytes sb = readFile(seq);
  for (std::size_t k = 0; k < 3; ++k) {
    const nlohmann::json &f = es["frames"][k], &g = is["frames"][k];
    CAPTURE(k, f.dump());
    REQUIRE(f.count("header") == 1);
    CHECK(f["header"] == g["header"]);
    CHECK(f["chunks"] == g["chunks"]);
    const std::size_t stream =
        g["offset"].get<std::size_t>() + g["bytes"].get<std::size_t>() - g["stream_bytes"].get<std::size_t>();
    requireLayoutMatchesBytes(f, sb.data() + stream, g["stream_bytes"].get<std::size_t>());
  }
  CHECK(strings(es["frames"][1]["header"]["contexts_bits"]).front() == "inter frame");
}

TEST_CASE("info of a cut file: --headers lists what is there, without it one error line, never a crash",
          "[cli][info][hostile]") {
  const Bytes seq = seedSequence("clamped");
  const nlohmann::json whole = infoJson(writeFile("whole.isozs", seq, seq.size()) + " --headers");
  const std::size_t headerBytes = whole["frames"][0]["offset"].get<std::size_t>();
  for (std::size_t size = 0; size < seq.size(); size += 13) {
    CAPTURE(size);
    const std::string path = writeFile("cut.isozs", seq, size);
    isoz::test::requireOneErrorLine(run("info " + path));  // a decode needs every byte
    const Run r = run("info --json --headers " + path);
    CAPTURE(r.out);
    if (size < headerBytes) {  // cut in the sequence's own header: nothing to list
      isoz::test::requireOneErrorLine(r);
      continue;
    }
    REQUIRE(r.status == 0);
    const nlohmann::json j = nlohmann::json::parse(r.out);
    CHECK(j["complete"] == false);
    CHECK(j["frame_count"] == 3);
    REQUIRE(j["frames"].size() <= 3);
    for (std::size_t k = 0; k < j["frames"].size(); ++k) {
      const nlohmann::json& f = j["frames"][k];
      const bool last = k + 1 == j["frames"].size();
      if (!last) CHECK(f["complete"] == true);
      CHECK(f["complete"] == (f["stream_bytes_present"] == f["stream_bytes"]));
      if (!last) CHECK(f == whole["frames"][k]);  // frames before the cut: as in the whole file
      if (f.count("header")) {
        CHECK(f["header"] == whole["frames"][k]["header"]);
        const std::size_t stream = f["offset"].get<std::size_t>() + f["bytes"].get<std::size_t>() -
                                   f["stream_bytes_present"].get<std::size_t>();
        requireLayoutMatchesBytes(f, seq.data() + stream, f["stream_bytes_present"].get<std::size_t>());
      }
    }
  }
  // One .isoz stream likewise: listed once its header is all there.
  const Bytes b = readFile(std::string(ISOZ_SOURCE_DIR) + "/tests/fuzz/corpus/fuzz_decode/sphere16");
  const std::size_t streamHeader = infoJson(writeFile("s.isoz", b, b.size()))["bytes_header"].get<std::size_t>();
  for (std::size_t size = 0; size < b.size(); size += 11) {
    CAPTURE(size);
    const Run r = run("info --json --headers " + writeFile("cut.isoz", b, size));
    if (size < streamHeader) {
      isoz::test::requireOneErrorLine(r);
      continue;
    }
    CAPTURE(r.out);
    REQUIRE(r.status == 0);
    const nlohmann::json j = nlohmann::json::parse(r.out);
    CHECK(j["complete"] == false);
    requireLayoutMatchesBytes(j, b.data(), size);
  }
  // A corrupt byte (in frame 1's stream) is an error with or without --headers.
  Bytes flipped = seq;
  flipped[whole["frames"][1]["offset"].get<std::size_t>() + 60] ^= 0x10;
  const std::string bad = writeFile("flipped.isozs", flipped, flipped.size());
  for (const std::string& args : {"info " + bad, "info --headers " + bad}) {
    const Run r = run(args);
    isoz::test::requireOneErrorLine(r);
    CHECK(r.out.find("CRC") != std::string::npos);
  }
}

// A chunk type no encoder writes (a newer format's, or a corrupt byte whose
// CRC was made to match: tests/fuzz/corpus/fuzz_headers/chunk_type_0x80, the
// last of sphere16_octree's four chunks, 'B' made 0x80): --headers lists it
// by its value, in JSON that is UTF-8 and in text that is plain ASCII; the
// decode refuses the stream with the decoder's error. (The raw byte made
// `--json` fail in nlohmann's writer, "invalid UTF-8 byte", and went to the
// terminal as it was.)
TEST_CASE("info --headers lists a chunk type no encoder writes by its value", "[cli][info][hostile]") {
  Bytes b = readFile(std::string(ISOZ_SOURCE_DIR) + "/tests/fuzz/corpus/fuzz_headers/chunk_type_0x80");
  b.erase(b.begin());  // the target's cut byte
  const std::string path = writeFile("type80.isoz", b, b.size());
  const nlohmann::json j = infoJson(path + " --headers");
  REQUIRE(j["chunks"].size() == 4);
  CHECK(j["complete"] == true);
  CHECK(j["chunks"][2]["type"] == "B");
  CHECK(j["chunks"][3]["type"] == "0x80");
  CHECK(j["chunks"][3]["name"] == "unknown");
  const Run text = run("info --headers " + path);
  REQUIRE(text.status == 0);
  CAPTURE(text.out);
  CHECK(text.out.find("chunks B8 B16 B45 0x80:80\n") != std::string::npos);
  CHECK(std::all_of(text.out.begin(), text.out.end(),
                    [](char c) { return static_cast<unsigned char>(c) < 0x80 && (c >= 0x20 || c == '\n'); }));
  isoz::test::requireOneErrorLine(run("info " + path));
}
