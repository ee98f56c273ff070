// isoz stats MESH [--json]: topology and size of a mesh file.
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "command.h"
#include "isoz/mesh_io.h"
#include "isoz/report/json_text.h"
#include "isoz/topology.h"

namespace isoz::cli {
namespace {

using report::jsonQuoted;

struct StatsOptions {
  std::string path;
  bool json = false;
};

// Shortest decimal that reads back as the same double; null if not finite.
std::string number(double x) {
  if (!std::isfinite(x)) return "null";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

// For people: 7 significant digits (float precision, which is what mesh files hold).
std::string shortNumber(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.7g", x);
  return buf;
}

std::string vec(const Vec3& v, bool json) {
  if (json) return "[" + number(v[0]) + ", " + number(v[1]) + ", " + number(v[2]) + "]";
  return "(" + shortNumber(v[0]) + ", " + shortNumber(v[1]) + ", " + shortNumber(v[2]) + ")";
}

const char* yesNo(bool b) { return b ? "yes" : "no"; }
const char* trueFalse(bool b) { return b ? "true" : "false"; }

int runStats(const StatsOptions& o) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  MeshReadInfo info;
  const PolygonMesh mesh = readMesh(o.path, &info);
  const auto t1 = Clock::now();
  const MeshTopology t = computeTopology(mesh);
  const std::optional<double> volume = t.watertight ? std::optional<double>(signedVolume(mesh)) : std::nullopt;
  const auto t2 = Clock::now();
  const double readSeconds = std::chrono::duration<double>(t1 - t0).count();
  const double statsSeconds = std::chrono::duration<double>(t2 - t1).count();
  const std::size_t otherFaces = t.faces - t.triangles - t.quads;

  if (o.json) {
    std::ostringstream j;
    j << "{\"vertices\": " << t.vertices << ", \"edges\": " << t.edges << ", \"faces\": " << t.faces
      << ", \"components\": " << t.components << ", \"genus\": " << (t.genus ? std::to_string(*t.genus) : "null")
      << ", \"boundary_edges\": " << t.boundaryEdges << ", \"nonmanifold_edges\": " << t.nonmanifoldEdges
      << ", \"nonmanifold_vertices\": " << t.nonmanifoldVertices << ", \"manifold\": " << trueFalse(t.manifold)
      << ", \"watertight\": " << trueFalse(t.watertight) << ", \"bbox\": {\"min\": " << vec(t.bbox.min, true)
      << ", \"max\": " << vec(t.bbox.max, true) << ", \"diagonal\": " << number(t.bbox.diagonal)
      << "}"
      // Beyond the required keys:
      << ", \"file\": " << jsonQuoted(o.path) << ", \"format\": " << jsonQuoted(info.format)
      << ", \"gzip\": " << trueFalse(info.gzip) << ", \"unreferenced_vertices\": " << t.unreferencedVertices
      << ", \"triangles\": " << t.triangles << ", \"quads\": " << t.quads << ", \"other_faces\": " << otherFaces
      << ", \"degenerate_faces\": " << t.degenerateFaces << ", \"skipped_faces\": " << info.skippedFaces
      << ", \"euler_characteristic\": " << t.eulerCharacteristic << ", \"oriented\": " << trueFalse(t.oriented)
      << ", \"orientable\": " << trueFalse(t.orientable) << ", \"volume\": " << (volume ? number(*volume) : "null")
      << ", \"read_seconds\": " << number(readSeconds) << ", \"stats_seconds\": " << number(statsSeconds) << "}\n";
    std::cout << j.str();
    return 0;
  }

  std::vector<std::pair<std::string, std::string>> rows;
  auto row = [&](std::string name, std::string value) { rows.emplace_back(std::move(name), std::move(value)); };
  row("file", o.path + " (" + info.format + (info.gzip ? ", gzip" : "") + ")");
  row("vertices",
      std::to_string(t.vertices) +
          (t.unreferencedVertices ? " (+ " + std::to_string(t.unreferencedVertices) + " unreferenced)" : ""));
  row("edges", std::to_string(t.edges));
  row("faces", std::to_string(t.faces) + " (" + std::to_string(t.triangles) + " triangles, " + std::to_string(t.quads) +
                   " quads, " + std::to_string(otherFaces) + " other)");
  if (t.degenerateFaces) row("degenerate faces", std::to_string(t.degenerateFaces));
  if (info.skippedFaces)
    row("skipped faces",
        std::to_string(info.skippedFaces) + " (in the file, not read: fewer than 3 distinct vertices)");
  row("components", std::to_string(t.components));
  row("euler characteristic", std::to_string(t.eulerCharacteristic));
  row("genus", t.genus ? std::to_string(*t.genus) : "- (not a closed orientable 2-manifold)");
  row("boundary edges", std::to_string(t.boundaryEdges));
  row("non-manifold edges", std::to_string(t.nonmanifoldEdges));
  row("non-manifold vertices", std::to_string(t.nonmanifoldVertices));
  row("manifold", yesNo(t.manifold));
  row("watertight", yesNo(t.watertight));
  row("oriented", yesNo(t.oriented));
  row("orientable", yesNo(t.orientable));
  row("bbox min", vec(t.bbox.min, false) + " file units");
  row("bbox max", vec(t.bbox.max, false) + " file units");
  row("bbox diagonal", shortNumber(t.bbox.diagonal) + " file units");
  row("volume", !volume       ? "- (not watertight)"
                : *volume < 0 ? shortNumber(*volume) + " file units^3 (negative: the faces point inward)"
                              : shortNumber(*volume) + " file units^3");
  char times[96];
  std::snprintf(times, sizeof times, "%.3f s read, %.3f s stats", readSeconds, statsSeconds);
  row("time", times);

  std::size_t width = 0;
  for (const auto& r : rows) width = std::max(width, r.first.size());
  std::ostringstream out;
  for (const auto& r : rows) out << r.first << ':' << std::string(width + 1 - r.first.size(), ' ') << r.second << '\n';
  std::cout << out.str();
  return 0;
}

}  // namespace

void addStatsCommand(CommandRegistry& registry) {
  auto options = std::make_shared<StatsOptions>();
  CLI::App* sub =
      registry.add("stats", "Topology of a mesh file: counts, components, genus, manifoldness, bounding box",
                   [options] { return runStats(*options); });
  sub->add_option("mesh", options->path, "Mesh file: .ply .obj .off .stl, each optionally .gz")->required();
  sub->add_flag("--json", options->json, "Print one JSON object instead of aligned text");
  sub->footer(
      "Counted from the file's raw face list, so non-manifold meshes are counted exactly.\n"
      "Components are edge-connected; genus is given only for closed orientable 2-manifolds.");
}

}  // namespace isoz::cli
