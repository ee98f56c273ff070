// The smooth motion field in sequences (format 3.2, contexts bit 2;
// docs/FORMAT.md, "Smooth motion (3.2)"): frames coded with it decode to the
// encoder's vertices bit for bit from their key frame, cost fewer bytes
// than without it on a surface that moves by sub-voxel steps, and the
// header and the frame record refuse what no encoder writes.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <string>

#include "isoz/core/reference/smooth_motion.h"
#include "isoz/sequence.h"
#include "support/header_edit.h"
#include "support/implicit_octree.h"
#include "support/shapes.h"
#include "support/sphere_frames.h"

namespace isoz::test {
namespace {

using Coded = CodedFrames;
Coded encodeDrifting(int count, int keyInterval, bool smoothMotion) {
  EncodeOptions o;
  o.normalError = 0.0125;  // narrow normal bins: where the field pays
  SequenceOptions so;
  so.clampedTangents = false;  // 3.1-3.3's placement, which these tests pin (3.4's: clamped_tangents_test.cpp)
  so.keyInterval = keyInterval;
  so.keepCheaper = false;
  so.smoothMotion = smoothMotion;
  so.refinedReferences = false;  // 3.2's field (3.3's: refined_references_test.cpp)
  return encodeFrames(count, o, so, DriftingSphere{{0.35, 0.25, -0.15}});
}

}  // namespace

TEST_CASE(
    "smooth motion: frames with the field decode to the encoder's vertices bit for bit from their key frame, in "
    "fewer bytes",
    "[sequence][smooth]") {
  const int count = 8, keyInterval = 4;  // frames 0 and 4 are key frames
  const Coded with = encodeDrifting(count, keyInterval, true);
  const Coded without = encodeDrifting(count, keyInterval, false);
  int fieldFrames = 0, fromPrevious = 0;
  std::size_t withBytes = 0, withoutBytes = 0;
  const ParsedSequence parsed = parseSequence(with.bytes.data(), with.bytes.size());
  for (int f = 0; f < count; ++f) {
    INFO("frame " << f << " coded " << with.stats[std::size_t(f)].coding);
    // Any frame decodes from its key frame alone: a fresh decoder each time.
    SequenceDecoder dec(with.bytes.data(), with.bytes.size());
    const DecodedSurface& s = dec.frame(std::size_t(f));
    CHECK(s.decoded.octree == with.octrees[std::size_t(f)]);  // exact topology
    CHECK(s.decoded.vertexPositions == with.decoded[std::size_t(f)]);
    const bool field = std::string(with.stats[std::size_t(f)].coding) == "inter-field";
    CHECK(s.decoded.header.features.smoothMotion == field);
    CHECK(int(s.decoded.header.versionMinor) == (field ? 2 : (f % keyInterval ? 1 : 0)));
    if (field) {
      ++fieldFrames;
      const SequenceFrameView& v = parsed.frames[std::size_t(f)];
      const FrameMotionParts parts = splitFrameMotion(with.bytes.data() + v.motionOffset, v.motionLength);
      REQUIRE(parts.fieldLength >= 3);
      fromPrevious += parts.field[2] == std::uint8_t(SmoothMotionBasis::PreviousField);
    }
    if (f % keyInterval) {
      withBytes += with.stats[std::size_t(f)].stream.totalBytes + with.stats[std::size_t(f)].motionBytes;
      withoutBytes += without.stats[std::size_t(f)].stream.totalBytes + without.stats[std::size_t(f)].motionBytes;
    }
  }
  // The frames decode alike in any order with one decoder.
  SequenceDecoder dec(with.bytes.data(), with.bytes.size());
  for (int f = count - 1; f >= 0; --f)
    CHECK(dec.frame(std::size_t(f)).decoded.vertexPositions == with.decoded[std::size_t(f)]);
  // Most inter frames take the field; frames after one with a field code
  // theirs against it where that is smaller.
  INFO("inter frames " << withBytes << " B with the field, " << withoutBytes << " B without; " << fieldFrames
                       << " frames with it, " << fromPrevious << " against the previous field");
  CHECK(fieldFrames >= 4);
  CHECK(fromPrevious >= 1);
  CHECK(withBytes < withoutBytes);
}

TEST_CASE("smooth motion: contexts bit 2 only with bit 5 and minor 2, a 3.1 reader refuses it, the record's parts",
          "[sequence][smooth]") {
  const Coded with = encodeDrifting(3, 30, true);
  const ParsedSequence parsed = parseSequence(with.bytes.data(), with.bytes.size());
  const std::vector<std::uint8_t> stream =
      firstFrameWith(parsed, with.bytes, [](const StreamHeader& h) { return h.features.smoothMotion; });
  // As written: 3.2, contexts 0xE5 (inter, geometry reference, reference tangents, smooth motion, isoz).
  CHECK(stream[5] == 2);
  CHECK(withContexts(stream, 2, 0xE5) == stream);
  // A 3.1 stream's bit 2 is part of the scheme: unknown (so a 3.1 decoder refuses 3.2's streams alike).
  CHECK(headerRefusal(withContexts(stream, 1, 0xE5)).find("unknown context scheme 5") != std::string::npos);
  // Without bit 5 (reference tangents): corrupt.
  CHECK(headerRefusal(withContexts(stream, 2, 0xC5)).find("without reference tangents") != std::string::npos);
  CHECK(headerRefusal(withContexts(stream, 2, 0xE1)).empty());  // 3.1's bits in a 3.2 stream
  // The record's motion: a field length that is zero or beyond the bytes is corrupt.
  for (const std::vector<std::uint8_t>& motion :
       {std::vector<std::uint8_t>{0x00, 0x01}, std::vector<std::uint8_t>{0x05, 0x01, 0x02},
        std::vector<std::uint8_t>{}}) {
    CHECK_THROWS_AS(splitFrameMotion(motion.data(), motion.size()), FormatError);
  }
  const std::vector<std::uint8_t> joined = joinFrameMotion({1, 2, 3}, {7, 8});
  const FrameMotionParts p = splitFrameMotion(joined.data(), joined.size());
  CHECK(std::vector<std::uint8_t>(p.blocks, p.blocks + p.blockLength) == std::vector<std::uint8_t>{1, 2, 3});
  CHECK(std::vector<std::uint8_t>(p.field, p.field + p.fieldLength) == std::vector<std::uint8_t>{7, 8});
}

}  // namespace isoz::test
