// Test support for isoz_metrics: explicit meshes with known geometry.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <utility>

#include "isoz/core/mesh/polygon_mesh.h"

namespace isoz::test {

// Icosphere: the icosahedron, `level` times split 1:4 with the edge midpoints
// pushed out to the sphere. Every vertex lies on the sphere of radius r.
inline PolygonMesh icosphere(int level, double r, const Vec3& center = {0, 0, 0}) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Vec3> p = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<std::uint32_t, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                                 {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                                 {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                                 {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  auto normalize = [](Vec3 v) {
    const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    return Vec3{v[0] / n, v[1] / n, v[2] / n};
  };
  for (Vec3& v : p) v = normalize(v);
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
    auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      p.push_back(normalize({p[a][0] + p[b][0], p[a][1] + p[b][1], p[a][2] + p[b][2]}));
      return mid[key] = std::uint32_t(p.size() - 1);
    };
    std::vector<std::array<std::uint32_t, 3>> g;
    for (auto& tri : f) {
      const std::uint32_t a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]), c = midpoint(tri[2], tri[0]);
      g.push_back({tri[0], a, c});
      g.push_back({tri[1], b, a});
      g.push_back({tri[2], c, b});
      g.push_back({a, b, c});
    }
    f.swap(g);
  }
  PolygonMesh m;
  for (const Vec3& v : p) m.addVertex({center[0] + r * v[0], center[1] + r * v[1], center[2] + r * v[2]});
  for (auto& tri : f) m.addFace({tri[0], tri[1], tri[2]});
  return m;
}

// The box [lo, lo + size]³ with each face split into k × k quads (outward,
// counter-clockwise). Vertices on the box's edges are shared.
inline PolygonMesh gridCube(int k, const Vec3& lo = {0, 0, 0}, double size = 1) {
  PolygonMesh m;
  std::map<std::array<int, 3>, std::uint32_t> index;
  auto vertex = [&](std::array<int, 3> c) {
    auto it = index.find(c);
    if (it != index.end()) return it->second;
    return index[c] = m.addVertex({lo[0] + size * c[0] / k, lo[1] + size * c[1] / k, lo[2] + size * c[2] / k});
  };
  // For axis a and side s, the face's two in-plane axes u, v with u × v = ±a.
  for (int a = 0; a < 3; ++a)
    for (int s = 0; s < 2; ++s) {
      int u = (a + 1) % 3, v = (a + 2) % 3;
      if (s == 0) std::swap(u, v);
      for (int i = 0; i < k; ++i)
        for (int j = 0; j < k; ++j) {
          std::uint32_t q[4];
          const int di[4] = {0, 1, 1, 0}, dj[4] = {0, 0, 1, 1};
          for (int c = 0; c < 4; ++c) {
            std::array<int, 3> g{};
            g[a] = s * k;
            g[u] = i + di[c];
            g[v] = j + dj[c];
            q[c] = vertex(g);
          }
          m.addFace(q, 4);
        }
    }
  return m;
}

// A height field z = h(x, y) over [0, 1]² as n × n quads (non-planar in general).
inline PolygonMesh heightField(int n, const std::function<double(double, double)>& h) {
  PolygonMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.addVertex({double(i) / n, double(j) / n, h(double(i) / n, double(j) / n)});
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const std::uint32_t a = j * (n + 1) + i;
      m.addFace({a, a + 1, a + n + 2, a + n + 1});
    }
  return m;
}

inline PolygonMesh transformed(PolygonMesh m, const std::function<Vec3(const Vec3&)>& f) {
  for (Vec3& p : m.positions) p = f(p);
  return m;
}

// Rotation about the axis (1, 2, 3) / |.| by angle (Rodrigues).
inline Vec3 rotate(const Vec3& p, double angle) {
  const double n = std::sqrt(14.0), k[3] = {1 / n, 2 / n, 3 / n};
  const double c = std::cos(angle), s = std::sin(angle), d = k[0] * p[0] + k[1] * p[1] + k[2] * p[2];
  const Vec3 kx{k[1] * p[2] - k[2] * p[1], k[2] * p[0] - k[0] * p[2], k[0] * p[1] - k[1] * p[0]};
  Vec3 r;
  for (int i = 0; i < 3; ++i) r[i] = p[i] * c + kx[i] * s + k[i] * d * (1 - c);
  return r;
}

}  // namespace isoz::test
