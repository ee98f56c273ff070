// The fields of `info --json`, in one place for every writer: isoz_report's
// nlohmann one (stream_report.h: `isoz info`, `isoz encode --json`,
// isoz.info) and the decoder-only program's own (apps/isoz_decode, which has
// no JSON library). Standard C++ only.
//
// A Writer has beginObject(key), endObject(), beginArray(key), endArray()
// and value(key, v) for strings, bools, doubles and integers; key is null
// inside arrays and for the outermost object.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "isoz/codec.h"
#include "isoz/core/format/stream_names.h"  // insideName, schemeName, sourceName
#include "isoz/report/stream_layout_fields.h"

namespace isoz::report {

struct StreamSummary {
  StreamHeader header;
  StreamStats stats;
  std::uint64_t vertices = 0;  // vertices of the final mesh
  // The stream as parsed (`isoz info`, isoz.info): adds "header" and
  // "chunks" (stream_layout_fields.h).
  std::optional<ParsedStream> layout;
};

inline double bitsPerVertex(std::uint64_t bytes, std::uint64_t vertices) {
  return vertices ? 8.0 * double(bytes) / double(vertices) : 0.0;
}

// Writes the fields into the object the writer has open (callers add their own).
template <class Writer>
void writeStreamFields(Writer& w, const StreamSummary& s) {
  const StreamStats& st = s.stats;
  const StreamHeader& h = s.header;
  const std::uint64_t v = s.vertices;
  w.value("format_version", std::to_string(h.versionMajor) + "." + std::to_string(h.versionMinor));
  w.value("grid", h.gridName);
  w.value("source", std::string(sourceName(h.source)));
  w.value("iso", double(h.iso));
  w.value("inside", std::string(insideName(h.inside)));
  w.value("contexts", std::string(schemeName(h.features.scheme)));
  w.value("levels", int(h.domain.levels));
  w.value("brick_level", st.brickLevel);
  w.value("bricks", st.bricks);
  w.beginObject("domain");
  w.beginArray("origin");
  for (const auto o : h.domain.origin) w.value(nullptr, o);
  w.endArray();
  w.value("points_per_axis", h.domain.pointsPerAxis());
  w.endObject();
  w.value("vertices", v);
  w.value("bytes_total", st.totalBytes);
  w.value("bytes_header", st.headerBytes);
  w.value("bytes_sign", st.signBytes());
  w.value("bytes_leaf", st.leafBytes());
  w.value("bytes_geometry", st.geometryBytes());
  w.value("bytes_geometry_normal", st.geometryNormalBytes);
  w.value("bytes_geometry_tangent", st.geometryTangentBytes);
  w.beginObject("bits_per_vertex");
  w.value("connectivity", bitsPerVertex(st.signBytes() + st.leafBytes(), v));
  w.value("sign", bitsPerVertex(st.signBytes(), v));
  w.value("leaf", bitsPerVertex(st.leafBytes(), v));
  w.value("geometry", bitsPerVertex(st.geometryBytes(), v));
  w.value("total", bitsPerVertex(st.totalBytes, v));
  w.endObject();
  w.beginArray("per_level");
  for (std::size_t l = 0; l < st.levels.size(); ++l) {
    w.beginObject();
    w.value("level", l);
    w.value("bytes_leaf", st.levels[l].leafBytes);
    w.value("bytes_sign", st.levels[l].signBytes);
    w.value("bytes_chunk", st.levels[l].chunkBytes);
    w.endObject();
  }
  w.endArray();
  if (s.layout) writeStreamLayout(w, *s.layout);
}

}  // namespace isoz::report
