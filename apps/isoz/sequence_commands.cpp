// isoz decode and isoz info of .isozs sequences: a frame, every frame, or
// what each frame holds.
#include "sequence_commands.h"

#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "command.h"
#include "format_util.h"
#include "isoz/core/octree/point_signs.h"
#include "isoz/mesh_io.h"
#include "isoz/openmesh/convert.h"
#include "isoz/report/headers_fields.h"
#include "isoz/report/json_builder.h"
#include "isoz/report/stream_report.h"
#include "isoz/sequence.h"
#include "isoz/topology.h"
#include "process_stats.h"
#include "tools_module.h"

namespace isoz::cli {
namespace {

bool endsWith(const std::string& s, const std::string& e) {
  return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
}

std::string frameName(std::size_t k, const std::string& ext) {
  std::string n = std::to_string(k);
  while (n.size() < 4) n = "0" + n;
  return "frame_" + n + "." + ext;
}

// Writes one decoded frame; returns its line for people.
std::string writeFrame(const SequenceDecodeArgs& a, const DecodedSurface& s, const std::string& path) {
  std::string line = withCommas(s.mesh.vertexCount()) + " vertices, " + withCommas(s.mesh.faceCount()) + " faces";
  if (a.check) {
    const OpenMeshConversion om = toOpenMesh(s.mesh);
    if (om.rejectedFaces > 0)
      throw std::runtime_error("OpenMesh rejected " + std::to_string(om.rejectedFaces) +
                               " faces (a decoder bug: please report it)");
    const MeshTopology t = computeTopology(s.mesh);
    line += ", " + std::to_string(t.components) + " components";
    if (t.genus) line += ", genus " + std::to_string(*t.genus);
    line += std::string(", ") + (t.watertight ? "watertight" : "NOT watertight") + ", " +
            (t.manifold ? "manifold" : "non-manifold");
  }
  if (endsWith(path, ".vdb")) {
    // A whole frame's own signs (level_set_output.h).
    const std::optional<SparseBitGrid> inside =
        s.decoded.complete ? std::optional<SparseBitGrid>(insidePoints(s.decoded.octree)) : std::nullopt;
    toolsModule("writing a .vdb level set")
        .writeLevelSetVdb(s.mesh, s.decoded.header, path, inside ? &*inside : nullptr, a.levelSet);
  } else {
    WriteOptions w;
    w.ascii = a.ascii;
    w.triangulate = a.triangulate;
    writeMesh(s.mesh, path, w);
  }
  return line;
}

}  // namespace

int decodeSequenceFile(const SequenceDecodeArgs& a, const std::vector<std::uint8_t>& bytes) {
  if ((a.frame >= 0) == a.all)
    throw UsageError(a.file + " is a sequence: give --frame K (one frame to a file) or --all (every frame, -o DIR/)");
  DecodeOptions o = a.options;
  SequenceDecoder dec(bytes.data(), bytes.size(), o);
  const std::size_t n = dec.frameCount();
  Stopwatch total;
  if (a.frame >= 0) {
    if (std::size_t(a.frame) >= n)
      throw UsageError("--frame " + std::to_string(a.frame) + ": " + a.file + " has frames 0.." +
                       std::to_string(n - 1));
    Stopwatch t;
    const DecodedSurface& s = dec.frame(std::size_t(a.frame));
    const double seconds = t.seconds();
    const std::string line = writeFrame(a, s, a.output);
    if (!a.quiet)
      std::cout << "decoded         frame " << a.frame << " of " << n << " (from key frame "
                << dec.keyFrameOf(std::size_t(a.frame)) << ")\n"
                << "mesh            " << line << "\n"
                << "output          " << a.output << "\n"
                << "time            " << secondsText(seconds) << " decode + mesh, " << secondsText(total.seconds())
                << " in all\n";
    return 0;
  }
  const std::string ext = a.format;
  if (!isMeshFileName("x." + ext) && ext != "vdb")
    throw UsageError("--format must be ply, obj, off or vdb, optionally with .gz (got '" + a.format + "')");
  std::string dir = a.output;
  if (!dir.empty() && dir.back() != '/') dir += '/';
  std::filesystem::create_directories(dir);
  for (std::size_t k = 0; k < n; ++k) {
    Stopwatch t;
    const DecodedSurface& s = dec.frame(k);
    const std::string path = dir + frameName(k, ext);
    const std::string line = writeFrame(a, s, path);
    if (!a.quiet)
      std::cout << path << "  " << (dec.kind(k) == FrameKind::Key ? "key  " : "inter") << "  " << line << ", "
                << secondsText(t.seconds()) << "\n";
  }
  if (!a.quiet)
    std::cout << "decoded " << n << " frames into " << dir << " in " << secondsText(total.seconds()) << "\n";
  return 0;
}

namespace {

// What the container and frame k's own stream say of it, decoded or not: the
// fields of a frame of `info --json` but its vertices, and its line for
// people (empty when its stream header is cut).
struct FrameLayout {
  nlohmann::json json;
  std::string line;
};

FrameLayout frameLayout(const ParsedSequence& p, std::size_t k, const std::vector<std::uint8_t>& bytes) {
  FrameLayout out;
  report::JsonBuilder b;
  b.beginObject();
  out.line = report::writeFrameLayout(b, p, k, bytes.data());  // the fields isoz-decode's --headers prints too
  b.endObject();
  out.json = b.take();
  return out;
}

}  // namespace

int sequenceInfo(const std::string& file, const std::vector<std::uint8_t>& bytes, bool json, bool headersOnly) {
  // --headers: the container as a prefix, no frame decoded.
  std::optional<SequenceDecoder> dec;
  std::optional<ParsedSequence> parsed;
  if (headersOnly)
    parsed = parseSequence(bytes.data(), bytes.size(), true);
  else
    dec.emplace(bytes.data(), bytes.size());
  const ParsedSequence& p = dec ? dec->container() : *parsed;
  nlohmann::json frames = nlohmann::json::array();
  std::size_t keys = 0, vertices = 0;
  // Printed at the end: a corrupt frame gives one error line, not a table cut by it.
  std::ostringstream out;
  if (!json) {
    out << report::sequenceTitleText(file, p) << "\n"
        << (headersOnly ? "frame  kind      bytes   motion\n"
                        : "frame  kind      bytes   motion   vertices      b/v\n");
  }
  for (std::size_t k = 0; k < p.frames.size(); ++k) {
    const SequenceFrameView& v = p.frames[k];
    FrameLayout f = frameLayout(p, k, bytes);
    const std::size_t record = f.json["bytes"].get<std::size_t>();
    keys += v.kind == FrameKind::Key;
    char row[128];
    std::string text = report::frameRow(p, k);
    if (dec) {
      const std::size_t nv = dec->frame(k).mesh.vertexCount();
      const double bpv = 8.0 * double(record) / double(std::max<std::size_t>(nv, 1));
      vertices += nv;
      f.json["empty"] = nv == 0;
      f.json["vertices"] = nv;
      f.json["bits_per_vertex"] = bpv;
      std::snprintf(row, sizeof row, " %10zu %8.2f", nv, bpv);
      text += row;
    }
    text += report::frameCutText(v);
    frames.push_back(std::move(f.json));
    if (!json) out << text << "\n       " << (f.line.empty() ? "(stream header cut)" : f.line) << "\n";
  }
  if (json) {
    report::JsonBuilder b;
    b.beginObject();
    report::writeSequenceFields(b, file, bytes.size(), p);
    b.endObject();
    nlohmann::json j = b.take();
    if (dec) {
      j["vertices"] = vertices;
      j["bits_per_vertex"] = 8.0 * double(bytes.size()) / double(std::max<std::size_t>(vertices, 1));
    }
    j["frames"] = std::move(frames);
    std::cout << report::jsonDump(j, 2) << "\n";
    return 0;
  }
  out << report::sequenceTotalText(bytes.size(), keys);
  if (dec)
    out << ", " << fixed(8.0 * double(bytes.size()) / double(std::max<std::size_t>(vertices, 1)), 2)
        << " bits/vertex over all frames";
  out << "\n";
  std::cout << out.str();
  return 0;
}

}  // namespace isoz::cli
