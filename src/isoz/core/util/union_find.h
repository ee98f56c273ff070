// Union-find over dense indices, with path halving: components of vertex
// fans (core/mesh/vertex_split.cpp) and of a mesh's faces (input/mesh_classify.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <numeric>
#include <vector>

namespace isoz {

struct UnionFind {
  std::vector<std::uint32_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) { parent[find(a)] = find(b); }
};

}  // namespace isoz
