// A nlohmann::json value built by the field writers that isoz-decode shares
// (their Writer: stream_fields.h).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace isoz::report {

// j as text (indent < 0: one line), every string's bytes that are not
// well-formed UTF-8 replaced by U+FFFD: a header's grid name is whatever the
// input said, and nlohmann's dump would otherwise throw on it. Every JSON
// that isoz prints goes through here (or through jsonQuoted, json_text.h).
inline std::string jsonDump(const nlohmann::json& j, int indent = -1) {
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

// The Writer of stream_fields.h, stream_layout_fields.h and headers_fields.h
// that builds a nlohmann::json value (isoz info, isoz encode, the Python module).
class JsonBuilder {
 public:
  void beginObject(const char* key = nullptr) { open(key, nlohmann::json::object()); }
  void endObject() { open_.pop_back(); }
  void beginArray(const char* key = nullptr) { open(key, nlohmann::json::array()); }
  void endArray() { open_.pop_back(); }
  template <class T>
  void value(const char* key, const T& v) {
    nlohmann::json& top = *open_.back();
    if (top.is_array())
      top.push_back(v);
    else
      top[key] = v;
  }
  nlohmann::json take() { return std::move(root_); }

 private:
  // Only the innermost open container grows, so the pointers to the outer
  // ones (each an element of the one around it) stay valid.
  void open(const char* key, nlohmann::json empty) {
    if (open_.empty()) {
      root_ = std::move(empty);
      open_.push_back(&root_);
      return;
    }
    nlohmann::json& top = *open_.back();
    if (top.is_array()) {
      top.push_back(std::move(empty));
      open_.push_back(&top.back());
    } else {
      open_.push_back(&(top[key] = std::move(empty)));
    }
  }
  nlohmann::json root_;
  std::vector<nlohmann::json*> open_;
};

}  // namespace isoz::report
