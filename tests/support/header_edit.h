// Test helpers for a header feature's refusals: the first frame of a
// sequence whose header has the feature, and its stream with the contexts
// byte and the minor version replaced, the header's CRC made right, so that
// a test reaches the header's own rules (which contexts bits a minor version
// may set) rather than the CRC check.
#pragma once

#include <catch2/catch.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "isoz/core/format/byte_io.h"
#include "isoz/core/format/crc32.h"
#include "isoz/core/format/stream_format.h"
#include "isoz/core/sequence/sequence_format.h"

namespace isoz::test {

// The isoz stream of the first frame of a parsed sequence (bytes) whose
// header has a feature (has(const StreamHeader&) is true); the test fails
// where no frame has it.
template <class Has>
std::vector<std::uint8_t> firstFrameWith(const ParsedSequence& parsed, const std::vector<std::uint8_t>& bytes,
                                         Has has) {
  for (const SequenceFrameView& v : parsed.frames) {
    const std::uint8_t* stream = bytes.data() + v.offset;
    if (has(parseStreamHeader(stream, v.length))) return std::vector<std::uint8_t>(stream, stream + v.length);
  }
  FAIL("no frame's header has the feature");
  return {};
}

// The frame's stream with its contexts byte and minor version replaced,
// the header CRC made right (the header payload's length is one byte).
inline std::vector<std::uint8_t> withContexts(std::vector<std::uint8_t> s, std::uint8_t minor, std::uint8_t contexts) {
  REQUIRE(s.size() > 7);
  REQUIRE(s[6] < 0x80);
  const std::size_t length = s[6];
  std::size_t c = 7 + 2;  // depth, brick level, then the origin's three varints
  for (int a = 0; a < 3; ++a)
    while (s[c++] & 0x80) {}
  s[5] = minor;
  s[c] = contexts;
  const std::uint32_t crc = crc32(s.data() + 7, length, crc32(s.data(), 7));
  for (int i = 0; i < 4; ++i) s[7 + length + std::size_t(i)] = std::uint8_t(crc >> (8 * i));
  return s;
}

// parseStreamHeader's refusal of s, or "" when it takes it.
inline std::string headerRefusal(const std::vector<std::uint8_t>& s) {
  try {
    parseStreamHeader(s.data(), s.size());
  } catch (const FormatError& e) { return e.what(); }
  return "";
}

}  // namespace isoz::test
