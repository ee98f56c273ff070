#include <catch2/catch.hpp>

#include <set>
#include <tuple>

#include "dc/dc_cases.h"
#include "isoz/core/mesh/sign_topology.h"

using namespace isoz;
using namespace isoz::test;

namespace {

InsideFn points(std::set<std::tuple<int, int, int>> pts) {
  return [pts](int x, int y, int z) { return pts.count({x, y, z}) > 0; };
}

}  // namespace

TEST_CASE("per-cell groups and loops on hand-checked patterns", "[topology]") {
  CHECK(cellInsideGroups(0) == 0);
  CHECK(cellLoopCount(0) == 0);
  CHECK(cellLoopCount(0xFF) == 0);
  CHECK(cellLoopCount(0x01) == 1);
  // Corners 0 and 3: diagonal on face z = 0, apart.
  CHECK(cellInsideGroups(0x09) == 2);
  CHECK(cellOutsideGroups(0x09) == 1);
  CHECK(cellLoopCount(0x09) == 2);
  // Their complement: outside corners 0, 3 joined across the ambiguous face.
  CHECK(cellOutsideGroups(0xF6) == 1);
  CHECK(cellLoopCount(0xF6) == 1);
  // Opposite corners 0, 7 outside: not 18-adjacent, two loops, no tunnel.
  CHECK(cellOutsideGroups(0x7E) == 2);
  CHECK(cellInsideGroups(0x7E) == 1);
  CHECK(cellLoopCount(0x7E) == 2);
}

TEST_CASE("Euler characteristic of hand-made sign fields", "[topology]") {
  struct Hand {
    const char* name;
    InsideFn inside;
    std::int64_t chi;
    std::size_t surfaces;
  };
  const std::vector<Hand> hands = {
      {"one point", points({{5, 5, 5}}), 1, 1},
      {"two points diagonal on a face: apart", points({{5, 5, 5}, {6, 6, 5}}), 2, 2},
      {"two points on a body diagonal: apart", points({{5, 5, 5}, {6, 6, 6}}), 2, 2},
      {"two points on an edge", points({{5, 5, 5}, {6, 5, 5}}), 1, 1},
      {"ring of eight points around an outside centre: a solid torus",
       points({{4, 4, 5}, {5, 4, 5}, {6, 4, 5}, {6, 5, 5}, {6, 6, 5}, {5, 6, 5}, {4, 6, 5}, {4, 5, 5}}), 0, 1},
      {"ring of four diagonal points: four balls", points({{5, 4, 5}, {6, 5, 5}, {5, 6, 5}, {4, 5, 5}}), 4, 4},
      {"3x3x3 block with its centre outside: a ball with a cavity",
       [](int x, int y, int z) {
         return x >= 4 && x <= 6 && y >= 4 && y <= 6 && z >= 4 && z <= 6 && !(x == 5 && y == 5 && z == 5);
       },
       2, 2},
  };
  for (const Hand& h : hands) {
    CAPTURE(h.name);
    const SignOctree t = implicitOctree(4, h.inside);
    const SignGrid g = denseSigns(t);
    CHECK(insideEulerCharacteristic(t) == h.chi);
    CHECK(insideEulerCharacteristicBruteForce(g) == h.chi);
    CHECK(signComponents(g).surfaces == h.surfaces);
  }
}

TEST_CASE("the sparse Euler characteristic equals the brute-force one", "[topology]") {
  std::vector<DcCase> cases = shapeCases();
  for (DcCase& c : randomCases(6, 4)) cases.push_back(c);
  for (const DcCase& c : cases) {
    CAPTURE(c.name);
    const SignOctree t = implicitOctree(c.levels, c.inside);
    const SignGrid g = denseSigns(t);
    // The dense grid is the shape's signs.
    ImplicitSignSource src(c.levels, c.inside);
    const int n = 1 << c.levels;
    bool same = true;
    for (int z = 0; z <= n; ++z)
      for (int y = 0; y <= n; ++y)
        for (int x = 0; x <= n; ++x) same = same && g.at(x, y, z) == int(src.sign(x, y, z));
    REQUIRE(same);
    const std::int64_t chi = insideEulerCharacteristic(t);
    CHECK(chi == insideEulerCharacteristicBruteForce(g));
    const SignComponents comp = signComponents(g);
    if (c.components >= 0) {
      CHECK(comp.surfaces == std::size_t(c.components));
      CHECK(totalGenus(comp.surfaces, 2 * chi) == c.genus);
    }
  }
}
