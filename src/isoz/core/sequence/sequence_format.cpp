#include "isoz/core/sequence/sequence_format.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>

#include "isoz/core/format/crc32.h"

namespace isoz {
namespace {

constexpr std::uint8_t kMagic[4] = {'I', 'S', 'Z', 'S'};

}  // namespace

bool isSequence(const std::uint8_t* data, std::size_t size) { return size >= 4 && std::memcmp(data, kMagic, 4) == 0; }

SequenceWriter::SequenceWriter(std::uint32_t frameCount, std::uint32_t keyInterval) : frameCount_(frameCount) {
  for (std::uint8_t m : kMagic) w_.u8(m);
  w_.u8(kSequenceMajor);
  w_.u8(kSequenceMinor);
  w_.varint(frameCount);
  w_.varint(keyInterval);
  w_.u32(crc32(w_.bytes().data(), w_.bytes().size()));
}

void SequenceWriter::add(FrameKind kind, const std::vector<std::uint8_t>& motion,
                         const std::vector<std::uint8_t>& stream) {
  if (written_ == frameCount_) throw std::logic_error("SequenceWriter: more frames than announced");
  if (written_ == 0 && kind != FrameKind::Key)
    throw std::logic_error("SequenceWriter: the first frame must be a key frame");
  if (kind == FrameKind::Key && !motion.empty()) throw std::logic_error("SequenceWriter: a key frame has no motion");
  ByteWriter framing;
  framing.u8(std::uint8_t(kind));
  if (kind == FrameKind::Inter) framing.varint(motion.size());
  framing.varint(stream.size());
  // The CRC covers the framing and the motion; the stream has its own.
  const std::uint32_t crc = crc32(motion.data(), motion.size(), crc32(framing.bytes().data(), framing.bytes().size()));
  w_.bytes(framing.bytes());
  w_.u32(crc);
  w_.bytes(motion);
  w_.bytes(stream);
  ++written_;
}

const std::vector<std::uint8_t>& SequenceWriter::bytes() const {
  if (written_ != frameCount_)
    throw std::logic_error("SequenceWriter: " + std::to_string(written_) + " of " + std::to_string(frameCount_) +
                           " frames written");
  return const_cast<ByteWriter&>(w_).bytes();
}

std::vector<std::uint8_t> joinFrameMotion(const std::vector<std::uint8_t>& blocks,
                                          const std::vector<std::uint8_t>& field) {
  ByteWriter w;
  w.varint(field.size());
  w.bytes(blocks);
  w.bytes(field);
  return std::move(w.bytes());
}

FrameMotionParts splitFrameMotion(const std::uint8_t* data, std::size_t length) {
  ByteReader r(data, length, "frame motion");
  const std::uint64_t field = r.varint();
  if (field == 0 || field > r.remaining())
    throw FormatError("corrupted sequence: a smooth motion field of " + std::to_string(field) + " bytes in " +
                      std::to_string(r.remaining()) + " bytes of motion");
  FrameMotionParts p;
  p.blocks = r.cursor();
  p.blockLength = r.remaining() - std::size_t(field);
  p.field = p.blocks + p.blockLength;
  p.fieldLength = std::size_t(field);
  return p;
}

ParsedSequence parseSequence(const std::uint8_t* data, std::size_t size, bool allowPrefix) {
  if (!isSequence(data, size)) throw FormatError("not an isoz sequence (bad magic bytes)");
  ParsedSequence out;
  ByteReader r(data, size, "isoz sequence header");
  r.skip(4);
  out.versionMajor = r.u8();
  out.versionMinor = r.u8();
  if (out.versionMajor != kSequenceMajor)
    throw FormatError("unsupported isoz sequence version " + std::to_string(out.versionMajor) + "." +
                      std::to_string(out.versionMinor) + " (this decoder reads " + std::to_string(kSequenceMajor) +
                      ".x)");
  const std::uint64_t frames = r.varint();
  const std::uint64_t keyInterval = r.varint();
  const std::size_t crcOffset = r.offset();
  const std::uint32_t stored = r.u32();
  if (kCheckCrc && crc32(data, crcOffset) != stored)
    throw FormatError("isoz sequence header: CRC mismatch (corrupted header)");
  // Every frame record takes at least 6 bytes: a count beyond that is a lie.
  if (frames == 0 || frames > 0xFFFFFFFFull || (!allowPrefix && frames > r.remaining() / 6))
    throw FormatError("corrupted sequence: header announces " + std::to_string(frames) + " frames in " +
                      std::to_string(r.remaining()) + " bytes");
  out.frameCount = std::uint32_t(frames);
  out.keyInterval = std::uint32_t(std::min<std::uint64_t>(keyInterval, 0xFFFFFFFFull));
  out.headerBytes = r.offset();

  for (std::uint32_t i = 0; i < out.frameCount; ++i) {
    const std::string what = "frame " + std::to_string(i) + " of " + std::to_string(out.frameCount);
    const std::size_t start = r.offset();
    SequenceFrameView f;
    std::uint8_t kind = 0;
    std::uint64_t length = 0, motionLength = 0;
    std::uint32_t crc = 0;
    std::size_t framingEnd = 0;
    try {
      kind = r.u8();
      if (kind == std::uint8_t(FrameKind::Inter)) motionLength = r.varint();
      length = r.varint();
      framingEnd = r.offset();
      crc = r.u32();
    } catch (const FormatError& e) {
      // The framing takes at most 25 bytes (kind, two 10-byte varints, CRC):
      // with fewer left the file was cut, with more a varint is corrupt.
      const bool cut = size - start < 25;
      if (cut && allowPrefix) {
        out.truncated = true;
        return out;
      }
      if (cut)
        throw FormatError("sequence cut short: " + what + " is missing (file ends at byte " + std::to_string(size) +
                          ")");
      throw FormatError("corrupted sequence: " + what + ": " + e.what());
    }
    if (motionLength > r.remaining()) {  // cut inside the motion (its CRC cannot be checked)
      if (allowPrefix) {
        out.truncated = true;
        return out;
      }
      throw FormatError("sequence cut short: " + what + "'s motion needs " + std::to_string(motionLength) + " bytes, " +
                        std::to_string(r.remaining()) + " left");
    }
    if (kCheckCrc && crc32(r.cursor(), std::size_t(motionLength), crc32(data + start, framingEnd - start)) != crc)
      throw FormatError("corrupted sequence: " + what + ": CRC mismatch in its framing or motion");
    if (kind > std::uint8_t(FrameKind::Inter))
      throw FormatError("corrupted sequence: " + what + ": unknown frame kind " + std::to_string(kind));
    f.kind = FrameKind(kind);
    f.recordOffset = start;
    f.motionOffset = r.offset();
    f.motionLength = std::size_t(motionLength);
    r.skip(f.motionLength);
    if (i == 0 && f.kind != FrameKind::Key) throw FormatError("corrupted sequence: frame 0 is not a key frame");
    f.offset = r.offset();
    if (length > r.remaining()) {
      if (!allowPrefix)
        throw FormatError("sequence cut short: " + what + " needs " + std::to_string(length) + " bytes, " +
                          std::to_string(r.remaining()) + " left");
      f.length = std::size_t(length);
      f.available = r.remaining();
      out.frames.push_back(f);
      out.truncated = true;
      return out;
    }
    f.length = f.available = std::size_t(length);
    r.skip(f.length);
    out.frames.push_back(f);
  }
  if (r.remaining() != 0 && !allowPrefix)
    throw FormatError("corrupted sequence: " + std::to_string(r.remaining()) + " bytes after the last frame");
  return out;
}

}  // namespace isoz
