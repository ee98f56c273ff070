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

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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

// Four doubles, with the operations a column's bounds need: SSE2 (the
// x86-64 baseline) where there is one, else four scalars. Each lane is
// rounded as the scalar expression would be, so the values are the same.
#if defined(__SSE2__)
struct Quad {
  __m128d lo, hi;
  static Quad load(const double* p) { return {_mm_loadu_pd(p), _mm_loadu_pd(p + 2)}; }
  static Quad splat(double x) { return {_mm_set1_pd(x), _mm_set1_pd(x)}; }
  Quad operator*(const Quad& o) const { return {_mm_mul_pd(lo, o.lo), _mm_mul_pd(hi, o.hi)}; }
  Quad operator+(const Quad& o) const { return {_mm_add_pd(lo, o.lo), _mm_add_pd(hi, o.hi)}; }
  double most() const {
    const __m128d m = _mm_max_pd(lo, hi);
    return _mm_cvtsd_f64(_mm_max_sd(m, _mm_unpackhi_pd(m, m)));
  }
  double least() const {
    const __m128d m = _mm_min_pd(lo, hi);
    return _mm_cvtsd_f64(_mm_min_sd(m, _mm_unpackhi_pd(m, m)));
  }
};
#else
struct Quad {
  double x[4];
  static Quad load(const double* p) { return {{p[0], p[1], p[2], p[3]}}; }
  static Quad splat(double v) { return {{v, v, v, v}}; }
  Quad operator*(const Quad& o) const { return {{x[0] * o.x[0], x[1] * o.x[1], x[2] * o.x[2], x[3] * o.x[3]}}; }
  Quad operator+(const Quad& o) const { return {{x[0] + o.x[0], x[1] + o.x[1], x[2] + o.x[2], x[3] + o.x[3]}}; }
  double most() const { return std::max(std::max(x[0], x[1]), std::max(x[2], x[3])); }
  double least() const { return std::min(std::min(x[0], x[1]), std::min(x[2], x[3])); }
};
#endif

// One side's bounds on the scan coordinate (scanRegion), k0 + ku du + kv dv
// each, in groups of four.
struct Bounds {
  static constexpr int kSize = 32 + 4;  // up to 32 bounds and a group of padding
  double k0[kSize], ku[kSize], kv[kSize];
  int n = 0;
  void add(double c0, double cu, double cv) { k0[n] = c0, ku[n] = cu, kv[n] = cv, ++n; }
  // Fills up to a whole number of groups, at least one, with the constant
  // `end` (ku = kv = 0: exactly end); returns the number of groups.
  int pad(double end) {
    for (int j = 0; j < 4; ++j) k0[n + j] = end, ku[n + j] = 0, kv[n + j] = 0;
    return n == 0 ? 1 : (n + 3) / 4;
  }
};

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
  // costs two multiply-adds a half-space and no division. The lower and the
  // upper bounds are kept apart, each padded to a multiple of four with the
  // box's own bound (k0 the box's end, ku = kv = 0: exactly that end), so a
  // column evaluates them four at a time with no branch per half-space (the
  // prisms and most wedges have at most four of each).
  constexpr int kMax = 32;  // more are left out: fewer half-spaces only enlarge the region
  const double from0 = double(lo[s]) - origin[s], to0 = double(hi[s]) - origin[s];
  Bounds lower, upper;
  double fixedRest[kMax], fu[kMax], fv[kMax];  // half-spaces along the scan axis: rest must be >= 0
  int fixed = 0;
  // Nearly along the scan axis (|g_s| tiny), a half-space is a test of the
  // column alone, loosened by the most g_s (S - origin_s) could add.
  const double span = std::max(std::fabs(from0), std::fabs(to0));
  for (int i = 0; i < count && i < kMax; ++i) {
    const HalfSpace& h = planes[i];
    // g_s (S - origin_s) <= c + slack - g_u (U - origin_u) - g_v (V - origin_v), all relative to origin
    const double c = h.c + kRegionSlack;
    const double gs = h.g[s];
    if (std::fabs(gs) > 1e-7) {
      const double inv = 1.0 / gs;
      (gs > 0 ? upper : lower).add(c * inv, -h.g[u] * inv, -h.g[v] * inv);
    } else {
      fixedRest[fixed] = c + std::fabs(gs) * span, fu[fixed] = -h.g[u], fv[fixed] = -h.g[v];
      ++fixed;
    }
  }
  const int lowerGroups = lower.pad(from0), upperGroups = upper.pad(to0);
  // The first group of each side in registers (most regions have no other).
  const Quad lower0 = Quad::load(lower.k0), lowerU = Quad::load(lower.ku), lowerV = Quad::load(lower.kv);
  const Quad upper0 = Quad::load(upper.k0), upperU = Quad::load(upper.ku), upperV = Quad::load(upper.kv);
  std::int64_t p[3];
  for (std::int64_t V = lo[v]; V <= hi[v]; ++V) {
    const double dv = double(V) - origin[v];
    // kv dv once a row, the same product as the column's: (k0 + ku du) + kv dv is rounded as before.
    const Quad dV = Quad::splat(dv), lowerRow = lowerV * dV, upperRow = upperV * dV;
    // The region's columns in a row are one run of U (its shadow on the
    // (U, V) plane is convex): past the run the row is done.
    bool inRun = false;
    for (std::int64_t U = lo[u]; U <= hi[u]; ++U) {
      const double du = double(U) - origin[u];
      bool empty = false;
      for (int i = 0; i < fixed; ++i) empty = empty || fixedRest[i] + fu[i] * du + fv[i] * dv < 0;
      const Quad dU = Quad::splat(du);
      double from = std::max(from0, (lower0 + lowerU * dU + lowerRow).most());
      double to = std::min(to0, (upper0 + upperU * dU + upperRow).least());
      for (int g = 1; g < lowerGroups; ++g)
        from = std::max(
            from, (Quad::load(lower.k0 + 4 * g) + Quad::load(lower.ku + 4 * g) * dU + Quad::load(lower.kv + 4 * g) * dV)
                      .most());
      for (int g = 1; g < upperGroups; ++g)
        to = std::min(
            to, (Quad::load(upper.k0 + 4 * g) + Quad::load(upper.ku + 4 * g) * dU + Quad::load(upper.kv + 4 * g) * dV)
                    .least());
      empty = empty || from > to;
      if (empty) {
        if (inRun) break;
        continue;
      }
      inRun = true;
      p[u] = U, p[v] = V;
      const std::int64_t first = ceilToInt(from + origin[s]), last = floorToInt(to + origin[s]);
      for (std::int64_t S = first; S <= last; ++S) {
        p[s] = S;
        visit(p[0], p[1], p[2]);
      }
    }
  }
}

}  // namespace isoz::levelset
