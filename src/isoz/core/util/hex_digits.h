// A number's lowercase hexadecimal digits, without a prefix: the one
// formatter for the format's error messages (unknown feature bits), the
// reports' header bytes ("0x0f") and isoz_decode's checksums ("%08x").
// Standard C++ only (the core's util layer, so that core and report share it).
#pragma once

#include <cstdint>
#include <string>

namespace isoz {

// hexDigits(0xef) == "ef", hexDigits(0x1, 2) == "01", hexDigits(0, 1) == "0":
// at least minWidth digits (zeros in front), and every digit the value needs.
inline std::string hexDigits(std::uint64_t value, int minWidth = 1) {
  static const char digits[] = "0123456789abcdef";
  std::string s;
  do s.insert(s.begin(), digits[value & 15]), value >>= 4;
  while (value);
  if (int(s.size()) < minWidth) s.insert(s.begin(), std::size_t(minWidth) - s.size(), '0');
  return s;
}

}  // namespace isoz
