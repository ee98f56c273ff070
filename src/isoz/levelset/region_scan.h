// The lattice points of a convex region given by half-spaces, column by
// column: the scan conversion of narrow_band.cpp's closest-feature regions
// (a triangle's prism, an edge's wedge, a vertex's cone; Mauch's
// characteristic/scan-conversion method, "A fast algorithm for computing the
// closest point and distance transform", 2000).
//
// Along the box's longest axis each column's points inside every half-space
// form one interval, found from the half-spaces' linear bounds: the work is
// a few multiply-adds a column and nothing per point outside the region.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace isoz::levelset {

// g . (p - origin) <= c, with g a unit vector (so c and the slack are in voxels).
struct HalfSpace {
  double g[3];
  double c;
};

// Points this close outside a half-space still count: a lattice point on the
// boundary between two features' regions must not fall out of both by
// rounding. A larger region only adds candidates (each a true distance to
// some point of the surface), never a wrong value.
constexpr double kRegionSlack = 1e-4;

// Calls visit(x, y, z) for every lattice point in [lo, hi] (inclusive
// integer bounds) within kRegionSlack of every half-space.
template <typename Visit>
inline void scanRegion(const double origin[3], const HalfSpace* planes, int count, const std::int64_t lo[3],
                       const std::int64_t hi[3], Visit&& visit) {
  int s = 0;  // the scan axis: the box's longest, for the fewest columns
  for (int a = 1; a < 3; ++a)
    if (hi[a] - lo[a] > hi[s] - lo[s]) s = a;
  const int u = (s + 1) % 3, v = (s + 2) % 3;
  std::int64_t p[3];
  for (std::int64_t V = lo[v]; V <= hi[v]; ++V)
    for (std::int64_t U = lo[u]; U <= hi[u]; ++U) {
      double from = double(lo[s]), to = double(hi[s]);
      const double du = double(U) - origin[u], dv = double(V) - origin[v];
      bool empty = false;
      for (int i = 0; i < count && !empty; ++i) {
        const HalfSpace& h = planes[i];
        const double rest = h.c + kRegionSlack - h.g[u] * du - h.g[v] * dv;  // g_s (p_s - origin_s) <= rest
        const double gs = h.g[s];
        if (gs > 1e-12)
          to = std::min(to, origin[s] + rest / gs);
        else if (gs < -1e-12)
          from = std::max(from, origin[s] + rest / gs);
        else
          empty = rest < 0;
        empty = empty || from > to;
      }
      if (empty) continue;
      p[u] = U, p[v] = V;
      const std::int64_t first = std::int64_t(std::ceil(from)), last = std::int64_t(std::floor(to));
      for (std::int64_t S = first; S <= last; ++S) {
        p[s] = S;
        visit(p[0], p[1], p[2]);
      }
    }
}

}  // namespace isoz::levelset
