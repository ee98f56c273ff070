// Golden streams: one saved stream (tests/data/golden) of each kind the
// decoder promises to read, in every supported format version (docs/FORMAT.md,
// "Versions": 3.0, 3.1, 3.2 and 3.3, sequence container 1.0): octree and geometry, a
// bricked stream, a sequence with block motion and inter frames' vertex
// references (3.0), one whose inter frames take reference tangents (3.1), and two 3.2 ones: inter frames that
// flag vertices coding their own tangent bins, and inter frames that carry a smooth motion field, and a 3.3 one
// (refined references). Each decodes to
// the mesh it decoded to
// when it was saved: a checksum (CRC-32) of the decoded positions' bytes and of the faces, with the vertex and face
// counts. A decoder change that moves one vertex by one bit fails here; if a change is meant to (never for a released
// version's bytes), the message prints the new values.
//
// The streams were written by the 3.0 encoder (the seeds sphere16,
// sphere24_bricks and moving_motion of tests/fuzz/make_corpus.sh) and the
// 3.1 one (moving_tangents, without the fuzz seed's mode byte), and the 3.2
// ones (flagged_tangents; moving_field, likewise; field_and_flags, the two
// together), and the 3.3 one (refined_references), and are never rewritten.
// Their chunks are the bytes 2.5 wrote for the same input,
// and the checksums those of 2.5's golden streams.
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
      {"data/golden/sphere16.isoz", "3.0", {{890, 888, 0x88b11bd6}}},
      {"data/golden/sphere24_bricks.isoz", "3.0", {{2258, 2256, 0x88a857f0}}},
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
  // The bricked one is bricked.
  const std::vector<std::uint8_t> bricked = readFile("data/golden/sphere24_bricks.isoz");
  CHECK(decodeStream(bricked.data(), bricked.size()).stats.bricks > 1);
}

TEST_CASE("golden sequences decode to their saved meshes, frame by frame", "[golden][sequence]") {
  const std::vector<Golden> sequences = {
      {"data/golden/moving_motion.isozs",
       "3.0 3.0 3.0 3.0",
       {{680, 678, 0x1623a4c3}, {666, 664, 0x609d3431}, {660, 658, 0xdee105d5}, {662, 660, 0xfb49782b}}},
      // Format 3.1: inter frames whose referenced vertices take their tangents from the previous frame.
      {"data/golden/moving_tangents.isozs",
       "3.0 3.1 3.1 3.1",
       {{680, 678, 0x00f59432}, {666, 664, 0xc9096c63}, {660, 658, 0x4b39e3b5}, {662, 660, 0xc61186b7}}},
      // Format 3.2: inter frames whose vertices that reference tangents would misplace code their own tangent
      // bins, flagged (tests/sequence/tangent_flags_test.cpp wrote it: ISOZ_WRITE_GOLDEN=FILE, tag [tanflag]).
      {"data/golden/flagged_tangents.isozs",
       "3.0 3.2 3.2 3.2",
       {{2708, 2706, 0xdd5ce9f5}, {2716, 2714, 0x4045d2b5}, {2708, 2706, 0x9fc29807}, {2722, 2720, 0xe33f3121}}},
      // Format 3.2: inter frames whose referenced vertices' normal contexts follow a smooth motion field.
      {"data/golden/moving_field.isozs",
       "3.0 3.2 3.2 3.2",
       {{680, 678, 0x00f59432}, {666, 664, 0x13033218}, {660, 658, 0x2a62cc65}, {662, 660, 0xdb122873}}},
      // Format 3.2, contexts bits 2 and 4 together: inter frames with tangent flags and the smooth motion field
      // (tests/sequence/field_and_flags_test.cpp wrote it: ISOZ_WRITE_GOLDEN=FILE, tag [smooth][tanflag]).
      {"data/golden/field_and_flags.isozs",
       "3.0 3.2 3.2 3.2 3.2",
       {{3702, 3700, 0xa29ed217},
        {3696, 3694, 0x207e863d},
        {3664, 3662, 0xe89a5961},
        {3704, 3702, 0xde55aa77},
        {3706, 3704, 0x2a0948be}}},
      // Format 3.3: inter frames with refined references and the smooth motion field (contexts bits 2 and 3;
      // tests/sequence/refined_references_test.cpp wrote it: ISOZ_WRITE_GOLDEN=FILE, tag [refined][header]).
      {"data/golden/refined_references.isozs",
       "3.0 3.3 3.3",
       {{3702, 3700, 0xe5cd032d}, {3652, 3650, 0x16c80f59}, {3702, 3700, 0x7d3b8188}}},
      // Format 3.4: inter frames whose vertices that take their reference's tangents stay inside their cells
      // (features bit 0; tests/sequence/clamped_tangents_test.cpp wrote it: ISOZ_WRITE_GOLDEN=FILE, tag
      // [clamped][header]).
      {"data/golden/clamped_tangents.isozs",
       "3.0 3.4 3.4",
       {{3702, 3700, 0x932566f0}, {3652, 3650, 0xc8768222}, {3702, 3700, 0x4381e6c2}}},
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
  // The stream of both bits has both on every inter frame.
  const std::vector<std::uint8_t> both = readFile("data/golden/field_and_flags.isozs");
  SequenceDecoder dec(both.data(), both.size());
  for (std::size_t k = 1; k < dec.frameCount(); ++k) {
    const StreamHeader& h = dec.frame(k).decoded.header;
    CHECK((h.features.tangentFlags && h.features.smoothMotion));
  }
  // With motion: every frame after the key frame is an inter frame with block motion.
  const std::vector<std::uint8_t> bytes = readFile("data/golden/moving_motion.isozs");
  const ParsedSequence p = parseSequence(bytes.data(), bytes.size());
  for (std::size_t k = 1; k < p.frames.size(); ++k) {
    CHECK(p.frames[k].kind == FrameKind::Inter);
    CHECK(p.frames[k].motionLength > 0);
  }
}
