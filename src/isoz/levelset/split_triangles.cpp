#include "isoz/levelset/split_triangles.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace isoz::levelset {
namespace {

float extent(const std::array<float, 3>& p, const std::array<float, 3>& q) {
  return std::max({std::fabs(p[0] - q[0]), std::fabs(p[1] - q[1]), std::fabs(p[2] - q[2])});
}

float lengthSquared(const std::array<float, 3>& p, const std::array<float, 3>& q) {
  const float x = p[0] - q[0], y = p[1] - q[1], z = p[2] - q[2];
  return x * x + y * y + z * z;
}

std::uint64_t edgeKey(std::uint32_t a, std::uint32_t b) {
  return a < b ? (std::uint64_t(a) << 32) | b : (std::uint64_t(b) << 32) | a;
}

}  // namespace

void splitWideTriangles(std::vector<std::array<float, 3>>& points, std::vector<std::array<std::uint32_t, 3>>& triangles,
                        float maxExtent, std::size_t maxTriangles) {
  using Tri = std::array<std::uint32_t, 3>;
  auto wide = [&](std::uint32_t a, std::uint32_t b) { return a != b && extent(points[a], points[b]) > maxExtent; };
  // Refused before any is cut: a triangle k halvings too wide becomes at
  // most 4^k (a hostile prefix's few huge cells would otherwise fill memory first).
  double bound = 0;
  bool anyWide = false;
  for (const Tri& t : triangles) {
    const float e = std::max(
        {extent(points[t[0]], points[t[1]]), extent(points[t[1]], points[t[2]]), extent(points[t[2]], points[t[0]])});
    anyWide = anyWide || e > maxExtent;
    bound += e > maxExtent ? std::pow(4.0, std::ceil(std::log2(double(e) / double(maxExtent)))) : 1.0;
  }
  if (bound > double(maxTriangles))
    throw std::length_error("the level set's band would need about " + std::to_string(std::llround(bound)) +
                            " triangles, more than " + std::to_string(maxTriangles) +
                            " (a coarse prefix of a very large domain)");
  if (!anyWide) return;  // a whole decode's fine cells: no second pass to find that nothing is cut
  for (;;) {
    // The midpoint of every wide edge, made once for both its triangles:
    // (p + q) / 2 rounds the same whichever end comes first.
    std::unordered_map<std::uint64_t, std::uint32_t> mid;
    for (const Tri& t : triangles)
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t a = t[std::size_t(k)], b = t[std::size_t((k + 1) % 3)];
        if (!wide(a, b) || mid.count(edgeKey(a, b))) continue;
        if (points.size() >= std::size_t(UINT32_MAX))
          throw std::length_error("the level set's band needs more than 2^32 points");
        const std::array<float, 3>& p = points[a];
        const std::array<float, 3>& q = points[b];
        mid.emplace(edgeKey(a, b), std::uint32_t(points.size()));
        points.push_back({(p[0] + q[0]) * 0.5f, (p[1] + q[1]) * 0.5f, (p[2] + q[2]) * 0.5f});
      }
    if (mid.empty()) return;
    std::vector<Tri> out;
    out.reserve(triangles.size() + 3 * mid.size());
    for (const Tri& t : triangles) {
      std::uint32_t m[3];
      int cuts = 0, first = -1, uncut = -1;
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t a = t[std::size_t(k)], b = t[std::size_t((k + 1) % 3)];
        const bool cut = wide(a, b);
        m[k] = cut ? mid.at(edgeKey(a, b)) : UINT32_MAX;
        if (cut)
          ++cuts, first = first < 0 ? k : first;
        else
          uncut = k;
      }
      // Rotated so that edge 0 (a b) is the cut one (one cut) or edge 2 (c a) the uncut one (two).
      const int r = cuts == 1 ? first : cuts == 2 ? (uncut + 1) % 3 : 0;
      const std::uint32_t a = t[std::size_t(r)], b = t[std::size_t((r + 1) % 3)], c = t[std::size_t((r + 2) % 3)];
      const std::uint32_t ab = m[r], bc = m[(r + 1) % 3], ca = m[(r + 2) % 3];
      switch (cuts) {
        case 0:
          out.push_back(t);
          break;
        case 1:
          out.push_back({a, ab, c}), out.push_back({ab, b, c});
          break;
        case 2:
          out.push_back({ab, b, bc});
          // The quad a ab bc c, along its shorter diagonal.
          if (lengthSquared(points[a], points[bc]) <= lengthSquared(points[ab], points[c]))
            out.push_back({a, ab, bc}), out.push_back({a, bc, c});
          else
            out.push_back({a, ab, c}), out.push_back({ab, bc, c});
          break;
        default:
          out.push_back({a, ab, ca}), out.push_back({ab, b, bc}), out.push_back({bc, c, ca}),
              out.push_back({ab, bc, ca});
      }
    }
    if (out.size() > maxTriangles)  // not reached when the bound above holds
      throw std::length_error("the level set's band needs more than " + std::to_string(maxTriangles) + " triangles");
    triangles = std::move(out);
  }
}

}  // namespace isoz::levelset
