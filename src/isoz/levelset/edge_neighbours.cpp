#include "isoz/levelset/edge_neighbours.h"

#include <algorithm>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace isoz::levelset {
namespace {

// One half-edge from the vertex being visited to a higher vertex.
struct HalfEdge {
  std::uint32_t to, triangle, slot;
};

}  // namespace

EdgeNeighbours edgeNeighbours(const std::vector<std::uint32_t>& ringStart, const std::vector<std::uint32_t>& ring,
                              const std::vector<std::array<std::uint32_t, 3>>& triangles) {
  EdgeNeighbours out;
  out.across.resize(triangles.size());
  // Degenerate edges (both ends one vertex) are visited by no vertex below.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, triangles.size(), 65536),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t t = r.begin(); t != r.end(); ++t)
                        for (int k = 0; k < 3; ++k)
                          if (triangles[t][std::size_t(k)] == triangles[t][std::size_t((k + 1) % 3)])
                            out.across[t][std::size_t(k)] = EdgeNeighbours::kIrregular;
                    });
  const std::size_t vertices = ringStart.empty() ? 0 : ringStart.size() - 1;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, vertices, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
    std::vector<HalfEdge> edges;  // the visited vertex's half-edges to higher vertices (about 6)
    for (std::size_t v = r.begin(); v != r.end(); ++v) {
      edges.clear();
      for (std::uint32_t i = ringStart[v]; i < ringStart[v + 1]; ++i) {
        const std::uint32_t f = ring[i];
        for (std::uint32_t k = 0; k < 3; ++k) {
          const std::uint32_t a = triangles[f][k], b = triangles[f][(k + 1) % 3];
          if (a == b || std::min(a, b) != v) continue;
          edges.push_back({std::max(a, b), f, k});
        }
      }
      // By the far vertex: each group is one edge's half-edges. (A triangle
      // listed twice in the ring, at two corners, gives its half-edges
      // twice: irregular, as it is.)
      std::sort(edges.begin(), edges.end(), [](const HalfEdge& x, const HalfEdge& y) { return x.to < y.to; });
      for (std::size_t g = 0; g < edges.size();) {
        std::size_t e = g + 1;
        while (e < edges.size() && edges[e].to == edges[g].to) ++e;
        if (e - g == 1) {
          out.across[edges[g].triangle][edges[g].slot] = EdgeNeighbours::kBoundary;
        } else if (e - g == 2 && edges[g].triangle != edges[g + 1].triangle) {
          out.across[edges[g].triangle][edges[g].slot] = edges[g + 1].triangle;
          out.across[edges[g + 1].triangle][edges[g + 1].slot] = edges[g].triangle;
        } else {
          for (std::size_t i = g; i < e; ++i) out.across[edges[i].triangle][edges[i].slot] = EdgeNeighbours::kIrregular;
        }
        g = e;
      }
    }
  });
  return out;
}

}  // namespace isoz::levelset
