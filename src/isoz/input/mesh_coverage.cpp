#include "isoz/input/mesh_coverage.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <iomanip>
#include <sstream>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace isoz::input {

Coverage meshCoverage(const TriangleSoup& soup, const openvdb::FloatGrid& grid, const InsideTest& inside, double radius,
                      std::size_t samples) {
  Coverage c;
  const std::size_t n = soup.triangles.size();
  std::vector<double> cumulative(n + 1, 0.0);
  for (std::size_t t = 0; t < n; ++t) {
    const openvdb::Vec3I& f = soup.triangles[t];
    const openvdb::Vec3d a(soup.points[f[0]]), b(soup.points[f[1]]), d(soup.points[f[2]]);
    cumulative[t + 1] = cumulative[t] + 0.5 * (b - a).cross(d - a).length();
  }
  const double total = cumulative[n];
  if (!(total > 0) || samples == 0) return c;
  c.samples = samples;
  const openvdb::math::Transform& xform = grid.transform();
  // The lattice offsets within `radius` of a point, relative to its floor.
  const int reach = int(std::ceil(radius)) + 1;
  std::atomic<std::size_t> covered{0};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, samples, 1024), [&](const tbb::blocked_range<std::size_t>& r) {
    openvdb::FloatGrid::ConstAccessor acc = grid.getConstAccessor();
    std::size_t mine = 0;
    for (std::size_t k = r.begin(); k != r.end(); ++k) {
      // Systematic sampling over the cumulative area; in the triangle, a
      // low-discrepancy pair folded onto it.
      const double at = (double(k) + 0.5) / double(samples) * total;
      const std::size_t t = std::min<std::size_t>(
          n - 1, std::size_t(std::upper_bound(cumulative.begin(), cumulative.end(), at) - cumulative.begin()) - 1);
      double u = std::fmod(double(k) * 0.7548776662466927, 1.0), v = std::fmod(double(k) * 0.5698402909980532, 1.0);
      if (u + v > 1) u = 1 - u, v = 1 - v;
      const openvdb::Vec3I& f = soup.triangles[t];
      const openvdb::Vec3d a(soup.points[f[0]]), b(soup.points[f[1]]), d(soup.points[f[2]]);
      const openvdb::Vec3d p = xform.worldToIndex(a + u * (b - a) + v * (d - a));
      const openvdb::Coord base(int(std::floor(p[0])), int(std::floor(p[1])), int(std::floor(p[2])));
      bool in = false, out = false;
      for (int x = -reach + 1; x <= reach && !(in && out); ++x)
        for (int y = -reach + 1; y <= reach && !(in && out); ++y)
          for (int z = -reach + 1; z <= reach && !(in && out); ++z) {
            const openvdb::Coord q = base + openvdb::Coord(x, y, z);
            const double dx = q.x() - p[0], dy = q.y() - p[1], dz = q.z() - p[2];
            if (dx * dx + dy * dy + dz * dz > radius * radius) continue;
            (inside(acc.getValue(q)) ? in : out) = true;
          }
      mine += in && out;
    }
    covered.fetch_add(mine, std::memory_order_relaxed);
  });
  c.fraction = double(covered.load()) / double(samples);
  return c;
}

void reportCoverage(const TriangleSoup& soup, InputGrid& in) {
  const Coverage c = meshCoverage(soup, *in.grid, InsideTest(in.iso, in.inside));
  in.coverage = c.fraction;
  if (c.fraction >= kCoverageWanted) return;
  std::ostringstream s;
  s << "only " << std::fixed << std::setprecision(1) << 100 * c.fraction
    << "% of the mesh's area lies within 2 voxels of the encoded surface (the rest is lost); "
       "try --sign winding or --sign shell, or a higher --resolution";
  in.warnings.push_back(s.str());
}

}  // namespace isoz::input
