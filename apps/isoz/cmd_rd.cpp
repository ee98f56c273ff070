// isoz rd: the rate-distortion curve of an .isoz stream (paper Figure 4).
//
// The stream is fed to a StreamDecoder in growing prefixes (every chunk end
// plus a dozen points inside every chunk); each prefix's surface is measured
// against a reference mesh with the Metro distance.
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>

#include "command.h"
#include "format_util.h"
#include "isoz/decoder.h"
#include "isoz/distance.h"
#include "isoz/mesh_io.h"
#include "isoz/progressive/rd_curve.h"
#include "isoz/stream_decoder.h"
#include "process_stats.h"
#include "stream_file.h"

namespace isoz::cli {
namespace {

struct RdArgs {
  std::string file, reference, csv, plot, title;
  std::size_t samples = 20000;
  int points = 12;
  bool vertexSamples = false;
  bool quiet = false;
};

std::string stem(const std::string& path) {
  std::string s = path.substr(path.find_last_of("/\\") + 1);
  const std::size_t dot = s.find('.');
  return dot == std::string::npos || dot == 0 ? s : s.substr(0, dot);
}

int runRd(const RdArgs& a) {
  if (a.csv.empty() && a.plot.empty()) throw UsageError("give --csv FILE, --plot FILE.svg or both");
  if (a.points < 0 || a.points > 1000) throw UsageError("--points must be in 0..1000");
  Stopwatch total;
  const std::vector<std::uint8_t> bytes = readStreamFile(a.file);
  const ParsedStream parsed = parseStream(bytes.data(), bytes.size());  // strict: a whole, intact stream
  const int L = parsed.header.domain.levels;
  const std::size_t octreeBytes = parsed.chunks.size() >= std::size_t(L) ? parsed.chunks[std::size_t(L) - 1].offset +
                                                                               parsed.chunks[std::size_t(L) - 1].length
                                                                         : bytes.size();

  PolygonMesh reference;
  std::string referenceName;
  if (!a.reference.empty()) {
    reference = readMesh(a.reference);
    referenceName = a.reference.substr(a.reference.find_last_of("/\\") + 1);
  } else {
    reference = decodeSurface(bytes.data(), bytes.size()).mesh;
    referenceName = "the full decode";
  }

  DistanceOptions dopt;
  dopt.samples = a.samples;
  dopt.vertexSamples = a.vertexSamples;
  dopt.dropDegenerateFaces = true;  // coarse prefixes may have zero-area polygons

  const std::vector<RdCut> cuts = planRdCuts(bytes.data(), bytes.size(), a.points);
  StreamDecoder decoder;
  std::vector<RdPoint> points;
  std::size_t fed = 0, empty = 0;
  double metroSeconds = 0;
  if (!a.quiet)
    std::cout << "prefixes        " << cuts.size() << " (every chunk end and " << a.points
              << " inside each chunk), distance to " << referenceName << ", " << withCommas(a.samples)
              << " samples per direction\n"
              << "     bytes      %  levels  geometry       rms e-4   Hausdorff e-4    faces\n";
  for (const RdCut& cut : cuts) {
    decoder.append(bytes.data() + fed, cut.bytes - fed);
    fed = cut.bytes;
    const DecodedSurface& s = decoder.current();
    if (s.mesh.faceCount() == 0) {
      ++empty;
      continue;
    }
    DistanceReport r;
    try {
      r = surfaceDistance(s.mesh, reference, dopt);
    } catch (const std::invalid_argument&) {
      ++empty;  // a prefix whose polygons have no area at all
      continue;
    }
    metroSeconds += r.seconds;
    RdPoint p;
    p.bytes = cut.bytes;
    p.fraction = double(cut.bytes) / double(bytes.size());
    p.levelsComplete = s.decoded.levelsComplete;
    p.verticesWithGeometry = s.decoded.normalsDecoded;
    p.tangentsDecoded = s.decoded.tangentsDecoded;
    p.rms_e4 = r.symmetric.rms_e4;
    p.max_e4 = r.symmetric.max_e4;
    p.vertices = s.mesh.vertexCount();
    p.faces = s.mesh.faceCount();
    p.phase = cut.phase;
    p.level = cut.level;
    p.chunkEnd = cut.chunkEnd;
    points.push_back(p);
    if (!a.quiet && cut.chunkEnd) {
      std::string where = cut.phase == RdPhase::Octree ? "L" + std::to_string(cut.level) + " end"
                                                       : std::string(rdPhaseName(cut.phase)) + " end";
      std::cout << std::setw(10) << withCommas(p.bytes) << std::setw(7) << fixed(100 * p.fraction, 1) << std::setw(8)
                << p.levelsComplete << std::setw(10) << withCommas(p.tangentsDecoded) << std::setw(14)
                << fixed(p.rms_e4, 3) << std::setw(16) << fixed(p.max_e4, 2) << std::setw(9) << withCommas(p.faces)
                << "   " << where << "\n";
    }
  }

  if (!a.csv.empty()) {
    std::ofstream f(a.csv);
    if (!f) throw UsageError("cannot write " + a.csv);
    writeRdCsv(f, points);
  }
  if (!a.plot.empty()) {
    RdPlotInfo info;
    info.model = a.title.empty() ? (parsed.header.gridName.empty() ? stem(a.file) : parsed.header.gridName) : a.title;
    info.note = "symmetric Metro distance to " + referenceName + ", " + withCommas(a.samples) +
                " samples per direction; " + std::to_string(points.size()) + " prefixes";
    info.totalBytes = bytes.size();
    info.octreeBytes = octreeBytes;
    info.levels = L;
    std::ofstream f(a.plot);
    if (!f) throw UsageError("cannot write " + a.plot);
    f << rdSvg(points, info);
  }
  if (!a.quiet) {
    std::cout << "points          " << points.size() << " measured";
    if (empty) std::cout << ", " << empty << " prefixes too short for any surface";
    std::cout << "\n";
    if (!a.csv.empty()) std::cout << "csv             " << a.csv << "\n";
    if (!a.plot.empty()) std::cout << "plot            " << a.plot << "\n";
    std::cout << "time            " << secondsText(total.seconds()) << " (Metro " << secondsText(metroSeconds) << ", "
              << decoder.decodes() << " decodes, " << decoder.meshings() << " meshings, " << decoder.repositionings()
              << " geometry-only updates)\n";
  }
  return 0;
}

}  // namespace

void addRdCommand(CommandRegistry& registry) {
  auto a = std::make_shared<RdArgs>();
  CLI::App* c = registry.add(
      "rd",
      "Rate-distortion curve of an .isoz stream, as in Figure 4 of the paper: decode growing prefixes (every "
      "octree level end and geometry chunk end, plus --points prefixes inside every chunk) and measure each "
      "surface's symmetric Metro distance to a reference mesh. Distortions are RMS and Hausdorff in units of 1e-4 "
      "of the reference's bounding-box diagonal; rates are bytes received.\n"
      "CSV columns: bytes, fraction, levels_complete, vertices_with_geometry (normal residual received), rms_e4, "
      "max_e4, vertices, faces, tangents_decoded, phase (octree|normals|tangents), level, chunk_end (1 at a chunk's "
      "end). The SVG plots RMS and Hausdorff against bytes on a log axis, marks level ends, shades the geometry "
      "phase and shows it close up.\n"
      "Example:\n"
      "  isoz encode horse.ply.gz -o horse.isoz\n"
      "  isoz rd horse.isoz --reference horse.ply.gz --csv rd.csv --plot rd.svg",
      [a] { return runRd(*a); });
  c->add_option("file", a->file, "An .isoz file")->required();
  c->add_option("-r,--reference", a->reference,
                "Reference mesh (.ply .obj .off .stl, optionally .gz): the original mesh for mesh inputs. Default: "
                "the full decode of the stream (then the curve ends at 0)");
  c->add_option("--csv", a->csv, "Write the measured points to this CSV file");
  c->add_option("--plot", a->plot, "Write the plot to this SVG file");
  c->add_option("--samples", a->samples,
                "Metro samples per direction and prefix (more: smoother curve, slower; about 1 s per 100k on a "
                "257^3 model). Default 20000")
      ->check(CLI::Range(std::size_t(100), std::size_t(100000000)));
  c->add_option("--points", a->points, "Prefixes measured inside each chunk, besides its end. Default 12");
  c->add_flag("--vertex-samples", a->vertexSamples,
              "Also sample every mesh vertex (Metro's default: catches a few more Hausdorff extremes, costs one "
              "query per vertex and prefix)");
  c->add_option("--title", a->title, "Model name in the plot's title (default: the grid name or the file name)");
  c->add_flag("-q,--quiet", a->quiet, "Print nothing");
}

}  // namespace isoz::cli
