#include "surface_topology.h"

#include <algorithm>
#include <numeric>

namespace isoz::bench {

namespace {

std::uint32_t root(std::vector<std::uint32_t>& parent, std::uint32_t v) {
  while (parent[v] != v) v = parent[v] = parent[parent[v]];  // path halving
  return v;
}

}  // namespace

SurfaceTopology topologyOf(std::size_t vertexCount, const std::vector<std::array<std::uint32_t, 3>>& triangles) {
  std::vector<std::uint32_t> parent(vertexCount);
  std::iota(parent.begin(), parent.end(), 0u);
  std::vector<bool> used(vertexCount, false);
  std::vector<std::uint64_t> edges;
  edges.reserve(3 * triangles.size());
  for (const auto& t : triangles) {
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t a = t[i], b = t[(i + 1) % 3];
      used[a] = true;
      edges.push_back(std::uint64_t(std::min(a, b)) << 32 | std::max(a, b));
      const std::uint32_t ra = root(parent, a), rb = root(parent, b);
      if (ra != rb) parent[ra] = rb;
    }
  }
  std::sort(edges.begin(), edges.end());
  const auto edgeCount = std::size_t(std::unique(edges.begin(), edges.end()) - edges.begin());
  SurfaceTopology out;
  std::size_t vertices = 0;
  for (std::uint32_t v = 0; v < vertexCount; ++v) {
    if (!used[v]) continue;
    ++vertices;
    if (root(parent, v) == v) ++out.surfaces;
  }
  out.euler = long(vertices) - long(edgeCount) + long(triangles.size());
  return out;
}

}  // namespace isoz::bench
