// A cheap proof that an edge's wedge holds no lattice point, before
// narrow_band.cpp's scanEdge sets up scanRegion on it (four half-spaces,
// a division each, then every column of the wedge's box). On a smooth fine
// mesh the wedge between the two triangles' normals is a thin sliver: on the
// dragon at 1024, 69% of the 8.05 M wedges hold no lattice point.
//
// The bound. With the two triangles' half-spaces a_f . o >= -s (o = p - A,
// a_f = -g_f the direction away from triangle f across the edge, s the
// slack), write P = a_0 . o and Q = a_1 . o. Then P - Q <= P + Q + 2s (as
// Q >= -s) and the same with P, Q swapped, so
//   |(a_0 - a_1) . o| <= (a_0 + a_1) . o + 2s
//                     <= |a_0 + a_1| r + |(a_0 + a_1) . u| (len + s) + 2s,
// splitting o into its part across the edge (length r <= reach, the
// distance to the edge's line) and its part along u (in [-s, len + s]).
// On a nearly flat edge a_0 is nearly -a_1: |a_0 + a_1| is about the angle
// between the normals, and the wedge lies in a thin slab about the plane
// through the edge and its normals. Only the lattice points in that slab and
// the scan's box are tested (one interval of the scan coordinate per column,
// nearly always empty) against every half-space. The test is exact: it
// answers "empty" only when no lattice point of the box within `reach` of
// the edge's line is within the slack (plus a margin for rounding) of every
// half-space, where the region scan would keep nothing either. Only Cauchy-
// Schwarz is used: nothing assumes the vectors exactly unit or orthogonal.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "isoz/levelset/region_scan.h"

namespace isoz::levelset {

// The slab's thickness, in lattice steps along the scan axis, above which
// the proof is not tried: a wide wedge has points in many columns and the
// region scan finds them about as fast.
constexpr double kEmptyWedgeMaxSpan = 1.0;

// origin: the edge's first end A; planes[0, count): the wedge's half-spaces
// g . (p - A) <= c (to be met within `slack`), where planes[face0] and
// planes[face1] are its two triangles' (c = 0, g across the edge into the
// triangle); u, len: the edge's unit direction and length; [lo, hi]: the box
// the scan would visit. True only when no lattice point p of the box with
// distance at most `reach` from the edge's line lies within `slack` of every
// half-space; false also when the slab is too thick for the proof to pay.
inline bool wedgeHoldsNoLatticePoint(const double origin[3], const HalfSpace* planes, int count, int face0, int face1,
                                     const double u[3], double len, double reach, double slack,
                                     const std::int64_t lo[3], const std::int64_t hi[3]) {
  if (lo[0] > hi[0] || lo[1] > hi[1] || lo[2] > hi[2]) return true;
  const double* g0 = planes[face0].g;
  const double* g1 = planes[face1].g;
  // a_0 - a_1 = g_1 - g_0 (the slab's normal, not normalised) and a_0 + a_1 = -(g_0 + g_1).
  double D[3], sum[3];
  for (int k = 0; k < 3; ++k) D[k] = g1[k] - g0[k], sum[k] = g0[k] + g1[k];
  const double sumLen = std::sqrt(sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2]);
  const double sumAlong = std::fabs(sum[0] * u[0] + sum[1] * u[1] + sum[2] * u[2]);
  // The margin covers the scan's and this bound's rounding (values of a few
  // voxels, so 1e-7 is far above double rounding and far below a lattice step).
  constexpr double kMargin = 1e-7;
  const double half = sumLen * reach + sumAlong * (len + slack) + 2 * slack + kMargin;
  int s = 0;  // the scan axis: the slab normal's largest component, for the thinnest interval
  for (int a = 1; a < 3; ++a)
    if (std::fabs(D[a]) > std::fabs(D[s])) s = a;
  if (!(std::fabs(D[s]) > 1e-3)) return false;  // the normals nearly opposite: no thin slab
  const double inv = 1.0 / D[s];
  if (2 * half * std::fabs(inv) > kEmptyWedgeMaxSpan) return false;
  const int a1 = (s + 1) % 3, a2 = (s + 2) % 3;
  // D_s (S - A_s) in [-half, half] - D_1 (X_1 - A_1) - D_2 (X_2 - A_2): a column's
  // interval about mid = A_s + k1 d1 + k2 d2, of half width `width`.
  const double k1 = -D[a1] * inv, k2 = -D[a2] * inv, width = std::fabs(half * inv);
  // The columns worth trying: the wedge's points are within [-slack, len + slack]
  // along u and within the reach along e = D x u / |D x u| (across the edge,
  // in the slab: |e . o| is at most the distance to the edge's line). At a
  // column's mid, c . o is linear in (d1, d2), off from a point's by at most
  // |c_s| width: so each row X2 of the box has one interval of X1 to try.
  double e[3] = {D[1] * u[2] - D[2] * u[1], D[2] * u[0] - D[0] * u[2], D[0] * u[1] - D[1] * u[0]};
  const double eLen = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
  if (!(eLen > 1e-9)) return false;
  for (double& x : e) x /= eLen;
  struct Band {
    double c1, c2, low, high;  // low <= c1 d1 + c2 d2 <= high
  };
  const auto band = [&](const double* c, double low, double high) {
    const double loose = std::fabs(c[s]) * width + kMargin;
    return Band{c[a1] + c[s] * k1, c[a2] + c[s] * k2, low - loose, high + loose};
  };
  const Band bands[2] = {band(u, -slack, len + slack), band(e, -reach, reach)};
  const double reach2 = reach * reach;
  for (std::int64_t X2 = lo[a2]; X2 <= hi[a2]; ++X2) {
    const double d2 = double(X2) - origin[a2];
    double from = double(lo[a1]) - origin[a1], to = double(hi[a1]) - origin[a1];  // d1's range
    for (const Band& b : bands) {
      const double low = b.low - b.c2 * d2, high = b.high - b.c2 * d2;  // low <= c1 d1 <= high
      if (std::fabs(b.c1) > 1e-9) {
        const double i1 = 1.0 / b.c1, x = low * i1, y = high * i1;
        from = std::max(from, std::min(x, y)), to = std::min(to, std::max(x, y));
      } else if (low > 0 || high < 0) {
        from = 1, to = 0;  // c1 d1 is about 0: the row is out
      }
    }
    if (from > to) continue;
    const std::int64_t X1first = ceilToInt(from + origin[a1] - 1e-9), X1last = floorToInt(to + origin[a1] + 1e-9);
    for (std::int64_t X1 = X1first; X1 <= X1last; ++X1) {
      const double d1 = double(X1) - origin[a1];
      const double mid = origin[s] + k1 * d1 + k2 * d2;
      const std::int64_t first = std::max(lo[s], ceilToInt(mid - width)),
                         last = std::min(hi[s], floorToInt(mid + width));
      for (std::int64_t S = first; S <= last; ++S) {
        double o[3];
        o[s] = double(S) - origin[s], o[a1] = d1, o[a2] = d2;
        const double along = o[0] * u[0] + o[1] * u[1] + o[2] * u[2];
        if (o[0] * o[0] + o[1] * o[1] + o[2] * o[2] - along * along > reach2) continue;
        int i = 0;
        while (i < count &&
               planes[i].g[0] * o[0] + planes[i].g[1] * o[1] + planes[i].g[2] * o[2] <= planes[i].c + slack + kMargin)
          ++i;
        if (i == count) return false;  // a point the scan may keep
      }
    }
  }
  return true;
}

}  // namespace isoz::levelset
