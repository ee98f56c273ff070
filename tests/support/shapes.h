// Test support: small synthetic shapes on an integer lattice.
#pragma once

#include <cmath>
#include <cstdint>
#include <memory>
#include <random>

#include "support/implicit_octree.h"

namespace isoz::test {

inline InsideFn sphere(double cx, double cy, double cz, double r) {
  return [=](int x, int y, int z) { return (x - cx) * (x - cx) + (y - cy) * (y - cy) + (z - cz) * (z - cz) <= r * r; };
}
// Torus around the z axis through (cx, cy, cz).
inline InsideFn torus(double cx, double cy, double cz, double R, double r) {
  return [=](int x, int y, int z) {
    double q = std::hypot(x - cx, y - cy) - R;
    return q * q + (z - cz) * (z - cz) <= r * r;
  };
}
// Spherical shell with a ball inside it: three surfaces, nested.
inline InsideFn nestedShells(double c, double r1, double r2, double r3) {
  return [=](int x, int y, int z) {
    double d = std::sqrt((x - c) * (x - c) + (y - c) * (y - c) + (z - c) * (z - c));
    return (d <= r3 && d >= r2) || d <= r1;
  };
}
// Gyroid sheet thickened inside a ball: a surface with many handles.
inline InsideFn gyroid(double c, double radius, double period) {
  return [=](int x, int y, int z) {
    const double k = 2 * M_PI / period;
    double g =
        std::sin(k * x) * std::cos(k * y) + std::sin(k * y) * std::cos(k * z) + std::sin(k * z) * std::cos(k * x);
    double d2 = (x - c) * (x - c) + (y - c) * (y - c) + (z - c) * (z - c);
    return std::fabs(g) < 0.6 && d2 <= radius * radius;
  };
}
inline InsideFn box(int x0, int y0, int z0, int x1, int y1, int z1) {
  return [=](int x, int y, int z) { return x >= x0 && x <= x1 && y >= y0 && y <= y1 && z >= z0 && z <= z1; };
}
// Independent random signs with probability p of inside (a worst case for the coder).
inline InsideFn randomSigns(std::uint32_t seed, double p, int n) {
  auto bits = std::make_shared<std::vector<std::uint8_t>>(std::size_t(n + 1) * (n + 1) * (n + 1));
  std::mt19937 rng(seed);
  std::bernoulli_distribution coin(p);
  for (auto& b : *bits) b = coin(rng);
  return [=](int x, int y, int z) { return (*bits)[(std::size_t(z) * (n + 1) + y) * (n + 1) + x] != 0; };
}

}  // namespace isoz::test
