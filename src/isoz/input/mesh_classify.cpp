#include "isoz/input/mesh_classify.h"

#include <algorithm>
#include <cstring>
#include <numeric>
#include <unordered_map>

#include "isoz/core/util/union_find.h"

namespace isoz::input {
namespace {

struct PointKey {
  std::uint32_t bits[3];
  bool operator==(const PointKey& o) const { return std::memcmp(bits, o.bits, sizeof bits) == 0; }
};
struct PointHash {
  std::size_t operator()(const PointKey& k) const {
    return (std::size_t(k.bits[0]) * 73856093u) ^ (std::size_t(k.bits[1]) * 19349663u) ^
           (std::size_t(k.bits[2]) * 83492791u);
  }
};

}  // namespace

std::string withThousands(std::size_t n) {
  std::string digits = std::to_string(n), out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return out;
}

std::string MeshClass::describe() const {
  std::string s;
  auto add = [&](const std::string& part) { s += (s.empty() ? "" : ", ") + part; };
  auto plural = [](std::size_t n, const char* one, const char* many) {
    return withThousands(n) + " " + (n == 1 ? one : many);
  };
  if (boundaryEdges)
    add("open (" + plural(holes, "hole", "holes") + ", " + plural(boundaryEdges, "boundary edge", "boundary edges") +
        ")");
  if (nonManifoldEdges) add("non-manifold (" + plural(nonManifoldEdges, "edge", "edges") + " on three or more faces)");
  if (inconsistentEdges) add("inconsistently oriented (" + plural(inconsistentEdges, "edge", "edges") + ")");
  if (s.empty()) s = "closed";
  if (components > 1) add(plural(components, "component", "components"));
  return s;
}

MeshClass classifyMesh(const std::vector<std::array<float, 3>>& points,
                       const std::vector<std::array<std::uint32_t, 3>>& triangles,
                       std::vector<std::array<std::uint32_t, 2>>* boundary) {
  // Weld: each position's first vertex stands for all (+0 and -0 are one).
  std::vector<std::uint32_t> weld(points.size());
  std::unordered_map<PointKey, std::uint32_t, PointHash> first;
  first.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    PointKey k;
    for (int a = 0; a < 3; ++a) {
      const float v = points[i][a] == 0.0f ? 0.0f : points[i][a];
      std::memcpy(&k.bits[a], &v, sizeof v);
    }
    weld[i] = first.emplace(k, std::uint32_t(i)).first->second;
  }
  MeshClass c;
  // Every directed edge of a non-degenerate triangle, sorted by its undirected key.
  struct Edge {
    std::uint64_t key;
    std::uint32_t triangle;
    bool forward;  // runs from the smaller vertex to the larger
  };
  std::vector<Edge> edges;
  edges.reserve(triangles.size() * 3);
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const std::uint32_t v[3] = {weld[triangles[t][0]], weld[triangles[t][1]], weld[triangles[t][2]]};
    if (v[0] == v[1] || v[1] == v[2] || v[2] == v[0]) continue;
    ++c.triangles;
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = v[k], b = v[(k + 1) % 3];
      edges.push_back({(std::uint64_t(std::min(a, b)) << 32) | std::max(a, b), std::uint32_t(t), a < b});
    }
  }
  std::sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) { return x.key < y.key; });
  UnionFind pieces(triangles.size()), loops(points.size());
  std::vector<char> onBoundary(points.size(), 0);
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    int forward = 0;
    while (j < edges.size() && edges[j].key == edges[i].key) {
      forward += edges[j].forward ? 1 : -1;
      pieces.unite(edges[i].triangle, edges[j].triangle);
      ++j;
    }
    const std::size_t n = j - i;
    if (n == 1) {
      ++c.boundaryEdges;
      const std::uint32_t a = std::uint32_t(edges[i].key >> 32), b = std::uint32_t(edges[i].key & 0xffffffffu);
      loops.unite(a, b);
      onBoundary[a] = onBoundary[b] = 1;
      if (boundary) boundary->push_back({a, b});
    } else if (n > 2) {
      ++c.nonManifoldEdges;
    } else if (forward != 0) {
      ++c.inconsistentEdges;
    }
    i = j;
  }
  for (std::size_t v = 0; v < points.size(); ++v)
    if (onBoundary[v] && loops.find(std::uint32_t(v)) == v) ++c.holes;
  std::vector<char> seen(triangles.size(), 0);
  for (const Edge& e : edges) {
    const std::uint32_t r = pieces.find(e.triangle);
    if (!seen[r]) seen[r] = 1, ++c.components;
  }
  return c;
}

}  // namespace isoz::input
