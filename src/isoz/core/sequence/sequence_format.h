// The .isozs container: a sequence of isoz streams, one per frame.
// docs/FORMAT.md, "Sequences", describes it byte by byte.
//
// Each frame is a whole isoz stream (header, chunks, CRCs): a key frame is an
// ordinary stream, an inter frame one whose contexts also see the previous
// frame (StreamHeader::features.interFrame). The container only frames them, so any frame's
// bytes can be handed to the stream decoder as they are.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "isoz/core/format/byte_io.h"

namespace isoz {

constexpr std::uint8_t kSequenceMajor = 1;
constexpr std::uint8_t kSequenceMinor = 0;

enum class FrameKind : std::uint8_t { Key = 0, Inter = 1 };

struct SequenceFrameView {
  FrameKind kind = FrameKind::Key;
  std::size_t recordOffset = 0;                    // the frame record's first byte (its kind)
  std::size_t motionOffset = 0, motionLength = 0;  // inter frames: the block motion (motion_field.h)
  std::size_t offset = 0;                          // first byte of the frame's isoz stream
  std::size_t length = 0;                          // its length as written
  std::size_t available = 0;                       // bytes present (< length in a cut file)
  bool complete() const { return available == length; }
};

struct ParsedSequence {
  std::uint8_t versionMajor = kSequenceMajor, versionMinor = kSequenceMinor;
  std::uint32_t frameCount = 0;   // as the header says
  std::uint32_t keyInterval = 0;  // the encoder's setting (informative)
  std::size_t headerBytes = 0;
  std::vector<SequenceFrameView> frames;  // in file order; the last may be cut in prefix mode
  bool truncated = false;                 // fewer frames, or bytes, than the header promises
};

// Does the buffer start like a sequence (magic "ISZS")?
bool isSequence(const std::uint8_t* data, std::size_t size);

// Incremental writer: the header, then one record per frame.
class SequenceWriter {
 public:
  SequenceWriter(std::uint32_t frameCount, std::uint32_t keyInterval);
  // Appends a frame: its block motion (inter frames only) and its isoz
  // stream. Throws std::logic_error past frameCount frames, or for an inter
  // frame first.
  void add(FrameKind kind, const std::vector<std::uint8_t>& motion, const std::vector<std::uint8_t>& stream);
  std::uint32_t framesWritten() const { return written_; }
  // The whole file; std::logic_error unless every frame was added.
  const std::vector<std::uint8_t>& bytes() const;

 private:
  ByteWriter w_;
  std::uint32_t frameCount_, written_ = 0;
};

// An inter frame whose stream has contexts bit 2 (format 3.2, a smooth
// motion field) holds two parts in its record's motion bytes: a varint F,
// the block motion (the rest), then the F bytes of its smooth motion
// (smooth_motion.h). docs/FORMAT.md, "Smooth motion (3.2)".
struct FrameMotionParts {
  const std::uint8_t* blocks = nullptr;
  std::size_t blockLength = 0;
  const std::uint8_t* field = nullptr;
  std::size_t fieldLength = 0;
};
std::vector<std::uint8_t> joinFrameMotion(const std::vector<std::uint8_t>& blocks,
                                          const std::vector<std::uint8_t>& field);
// FormatError where F does not fit or the field is empty.
FrameMotionParts splitFrameMotion(const std::uint8_t* data, std::size_t length);

// Strict: FormatError for anything but a whole, intact container (the frames'
// own streams are checked when they are decoded). Prefix: a file cut after
// its header parses, and the frames present are returned, the last possibly
// cut. Frame 0 must be a key frame.
ParsedSequence parseSequence(const std::uint8_t* data, std::size_t size, bool allowPrefix = false);

}  // namespace isoz
