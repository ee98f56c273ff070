// isoz distance: Metro-style symmetric distance between two meshes.
#include <iomanip>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "command.h"
#include "format_util.h"
#include "isoz/distance.h"
#include "isoz/mesh_io.h"
#include "isoz/report/json_builder.h"

namespace isoz::cli {
namespace {

struct DistanceArgs {
  std::string a, b;
  bool json = false, dropDegenerate = false;
  std::size_t samples = 0;
};

nlohmann::json statsJson(const DistanceStats& s) {
  return {{"mean", s.mean},       {"rms", s.rms},       {"max", s.max},       {"min", s.min},
          {"mean_e4", s.mean_e4}, {"rms_e4", s.rms_e4}, {"max_e4", s.max_e4}, {"samples", s.samples}};
}

int runDistance(const DistanceArgs& args) {
  const PolygonMesh a = readMesh(args.a), b = readMesh(args.b);
  DistanceOptions opt;
  opt.samples = args.samples;
  opt.dropDegenerateFaces = args.dropDegenerate;
  const DistanceReport r = surfaceDistance(a, b, opt);
  if (args.json) {
    std::cout << report::jsonDump(
                     nlohmann::json{{"a", args.a},
                                    {"b", args.b},
                                    {"diagonal", r.diagonal},
                                    {"a_to_b", statsJson(r.aToB)},
                                    {"b_to_a", statsJson(r.bToA)},
                                    {"symmetric", statsJson(r.symmetric)},
                                    {"mean", r.symmetric.mean},
                                    {"rms", r.symmetric.rms},
                                    {"max", r.symmetric.max},
                                    {"mean_e4", r.symmetric.mean_e4},
                                    {"rms_e4", r.symmetric.rms_e4},
                                    {"max_e4", r.symmetric.max_e4},
                                    {"zero_area_faces", {{"a", r.a.zeroAreaFaces}, {"b", r.b.zeroAreaFaces}}},
                                    {"dropped_faces", {{"a", r.a.droppedFaces}, {"b", r.b.droppedFaces}}},
                                    {"seconds", r.seconds}},
                     2)
              << "\n";
    return 0;
  }
  auto row = [](const std::string& name, const DistanceStats& s) {
    std::cout << "  " << std::left << std::setw(10) << name << std::right << std::setw(14) << s.mean << std::setw(14)
              << s.rms << std::setw(14) << s.max << std::setw(10) << fixed(s.mean_e4, 3) << std::setw(10)
              << fixed(s.rms_e4, 3) << std::setw(10) << fixed(s.max_e4, 3) << std::setw(12) << withCommas(s.samples)
              << "\n";
  };
  // Faces of no area: measured as segments or points, or dropped.
  auto degenerate = [](const MeshSummary& m) {
    std::string s;
    auto faces = [](std::size_t n) { return withCommas(n) + (n == 1 ? " zero-area face" : " zero-area faces"); };
    if (m.zeroAreaFaces) s += ", " + faces(m.zeroAreaFaces) + " measured as segments or points";
    if (m.droppedFaces) s += ", " + faces(m.droppedFaces) + " dropped";
    return s;
  };
  std::cout << "A               " << args.a << " (" << withCommas(r.a.triangles) << " triangles" << degenerate(r.a)
            << ")\n"
            << "B (reference)   " << args.b << " (" << withCommas(r.b.triangles) << " triangles" << degenerate(r.b)
            << ", bbox diagonal " << r.diagonal << ")\n"
            << std::setprecision(6) << "  " << std::left << std::setw(10) << "" << std::right << std::setw(14) << "mean"
            << std::setw(14) << "rms" << std::setw(14) << "max" << std::setw(10) << "mean e-4" << std::setw(10)
            << "rms e-4" << std::setw(10) << "max e-4" << std::setw(12) << "samples\n";
  row("A to B", r.aToB);
  row("B to A", r.bToA);
  row("symmetric", r.symmetric);
  std::cout << "absolute values in the meshes' units; e-4 columns relative to B's bounding-box diagonal x 1e4 "
               "(symmetric = the larger direction, as Metro; max = Hausdorff); "
            << secondsText(r.seconds) << "\n";
  return 0;
}

}  // namespace

void addDistanceCommand(CommandRegistry& registry) {
  auto a = std::make_shared<DistanceArgs>();
  CLI::App* c = registry.add("distance",
                             "Metro distance (Cignoni et al. 1998) between mesh A and reference mesh B: mean, RMS and "
                             "Hausdorff, absolute and in 1e-4 of B's bounding-box diagonal.",
                             [a] { return runDistance(*a); });
  c->add_option("a", a->a, "Mesh A (.ply .obj .off .stl, optionally .gz)")->required();
  c->add_option("b", a->b, "Reference mesh B")->required();
  c->add_option("--samples", a->samples, "Samples per direction (default 10 x the larger triangle count)");
  c->add_flag("--drop-degenerate", a->dropDegenerate,
              "Skip faces of zero area (vertices on one line or at one point; fewer than 3 vertices) instead of "
              "measuring them as the segments or points they are (their vertices and edges sampled, distances to "
              "them too; they add no area)");
  c->add_flag("--json", a->json, "One JSON object");
}

}  // namespace isoz::cli
