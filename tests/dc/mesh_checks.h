// Test support: topology of a PolygonMesh by plain counting (no OpenMesh).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <numeric>
#include <string>
#include <tuple>
#include <vector>

#include "isoz/core/mesh/polygon_mesh.h"

namespace isoz::test {

struct MeshTopology {
  std::size_t vertices = 0;  // vertices used by some face
  std::size_t unusedVertices = 0;
  std::size_t edges = 0;  // undirected
  std::size_t faces = 0;
  std::size_t degenerateFaces = 0;      // fewer than 3 vertices, or a vertex twice
  std::size_t boundaryEdges = 0;        // used by one face
  std::size_t overusedEdges = 0;        // used by more than two faces
  std::size_t repeatedHalfEdges = 0;    // a directed edge in two faces: not consistently oriented
  std::size_t nonManifoldVertices = 0;  // faces around the vertex are not one disk
  std::size_t components = 0;
  double volume = 0;  // divergence theorem over fan triangles

  std::int64_t euler() const { return std::int64_t(vertices) - std::int64_t(edges) + std::int64_t(faces); }
  bool watertight() const { return boundaryEdges == 0 && overusedEdges == 0 && degenerateFaces == 0; }
  bool closedOrientedManifold() const {
    return watertight() && repeatedHalfEdges == 0 && nonManifoldVertices == 0 && unusedVertices == 0;
  }
  std::string summary() const {
    return "V=" + std::to_string(vertices) + " E=" + std::to_string(edges) + " F=" + std::to_string(faces) +
           " unused=" + std::to_string(unusedVertices) + " degenerate=" + std::to_string(degenerateFaces) +
           " boundary=" + std::to_string(boundaryEdges) + " overused=" + std::to_string(overusedEdges) +
           " repeatedHalfEdges=" + std::to_string(repeatedHalfEdges) +
           " nonManifoldVertices=" + std::to_string(nonManifoldVertices) + " components=" + std::to_string(components) +
           " volume=" + std::to_string(volume);
  }
};

inline MeshTopology analyze(const PolygonMesh& m) {
  MeshTopology t;
  const std::size_t nv = m.vertexCount();
  t.faces = m.faceCount();
  std::vector<std::uint8_t> used(nv, 0);
  // Directed half-edges (from, to).
  std::vector<std::pair<std::uint32_t, std::uint32_t>> half;
  // Link of each vertex: (vertex, previous, next) per face corner.
  std::vector<std::array<std::uint32_t, 3>> corners;
  std::vector<std::uint32_t> parent(nv);
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](std::uint32_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  for (std::size_t f = 0; f < m.faceCount(); ++f) {
    const std::uint32_t* v = m.face(f);
    const std::size_t n = m.faceSize(f);
    std::vector<std::uint32_t> sorted(v, v + n);
    std::sort(sorted.begin(), sorted.end());
    if (n < 3 || std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) ++t.degenerateFaces;
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint32_t a = v[k], b = v[(k + 1) % n], p = v[(k + n - 1) % n];
      used[a] = 1;
      half.push_back({a, b});
      corners.push_back({a, p, b});
      parent[find(a)] = find(b);
    }
    // Fan triangles from the first vertex.
    for (std::size_t k = 1; k + 1 < n; ++k) {
      const Vec3 &p0 = m.positions[v[0]], &p1 = m.positions[v[k]], &p2 = m.positions[v[k + 1]];
      t.volume += (p0[0] * (p1[1] * p2[2] - p1[2] * p2[1]) - p0[1] * (p1[0] * p2[2] - p1[2] * p2[0]) +
                   p0[2] * (p1[0] * p2[1] - p1[1] * p2[0])) /
                  6.0;
    }
  }
  for (std::size_t v = 0; v < nv; ++v) {
    if (used[v]) {
      ++t.vertices;
      if (find(std::uint32_t(v)) == v) ++t.components;
    } else {
      ++t.unusedVertices;
    }
  }
  // Directed duplicates, then undirected multiplicities.
  std::sort(half.begin(), half.end());
  for (std::size_t i = 1; i < half.size(); ++i) t.repeatedHalfEdges += half[i] == half[i - 1];
  std::vector<std::pair<std::uint32_t, std::uint32_t>> und(half.size());
  for (std::size_t i = 0; i < half.size(); ++i)
    und[i] = {std::min(half[i].first, half[i].second), std::max(half[i].first, half[i].second)};
  std::sort(und.begin(), und.end());
  for (std::size_t i = 0, j; i < und.size(); i = j) {
    for (j = i + 1; j < und.size() && und[j] == und[i]; ++j) {}
    ++t.edges;
    if (j - i == 1) ++t.boundaryEdges;
    if (j - i > 2) ++t.overusedEdges;
  }
  // A vertex is manifold when the (previous, next) pairs of its corners form
  // one cycle: every link vertex has degree two and the link is connected.
  std::sort(corners.begin(), corners.end());
  for (std::size_t i = 0, j; i < corners.size(); i = j) {
    for (j = i + 1; j < corners.size() && corners[j][0] == corners[i][0]; ++j) {}
    std::vector<std::uint32_t> ends;
    for (std::size_t k = i; k < j; ++k) ends.push_back(corners[k][1]), ends.push_back(corners[k][2]);
    std::vector<std::uint32_t> s = ends;
    std::sort(s.begin(), s.end());
    bool ok = true;
    for (std::size_t k = 0; k < s.size(); k += 2)
      ok = ok && k + 1 < s.size() && s[k] == s[k + 1] && (k + 2 >= s.size() || s[k + 2] != s[k]);
    if (ok) {
      // Connected: walk the cycle from the first corner.
      const std::size_t count = j - i;
      std::vector<std::uint8_t> seen(count, 0);
      std::uint32_t from = corners[i][1], at = corners[i][2];
      seen[0] = 1;
      std::size_t visited = 1;
      for (;;) {
        std::size_t next = count;
        for (std::size_t k = 0; k < count; ++k)
          if (!seen[k] && (corners[i + k][1] == at || corners[i + k][2] == at)) {
            next = k;
            break;
          }
        if (next == count) break;
        seen[next] = 1;
        ++visited;
        at = corners[i + next][1] == at ? corners[i + next][2] : corners[i + next][1];
      }
      ok = visited == count && at == from;
    }
    if (!ok) ++t.nonManifoldVertices;
  }
  return t;
}

// Faces as vertex cycles rotated to start at their smallest vertex, sorted:
// equal for two meshes with the same polygons in any order.
inline std::vector<std::vector<std::uint32_t>> canonicalFaces(const PolygonMesh& m) {
  std::vector<std::vector<std::uint32_t>> out;
  for (std::size_t f = 0; f < m.faceCount(); ++f) {
    std::vector<std::uint32_t> v(m.face(f), m.face(f) + m.faceSize(f));
    std::rotate(v.begin(), std::min_element(v.begin(), v.end()), v.end());
    out.push_back(std::move(v));
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace isoz::test
