// libFuzzer target: the headers-only reader of `isoz info --headers` and
// `isoz-decode info --headers` (isoz/report/headers_fields.h), which reads an
// .isoz or .isozs file's framing, headers and chunk tables without decoding,
// and lists a cut file as far as it goes. Its input is untrusted: it returns
// a layout or one FormatError, and nothing else escapes (an exception of
// another kind is a crash here). What it returns is checked:
// - its JSON, written by both kinds of Writer (nlohmann's JsonBuilder, and
//   text through report::jsonQuoted as isoz-decode's writer does), is a
//   well-formed JSON object (UTF-8 included), the same object both ways;
// - its layout lies inside the bytes, and only a cut file's last chunk or
//   frame is incomplete;
// - where the strict reader (the decoder's) also accepts the bytes, the
//   header fields agree and nothing is cut;
// - where the whole file lists, a cut of it (at the fraction of the input's
//   first byte) lists too, as a prefix of the whole's layout.
// The check itself, shared by the libFuzzer target (fuzz_headers.cpp) and
// the corpus replay test (replay_corpus_test.cpp).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fuzz_support.h"
#include "isoz/report/headers_fields.h"
#include "isoz/report/json_builder.h"
#include "isoz/report/json_text.h"

namespace isoz::fuzz {

// A Writer that writes compact JSON text with report::jsonQuoted, as
// isoz-decode's JsonWriter does (the decoder-only program is not a library
// the tests can link), and checks the calls' nesting: a key inside an
// object, none inside an array, each end matching its begin.
class JsonTextWriter {
 public:
  void beginObject(const char* key = nullptr) { open(key, '{'); }
  void endObject() { close('{'); }
  void beginArray(const char* key = nullptr) { open(key, '['); }
  void endArray() { close('['); }
  template <class T>
  void value(const char* key, const T& v) {
    separator(key);
    if constexpr (std::is_same_v<T, std::string>)
      text_ += report::jsonQuoted(v);
    else if constexpr (std::is_same_v<T, bool>)
      text_ += v ? "true" : "false";
    else
      text_ += std::to_string(v);
  }
  const std::string& text() const {
    if (!open_.empty()) fail("headers: a JSON container left open");
    return text_;
  }

 private:
  void separator(const char* key) {
    if (open_.empty()) {
      if (!text_.empty()) fail("headers: JSON written after the object's end");
      if (key) fail("headers: a key outside any object");
      return;
    }
    if ((open_.back() == '{') != (key != nullptr)) fail("headers: a key in an array, or none in an object");
    if (!first_.back()) text_ += ",";
    first_.back() = false;
    if (key) text_ += report::jsonQuoted(key) + ":";
  }
  void open(const char* key, char bracket) {
    separator(key);
    text_ += bracket;
    open_.push_back(bracket);
    first_.push_back(true);
  }
  void close(char bracket) {
    if (open_.empty() || open_.back() != bracket) fail("headers: a JSON end without its begin");
    text_ += bracket == '{' ? '}' : ']';
    open_.pop_back();
    first_.pop_back();
  }
  std::string text_;
  std::vector<char> open_;
  std::vector<bool> first_;
};

// What the reader gives for `bytes`: the object of `info --headers --json`
// (as both command lines build it) and the lines of its text, or nothing
// where it ends in a FormatError. Checks the JSON both ways.
struct HeadersResult {
  nlohmann::json json;
  std::vector<std::string> lines;
};

template <class Writer>
std::vector<std::string> writeHeaders(Writer& w, const std::vector<std::uint8_t>& bytes) {
  std::vector<std::string> lines;
  w.beginObject();
  if (!isSequence(bytes.data(), bytes.size())) {
    const ParsedStream p = parseStream(bytes.data(), bytes.size(), true);
    report::writeStreamHeaders(w, "input", bytes.size(), p);
    lines.push_back(report::streamHeadersText("input", bytes.size(), p));
  } else {
    const ParsedSequence p = parseSequence(bytes.data(), bytes.size(), true);
    report::writeSequenceFields(w, "input", bytes.size(), p);
    w.beginArray("frames");
    for (std::size_t k = 0; k < p.frames.size(); ++k) {
      w.beginObject();
      lines.push_back(report::writeFrameLayout(w, p, k, bytes.data()));
      lines.push_back(report::frameRow(p, k));
      w.endObject();
    }
    w.endArray();
  }
  w.endObject();
  return lines;
}

inline std::optional<HeadersResult> readHeaders(const std::vector<std::uint8_t>& bytes) {
  HeadersResult r;
  std::string text;
  try {
    report::JsonBuilder b;
    r.lines = writeHeaders(b, bytes);
    r.json = b.take();
    JsonTextWriter t;
    writeHeaders(t, bytes);
    text = t.text();
  } catch (const FormatError&) { return std::nullopt; }
  // Outside the try: any exception from here on is a broken promise.
  std::string dumped;
  try {
    dumped = r.json.dump();  // throws for a string that is not UTF-8
  } catch (const nlohmann::json::exception& e) {
    fail((std::string("headers: the JSON object does not print: ") + e.what()).c_str());
  }
  nlohmann::json parsed;
  try {
    parsed = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    fail((std::string("headers: the JSON text is not well-formed: ") + e.what()).c_str());
  }
  if (!parsed.is_object() || parsed != r.json) fail("headers: the two writers give different objects");
  if (nlohmann::json::parse(dumped) != r.json) fail("headers: the JSON object does not read back");
  return r;
}

// A stream's chunk table, as the reader lists it, inside the buffer: only
// the last chunk cut, and cut only where the stream is.
inline void checkChunks(const nlohmann::json& j, std::size_t size, bool prefixOk) {
  const nlohmann::json& chunks = j.at("chunks");
  if (chunks.size() > j.at("header").at("chunk_count").get<std::size_t>()) fail("headers: more chunks than counted");
  for (std::size_t i = 0; i < chunks.size(); ++i) {
    const nlohmann::json& c = chunks[i];
    const std::size_t present = c.at("bytes_present").get<std::size_t>();
    if (present > c.at("bytes").get<std::size_t>() || c.at("offset").get<std::size_t>() + present > size)
      fail("headers: a chunk past the end of its bytes");
    if (!c.at("complete").get<bool>() && (i + 1 != chunks.size() || !prefixOk)) fail("headers: a cut chunk not last");
  }
}

// The whole's layout, cut: the cut's must agree with it as far as it goes.
inline void checkCutAgrees(const nlohmann::json& cut, const nlohmann::json& whole) {
  if (cut.at("header") != whole.at("header")) fail("headers: a cut stream's header differs from the whole's");
  const nlohmann::json &a = cut.at("chunks"), &b = whole.at("chunks");
  if (a.size() > b.size()) fail("headers: a cut stream lists more chunks than the whole");
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (const char* key : {"type", "name", "offset", "bytes"})
      if (a[i].at(key) != b[i].at(key)) fail("headers: a cut stream's chunk differs from the whole's");
    if (a[i].at("bytes_present").get<std::size_t>() > b[i].at("bytes_present").get<std::size_t>())
      fail("headers: a cut chunk has more bytes than the whole's");
  }
}

