// What `info --headers` reports without decoding anything, in one place for
// `isoz info` (nlohmann, stream_report.h) and `isoz-decode info` (its own
// writer): an .isoz file's header and chunk table, and an .isozs file's
// header fields and each frame's record with its stream's header and chunk
// table (stream_layout_fields.h). Standard C++ only; a Writer as in
// stream_fields.h.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "isoz/core/format/stream_format.h"
#include "isoz/core/sequence/sequence_format.h"
#include "isoz/report/number_text.h"
#include "isoz/report/stream_layout_fields.h"

namespace isoz::report {

// An .isoz file (parseStream's prefix mode): file, format_version, bytes,
// complete (not cut short), header, chunks.
template <class Writer>
void writeStreamHeaders(Writer& w, const std::string& file, std::size_t size, const ParsedStream& p) {
  w.value("file", file);
  w.value("format_version", std::to_string(p.header.versionMajor) + "." + std::to_string(p.header.versionMinor));
  w.value("bytes", size);
  w.value("complete", !p.truncated);
  writeStreamLayout(w, p);
}

// The text of an .isoz file's --headers, as both command lines print it:
// "file            F (isoz bitstream 3.4), 12.3 kB[, cut short]" and
// "header          " streamLayoutLine, each with its newline.
inline std::string streamHeadersText(const std::string& file, std::size_t size, const ParsedStream& p) {
  return "file            " + file + " (isoz bitstream " + std::to_string(p.header.versionMajor) + "." +
         std::to_string(p.header.versionMinor) + "), " + bytesText(size) + (p.truncated ? ", cut short" : "") +
         "\nheader          " + streamLayoutLine(p) + "\n";
}

// An .isozs file's own fields: file, version, bytes, frame_count (as its
// header says), complete, key_interval, key_frames (of the frames present).
template <class Writer>
void writeSequenceFields(Writer& w, const std::string& file, std::size_t size, const ParsedSequence& p) {
  std::size_t keys = 0;
  for (const SequenceFrameView& v : p.frames) keys += v.kind == FrameKind::Key;
  w.value("file", file);
  w.value("version", std::to_string(p.versionMajor) + "." + std::to_string(p.versionMinor));
  w.value("bytes", size);
  w.value("frame_count", p.frameCount);
  w.value("complete", !p.truncated);
  w.value("key_interval", p.keyInterval);
  w.value("key_frames", keys);
}

// Frame k of `bytes` (the .isozs file): frame, kind, key, offset (of its
// record), bytes (the record, as present), motion_bytes, stream_bytes,
// stream_bytes_present, complete, and where its stream's header is present
// motion_block_bytes, motion_field_bytes (the smooth motion field), header
// and chunks. Returns that stream's streamLayoutLine, "" where its header
// is cut. FormatError for motion bytes no encoder writes, as the decoder.
template <class Writer>
std::string writeFrameLayout(Writer& w, const ParsedSequence& p, std::size_t k, const std::uint8_t* bytes) {
  const SequenceFrameView& v = p.frames[k];
  w.value("frame", k);
  w.value("kind", std::string(v.kind == FrameKind::Key ? "key" : "inter"));
  w.value("key", v.kind == FrameKind::Key);
  w.value("offset", v.recordOffset);
  w.value("bytes", v.offset + v.available - v.recordOffset);
  w.value("motion_bytes", v.motionLength);
  w.value("stream_bytes", v.length);
  w.value("stream_bytes_present", v.available);
  w.value("complete", v.complete());
  const std::uint8_t* stream = bytes + v.offset;
  if (!streamHeaderReceived(stream, v.available)) return {};  // cut in its header: nothing more to say
  const ParsedStream s = parseStream(stream, v.available, !v.complete());
  // With a smooth motion field: varint F, the block motion, the field's F bytes.
  std::size_t blocks = v.motionLength, field = 0;
  if (s.header.features.smoothMotion) {
    const FrameMotionParts m = splitFrameMotion(bytes + v.motionOffset, v.motionLength);
    blocks = m.blockLength, field = m.fieldLength;
  }
  w.value("motion_block_bytes", blocks);
  w.value("motion_field_bytes", field);
  writeStreamLayout(w, s);
  return streamLayoutLine(s);
}

// A Writer that writes nothing: frame k's layout line alone (text output).
struct DiscardFields {
  void beginObject(const char* = nullptr) {}
  void endObject() {}
  void beginArray(const char* = nullptr) {}
  void endArray() {}
  template <class T>
  void value(const char*, const T&) {}
};
inline std::string frameLayoutLine(const ParsedSequence& p, std::size_t k, const std::uint8_t* bytes) {
  DiscardFields none;
  return writeFrameLayout(none, p, k, bytes);
}

// The text of a frame's row, as `info` prints it: frame, kind, record
// bytes, motion bytes ("%5zu  %-5s %10zu %8zu").
inline std::string frameRow(const ParsedSequence& p, std::size_t k) {
  const SequenceFrameView& v = p.frames[k];
  const std::size_t record = v.offset + v.available - v.recordOffset;
  std::string kind = v.kind == FrameKind::Key ? "key" : "inter";
  kind.resize(5, ' ');
  auto pad = [](std::string s, std::size_t width) {
    return std::string(s.size() < width ? width - s.size() : 0, ' ') + s;
  };
  return pad(std::to_string(k), 5) + "  " + kind + " " + pad(std::to_string(record), 10) + " " +
         pad(std::to_string(v.motionLength), 8);
}

// The first line of a sequence's text (no newline): "file            F
// (isoz sequence 1.0), 3 frames, key interval 0[, cut short: 2 frames present]".
inline std::string sequenceTitleText(const std::string& file, const ParsedSequence& p) {
  std::string s = "file            " + file + " (isoz sequence " + std::to_string(p.versionMajor) + "." +
                  std::to_string(p.versionMinor) + "), " + std::to_string(p.frameCount) + " frames, key interval " +
                  std::to_string(p.keyInterval);
  if (p.truncated) s += ", cut short: " + std::to_string(p.frames.size()) + " frames present";
  return s;
}

// After a cut frame's row: "  (cut: 1,234 B of 5.6 kB)"; "" for a whole one.
inline std::string frameCutText(const SequenceFrameView& v) {
  return v.complete() ? std::string() : "  (cut: " + bytesText(v.available) + " of " + bytesText(v.length) + ")";
}

// The last line of a sequence's text (no newline): "total           12.3 kB, 2 key frames".
inline std::string sequenceTotalText(std::size_t size, std::size_t keys) {
  return "total           " + bytesText(size) + ", " + std::to_string(keys) + " key frames";
}

}  // namespace isoz::report
