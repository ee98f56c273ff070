#include "isoz/report/stream_report.h"

#include <iomanip>
#include <utility>
#include <vector>

#include "isoz/report/json_builder.h"
#include "isoz/report/number_text.h"

namespace isoz::report {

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
