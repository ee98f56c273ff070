// A string as a JSON string literal, for the JSON that isoz writes without a
// JSON library (`isoz stats --json`, and `isoz-decode info --json`, whose
// decoder-only build has nothing but a C++17 compiler). Standard C++ only.
#pragma once

#include <cstddef>
#include <cstdio>
#include <string>

namespace isoz::report {

// The length of the well-formed UTF-8 sequence that starts at s[i] (1-4),
// or 0 when the bytes there are not one (a stray continuation byte, an
// overlong form, a surrogate, beyond U+10FFFF, or cut short).
inline std::size_t utf8SequenceLength(const std::string& s, std::size_t i) {
  const auto at = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char b = at(i);
  if (b < 0x80) return 1;
  std::size_t n = 0;
  unsigned char lo = 0x80, hi = 0xBF;  // the second byte's range (RFC 3629's table)
  if (b >= 0xC2 && b <= 0xDF)
    n = 2;
  else if (b == 0xE0)
    n = 3, lo = 0xA0;
  else if (b >= 0xE1 && b <= 0xEC)
    n = 3;
  else if (b == 0xED)
    n = 3, hi = 0x9F;
  else if (b >= 0xEE && b <= 0xEF)
    n = 3;
  else if (b == 0xF0)
    n = 4, lo = 0x90;
  else if (b >= 0xF1 && b <= 0xF3)
    n = 4;
  else if (b == 0xF4)
    n = 4, hi = 0x8F;
  else
    return 0;
  if (i + n > s.size()) return 0;
  if (at(i + 1) < lo || at(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k)
    if (at(i + k) < 0x80 || at(i + k) > 0xBF) return 0;
  return n;
}

// s quoted: quote, backslash and control characters escaped; UTF-8 passes
// through as it is, and each byte that is not part of well-formed UTF-8 (a
// Latin-1 grid name, a crafted header) becomes U+FFFD, so that the output is
// always valid JSON (nlohmann's dumps do the same: jsonDump, json_builder.h).
inline std::string jsonQuoted(const std::string& s) {
  std::string q = "\"";
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (static_cast<unsigned char>(c) >= 0x80) {
      const std::size_t n = utf8SequenceLength(s, i);
      if (n == 0) {
        q += "\\ufffd";
      } else {
        q.append(s, i, n);
        i += n - 1;
      }
      continue;
    }
    switch (c) {
      case '"':
        q += "\\\"";
        break;
      case '\\':
        q += "\\\\";
        break;
      case '\n':
        q += "\\n";
        break;
      case '\t':
        q += "\\t";
        break;
      case '\r':
        q += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", unsigned(static_cast<unsigned char>(c)));
          q += buf;
        } else {
          q += c;
        }
    }
  }
  return q + "\"";
}

}  // namespace isoz::report
