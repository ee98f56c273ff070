// Each triangle's neighbours across its three edges, found once for a whole
// piece from the vertices' triangle rings (narrow_band.cpp's edge scan).
//
// The band's edge scan needs, for every edge, the triangles that hold it:
// the lowest of them scans the edge's wedge, bounded by all of them. Found
// by a search of one vertex's ring from each of an edge's triangles, that
// search's loads were the hottest part of the edges. Here each edge is met
// once, at its lower-numbered vertex, in one pass over the rings.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace isoz::levelset {

// EdgeNeighbours::across[t][k]: edge k of triangle t runs from its vertex k
// to its vertex (k + 1) % 3.
struct EdgeNeighbours {
  // No other triangle holds the edge (a boundary edge).
  static constexpr std::uint32_t kBoundary = 0xffffffffu;
  // Not a plain edge of two triangles: three or more half-edges, or two of
  // one triangle (a repeated vertex), or a degenerate edge (both ends one
  // vertex). Whoever needs the edge's triangles searches the ring then.
  static constexpr std::uint32_t kIrregular = 0xfffffffeu;
  std::vector<std::array<std::uint32_t, 3>> across;  // the one other triangle, kBoundary or kIrregular
};

// ringStart/ring: each vertex v's triangles are ring[ringStart[v],
// ringStart[v + 1]) (a triangle listed once per corner at v); triangles:
// each triangle's vertices. Runs in parallel over the vertices; each edge is
// written by the thread of its lower vertex only.
EdgeNeighbours edgeNeighbours(const std::vector<std::uint32_t>& ringStart, const std::vector<std::uint32_t>& ring,
                              const std::vector<std::array<std::uint32_t, 3>>& triangles);

}  // namespace isoz::levelset
