// Golden streams: one saved stream (tests/data/golden) of every format version
// the decoder promises to read (docs/FORMAT.md: 2.0 to 2.5, inter frames 2.3
// to 2.5; sequence container 1.0), octree and geometry, bricked or not, the
// paper's contexts and isoz's, and sequences with and without motion and
// vertex references. Each decodes to the mesh it decoded to when it was saved:
// a checksum (CRC-32) of the decoded positions' bytes and of the faces, with
// the vertex and face counts. A decoder change that moves one vertex by one
// bit fails here; if a change is meant to (never for these versions' bytes),
// the message prints the new values.
//
// The streams were written by the encoders of their versions (the seeds of
// tests/fuzz/make_corpus.sh; head_mr_format_2_0.isoz by isoz 2.0) and are
// never rewritten.
#include <catch2/catch.hpp>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "isoz/core/format/crc32.h"
#include "isoz/decoder.h"
#include "isoz/sequence.h"

using namespace isoz;

namespace {

std::vector<std::uint8_t> readFile(const std::string& relative) {
  const std::string path = std::string(ISOZ_SOURCE_DIR) + "/tests/" + relative;
  std::ifstream in(path, std::ios::binary);
  if (!in) FAIL("cannot read " << path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct MeshSum {
  std::size_t vertices = 0, faces = 0;
  std::uint32_t crc = 0;
  bool operator==(const MeshSum& o) const { return vertices == o.vertices && faces == o.faces && crc == o.crc; }
};

MeshSum sum(const PolygonMesh& m) {
  MeshSum s;
  s.vertices = m.positions.size();
  s.faces = m.faceCount();
  s.crc = crc32(reinterpret_cast<const std::uint8_t*>(m.positions.data()), m.positions.size() * sizeof(Vec3));
  s.crc = crc32(reinterpret_cast<const std::uint8_t*>(m.faceStart.data()), m.faceStart.size() * sizeof(std::uint32_t),
                s.crc);
  s.crc = crc32(reinterpret_cast<const std::uint8_t*>(m.faceVertices.data()),
                m.faceVertices.size() * sizeof(std::uint32_t), s.crc);
  return s;
}

std::string text(const MeshSum& s) {
  char b[96];
  std::snprintf(b, sizeof b, "{%zu, %zu, 0x%08x}", s.vertices, s.faces, unsigned(s.crc));
  return b;
}

struct Golden {
  const char* file;
  const char* version;  // the stream's format version (each frame's, for a sequence)
  std::vector<MeshSum> frames;
};

}  // namespace

TEST_CASE("golden streams of every format version decode to their saved meshes", "[golden]") {
  const std::vector<Golden> streams = {
      {"data/head_mr_format_2_0.isoz", "2.0", {{27510, 27344, 0xb67040fc}}},
      {"data/golden/sphere16.isoz", "2.0", {{890, 888, 0xdc8f907b}}},
      {"data/golden/sphere16_paper.isoz", "2.0", {{890, 888, 0xdc8f907b}}},
      {"data/golden/sphere16_octree.isoz", "2.0", {{890, 888, 0xda5390b8}}},
      {"data/golden/eight20_bricks.isoz", "2.0", {{434, 436, 0x25772ed3}}},
      {"data/golden/sphere16_v2_4.isoz", "2.4", {{890, 888, 0x8a9cccb4}}},
      {"data/golden/sphere24_bricks_v2_4.isoz", "2.4", {{2258, 2256, 0x899841ba}}},
      {"data/golden/sphere16_v2_5.isoz", "2.5", {{890, 888, 0x88b11bd6}}},
      {"data/golden/sphere24_bricks_v2_5.isoz", "2.5", {{2258, 2256, 0x88a857f0}}},
      {"data/golden/head_mr_v2_5.isoz", "2.5", {{19878, 19468, 0xa15344c6}}},
  };
  for (const Golden& g : streams) {
    CAPTURE(g.file);
    const std::vector<std::uint8_t> bytes = readFile(g.file);
    const DecodedSurface s = decodeSurface(bytes.data(), bytes.size());
    REQUIRE(s.decoded.complete);
    const std::string version =
        std::to_string(s.decoded.header.versionMajor) + "." + std::to_string(s.decoded.header.versionMinor);
    CHECK(version == g.version);
    const MeshSum got = sum(s.mesh);
    INFO("decoded " << text(got) << ", saved " << text(g.frames[0]));
    CHECK(got == g.frames[0]);
  }
}

TEST_CASE("golden sequences decode to their saved meshes, frame by frame", "[golden][sequence]") {
  const std::vector<Golden> sequences = {
      {"data/golden/moving.isozs",
       "2.0 2.3 2.3 2.0",
       {{680, 678, 0x6355770d}, {666, 664, 0x280fc49e}, {660, 658, 0x89e01e49}, {662, 660, 0xf0200cfd}}},
      {"data/golden/moving_plain.isozs",
       "2.0 2.3 2.3 2.3",
       {{680, 678, 0x6355770d}, {666, 664, 0x280fc49e}, {660, 658, 0x89e01e49}, {662, 660, 0xf0200cfd}}},
      {"data/golden/moving_motion.isozs",
       "2.0 2.3 2.3 2.3",
       {{680, 678, 0x1623a4c3}, {666, 664, 0x609d3431}, {660, 658, 0xdee105d5}, {662, 660, 0xfb49782b}}},
      {"data/golden/moving_motion_v2_4.isozs",
       "2.4 2.4 2.4 2.4",
       {{680, 678, 0x1623a4c3}, {666, 664, 0x609d3431}, {660, 658, 0xdee105d5}, {662, 660, 0xfb49782b}}},
      {"data/golden/moving_motion_v2_5.isozs",
       "2.5 2.5 2.5 2.5",
       {{680, 678, 0x1623a4c3}, {666, 664, 0x609d3431}, {660, 658, 0xdee105d5}, {662, 660, 0xfb49782b}}},
  };
  for (const Golden& g : sequences) {
    CAPTURE(g.file);
    const std::vector<std::uint8_t> bytes = readFile(g.file);
    SequenceDecoder dec(bytes.data(), bytes.size());
    REQUIRE(dec.frameCount() == g.frames.size());
    std::string versions;
    for (std::size_t k = 0; k < dec.frameCount(); ++k) {
      const DecodedSurface& s = dec.frame(k);
      REQUIRE(s.decoded.complete);
      versions += (k ? " " : "") + std::to_string(s.decoded.header.versionMajor) + "." +
                  std::to_string(s.decoded.header.versionMinor);
      const MeshSum got = sum(s.mesh);
      INFO("frame " << k << ": decoded " << text(got) << ", saved " << text(g.frames[k]));
      CHECK(got == g.frames[k]);
    }
    INFO("frame versions " << versions);
    CHECK(versions == g.version);
  }
}
