#include "isoz/core/mesh/vertex_split.h"

#include <algorithm>

#include "isoz/core/util/union_find.h"

namespace isoz {

std::size_t splitNonManifoldVertices(PolygonMesh& mesh, std::vector<std::uint32_t>* copyOf) {
  // Corners grouped by vertex (counting sort); corner c is faceVertices[c].
  const std::size_t nv = mesh.vertexCount(), nc = mesh.faceVertices.size();
  std::vector<std::uint32_t> faceOf(nc);
  for (std::size_t f = 0; f < mesh.faceCount(); ++f)
    for (std::uint32_t c = mesh.faceStart[f]; c < mesh.faceStart[f + 1]; ++c) faceOf[c] = std::uint32_t(f);
  std::vector<std::uint32_t> start(nv + 1, 0), corners(nc);
  for (std::uint32_t v : mesh.faceVertices) ++start[v + 1];
  for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t c = 0; c < nc; ++c) corners[fill[mesh.faceVertices[c]]++] = std::uint32_t(c);
  }
  auto neighbours = [&](std::uint32_t c, std::uint32_t& prev, std::uint32_t& next) {
    const std::uint32_t f = faceOf[c], b = mesh.faceStart[f], n = mesh.faceStart[f + 1] - b;
    const std::uint32_t i = c - b;
    prev = mesh.faceVertices[b + (i + n - 1) % n];
    next = mesh.faceVertices[b + (i + 1) % n];
  };

  std::size_t added = 0;
  UnionFind groups(nc);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> byOther;  // (other endpoint, corner)
  for (std::size_t v = 0; v < nv; ++v) {
    const std::uint32_t b = start[v], e = start[v + 1];
    if (e - b < 2) continue;
    // Two corners of v are in one fan when their faces share an edge (v, x).
    byOther.clear();
    for (std::uint32_t k = b; k < e; ++k) {
      std::uint32_t prev, next;
      neighbours(corners[k], prev, next);
      byOther.emplace_back(prev, corners[k]);
      byOther.emplace_back(next, corners[k]);
    }
    std::sort(byOther.begin(), byOther.end());
    for (std::size_t i = 0; i + 1 < byOther.size(); ++i)
      if (byOther[i].first == byOther[i + 1].first) {
        // Only an edge with exactly two faces joins fans.
        const bool manifoldEdge = (i + 2 >= byOther.size() || byOther[i + 2].first != byOther[i].first) &&
                                  (i == 0 || byOther[i - 1].first != byOther[i].first);
        if (manifoldEdge) groups.unite(byOther[i].second, byOther[i + 1].second);
      }
    // The fan of the first corner keeps v; every other fan gets a copy.
    const std::uint32_t keep = groups.find(corners[b]);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> copies;  // (fan root, new vertex)
    for (std::uint32_t k = b; k < e; ++k) {
      const std::uint32_t root = groups.find(corners[k]);
      if (root == keep) continue;
      auto it = std::find_if(copies.begin(), copies.end(), [&](const auto& p) { return p.first == root; });
      if (it == copies.end()) {
        copies.emplace_back(root, mesh.addVertex(mesh.positions[v]));
        if (copyOf) copyOf->push_back(std::uint32_t(v));
        ++added;
        it = copies.end() - 1;
      }
      mesh.faceVertices[corners[k]] = it->second;
    }
  }
  return added;
}

}  // namespace isoz
