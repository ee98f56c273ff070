// Refined references in sequences (format 3.3, contexts bit 3;
// codec/refined_references.h, docs/FORMAT.md "Refined references (3.3)"):
// frames coded with them decode to the encoder's vertices bit for bit from
// their key frame (the decoder predicts from decoded data only), keep the
// exact topology and any prefix watertight, cost fewer bytes than the 3.2
// field coding of the same frame, and the header refuses bit 3 where no
// encoder writes it.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <string>
#include <utility>

#include "dc/mesh_checks.h"
#include "isoz/core/codec/refined_references.h"
#include "isoz/sequence.h"
#include "support/header_edit.h"
#include "support/implicit_octree.h"
#include "support/shapes.h"
#include "support/sphere_frames.h"

namespace isoz::test {
namespace {

using Coded = CodedFrames;
Coded encodeDrifting(int count, int keyInterval, bool refined) {
  EncodeOptions o;
  o.normalError = 0.025;
  SequenceOptions so;
  so.clampedTangents = false;  // 3.1-3.3's placement, which these tests pin (3.4's: clamped_tangents_test.cpp)
  so.keyInterval = keyInterval;
  so.keepCheaper = false;
  so.refinedReferences = refined;
  // Steps large enough that many vertices cross a cell face from one frame
  // to the next (their references lie in a neighbouring cell).
  return encodeFrames(count, o, so, DriftingSphere{{0.45, 0.3, -0.2}});
}

bool refinedCoding(const SequenceFrameStats& s) { return std::string(s.coding) == "inter-field-refined"; }

// A weighed candidate's bytes (none: not weighed).
std::size_t candidateBytes(const SequenceFrameStats& s, const char* name) {
  for (const SequenceCandidateStats& c : s.candidates)
    if (std::string(c.name) == name) return c.bytes;
  return 0;
}

}  // namespace

TEST_CASE(
    "refined references: 3.3 frames decode to the encoder's vertices bit for bit from their key frame, in fewer bytes "
    "than the 3.2 field coding",
    "[sequence][refined]") {
  const int count = 8, keyInterval = 4;  // frames 0 and 4 are key frames
  const Coded coded = encodeDrifting(count, keyInterval, true);
  int refinedFrames = 0;
  std::size_t refinedBytes = 0, fieldBytes = 0;
  for (int f = 0; f < count; ++f) {
    const SequenceFrameStats& st = coded.stats[std::size_t(f)];
    INFO("frame " << f << " coded " << st.coding);
    // Any frame decodes from its key frame alone: a fresh decoder each time.
    SequenceDecoder dec(coded.bytes.data(), coded.bytes.size());
    const DecodedSurface& s = dec.frame(std::size_t(f));
    CHECK(s.decoded.octree == coded.octrees[std::size_t(f)]);  // exact topology
    CHECK(s.decoded.vertexPositions == coded.decoded[std::size_t(f)]);
    CHECK(s.mesh.faceCount() > 0);
    CHECK(analyze(s.mesh).watertight());
    CHECK(s.decoded.header.features.refinedReferences == refinedCoding(st));
    if (refinedCoding(st)) {
      ++refinedFrames;
      CHECK(int(s.decoded.header.versionMinor) == 3);
      CHECK(s.decoded.header.features.smoothMotion);
      refinedBytes += candidateBytes(st, "inter-field-refined");
      fieldBytes += candidateBytes(st, "inter-field");
    }
  }
  // The frames decode alike in any order with one decoder.
  SequenceDecoder dec(coded.bytes.data(), coded.bytes.size());
  for (int f = count - 1; f >= 0; --f)
    CHECK(dec.frame(std::size_t(f)).decoded.vertexPositions == coded.decoded[std::size_t(f)]);
  INFO(refinedFrames << " refined frames: " << refinedBytes << " B, " << fieldBytes << " B as 3.2's inter-field");
  CHECK(refinedFrames >= 4);
  CHECK(refinedBytes < fieldBytes);
  // Off, no frame is 3.3 (a 3.2 decoder reads the sequence).
  const Coded off = encodeDrifting(count, keyInterval, false);
  SequenceDecoder offDec(off.bytes.data(), off.bytes.size());
  for (int f = 0; f < count; ++f) CHECK(int(offDec.frame(std::size_t(f)).decoded.header.versionMinor) <= 2);
}

TEST_CASE("refined references: any prefix of a 3.3 frame decodes watertight, with its exact topology",
          "[sequence][refined]") {
  const Coded coded = encodeDrifting(3, 30, true);
  REQUIRE(refinedCoding(coded.stats[2]));
  CHECK(checkPrefixesOf(coded, 2) > 10);
}

// Also writes the golden stream tests/data/golden/refined_references.isozs
// (ISOZ_WRITE_GOLDEN=FILE isoz_sequence_tests "[refined][header]").
TEST_CASE("refined references: contexts bit 3 only with bit 5 and minor 3, a 3.2 reader refuses it",
          "[sequence][refined][header]") {
  const Coded coded = encodeDrifting(3, 30, true);
  const ParsedSequence parsed = parseSequence(coded.bytes.data(), coded.bytes.size());
  const std::vector<std::uint8_t> stream =
      firstFrameWith(parsed, coded.bytes, [](const StreamHeader& h) { return h.features.refinedReferences; });
  // As written: 3.3, contexts 0xED (inter, geometry reference, reference
  // tangents, refined references, smooth motion, isoz).
  CHECK(stream[5] == 3);
  CHECK(withContexts(stream, 3, 0xED) == stream);
  // A 3.2 stream's bit 3 is part of the scheme: unknown (a 3.2 decoder refuses 3.3's streams alike).
  CHECK(headerRefusal(withContexts(stream, 2, 0xED)).find("unknown context scheme 9") != std::string::npos);
  // Without bit 5 (reference tangents): corrupt.
  CHECK(headerRefusal(withContexts(stream, 3, 0xC9)).find("refined reference contexts") != std::string::npos);
  CHECK(headerRefusal(withContexts(stream, 3, 0xE5)).empty());  // 3.2's bits in a 3.3 stream
  CHECK(headerRefusal(withContexts(stream, 3, 0xE9)).empty());  // bit 3 without the field
  if (const char* golden = std::getenv("ISOZ_WRITE_GOLDEN")) {  // tests/data/golden/refined_references.isozs
    std::ofstream out(golden, std::ios::binary);
    out.write(reinterpret_cast<const char*>(coded.bytes.data()), std::streamsize(coded.bytes.size()));
  }
}

TEST_CASE("refined references: the quarter of a bin, clamped as the ranked bins' is", "[sequence][refined]") {
  CHECK(referenceQuarter(0.0, 8) == 0);
  CHECK(referenceQuarter(2.24, 8) == 0);
  CHECK(referenceQuarter(2.25, 8) == 1);
  CHECK(referenceQuarter(2.6, 8) == 2);
  CHECK(referenceQuarter(2.99, 8) == 3);
  CHECK(referenceQuarter(-3.4, 8) == 0);  // below the bins: the first bin's bottom
  CHECK(referenceQuarter(8.0, 8) == 3);   // the last bin's top edge
  CHECK(referenceQuarter(1e300, 8) == 3);
  CHECK(referenceQuarter(std::numeric_limits<double>::quiet_NaN(), 8) == 0);  // a hostile range
}

}  // namespace isoz::test
