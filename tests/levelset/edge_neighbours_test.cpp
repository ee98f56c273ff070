// Each triangle's neighbours across its edges (edge_neighbours.h) against a
// search of every triangle, on a sheet with a boundary, a fin on one edge
// (three triangles), a triangle with a repeated vertex and a doubled triangle.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "isoz/levelset/edge_neighbours.h"

using namespace isoz::levelset;

namespace {

using Triangles = std::vector<std::array<std::uint32_t, 3>>;

// What across[t][k] must be, from every half-edge of every triangle.
std::uint32_t expectedAcross(const Triangles& tris, std::size_t t, int k) {
  const std::uint32_t a = tris[t][std::size_t(k)], b = tris[t][std::size_t((k + 1) % 3)];
  if (a == b) return EdgeNeighbours::kIrregular;
  std::vector<std::uint32_t> holders;  // one entry per half-edge on {a, b}
  for (std::size_t f = 0; f < tris.size(); ++f)
    for (int j = 0; j < 3; ++j) {
      const std::uint32_t p = tris[f][std::size_t(j)], q = tris[f][std::size_t((j + 1) % 3)];
      if ((p == a && q == b) || (p == b && q == a)) holders.push_back(std::uint32_t(f));
    }
  if (holders.size() == 1) return EdgeNeighbours::kBoundary;
  if (holders.size() == 2 && holders[0] != holders[1]) return holders[0] == t ? holders[1] : holders[0];
  return EdgeNeighbours::kIrregular;
}

}  // namespace

TEST_CASE("each triangle's neighbours across its edges are the other triangle that holds the edge",
          "[levelset][output]") {
  // A 6 x 5 sheet of vertices (y * 6 + x), two triangles a square, windings mixed.
  Triangles tris;
  for (std::uint32_t y = 0; y < 4; ++y)
    for (std::uint32_t x = 0; x < 5; ++x) {
      const std::uint32_t v = y * 6 + x;
      if ((x + y) % 2)
        tris.push_back({v, v + 1, v + 7}), tris.push_back({v, v + 7, v + 6});
      else
        tris.push_back({v + 1, v, v + 7}), tris.push_back({v + 6, v + 7, v});
    }
  const std::uint32_t extra = 30;
  tris.push_back({7, 8, extra});  // a fin: edge 7-8 now has three triangles
  tris.push_back({14, 14, 15});   // a repeated vertex
  tris.push_back({20, 21, 27});   // this one twice
  tris.push_back({21, 20, 27});
  tris.push_back({2, 3, 9}), tris.push_back({2, 3, 9});  // the same triangle twice
  std::vector<std::uint32_t> ringStart(extra + 2, 0), ring;
  for (const auto& t : tris)
    for (std::uint32_t v : t) ++ringStart[v + 1];
  for (std::size_t v = 0; v + 1 < ringStart.size(); ++v) ringStart[v + 1] += ringStart[v];
  ring.resize(3 * tris.size());
  std::vector<std::uint32_t> fill(ringStart.begin(), ringStart.end() - 1);
  for (std::size_t t = 0; t < tris.size(); ++t)
    for (std::uint32_t v : tris[t]) ring[fill[v]++] = std::uint32_t(t);

  const EdgeNeighbours edges = edgeNeighbours(ringStart, ring, tris);
  REQUIRE(edges.across.size() == tris.size());
  std::size_t boundary = 0, irregular = 0, inner = 0, wrong = 0;
  for (std::size_t t = 0; t < tris.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t want = expectedAcross(tris, t, k), got = edges.across[t][std::size_t(k)];
      wrong += got != want;
      boundary += want == EdgeNeighbours::kBoundary;
      irregular += want == EdgeNeighbours::kIrregular;
      inner += want < EdgeNeighbours::kIrregular;
    }
  INFO(inner << " inner half-edges, " << boundary << " boundary, " << irregular << " irregular");
  CHECK(wrong == 0);
  // Every kind is exercised.
  CHECK(inner > 50);
  CHECK(boundary > 10);
  CHECK(irregular >= 10);
}
