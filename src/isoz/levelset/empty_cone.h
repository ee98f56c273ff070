// A cheap proof that a vertex's cone holds no lattice point, before
// narrow_band.cpp's scanVertex finds the cone's extreme rays (every pair of
// the vertex's edges tested against every edge: up to n^3 / 2 dot products).
//
// The cone of vertex P is the set of points p with d_i . (p - P) <= 0 for
// every unit edge direction d_i from P: the points whose nearest point on
// the surface may be P. On a smooth fine mesh it is thin or only P itself
// (a saddle): on the dragon at 1024, 2.5 M of the 2.7 M vertices' cones hold
// no lattice point within the half width. Then nothing need be set up.
//
// The bound. Let the fan be closed (each edge starts one triangle at P and
// ends another, in the triangles' winding) and every triangle turn the same
// way about an axis N (here the sum of the triangles' d_a x d_b). Project
// the edges into the plane across N: d_i = alpha_i N + rho_i u_i. The
// triangles' sectors from u_a to u_b then wind around N at least once, so
// every direction t across N lies in a sector of angle theta_f < pi, within
// theta_f / 2 of one of its two edges: u_i . t >= c = min_f cos(theta_f / 2).
// A point o = p - P = h N + r t of the cone (with slack s: d_i . o <= s)
// has rho_i r c <= rho_i r (u_i . t) <= s - alpha_i h for that edge, so
//   r <= (s / rho_min + kappa h) / c,  kappa_i = -alpha_i / rho_i,
// with kappa the largest kappa_i above P (h >= 0) and the least below: a
// circular cone about N on each side, narrow when the fan is nearly flat.
// Only the lattice points in those two cones' boxes (a few) are tested
// against the edges' half-spaces. The test is exact: it answers "empty"
// only when no lattice point within w of P is within the slack of every
// half-space, where the region scan would keep nothing either.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "isoz/levelset/region_scan.h"

