// Exact (double precision) closest point on a triangle, after Ericson,
// "Real-Time Collision Detection" (2005), 5.1.5: Voronoi regions of the
// vertices and edges first, the interior last. Degenerate triangles (zero
// area, the interior case unreachable in exact arithmetic) fall back to the
// closest point on the three edges.
#pragma once

#include <cmath>

#include "isoz/core/mesh/polygon_mesh.h"

namespace isoz::metrics {

inline Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline Vec3 madd(const Vec3& a, double s, const Vec3& d) { return {a[0] + s * d[0], a[1] + s * d[1], a[2] + s * d[2]}; }
inline double distance2(const Vec3& a, const Vec3& b) {
  const Vec3 d = sub(a, b);
  return dot(d, d);
}

// Closest point to p on segment ab.
inline Vec3 closestPointOnSegment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = sub(b, a);
  const double len2 = dot(ab, ab);
  if (!(len2 > 0)) return a;
  double t = dot(sub(p, a), ab) / len2;
  t = t < 0 ? 0 : (t > 1 ? 1 : t);
  return madd(a, t, ab);
}

inline Vec3 closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = sub(b, a), ac = sub(c, a), ap = sub(p, a);
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = sub(p, b);
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return madd(a, d1 / (d1 - d3), ab);
  const Vec3 cp = sub(p, c);
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return madd(a, d2 / (d2 - d6), ac);
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return madd(b, (d4 - d3) / ((d4 - d3) + (d5 - d6)), sub(c, b));
  const double denom = va + vb + vc;
  if (!(denom > 0) || !std::isfinite(denom)) {
    // Degenerate (or numerically so): the nearest of the three edges.
    const Vec3 e[3] = {closestPointOnSegment(p, a, b), closestPointOnSegment(p, b, c), closestPointOnSegment(p, c, a)};
    int best = 0;
    for (int i = 1; i < 3; ++i)
      if (distance2(p, e[i]) < distance2(p, e[best])) best = i;
    return e[best];
  }
  const double v = vb / denom, w = vc / denom;
  return madd(madd(a, v, ab), w, ac);
}

}  // namespace isoz::metrics
