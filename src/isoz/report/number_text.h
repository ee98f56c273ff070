// Numbers for people: thousands separators, units, fixed decimals (what isoz
// prints; apps/isoz/format_util.h brings them into the command line).
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

namespace isoz::report {

inline std::string withCommas(std::uint64_t n) {
  std::string s = std::to_string(n);
  for (int i = int(s.size()) - 3; i > 0; i -= 3) s.insert(std::size_t(i), ",");
  return s;
}

inline std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// "12,345 B" below 10 kB, else "123.4 kB" / "12.3 MB" (decimal units).
inline std::string bytesText(std::uint64_t n) {
  if (n < 10000) return withCommas(n) + " B";
  if (n < 10000000) return fixed(n / 1e3, 1) + " kB";
  return fixed(n / 1e6, 1) + " MB";
}

inline std::string secondsText(double s) {
  if (s < 1) return fixed(s * 1e3, 0) + " ms";
  return fixed(s, 2) + " s";
}

}  // namespace isoz::report
