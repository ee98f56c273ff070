#include "json_writer.h"

#include <cmath>
#include <cstdio>

namespace isoz::decode_cli {

void JsonWriter::separator(const char* key) {
  if (!empty_.empty()) {
    if (!empty_.back()) out_ << ",";
    empty_.back() = false;
    out_ << "\n" << std::string(2 * empty_.size(), ' ');
  }
  if (key) out_ << jsonQuoted(key) << ": ";
}

void JsonWriter::open(const char* key, char bracket) {
  separator(key);
  out_ << bracket;
  empty_.push_back(true);
}

void JsonWriter::close(char bracket) {
  const bool wasEmpty = empty_.back();
  empty_.pop_back();
  if (!wasEmpty) out_ << "\n" << std::string(2 * empty_.size(), ' ');
  out_ << bracket;
  if (empty_.empty()) out_ << "\n";
}

void JsonWriter::raw(const char* key, const std::string& text) {
  separator(key);
  out_ << text;
}

void JsonWriter::value(const char* key, const std::string& v) { raw(key, jsonQuoted(v)); }

void JsonWriter::value(const char* key, double v) {
  if (!std::isfinite(v)) return raw(key, "null");  // JSON has no inf or nan
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);  // reads back to the same double
  std::string text = buf;
  // A double stays one when read back (0.0, not 0), as JSON libraries print it.
  if (text.find_first_of(".e") == std::string::npos) text += ".0";
  raw(key, text);
}

}  // namespace isoz::decode_cli
