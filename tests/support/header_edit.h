// Test helpers that edit a stream's header in place: the contexts byte and
// the minor version replaced with the header's CRC made right, so that a
// test reaches the header's own rules (which contexts bits a minor version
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

namespace isoz::test {

// The frame's stream with its contexts byte and minor version replaced,
// the header CRC made right (the header payload's length is one byte).
inline std::vector<std::uint8_t> withContexts(const std::uint8_t* stream, std::size_t size, std::uint8_t minor,
                                              std::uint8_t contexts) {
  std::vector<std::uint8_t> s(stream, stream + size);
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