namespace isoz::levelset {

namespace empty_cone_detail {

struct Vec {
  double x, y, z;
};
inline double dot(const Vec& a, const Vec& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec cross(const Vec& a, const Vec& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// True when no lattice point p of the truncated cone's box (the discs of
// radius r0 at P and r1 at P + height axis) has |p - P| <= reach and
// d_i . (p - P) <= slack for every i.
template <typename V>
bool noPointIn(const V& P, const Vec& axis, double height, double r0, double r1, const V* dir, int n, double reach,
               double slack) {
  const double p[3] = {P.x, P.y, P.z}, a[3] = {axis.x, axis.y, axis.z};
  std::int64_t lo[3], hi[3];
  for (int k = 0; k < 3; ++k) {
    const double spread = std::sqrt(std::max(0.0, 1 - a[k] * a[k]));  // a disc's half extent per unit radius
    const double top = p[k] + height * a[k];
    lo[k] = ceilToInt(std::max(std::min(p[k] - r0 * spread, top - r1 * spread), p[k] - reach) - 1e-9);
    hi[k] = floorToInt(std::min(std::max(p[k] + r0 * spread, top + r1 * spread), p[k] + reach) + 1e-9);
    if (lo[k] > hi[k]) return true;
  }
  const double reach2 = reach * reach;
  for (std::int64_t z = lo[2]; z <= hi[2]; ++z)
    for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
      for (std::int64_t x = lo[0]; x <= hi[0]; ++x) {
        const double ox = double(x) - p[0], oy = double(y) - p[1], oz = double(z) - p[2];
        if (ox * ox + oy * oy + oz * oz > reach2) continue;
        int i = 0;
        while (i < n && dir[i].x * ox + dir[i].y * oy + dir[i].z * oz <= slack) ++i;
        if (i == n) return false;
      }
  return true;
}

}  // namespace empty_cone_detail

// The most edges a fan may have for the test (bit masks of 32 bits).
constexpr int kEmptyConeMaxEdges = 32;

// dir[0, n): the unit directions from P along its edges (V has x, y, z);
// fan[0, faces): each triangle at P as the two edges (indices into dir) it
// has at P, in its winding (P, a, b). True only when no lattice point p with
// |p - P| <= reach lies within `slack` of every half-space d_i . (p - P) <= 0;
// false also when the fan is not closed, not turning one way, or too folded
// for the bound (the caller then finds the cone the exact way).
template <typename V>
bool coneHoldsNoLatticePoint(const V& P, const V* dir, int n, const std::array<int, 2>* fan, int faces, double reach,
                             double slack) {
  using namespace empty_cone_detail;
  if (n < 3 || n > kEmptyConeMaxEdges || faces != n) return false;
  // Closed: every edge starts exactly one triangle and ends exactly one.
  std::uint32_t starts = 0, ends = 0;
  for (int f = 0; f < faces; ++f) {
    const int a = fan[f][0], b = fan[f][1];
    if (a < 0 || b < 0 || a >= n || b >= n || a == b) return false;
    const std::uint32_t ba = std::uint32_t(1) << a, bb = std::uint32_t(1) << b;
    if ((starts & ba) || (ends & bb)) return false;
    starts |= ba, ends |= bb;
  }
  const std::uint32_t all = n == 32 ? ~std::uint32_t(0) : (std::uint32_t(1) << n) - 1;
  if (starts != all || ends != all) return false;
  auto vec = [&](int i) { return Vec{dir[i].x, dir[i].y, dir[i].z}; };
  // The axis, and every triangle turning positively about it.
  Vec turn[kEmptyConeMaxEdges];
  Vec N{0, 0, 0};
  for (int f = 0; f < faces; ++f) {
    turn[f] = cross(vec(fan[f][0]), vec(fan[f][1]));
    N = {N.x + turn[f].x, N.y + turn[f].y, N.z + turn[f].z};
  }
  const double len = std::sqrt(dot(N, N));
  if (!(len > 1e-9)) return false;
  N = {N.x / len, N.y / len, N.z / len};
  double alpha[kEmptyConeMaxEdges];
  double alphaLow = 1, alphaHigh = -1;
  for (int i = 0; i < n; ++i) {
    alpha[i] = dot(vec(i), N);
    alphaLow = std::min(alphaLow, alpha[i]), alphaHigh = std::max(alphaHigh, alpha[i]);
  }
  // An edge nearly along the axis has no direction across it.
  const double across2 = 1 - std::max(alphaLow * alphaLow, alphaHigh * alphaHigh);
  if (!(across2 > 1e-6)) return false;
  // c^2 = min over the sectors of cos^2(theta_f / 2) = (1 + cos theta_f) / 2.
  double c2 = 1;
  for (int f = 0; f < faces; ++f) {
    const int a = fan[f][0], b = fan[f][1];
    const double ra2 = 1 - alpha[a] * alpha[a], rb2 = 1 - alpha[b] * alpha[b];
    // sin theta_f rho_a rho_b = (d_a x d_b) . N: the sector must turn positively, clearly.
    if (!(dot(turn[f], N) > 1e-9)) return false;
    const double cosTheta = (dot(vec(a), vec(b)) - alpha[a] * alpha[b]) / std::sqrt(ra2 * rb2);
    c2 = std::min(c2, 0.5 * (1 + cosTheta));
  }
  if (!(c2 > 0.01)) return false;  // a sector near a half turn: the bound is too loose to pay
  const double c = std::sqrt(c2);
  const double r0 = slack / std::sqrt(across2) / c;  // the cones' radius at P
  // kappa = -alpha / rho decreases with alpha: its largest is at alphaLow, its least at alphaHigh.
  const double kappaUp = -alphaLow / std::sqrt(1 - alphaLow * alphaLow);
  const double kappaDown = alphaHigh / std::sqrt(1 - alphaHigh * alphaHigh);  // minus the least kappa
  // Each side's cone: r <= r0 + (kappa / c) |h|, for |h| up to reach, or to where r reaches 0.
  for (int side = 0; side < 2; ++side) {
    const double kappa = side == 0 ? kappaUp : kappaDown;
    const Vec axis = side == 0 ? N : Vec{-N.x, -N.y, -N.z};
    const double slope = kappa / c;
    const double height = slope >= 0 ? reach : std::min(reach, r0 / -slope);
    // (Not clipped to the reach: the box of the two discs holds the cone
    // only while its radius is linear in h; noPointIn clips to the ball's box.)
    const double r1 = std::max(0.0, r0 + slope * height);
    if (!noPointIn(P, axis, height, r0, r1, dir, n, reach, slack)) return false;
  }
  return true;
}

}  // namespace isoz::levelset
