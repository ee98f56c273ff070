// The exact point-triangle distance, and the Embree-backed index against a
// brute-force minimum over all triangles.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

#include "isoz/metrics/closest_point.h"
#include "isoz/metrics/triangle_index.h"

using namespace isoz;
using namespace isoz::metrics;

namespace {

// Independent reference: the orthogonal projection onto the plane if it falls
// inside the triangle (barycentric coordinates by Cramer's rule), otherwise the
// closest of the three edges. Valid for non-degenerate triangles.
double referenceDistance2(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 e0 = sub(b, a), e1 = sub(c, a), w = sub(p, a);
  const double d00 = dot(e0, e0), d01 = dot(e0, e1), d11 = dot(e1, e1), d20 = dot(w, e0), d21 = dot(w, e1);
  const double det = d00 * d11 - d01 * d01;
  const double v = (d11 * d20 - d01 * d21) / det, u = (d00 * d21 - d01 * d20) / det;
  if (v >= 0 && u >= 0 && u + v <= 1) return distance2(p, madd(madd(a, v, e0), u, e1));
  return std::min({distance2(p, closestPointOnSegment(p, a, b)), distance2(p, closestPointOnSegment(p, b, c)),
                   distance2(p, closestPointOnSegment(p, c, a))});
}

Vec3 randomPoint(std::mt19937& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  return {u(rng), u(rng), u(rng)};
}

}  // namespace

TEST_CASE("closest point on a triangle matches the projection-or-edges reference", "[metrics]") {
  std::mt19937 rng(7);
  for (int i = 0; i < 20000; ++i) {
    const Vec3 a = randomPoint(rng, -1, 1), b = randomPoint(rng, -1, 1), c = randomPoint(rng, -1, 1);
    const Vec3 p = randomPoint(rng, -2, 2);
    const Vec3 q = closestPointOnTriangle(p, a, b, c);
    // q lies on the triangle: its distance to the triangle is zero (to rounding).
    REQUIRE(referenceDistance2(q, a, b, c) <= 1e-24);
    const double ref = referenceDistance2(p, a, b, c);
    REQUIRE(distance2(p, q) == Approx(ref).epsilon(1e-9).margin(1e-24));
  }
}

TEST_CASE("closest point on degenerate triangles is the closest point of their segments", "[metrics]") {
  const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{2, 0, 0}, p{0.5, 1, 0}, far{3, 1, 0};
  CHECK(distance2(p, closestPointOnTriangle(p, a, b, c)) == Approx(1.0));
  CHECK(distance2(far, closestPointOnTriangle(far, a, b, c)) == Approx(2.0));
  CHECK(distance2(far, closestPointOnTriangle(far, a, a, a)) == Approx(10.0));
  const Vec3 q = closestPointOnTriangle(p, c, a, b);
  CHECK(std::isfinite(q[0]));
  CHECK(distance2(p, q) == Approx(1.0));
}

TEST_CASE("the triangle index finds the exact closest triangle", "[metrics]") {
  std::mt19937 rng(11);
  std::vector<Vec3> positions;
  std::vector<Triangle> triangles;
  std::uniform_real_distribution<double> small(-0.05, 0.05);
  // A soup of 3000 small triangles, some of them slivers, in a box far from
  // the origin (float rounding of coordinates matters there).
  const Vec3 offset{1000, -2000, 500};
  for (std::uint32_t i = 0; i < 3000; ++i) {
    const Vec3 c = madd(offset, 1, randomPoint(rng, 0, 10));
    const Vec3 d1{small(rng), small(rng), small(rng)};
    const Vec3 d2 = i % 5 ? Vec3{small(rng), small(rng), small(rng)} : Vec3{2 * d1[0], 2 * d1[1], 2 * d1[2] + 1e-9};
    positions.push_back(c);
    positions.push_back(madd(c, 1, d1));
    positions.push_back(madd(c, 1, d2));
    triangles.push_back({3 * i, 3 * i + 1, 3 * i + 2});
  }
  const Vec3 origin{offset[0] + 5, offset[1] + 5, offset[2] + 5};
  const TriangleIndex index(positions, triangles, origin, 40);
  for (int i = 0; i < 3000; ++i) {
    const Vec3 q = madd(offset, 1, randomPoint(rng, -5, 15));
    double best = std::numeric_limits<double>::infinity();
    for (const Triangle& t : triangles)
      best = std::min(best, distance2(q, closestPointOnTriangle(q, positions[t[0]], positions[t[1]], positions[t[2]])));
    const TriangleIndex::Hit h = index.closest(q);
    REQUIRE(h.distance2 == best);
    REQUIRE(distance2(q, h.point) == best);
    // With a hint (any point on the surface) the answer is the same.
    const Vec3 hint = positions[3 * (i % triangles.size()) + 1];
    REQUIRE(index.closest(q, &hint).distance2 == best);
    REQUIRE(index.closest(q, &h.point).distance2 == best);
  }
}
