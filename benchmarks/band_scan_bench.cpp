// The narrow band's region scan alone (src/isoz/levelset/narrow_band.cpp),
// without the decode, the signing and the file write around it: the piece of
// decode -o x.vdb that issue 35 is about, timed on one thread so that two
// builds can be compared on a loaded machine by their least time.
//
//   isoz_bench_band_scan STREAM.isoz [--repeats R] [--half-width W]
//
// Decodes the stream's surface once, piece by piece as decode -o x.vdb does
// (decodeSurfaceToSink), keeps the pieces' index-space triangles, then runs
// narrowBandDistances over every piece R times on one thread. Prints one JSON
// object: the least and the median CPU seconds of a pass (std::clock: the
// process's CPU time, which a loaded machine inflates less than wall time), the pieces, triangles,
// band points (distances below the half width) and the sum of their
// distances (equal between builds that compute the same band).
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iterator>
#include <mutex>
#include <vector>

#include <tbb/task_arena.h>

#include "isoz/core/format/stream_format.h"
#include "isoz/decoder.h"
#include "isoz/levelset/band_grid.h"
#include "isoz/levelset/narrow_band.h"
#include "isoz/levelset/vdb_transform.h"

namespace {

struct Piece {
  std::vector<std::array<float, 3>> points;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

int usage() {
  std::fprintf(stderr, "usage: isoz_bench_band_scan STREAM.isoz [--repeats R] [--half-width W]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  int repeats = 5;
  float halfWidth = 3.0f;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--repeats")
      repeats = std::max(1, std::atoi(argv[i + 1]));
    else if (flag == "--half-width")
      halfWidth = float(std::atof(argv[i + 1]));
    else
      return usage();
  }
  try {
    std::ifstream in(argv[1], std::ios::binary);
    const std::vector<std::uint8_t> stream{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    if (stream.empty()) throw std::runtime_error(std::string("cannot read ") + argv[1]);
    const isoz::StreamHeader header = isoz::parseStreamHeader(stream.data(), stream.size());
    const openvdb::math::Transform::Ptr xform = isoz::levelset::vdbTransform(header.transform);
    std::vector<Piece> pieces;
    std::mutex lock;
    isoz::decodeSurfaceToSink(stream.data(), stream.size(), [&](isoz::PolygonMesh&& mesh) {
      Piece p;
      isoz::levelset::indexTriangles(mesh, *xform, p.points, p.triangles);
      std::lock_guard<std::mutex> guard(lock);
      if (!p.triangles.empty()) pieces.push_back(std::move(p));
    });
    // The pieces arrive from the decoding threads: a fixed order for the sums.
    std::sort(pieces.begin(), pieces.end(), [](const Piece& a, const Piece& b) {
      return a.points.front() < b.points.front() ||
             (a.points.front() == b.points.front() && a.triangles.size() < b.triangles.size());
    });
    std::size_t triangles = 0;
    for (const Piece& p : pieces) triangles += p.triangles.size();
    std::vector<double> seconds;
    std::size_t bandPoints = 0;
    double distanceSum = 0;
    tbb::task_arena one(1);
    for (int r = 0; r < repeats; ++r) {
      bandPoints = 0, distanceSum = 0;
      const std::clock_t start = std::clock();
      one.execute([&] {
        for (const Piece& p : pieces) {
          const std::optional<isoz::levelset::NarrowBand> band =
              isoz::levelset::narrowBandDistances(p.points, p.triangles, halfWidth, 2.0f * (8.0f - halfWidth));
          if (!band) throw std::runtime_error("a piece is too coarse for the local band");
          for (float d : band->distance)
            if (d < halfWidth) ++bandPoints, distanceSum += d;
        }
      });
      seconds.push_back(double(std::clock() - start) / CLOCKS_PER_SEC);
    }
    std::sort(seconds.begin(), seconds.end());
    std::printf(
        "{\"pieces\": %zu, \"triangles\": %zu, \"band_points\": %zu, \"distance_sum_voxels\": %.6f, "
        "\"repeats\": %d, \"cpu_seconds_least\": %.3f, \"cpu_seconds_median\": %.3f}\n",
        pieces.size(), triangles, bandPoints, distanceSum, repeats, seconds.front(), seconds[seconds.size() / 2]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "isoz_bench_band_scan: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