inline void checkLayout(const HeadersResult& r, std::size_t size, bool sequence) {
  const nlohmann::json& j = r.json;
  if (j.at("bytes").get<std::size_t>() != size) fail("headers: bytes is not the file's size");
  if (!sequence) return checkChunks(j, size, !j.at("complete").get<bool>());
  const nlohmann::json& frames = j.at("frames");
  if (frames.size() > j.at("frame_count").get<std::size_t>()) fail("headers: more frames than counted");
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const nlohmann::json& f = frames[k];
    const std::size_t present = f.at("stream_bytes_present").get<std::size_t>();
    if (f.at("offset").get<std::size_t>() + f.at("bytes").get<std::size_t>() > size ||
        present > f.at("stream_bytes").get<std::size_t>())
      fail("headers: a frame past the end of its bytes");
    if (!f.at("complete").get<bool>() && k + 1 != frames.size()) fail("headers: a cut frame not last");
    if (k == 0 && !f.at("key").get<bool>()) fail("headers: frame 0 is not a key frame");
    if (f.contains("header")) checkChunks(f, present, !f.at("complete").get<bool>());
  }
}

inline int headersTarget(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const unsigned cutByte = data[0];
  const std::vector<std::uint8_t> bytes(data + 1, data + size);
  const bool sequence = isSequence(bytes.data(), bytes.size());
  const std::optional<HeadersResult> whole = readHeaders(bytes);
  if (whole) checkLayout(*whole, bytes.size(), sequence);

  // The strict reader, where it accepts the bytes, reads the same fields.
  try {
    if (sequence) {
      const ParsedSequence s = parseSequence(bytes.data(), bytes.size());
      const ParsedSequence p = parseSequence(bytes.data(), bytes.size(), true);
      if (p.truncated || p.frameCount != s.frameCount || p.keyInterval != s.keyInterval ||
          p.frames.size() != s.frames.size())
        fail("headers: the sequence's fields differ from the strict reader's");
    } else {
      const ParsedStream s = parseStream(bytes.data(), bytes.size());
      if (!whole) fail("headers: the strict reader accepts a stream the headers reader refuses");
      report::JsonBuilder b;
      b.beginObject();
      report::writeStreamHeaders(b, "input", bytes.size(), s);
      b.endObject();
      if (b.take() != whole->json) fail("headers: the stream's fields differ from the strict reader's");
    }
  } catch (const FormatError&) {}

  // A cut of a file that lists: listed as far as it goes (an exact-size
  // copy, so that AddressSanitizer sees a read past the cut).
  if (!whole) return 0;
  const std::size_t cut = bytes.size() * cutByte / 256;
  const std::vector<std::uint8_t> prefix(bytes.begin(), bytes.begin() + std::ptrdiff_t(cut));
  const std::size_t headerBytes = sequence ? parseSequence(bytes.data(), bytes.size(), true).headerBytes
                                           : whole->json.at("header").at("bytes").get<std::size_t>();
  const std::optional<HeadersResult> part = readHeaders(prefix);
  if (!part) {
    // Only a cut in the file's own header may fail.
    if (cut >= headerBytes) fail("headers: a cut after the header of a file that lists fails");
    return 0;
  }
  checkLayout(*part, prefix.size(), sequence);
  if (!sequence) return checkCutAgrees(part->json, whole->json), 0;
  const nlohmann::json &a = part->json.at("frames"), &b = whole->json.at("frames");
  if (a.size() > b.size()) fail("headers: a cut sequence lists more frames than the whole");
  for (std::size_t k = 0; k < a.size(); ++k) {
    for (const char* key : {"frame", "kind", "offset", "motion_bytes", "stream_bytes"})
      if (a[k].at(key) != b[k].at(key)) fail("headers: a cut sequence's frame differs from the whole's");
    if (a[k].contains("header")) {
      if (!b[k].contains("header")) fail("headers: a cut frame has a header the whole's has not");
      checkCutAgrees(a[k], b[k]);
    }
  }
  return 0;
}

}  // namespace isoz::fuzz
