#include "sequence_motion.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include <openvdb/tools/VolumeToMesh.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "isoz/metrics/triangle_index.h"

namespace isoz::bench {

namespace {

struct Surface {
  std::vector<Vec3> positions;
  std::vector<metrics::Triangle> triangles;
};

// volumeToMesh at iso 0 (adaptivity 0: every cell's vertex), quads split in two.
Surface meshOf(const openvdb::FloatGrid& grid) {
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> tris;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(grid, points, tris, quads, 0.0, 0.0);
  Surface s;
  s.positions.reserve(points.size());
  for (const auto& p : points) s.positions.push_back({double(p[0]), double(p[1]), double(p[2])});
  s.triangles.reserve(tris.size() + 2 * quads.size());
  for (const auto& t : tris) s.triangles.push_back({t[0], t[1], t[2]});
  for (const auto& q : quads) {
    s.triangles.push_back({q[0], q[1], q[2]});
    s.triangles.push_back({q[0], q[2], q[3]});
  }
  return s;
}

double quantile(std::vector<double>& v, double q) {
  if (v.empty()) return 0;
  const auto k = std::size_t(std::lround(q * double(v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(k), v.end());
  return v[k];
}

double medianOf(std::vector<double> v) { return quantile(v, 0.5); }

}  // namespace

struct MotionMeter::Impl {
  Surface previous;
  std::unique_ptr<metrics::TriangleIndex> index;
};

MotionMeter::MotionMeter() : impl_(std::make_unique<Impl>()) {}
MotionMeter::~MotionMeter() = default;

bool MotionMeter::add(const openvdb::FloatGrid& grid, FrameMotion& out, SurfaceTopology* topology) {
  Surface now = meshOf(grid);
  if (topology) *topology = topologyOf(now.positions.size(), now.triangles);
  const double voxel = grid.voxelSize()[0];
  bool measured = false;
  if (impl_->index && !now.positions.empty()) {
    std::vector<double> d(now.positions.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, d.size(), 4096),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        const Vec3* hint = nullptr;
                        Vec3 last{};
                        for (std::size_t i = r.begin(); i < r.end(); ++i) {
                          const auto hit = impl_->index->closest(now.positions[i], hint);
                          d[i] = std::sqrt(hit.distance2) / voxel;
                          last = hit.point;
                          hint = &last;
                        }
                      });
    out.vertices = d.size();
    out.max = *std::max_element(d.begin(), d.end());
    double sum = 0;
    for (double x : d) sum += x;
    out.mean = sum / double(d.size());
    out.p90 = quantile(d, 0.9);
    out.median = quantile(d, 0.5);
    measured = true;
  }
  impl_->index.reset();
  impl_->previous = std::move(now);
  if (!impl_->previous.triangles.empty()) {
    // Origin and extent: the bounding box of both frames' vertices (the index
    // needs a bound on every query point, and the next frame's are unknown, so
    // the box is grown by a generous margin: 64 voxels).
    Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    for (const auto& p : impl_->previous.positions)
      for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], p[a]), hi[a] = std::max(hi[a], p[a]);
    const Vec3 centre{(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2};
    const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]}) + 128 * voxel;
    impl_->index =
        std::make_unique<metrics::TriangleIndex>(impl_->previous.positions, impl_->previous.triangles, centre, extent);
  }
  return measured;
}

MotionTable::MotionTable(const std::string& path) : path_(path) {
  std::ofstream f(path_);
  if (!f) throw std::runtime_error("cannot write " + path_);
  f << "frame\ttime\tvertices\tmedian_vox\tp90_vox\tmean_vox\tmax_vox\n";
}

void MotionTable::row(int frame, double time, const FrameMotion& m) {
  std::ofstream f(path_, std::ios::app);
  char buf[256];
  std::snprintf(buf, sizeof buf, "%d\t%.6f\t%zu\t%.4f\t%.4f\t%.4f\t%.4f\n", frame, time, m.vertices, m.median, m.p90,
                m.mean, m.max);
  f << buf;
  if (!f) throw std::runtime_error("cannot write " + path_);
  medians_.push_back(m.median);
  p90s_.push_back(m.p90);
}

double MotionTable::medianOfMedians() const { return medianOf(medians_); }
double MotionTable::medianOfP90() const { return medianOf(p90s_); }

}  // namespace isoz::bench
