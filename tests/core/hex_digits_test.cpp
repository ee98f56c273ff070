// hexDigits (util/hex_digits.h) against printf's "%0*llx": the format's error
// messages, `isoz info`'s header bytes and isoz_decode's checksums all print
// through it, and must print what printf would.
#include <catch2/catch.hpp>

#include <cstdint>
#include <cstdio>
#include <random>
#include <string>

#include "isoz/core/util/hex_digits.h"

using namespace isoz;

namespace {
std::string printfHex(std::uint64_t v, int width) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%0*llx", width, static_cast<unsigned long long>(v));
  return buf;
}
}  // namespace

TEST_CASE("hexDigits is printf's %0*llx: zero, powers of 16, all widths, random values", "[util]") {
  REQUIRE(hexDigits(0) == "0");
  REQUIRE(hexDigits(0, 2) == "00");
  REQUIRE(hexDigits(0xef) == "ef");
  REQUIRE(hexDigits(0x1, 2) == "01");
  REQUIRE(hexDigits(0x1ff, 2) == "1ff");  // wider than minWidth: every digit kept
  REQUIRE(hexDigits(~std::uint64_t(0)) == "ffffffffffffffff");
  std::mt19937_64 rng(33);
  for (int width = 0; width <= 20; ++width) {
    for (int shift = 0; shift < 64; ++shift) {
      const std::uint64_t p = std::uint64_t(1) << shift;
      for (std::uint64_t v : {p, p - 1, p + 1}) REQUIRE(hexDigits(v, width) == printfHex(v, width));
    }
    for (int i = 0; i < 200; ++i) {
      const std::uint64_t v = rng() >> (rng() % 64);
      REQUIRE(hexDigits(v, width) == printfHex(v, width));
    }
  }
}
