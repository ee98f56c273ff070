// isoz rd: the rate-distortion curve of an .isoz stream (paper Figure 4).
//
// The stream is fed to a StreamDecoder in growing prefixes (every chunk end
// plus a dozen points inside every chunk); each prefix's surface is measured
// against a reference mesh with the Metro distance.
#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <exception>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <mutex>
#include <thread>

#include "command.h"
#include "common_options.h"
#include "format_util.h"
#include "isoz/core/format/stream_layout.h"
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
  std::size_t samples = 30000;
  int points = 12;
  int jobs = std::max(1, std::min(4, int(std::thread::hardware_concurrency())));
  bool noVertexSamples = false;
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
  if (a.jobs < 1 || a.jobs > 64) throw UsageError("--jobs must be in 1..64");
  Stopwatch total;
  const std::vector<std::uint8_t> bytes = readStreamFile(a.file);
  const ParsedStream parsed = parseStream(bytes.data(), bytes.size());  // strict: a whole, intact stream
  const int L = parsed.header.domain.levels;
  const std::size_t octreeBytes = bytesThroughLevel(parsed, L - 1).value_or(bytes.size());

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
  dopt.vertexSamples = !a.noVertexSamples;
  dopt.dropDegenerateFaces = true;  // coarse prefixes may have zero-area polygons

  const std::vector<RdCut> cuts = planRdCuts(bytes.data(), bytes.size(), a.points);
  if (!a.quiet)
    std::cout << "prefixes        " << cuts.size() << " (every chunk end and " << a.points
              << " inside each chunk), distance to " << referenceName << ", " << withCommas(a.samples)
              << " samples per direction, " << a.jobs << (a.jobs == 1 ? " job" : " jobs") << "\n";

  // The prefixes decode in order on this thread (the stream decoder reuses
  // what it can); their Metro distances run on `jobs` worker threads. Most of
  // a distance's cost is fixed (spatial indexes of both meshes), so several
  // at once use the cores better than one at a time. At most 2 x jobs meshes
  // wait in the queue.
  struct Job {
    std::size_t index;
    PolygonMesh mesh;
  };
  struct Result {
    bool measured = false;
    DistanceReport report;
  };
  std::vector<RdPoint> points(cuts.size());
  std::vector<Result> results(cuts.size());
  std::deque<Job> queue;
  std::mutex mutex;
  std::condition_variable changed;
  bool finished = false;
  std::exception_ptr failure;
  auto worker = [&] {
    for (;;) {
      Job job;
      {
        std::unique_lock<std::mutex> lock(mutex);
        changed.wait(lock, [&] { return !queue.empty() || finished; });
        if (queue.empty()) return;
        job = std::move(queue.front());
        queue.pop_front();
        changed.notify_all();
      }
      Result r;
      try {
        r.report = surfaceDistance(job.mesh, reference, dopt);
        r.measured = true;
      } catch (const std::invalid_argument&) {
        // a prefix whose polygons have no area at all: not measured
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!failure) failure = std::current_exception();
      }
      std::lock_guard<std::mutex> lock(mutex);
      results[job.index] = std::move(r);
    }
  };
  std::vector<std::thread> workers;
  for (int i = 0; i < a.jobs; ++i) workers.emplace_back(worker);

  StreamDecoder decoder;
  std::size_t fed = 0;
  try {
    for (std::size_t i = 0; i < cuts.size(); ++i) {
      const RdCut& cut = cuts[i];
      decoder.append(bytes.data() + fed, cut.bytes - fed);
      fed = cut.bytes;
      const DecodedSurface& s = decoder.current();
      RdPoint& p = points[i];
      p.bytes = cut.bytes;
      p.fraction = double(cut.bytes) / double(bytes.size());
      p.levelsComplete = s.decoded.levelsComplete;
      p.verticesWithGeometry = s.decoded.normalsDecoded;
      p.tangentsDecoded = s.decoded.tangentsDecoded;
      p.vertices = s.mesh.vertexCount();
      p.faces = s.mesh.faceCount();
      p.phase = cut.phase;
      p.level = cut.level;
      p.chunkEnd = cut.chunkEnd;
      if (s.mesh.faceCount() == 0) continue;
      std::unique_lock<std::mutex> lock(mutex);
      changed.wait(lock, [&] { return queue.size() < 2 * std::size_t(a.jobs) || failure; });
      if (failure) break;
      queue.push_back(Job{i, s.mesh});
      changed.notify_all();
    }
  } catch (...) {
    std::lock_guard<std::mutex> lock(mutex);
    if (!failure) failure = std::current_exception();
  }
  {
    std::lock_guard<std::mutex> lock(mutex);
    finished = true;
    if (failure) queue.clear();
  }
  changed.notify_all();
  for (std::thread& t : workers) t.join();
  if (failure) std::rethrow_exception(failure);

  // Keep the measured points, in byte order.
  std::size_t empty = 0;
  double metroSeconds = 0;
  {
    std::vector<RdPoint> kept;
    for (std::size_t i = 0; i < cuts.size(); ++i) {
      if (!results[i].measured) {
        ++empty;
        continue;
      }
      points[i].rms_e4 = results[i].report.symmetric.rms_e4;
      points[i].max_e4 = results[i].report.symmetric.max_e4;
      metroSeconds += results[i].report.seconds;
      kept.push_back(points[i]);
    }
    points.swap(kept);
  }
  if (!a.quiet) {
    std::cout << "     bytes      %  levels  geometry       rms e-4   Hausdorff e-4    faces\n";
    for (const RdPoint& p : points) {
      if (!p.chunkEnd) continue;
      const std::string where = p.phase == RdPhase::Octree ? "L" + std::to_string(p.level) + " end"
                                                           : std::string(rdPhaseName(p.phase)) + " end";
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
                " samples per direction" + (a.noVertexSamples ? "" : " + every vertex") + "; " +
                std::to_string(points.size()) + " prefixes";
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
    std::cout << "time            " << secondsText(total.seconds()) << " (Metro " << secondsText(metroSeconds)
              << " summed over the jobs, " << decoder.decodes() << " decodes, " << decoder.meshings() << " meshings, "
              << decoder.repositionings() << " geometry-only updates)\n";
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
  addMetroSamplesOption(c, a->samples,
                        "Metro samples per direction and prefix, on edges and faces (more: a smoother RMS curve; the "
                        "cost of a prefix is mostly fixed, building both meshes' spatial indexes). Default 30000, plus "
                        "every vertex (see --no-vertex-samples)");
  c->add_option("--points", a->points, "Prefixes measured inside each chunk, besides its end. Default 12");
  c->add_option("-j,--jobs", a->jobs,
                "Distances measured at once, each on its own thread (memory: a few copies of the mesh). Default: "
                "the number of cores, at most 4");
  c->add_flag("--no-vertex-samples", a->noVertexSamples,
              "Do not sample every mesh vertex (Metro does by default: the Hausdorff distance is often at a vertex, "
              "e.g. a spike of the original mesh). Faster on big meshes; RMS is unchanged in expectation");
  c->add_option("--title", a->title, "Model name in the plot's title (default: the grid name or the file name)");
  addQuietFlag(c, a->quiet);
}

}  // namespace isoz::cli
