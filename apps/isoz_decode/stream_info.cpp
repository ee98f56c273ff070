#include "stream_info.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "isoz/core/format/stream_names.h"
#include "isoz/core/util/hex_digits.h"
#include "isoz/report/headers_fields.h"
#include "isoz/report/stream_fields.h"
#include "isoz/sequence.h"
#include "json_writer.h"

namespace isoz::decode_cli {
using report::bitsPerVertex;

namespace {

struct Fnv1a {
  std::uint32_t h = 2166136261u;
  void add32(std::uint32_t v) {  // its four bytes, little endian
    for (int i = 0; i < 4; ++i) h = (h ^ ((v >> (8 * i)) & 0xffu)) * 16777619u;
  }
  std::string hex() const { return hexDigits(h, 8); }
};

std::string version(int major, int minor) { return std::to_string(major) + "." + std::to_string(minor); }

}  // namespace

std::string positionsChecksum(const PolygonMesh& mesh) {
  Fnv1a f;
  for (const Vec3& p : mesh.positions)
    for (int a = 0; a < 3; ++a) {
      const float c = float(p[std::size_t(a)]);
      std::uint32_t bits;
      std::memcpy(&bits, &c, 4);
      f.add32(bits);
    }
  return f.hex();
}

int printStreamInfo(std::ostream& out, const InfoRequest& r, const std::vector<std::uint8_t>& bytes) {
  DecodeOptions options;
  options.threads = r.threads;
  const bool prefix = r.maxBytes < bytes.size();
  if (prefix) options.maxBytes = r.maxBytes, options.allowPrefix = true;
  const DecodedSurface surface = decodeSurface(bytes.data(), bytes.size(), options);
  const Decoded& d = surface.decoded;
  const StreamHeader& h = d.header;
  const StreamStats& st = d.stats;
  const std::uint64_t v = surface.mesh.vertexCount();
  const std::size_t used = std::min(r.maxBytes, bytes.size());
  if (!r.json) {
    out << "file            " << r.file << " (isoz bitstream " << version(h.versionMajor, h.versionMinor) << ")\n"
        << "decoded         " << used << " of " << bytes.size() << " bytes, octree levels " << d.levelsComplete << "/"
        << h.domain.levels << (d.complete ? " (complete)" : " (a prefix)") << "\n"
        << "grid            " << (h.gridName.empty() ? "(unnamed)" : h.gridName) << ", " << sourceName(h.source) << "\n"
        << "iso             " << h.iso << " (inside " << insideName(h.inside) << ")\n"
        << "domain          " << h.domain.pointsPerAxis() << "^3 points (" << h.domain.levels << " levels)\n"
        << "mesh            " << v << " vertices, " << surface.mesh.faceCount() << " faces\n";
    if (d.hasGeometry)
      out << "geometry        " << d.tangentsDecoded << "/" << d.surfaceVertices << " vertices (normals "
          << d.normalsDecoded << ")\n";
    out << "size            " << st.totalBytes << " B, " << bitsPerVertex(st.totalBytes, v) << " bits/vertex\n";
    if (r.checksums) out << "checksum        positions " << positionsChecksum(surface.mesh) << "\n";
    return 0;
  }
  JsonWriter j(out);
  j.beginObject();
  // The header and chunk table as parsed, of the bytes decoded (a prefix's too).
  writeStreamFields(j, report::StreamSummary{h, st, v, parseStream(bytes.data(), used, prefix)});
  // What a prefix decode adds.
  j.value("faces", surface.mesh.faceCount());
  j.value("bytes", used);
  j.value("complete", d.complete);
  j.value("levels_complete", d.levelsComplete);
  j.value("normals_decoded", d.normalsDecoded);
  if (r.checksums) { j.value("checksum_positions", positionsChecksum(surface.mesh)); }
  j.endObject();
  return 0;
}

int printSequenceInfo(std::ostream& out, const InfoRequest& r, const std::vector<std::uint8_t>& bytes) {
  DecodeOptions options;
  options.threads = r.threads;
  SequenceDecoder dec(bytes.data(), bytes.size(), options);
  const ParsedSequence& p = dec.container();
  JsonWriter j(out);
  if (r.json) {
    j.beginObject();
    j.value("file", r.file);
    j.value("version", version(p.versionMajor, p.versionMinor));
    j.value("bytes", bytes.size());
    j.value("key_interval", p.keyInterval);
    j.beginArray("frames");
  } else {
    out << "file            " << r.file << " (isoz sequence " << version(p.versionMajor, p.versionMinor) << "), "
        << dec.frameCount() << " frames, key interval " << p.keyInterval << "\n"
        << "frame  kind      bytes   motion   vertices      faces\n";
  }
  std::size_t keys = 0, vertices = 0;
  for (std::size_t k = 0; k < dec.frameCount(); ++k) {
    const SequenceFrameView& f = p.frames[k];
    const DecodedSurface& s = dec.frame(k);
    const std::size_t record = (k + 1 < p.frames.size() ? p.frames[k + 1].recordOffset : bytes.size()) - f.recordOffset;
    const std::size_t nv = s.mesh.vertexCount();
    keys += f.kind == FrameKind::Key;
    vertices += nv;
    if (!r.json) {
      char row[128];
      std::snprintf(row, sizeof row, "%5zu  %-5s %10zu %8zu %10zu %10zu\n", k,
                    f.kind == FrameKind::Key ? "key" : "inter", record, f.motionLength, nv, s.mesh.faceCount());
      out << row;
      continue;
    }
    j.beginObject();
    j.value("frame", k);
    j.value("key", f.kind == FrameKind::Key);
    j.value("bytes", record);
    j.value("motion_bytes", f.motionLength);
    j.value("stream_bytes", f.length);
    j.value("vertices", nv);
    j.value("faces", s.mesh.faceCount());
    j.value("bits_per_vertex", bitsPerVertex(record, std::max<std::size_t>(nv, 1)));
    if (r.checksums) j.value("checksum_positions", positionsChecksum(s.mesh));
    j.endObject();
  }
  if (!r.json) {
    out << "total           " << bytes.size() << " B, " << keys << " key frames, "
        << bitsPerVertex(bytes.size(), std::max<std::size_t>(vertices, 1)) << " bits/vertex over all frames\n";
    return 0;
  }
  j.endArray();
  j.value("key_frames", keys);
  j.value("vertices", vertices);
  j.value("bits_per_vertex", bitsPerVertex(bytes.size(), std::max<std::size_t>(vertices, 1)));
  j.endObject();
  return 0;
}

int printHeaders(std::ostream& out, const InfoRequest& r, const std::vector<std::uint8_t>& bytes) {
  JsonWriter j(out);
  if (!isSequence(bytes.data(), bytes.size())) {
    const ParsedStream p = parseStream(bytes.data(), bytes.size(), true);
    if (r.json) {
      j.beginObject();
      report::writeStreamHeaders(j, r.file, bytes.size(), p);
      j.endObject();
      return 0;
    }
    out << report::streamHeadersText(r.file, bytes.size(), p);
    return 0;
  }
  const ParsedSequence p = parseSequence(bytes.data(), bytes.size(), true);
  if (r.json) {
    j.beginObject();
    report::writeSequenceFields(j, r.file, bytes.size(), p);
    j.beginArray("frames");
    for (std::size_t k = 0; k < p.frames.size(); ++k) {
      j.beginObject();
      report::writeFrameLayout(j, p, k, bytes.data());
      j.endObject();
    }
    j.endArray();
    j.endObject();
    return 0;
  }
  // Printed at the end: a corrupt frame gives one error line, not a table cut by it.
  std::ostringstream text;
  std::size_t keys = 0;
  text << report::sequenceTitleText(r.file, p) << "\nframe  kind      bytes   motion\n";
  for (std::size_t k = 0; k < p.frames.size(); ++k) {
    const SequenceFrameView& v = p.frames[k];
    keys += v.kind == FrameKind::Key;
    const std::string line = report::frameLayoutLine(p, k, bytes.data());
    text << report::frameRow(p, k) << report::frameCutText(v) << "\n       "
         << (line.empty() ? "(stream header cut)" : line) << "\n";
  }
  text << report::sequenceTotalText(bytes.size(), keys) << "\n";
  out << text.str();
  return 0;
}

}  // namespace isoz::decode_cli
