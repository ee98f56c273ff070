// The distance from a point to a triangle by brute force, for the band
// tests: the plane's foot if it falls inside, else the nearest of the three
// edges (independent of narrow_band.cpp's Voronoi regions).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

namespace isoz::test {

template <typename P>
double pointTriangleDistance(const std::array<double, 3>& p, const P& a, const P& b, const P& c) {
  auto sub = [](auto u, auto v) { return std::array<double, 3>{u[0] - v[0], u[1] - v[1], u[2] - v[2]}; };
  auto dot = [](auto u, auto v) { return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]; };
  auto toD = [](const P& f) { return std::array<double, 3>{double(f[0]), double(f[1]), double(f[2])}; };
  const std::array<double, 3> A = toD(a), B = toD(b), C = toD(c);
  auto segment = [&](const std::array<double, 3>& u, const std::array<double, 3>& v) {
    const auto d = sub(v, u);
    const double len2 = dot(d, d);
    const double t = len2 > 0 ? std::clamp(dot(sub(p, u), d) / len2, 0.0, 1.0) : 0.0;
    const std::array<double, 3> q{u[0] + t * d[0], u[1] + t * d[1], u[2] + t * d[2]};
    return std::sqrt(dot(sub(p, q), sub(p, q)));
  };
  double best = std::min({segment(A, B), segment(B, C), segment(C, A)});
  const auto e1 = sub(B, A), e2 = sub(C, A);
  const std::array<double, 3> n{e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                                e1[0] * e2[1] - e1[1] * e2[0]};
  const double n2 = dot(n, n);
  if (n2 > 0) {
    const double h = dot(sub(p, A), n) / n2;
    const std::array<double, 3> f{p[0] - h * n[0], p[1] - h * n[1], p[2] - h * n[2]};
    // Inside when the three sub-triangles agree in orientation with n.
    auto side = [&](const std::array<double, 3>& u, const std::array<double, 3>& v) {
      const auto x = sub(v, u), y = sub(f, u);
      const std::array<double, 3> c2{x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]};
      return dot(c2, n) >= 0;
    };
    if (side(A, B) && side(B, C) && side(C, A)) best = std::min(best, std::fabs(h) * std::sqrt(n2));
  }
  return best;
}

}  // namespace isoz::test
