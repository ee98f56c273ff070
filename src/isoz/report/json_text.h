// A string as a JSON string literal, for the JSON that isoz writes without a
// JSON library (`isoz stats --json`, and `isoz-decode info --json`, whose
// decoder-only build has nothing but a C++17 compiler). Standard C++ only.
#pragma once

#include <cstdio>
#include <string>

namespace isoz::report {

// s quoted: quote, backslash and control characters escaped; other bytes
// (UTF-8 included) pass through as they are.
inline std::string jsonQuoted(const std::string& s) {
  std::string q = "\"";
  for (const char c : s) {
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
