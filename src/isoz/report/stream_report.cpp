#include "isoz/report/stream_report.h"

#include <iomanip>

#include "isoz/report/number_text.h"

namespace isoz::report {

namespace {

double bitsPerVertex(std::uint64_t bytes, std::uint64_t vertices) {
  return vertices ? 8.0 * double(bytes) / double(vertices) : 0.0;
}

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
  const StreamStats& st = s.stats;
  const StreamHeader& h = s.header;
  const std::uint64_t v = s.vertices;
  nlohmann::json levels = nlohmann::json::array();
  for (std::size_t l = 0; l < st.levels.size(); ++l)
    levels.push_back({{"level", l},
                      {"bytes_leaf", st.levels[l].leafBytes},
                      {"bytes_sign", st.levels[l].signBytes},
                      {"bytes_chunk", st.levels[l].chunkBytes}});
  return {
      {"format_version", std::to_string(h.versionMajor) + "." + std::to_string(h.versionMinor)},
      {"grid", h.gridName},
      {"source", sourceName(h.source)},
      {"iso", h.iso},
      {"inside", insideName(h.inside)},
      {"contexts", schemeName(h.scheme)},
      {"levels", h.domain.levels},
      {"brick_level", st.brickLevel},
      {"bricks", st.bricks},
      {"domain", {{"origin", h.domain.origin}, {"points_per_axis", h.domain.pointsPerAxis()}}},
      {"vertices", v},
      {"bytes_total", st.totalBytes},
      {"bytes_header", st.headerBytes},
      {"bytes_sign", st.signBytes()},
      {"bytes_leaf", st.leafBytes()},
      {"bytes_geometry", st.geometryBytes()},
      {"bytes_geometry_normal", st.geometryNormalBytes},
      {"bytes_geometry_tangent", st.geometryTangentBytes},
      {"bits_per_vertex",
       {{"connectivity", bitsPerVertex(st.signBytes() + st.leafBytes(), v)},
        {"sign", bitsPerVertex(st.signBytes(), v)},
        {"leaf", bitsPerVertex(st.leafBytes(), v)},
        {"geometry", bitsPerVertex(st.geometryBytes(), v)},
        {"total", bitsPerVertex(st.totalBytes, v)}}},
      {"per_level", levels},
  };
}

}  // namespace isoz::report
