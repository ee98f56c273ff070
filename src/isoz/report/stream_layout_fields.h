// What a stream's header and chunk table say, as `isoz info` reports it for
// an .isoz file and for each frame of an .isozs sequence: the fields "header"
// and "chunks" of `info --json` (a Writer as in stream_fields.h), and the same
// in one line for people. Taken from the reader's own parse (parseStream),
// with the bits' names of format/header_bits.h. Standard C++ only.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "isoz/core/format/header_bits.h"
#include "isoz/core/format/stream_format.h"
#include "isoz/core/format/stream_names.h"
#include "isoz/core/util/hex_digits.h"

namespace isoz::report {

// "0x0f", "0xef", "0x1ff": at least two digits.
inline std::string hexByte(std::uint64_t v) { return "0x" + hexDigits(v, 2); }

// A chunk's type byte as reported: its letter ("O", "B", "N", "T"; any
// printable ASCII character), else its value ("0x80"). The reader lists a
// type no encoder writes (a newer format's, or a corrupt byte whose CRC was
// made to match), and the raw byte is no text: not UTF-8 in the JSON, a
// control character on a terminal.
inline std::string chunkTypeText(ChunkType type) {
  const auto b = std::uint8_t(type);
  return b > 0x20 && b < 0x7f ? std::string(1, char(b)) : hexByte(b);
}

// "header": {format_version, format_minor, levels, brick_level, scheme,
// contexts_byte, contexts_bits [names], features_field, features_bits
// [names], chunk_count, bytes}; "chunks": [{type ("O", chunkTypeText), name, offset (of its
// type byte in the stream), bytes (payload, as written), bytes_present,
// complete}]. A cut stream (parseStream's prefix mode) lists the chunks
// present, the last possibly incomplete.
template <class Writer>
void writeStreamLayout(Writer& w, const ParsedStream& p) {
  const StreamHeader& h = p.header;
  w.beginObject("header");
  w.value("format_version", std::to_string(h.versionMajor) + "." + std::to_string(h.versionMinor));
  w.value("format_minor", int(h.versionMinor));
  w.value("levels", int(h.domain.levels));
  w.value("brick_level", int(h.brickLevel));
  w.value("scheme", std::string(schemeName(h.features.scheme)));
  w.value("contexts_byte", int(contextsByte(h)));
  w.beginArray("contexts_bits");
  for (const std::string& n : contextsBitNames(h)) w.value(nullptr, n);
  w.endArray();
  w.value("features_field", featuresField(h));
  w.beginArray("features_bits");
  for (const std::string& n : featureBitNames(h)) w.value(nullptr, n);
  w.endArray();
  w.value("chunk_count", h.chunkCount);
  w.value("bytes", p.headerBytes);
  w.endObject();
  w.beginArray("chunks");
  for (const ChunkView& c : p.chunks) {
    w.beginObject();
    w.value("type", chunkTypeText(c.type));
    w.value("name", std::string(chunkTypeName(c.type)));
    w.value("offset", c.headerOffset);
    w.value("bytes", c.length);
    w.value("bytes_present", c.available);
    w.value("complete", c.complete());
    w.endObject();
  }
  w.endArray();
}

// "3.4, L 4, B 0, isoz, contexts 0xef (inter frame, ...), features 0x1
// (clamped reference tangents), chunks B7 B8 ... N170 T3" (a cut chunk:
// "N55/164"; a type no encoder writes: "0x80:12").
inline std::string streamLayoutLine(const ParsedStream& p) {
  const StreamHeader& h = p.header;
  auto list = [](const std::vector<std::string>& names) {
    std::string s;
    for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
    return s;
  };
  std::string line = std::to_string(h.versionMajor) + "." + std::to_string(h.versionMinor) + ", L " +
                     std::to_string(h.domain.levels) + ", B " + std::to_string(h.brickLevel) + ", " +
                     schemeName(h.features.scheme) + ", contexts " + hexByte(contextsByte(h));
  const std::vector<std::string> bits = contextsBitNames(h);
  if (!bits.empty()) line += " (" + list(bits) + ")";
  if (featuresField(h) != 0) line += ", features " + hexByte(featuresField(h)) + " (" + list(featureBitNames(h)) + ")";
  line += ", chunks";
  for (const ChunkView& c : p.chunks) {
    const std::string type = chunkTypeText(c.type);
    line += " " + type + (type.size() > 1 ? ":" : "");  // "0x80:80", not "0x8080"
    if (!c.complete()) line += std::to_string(c.available) + "/";
    line += std::to_string(c.length);
  }
  if (p.chunks.size() < h.chunkCount) line += " (" + std::to_string(h.chunkCount - p.chunks.size()) + " missing)";
  return line;
}

}  // namespace isoz::report
