// The one line `isoz: error: ...` says for a CLI11 parse error: CLI11's own
// text, on one line, with the bound of an open range (CLI::NonNegativeNumber
// and PositiveNumber check up to the largest double, which CLI11 prints with
// all its 309 digits) said in words.
#pragma once

#include <regex>
#include <string>

namespace isoz::cli {

inline std::string parseErrorText(std::string what) {
  for (char& ch : what)
    if (ch == '\n' || ch == '\r') ch = ' ';
  while (!what.empty() && what.back() == ' ') what.pop_back();
  // "Value -1 not in range 0.000000 to 1797...(309 digits).000000"
  static const std::regex openRange(R"(Value (\S+) not in range (-?[0-9]+)(\.0+)? to [0-9]{100,}(\.[0-9]+)?)");
  return std::regex_replace(what, openRange, "Value $1 is out of range: it must be at least $2");
}

}  // namespace isoz::cli
