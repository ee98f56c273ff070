// Test support for isoz_openmesh: small polygon meshes built in code, with
// counts that follow from their construction.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>

#include "isoz/core/mesh/polygon_mesh.h"

namespace isoz::test {

// Appends `part` to `mesh` (vertex indices shifted).
inline void append(PolygonMesh& mesh, const PolygonMesh& part) {
  const auto base = std::uint32_t(mesh.vertexCount());
  mesh.positions.insert(mesh.positions.end(), part.positions.begin(), part.positions.end());
  for (std::size_t f = 0; f < part.faceCount(); ++f) {
    std::uint32_t v[16];
    for (std::size_t k = 0; k < part.faceSize(f); ++k) v[k] = part.face(f)[k] + base;
    mesh.addFace(v, part.faceSize(f));
  }
}

// Axis-aligned cube [o, o + size]^3: 8 vertices (index x + 2y + 4z), 6 quads,
// counter-clockwise seen from outside.
inline PolygonMesh cube(double size = 1, Vec3 o = {0, 0, 0}) {
  PolygonMesh m;
  for (int i = 0; i < 8; ++i)
    m.addVertex({o[0] + size * (i & 1), o[1] + size * ((i >> 1) & 1), o[2] + size * ((i >> 2) & 1)});
  m.addFace({0, 2, 3, 1});  // -z
  m.addFace({4, 5, 7, 6});  // +z
  m.addFace({0, 1, 5, 4});  // -y
  m.addFace({2, 6, 7, 3});  // +y
  m.addFace({0, 4, 6, 2});  // -x
  m.addFace({1, 3, 7, 5});  // +x
  return m;
}

// Torus around the z axis as an n x m grid of quads (n around the axis, m
// around the tube), outward counter-clockwise: V = nm, E = 2nm, F = nm.
inline PolygonMesh torusGrid(int n, int m, double R = 3, double r = 1) {
  const double pi = std::acos(-1.0);
  PolygonMesh t;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double u = 2 * pi * i / n, v = 2 * pi * j / m;
      t.addVertex({(R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v)});
    }
  auto id = [&](int i, int j) { return std::uint32_t(((i % n) * m) + (j % m)); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) t.addFace({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  return t;
}

// Flat n x m grid of unit quads in the z = 0 plane, facing +z:
// V = (n+1)(m+1), F = nm, E = n(m+1) + m(n+1), boundary edges = 2(n+m).
inline PolygonMesh gridPatch(int n, int m) {
  PolygonMesh g;
  for (int j = 0; j <= m; ++j)
    for (int i = 0; i <= n; ++i) g.addVertex({double(i), double(j), 0});
  auto id = [&](int i, int j) { return std::uint32_t(j * (n + 1) + i); };
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) g.addFace({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  return g;
}

// Two triangles that share only vertex 0.
inline PolygonMesh bowtie() {
  PolygonMesh b;
  b.addVertex({0, 0, 0});
  b.addVertex({1, 1, 0});
  b.addVertex({1, -1, 0});
  b.addVertex({-1, -1, 0});
  b.addVertex({-1, 1, 0});
  b.addFace({0, 2, 1});
  b.addFace({0, 4, 3});
  return b;
}

// Four triangles (0, 1, apex) around the edge 0-1: one edge used four times.
inline PolygonMesh fourFacesOnAnEdge() {
  PolygonMesh m;
  m.addVertex({0, 0, 0});
  m.addVertex({0, 0, 1});
  m.addVertex({1, 0, 0.5});
  m.addVertex({0, 1, 0.5});
  m.addVertex({-1, 0, 0.5});
  m.addVertex({0, -1, 0.5});
  for (std::uint32_t apex = 2; apex < 6; ++apex) m.addFace({0, 1, apex});
  return m;
}

// Moebius strip of n quads: non-orientable, one boundary loop of 2n edges.
inline PolygonMesh moebius(int n) {
  const double pi = std::acos(-1.0);
  PolygonMesh s;
  for (int i = 0; i < n; ++i)
    for (int side = -1; side <= 1; side += 2) {
      const double u = 2 * pi * i / n, w = 0.5 * side;
      s.addVertex(
          {(2 + w * std::cos(u / 2)) * std::cos(u), (2 + w * std::cos(u / 2)) * std::sin(u), w * std::sin(u / 2)});
    }
  for (int i = 0; i < n; ++i) {
    const std::uint32_t a0 = 2 * i, a1 = 2 * i + 1;
    // After a full turn the strip comes back with its sides swapped.
    const bool last = i == n - 1;
    const std::uint32_t b0 = last ? 1 : 2 * (i + 1), b1 = last ? 0 : 2 * (i + 1) + 1;
    s.addFace({a0, b0, b1, a1});
  }
  return s;
}

// A mesh with every face reversed.
inline PolygonMesh reversed(const PolygonMesh& mesh) {
  PolygonMesh r;
  r.positions = mesh.positions;
  for (std::size_t f = 0; f < mesh.faceCount(); ++f) {
    std::uint32_t v[16];
    const std::size_t n = mesh.faceSize(f);
    for (std::size_t k = 0; k < n; ++k) v[k] = mesh.face(f)[n - 1 - k];
    r.addFace(v, n);
  }
  return r;
}

inline std::string sharedMesh(const std::string& name) { return std::string(ISOZ_SHARED_DATA) + "/meshes/" + name; }

}  // namespace isoz::test
