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

// floor and ceil of values well inside the int64 range (lattice coordinates
// below 2^23), without a call: built for baseline x86-64 (no SSE4.1), the
// compilers make std::floor a library call, and a column takes two.
inline std::int64_t floorToInt(double x) {
  const std::int64_t i = std::int64_t(x);  // truncates toward zero
  return i - std::int64_t(double(i) > x);
}
inline std::int64_t ceilToInt(double x) {
  const std::int64_t i = std::int64_t(x);
  return i + std::int64_t(double(i) < x);
}

// Calls visit(x, y, z) for every lattice point in [lo, hi] (inclusive
// integer bounds) within kRegionSlack of every half-space.
template <typename Visit>
inline void scanRegion(const double origin[3], const HalfSpace* planes, int count, const std::int64_t lo[3],
                       const std::int64_t hi[3], Visit&& visit) {
  // A thin region's box can hold no lattice point at all (on the dragon at
  // 1024: 11% of the edge wedges' boxes, 27% of the vertex cones'): then
  // there is nothing to set up.
  if (lo[0] > hi[0] || lo[1] > hi[1] || lo[2] > hi[2]) return;
  int s = 0;  // the scan axis: the box's longest, for the fewest columns
  for (int a = 1; a < 3; ++a)
    if (hi[a] - lo[a] > hi[s] - lo[s]) s = a;
  const int u = (s + 1) % 3, v = (s + 2) % 3;
  // Each half-space as a bound on the scan coordinate, linear in the
  // column's (U, V): S <= (or >=) k0 + ku U + kv V; set up once, so a column
  // costs two multiply-adds a half-space and no division.
  constexpr int kMax = 32;  // more are left out: fewer half-spaces only enlarge the region
  double k0[kMax], ku[kMax], kv[kMax];
  bool upper[kMax];
  int bounds = 0;
  double fixedRest[kMax], fu[kMax], fv[kMax];  // half-spaces along the scan axis: rest must be >= 0
  int fixed = 0;
  // Nearly along the scan axis (|g_s| tiny), a half-space is a test of the
  // column alone, loosened by the most g_s (S - origin_s) could add.
  const double span = std::max(std::fabs(double(lo[s]) - origin[s]), std::fabs(double(hi[s]) - origin[s]));
  for (int i = 0; i < count && i < kMax; ++i) {
    const HalfSpace& h = planes[i];
    // g_s (S - origin_s) <= c + slack - g_u (U - origin_u) - g_v (V - origin_v), all relative to origin
    const double c = h.c + kRegionSlack;
    const double gs = h.g[s];
    if (std::fabs(gs) > 1e-7) {
      const double inv = 1.0 / gs;
      k0[bounds] = c * inv, ku[bounds] = -h.g[u] * inv, kv[bounds] = -h.g[v] * inv;
      upper[bounds++] = gs > 0;
    } else {
      fixedRest[fixed] = c + std::fabs(gs) * span, fu[fixed] = -h.g[u], fv[fixed] = -h.g[v];
      ++fixed;
    }
  }
  std::int64_t p[3];
  for (std::int64_t V = lo[v]; V <= hi[v]; ++V)
    for (std::int64_t U = lo[u]; U <= hi[u]; ++U) {
      const double du = double(U) - origin[u], dv = double(V) - origin[v];
      bool empty = false;
      for (int i = 0; i < fixed; ++i) empty = empty || fixedRest[i] + fu[i] * du + fv[i] * dv < 0;
      double from = double(lo[s]) - origin[s], to = double(hi[s]) - origin[s];
      for (int i = 0; i < bounds; ++i) {
        const double bound = k0[i] + ku[i] * du + kv[i] * dv;
        if (upper[i])
          to = std::min(to, bound);
        else
          from = std::max(from, bound);
      }
      empty = empty || from > to;
      if (empty) continue;
      p[u] = U, p[v] = V;
      const std::int64_t first = ceilToInt(from + origin[s]), last = floorToInt(to + origin[s]);
      for (std::int64_t S = first; S <= last; ++S) {
        p[s] = S;
        visit(p[0], p[1], p[2]);
      }
    }
}

}  // namespace isoz::levelset
