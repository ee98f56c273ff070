#include <catch2/catch.hpp>

#include "isoz/core/format/crc32.h"
#include "isoz/core/format/stream_format.h"

using namespace isoz;

TEST_CASE("crc32 matches the standard check value", "[format]") {
  const std::string s = "123456789";
  CHECK(crc32(reinterpret_cast<const std::uint8_t*>(s.data()), s.size()) == 0xCBF43926u);
}

TEST_CASE("header and chunks round-trip", "[format]") {
  StreamHeader h;
  h.domain.levels = 8;
  h.domain.origin = {-5, 7, 1000000};
  h.inside = Inside::Above;
  h.iso = 60.5;
  h.rootCorners = 0;
  h.gridName = "ls_bunny";
  h.source = SourceKind::LevelSet;
  for (int kind = 0; kind < 3; ++kind) {
    if (kind == 1) h.transform.affine = {0.5, 0, 0, 1, 0, 0.5, 0, 2, 0, 0, 0.25, 3};
    if (kind == 2) h.transform.affine[1] = 0.125;
    std::vector<Chunk> chunks(3);
    chunks[1].payload = {1, 2, 3};
    for (int i = 0; i < 300; ++i) chunks[2].payload.push_back(std::uint8_t(i * 7 + 3));  // no two neighbours alike
    chunks[2].type = ChunkType::GeometryNormal;
    std::vector<std::uint8_t> bytes = writeStream(h, chunks);
    ParsedStream p = parseStream(bytes.data(), bytes.size());
    StreamHeader expected = h;
    expected.chunkCount = 3;
    expected.versionMinor = 0;  // the writer names the lowest minor that holds the stream's features (3.0 here)
    CHECK(p.header == expected);
    REQUIRE(p.chunks.size() == 3);
    CHECK(p.chunks[2].length == 300);
    CHECK(!p.truncated);
    // Every chunk reads back as written: type, length and payload bytes.
    for (std::size_t c = 0; c < chunks.size(); ++c) {
      CAPTURE(kind, c);
      const ChunkView& v = p.chunks[c];
      CHECK(v.type == chunks[c].type);
      CHECK(v.complete());
      REQUIRE(v.length == chunks[c].payload.size());
      REQUIRE(v.offset + v.length <= bytes.size());
      CHECK(std::vector<std::uint8_t>(bytes.begin() + std::ptrdiff_t(v.offset),
                                      bytes.begin() + std::ptrdiff_t(v.offset + v.length)) == chunks[c].payload);
    }
  }
}

TEST_CASE("every truncation and every flipped byte is reported, never accepted", "[format]") {
  StreamHeader h;
  h.domain.levels = 3;
  std::vector<Chunk> chunks(2);
  chunks[0].payload = {9, 8, 7, 6};
  chunks[1].payload = {5, 4};
  const std::vector<std::uint8_t> bytes = writeStream(h, chunks);
  for (std::size_t cut = 0; cut < bytes.size(); ++cut) {
    CAPTURE(cut);
    CHECK_THROWS_AS(parseStream(bytes.data(), cut), FormatError);
  }
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    for (int bit : {0, 7}) {
      std::vector<std::uint8_t> bad = bytes;
      bad[i] ^= std::uint8_t(1 << bit);
      CAPTURE(i, bit);
      CHECK_THROWS_AS(parseStream(bad.data(), bad.size()), FormatError);
    }
  }
  std::vector<std::uint8_t> longer = bytes;
  longer.push_back(0);
  CHECK_THROWS_AS(parseStream(longer.data(), longer.size()), FormatError);
}

TEST_CASE("a prefix parses in prefix mode, with the cut chunk marked", "[format]") {
  StreamHeader h;
  h.domain.levels = 3;
  std::vector<Chunk> chunks(2);
  chunks[0].payload.assign(10, 1);
  chunks[1].payload.assign(10, 2);
  const std::vector<std::uint8_t> bytes = writeStream(h, chunks);
  ParsedStream whole = parseStream(bytes.data(), bytes.size(), true);
  REQUIRE(whole.chunks.size() == 2);
  const std::size_t cut = whole.chunks[1].offset + 4;
  ParsedStream p = parseStream(bytes.data(), cut, true);
  CHECK(p.truncated);
  REQUIRE(p.chunks.size() == 2);
  CHECK(p.chunks[0].complete());
  CHECK(p.chunks[1].available == 4);
}
