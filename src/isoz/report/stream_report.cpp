#include "isoz/report/stream_report.h"

#include <iomanip>
#include <utility>
#include <vector>

#include "isoz/report/number_text.h"

namespace isoz::report {

namespace {

// writeStreamFields' Writer that builds a nlohmann::json value.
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

}  // namespace

void printRateTable(std::ostream& out, const StreamSummary& s) {
  const StreamStats& st = s.stats;
  const std::uint64_t v = s.vertices;
  const std::uint64_t sign = st.signBytes(), leaf = st.leafBytes();
  const std::uint64_t normal = st.geometryNormalBytes, tangent = st.geometryTangentBytes;
  const std::uint64_t framing = st.totalBytes - st.headerBytes - sign - leaf - normal - tangent;
  auto row = [&](const std::string& name, std::uint64_t bytes, bool rate) {
    out << "  " << std::left << std::setw(14) << name << std::right << std::setw(12) << withCommas(bytes) << " B";
    if (rate) out << std::setw(10) << fixed(bitsPerVertex(bytes, v), 3) << " b/v";
    out << "\n";
  };
  out << "vertices        " << withCommas(v) << "\n";
  out << "bricks          " << withCommas(st.bricks) << " (below level " << st.brickLevel << ")\n";
  row("sign", sign, true);
  row("leaf", leaf, true);
  row("connectivity", sign + leaf, true);
  if (normal + tangent > 0) {
    row("geo normal", normal, true);
    row("geo tangent", tangent, true);
    row("geometry", normal + tangent, true);
  }
  row("header", st.headerBytes, false);
  row("chunk framing", framing, false);
  row("total", st.totalBytes, true);
}

nlohmann::json toJson(const StreamSummary& s) {
  JsonBuilder b;
  b.beginObject();
  writeStreamFields(b, s);
  b.endObject();
  return b.take();
}

nlohmann::json toJson(const ParsedStream& p) {
  JsonBuilder b;
  b.beginObject();
  writeStreamLayout(b, p);
  b.endObject();
  return b.take();
}

}  // namespace isoz::report
