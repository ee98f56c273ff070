// newellNormal (core/mesh/polygon_mesh.h): the area vector that the renderer's
// shading and the sequence encoder's vertex normals (core/sequence/frame_cost)
// both take, checked against what a polygon's area vector is.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "isoz/core/mesh/polygon_mesh.h"

using namespace isoz;

namespace {

Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec3 minus(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double length(const Vec3& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

// A random orthonormal frame (u, v, u x v) and origin.
struct Plane {
  Vec3 u, v, n, o;
};
Plane randomPlane(std::mt19937& rng) {
  std::normal_distribution<double> g;
  Vec3 a{g(rng), g(rng), g(rng)}, b{g(rng), g(rng), g(rng)};
  const double la = length(a);
  for (double& c : a) c /= la;
  const double d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  for (int k = 0; k < 3; ++k) b[k] -= d * a[k];
  const double lb = length(b);
  for (double& c : b) c /= lb;
  return {a, b, cross(a, b), {10 * g(rng), 10 * g(rng), 10 * g(rng)}};
}

}  // namespace

TEST_CASE("newellNormal of a planar polygon is twice its area along its counter-clockwise normal") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> radius(0.1, 5.0);
  for (int trial = 0; trial < 200; ++trial) {
    const Plane p = randomPlane(rng);
    const int k = 3 + trial % 5;  // triangles to heptagons
    const double r = radius(rng);
    PolygonMesh m;
    std::vector<std::uint32_t> face;
    for (int i = 0; i < k; ++i) {
      const double t = 2 * M_PI * i / k, x = r * std::cos(t), y = r * std::sin(t);
      face.push_back(m.addVertex(
          {p.o[0] + x * p.u[0] + y * p.v[0], p.o[1] + x * p.u[1] + y * p.v[1], p.o[2] + x * p.u[2] + y * p.v[2]}));
    }
    m.addFace(face.data(), face.size());
    std::vector<std::uint32_t> reversed(face.rbegin(), face.rend());
    m.addFace(reversed.data(), reversed.size());

    const double area = 0.5 * k * r * r * std::sin(2 * M_PI / k);  // regular k-gon
    const Vec3 s = newellNormal(m, 0), back = newellNormal(m, 1);
    const double tol = 1e-9 * (1 + area);
    for (int c = 0; c < 3; ++c) {
      CHECK(s[c] == Approx(2 * area * p.n[c]).margin(tol));
      CHECK(back[c] == Approx(-s[c]).margin(tol));  // a clockwise face points the other way
    }
  }
}

TEST_CASE("newellNormal of a triangle is the cross product of its edges, and 0 for a degenerate face") {
  std::mt19937 rng(11);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 100; ++trial) {
    PolygonMesh m;
    const Vec3 a{g(rng), g(rng), g(rng)}, b{g(rng), g(rng), g(rng)}, c{g(rng), g(rng), g(rng)};
    m.addFace({m.addVertex(a), m.addVertex(b), m.addVertex(c)});
    const Vec3 want = cross(minus(b, a), minus(c, a));
    const Vec3 s = newellNormal(m, 0);
    for (int k = 0; k < 3; ++k) CHECK(s[k] == Approx(want[k]).margin(1e-12));
  }
  PolygonMesh line;  // three points on a line: no area
  line.addFace({line.addVertex({0, 0, 0}), line.addVertex({1, 2, 3}), line.addVertex({2, 4, 6})});
  const Vec3 z = newellNormal(line, 0);
  CHECK(length(z) == Approx(0).margin(1e-12));
}
