// A small JSON writer (standard C++ only): what `isoz-decode info --json`
// prints, without a JSON library, so the decoder-only build needs nothing but
// a C++17 compiler. Indented by two spaces, like `isoz info --json`.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <type_traits>
#include <vector>

#include "isoz/report/json_text.h"

namespace isoz::decode_cli {

class JsonWriter {
 public:
  explicit JsonWriter(std::ostream& out) : out_(out) {}

  void beginObject(const char* key = nullptr) { open(key, '{'); }
  void endObject() { close('}'); }
  void beginArray(const char* key = nullptr) { open(key, '['); }
  void endArray() { close(']'); }

  void value(const char* key, const std::string& v);
  void value(const char* key, const char* v) { value(key, std::string(v)); }
  void value(const char* key, bool v) { raw(key, v ? "true" : "false"); }
  void value(const char* key, double v);
  template <class T, std::enable_if_t<std::is_integral_v<T> && !std::is_same_v<T, bool>, int> = 0>
  void value(const char* key, T v) {
    raw(key, std::to_string(v));
  }

 private:
  void open(const char* key, char bracket);
  void close(char bracket);
  void raw(const char* key, const std::string& text);
  void separator(const char* key);  // comma, newline, indent, "key": (key only inside objects)

  std::ostream& out_;
  std::vector<bool> empty_;  // per open container: nothing written in it yet
};

using report::jsonQuoted;  // s as a JSON string literal (isoz/report/json_text.h)

}  // namespace isoz::decode_cli
