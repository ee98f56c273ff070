#include <catch2/catch.hpp>

#include <array>
#include <vector>

#include "isoz/core/mesh/sign_topology.h"
#include "isoz/core/octree/cell_sheets.h"

using namespace isoz;

namespace {

std::array<double, 3> cornerPos(int c) { return {double(c & 1), double((c >> 1) & 1), double((c >> 2) & 1)}; }
std::array<double, 3> edgeMid(int e) {
  std::array<double, 3> a = cornerPos(edgeCorner0(e)), b = cornerPos(edgeCorner1(e));
  return {(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2};
}
bool edgeOnFace(int e, int f) {
  const int n = f >> 1, side = f & 1;
  return edgeAxis(e) != n && ((edgeCorner0(e) >> n) & 1) == side;
}

// One of the 48 symmetries of the cube: new coordinate d = old coordinate perm[d], flipped if flip[d].
struct Symmetry {
  std::array<int, 3> perm;
  std::array<int, 3> flip;
  int corner(int c) const {
    int out = 0;
    for (int d = 0; d < 3; ++d) out |= (((c >> perm[d]) & 1) ^ flip[d]) << d;
    return out;
  }
  int edge(int e) const { return edgeBetween(corner(edgeCorner0(e)), corner(edgeCorner1(e))); }
  std::uint8_t pattern(std::uint8_t m) const {
    std::uint8_t out = 0;
    for (int c = 0; c < 8; ++c)
      if ((m >> c) & 1) out |= std::uint8_t(1 << corner(c));
    return out;
  }
  bool rotation() const {
    // Sign of the permutation times the product of the flips.
    int inversions = 0;
    for (int i = 0; i < 3; ++i)
      for (int j = i + 1; j < 3; ++j) inversions += perm[i] > perm[j];
    return ((inversions + flip[0] + flip[1] + flip[2]) & 1) == 0;
  }
};

std::vector<Symmetry> symmetries() {
  std::vector<Symmetry> out;
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (const auto& p : perms)
    for (int f = 0; f < 8; ++f) out.push_back({{p[0], p[1], p[2]}, {f & 1, (f >> 1) & 1, (f >> 2) & 1}});
  return out;
}

}  // namespace

TEST_CASE("edge and face numbering is what cell_sheets.h documents", "[sheets]") {
  for (int e = 0; e < 12; ++e) {
    const int c0 = edgeCorner0(e), c1 = edgeCorner1(e);
    CHECK((c0 ^ c1) == (1 << edgeAxis(e)));
    CHECK(edgeBetween(c0, c1) == e);
    CHECK(edgeBetween(c1, c0) == e);
  }
  CHECK(edgeCorner0(1) == 2);   // x edge at y = 1
  CHECK(edgeCorner0(5) == 1);   // y edge at x = 1
  CHECK(edgeCorner0(6) == 4);   // y edge at z = 1
  CHECK(edgeCorner0(11) == 3);  // z edge at x = y = 1
  for (int f = 0; f < 6; ++f) {
    const std::array<int, 4> q = faceCorners(f);
    const int n = f >> 1, side = f & 1;
    // Counter-clockwise seen from outside: the Newell normal points out.
    double normal[3] = {0, 0, 0};
    for (int i = 0; i < 4; ++i) {
      CHECK(((q[i] >> n) & 1) == side);
      const auto a = cornerPos(q[i]), b = cornerPos(q[(i + 1) % 4]);
      normal[0] += (a[1] - b[1]) * (a[2] + b[2]);
      normal[1] += (a[2] - b[2]) * (a[0] + b[0]);
      normal[2] += (a[0] - b[0]) * (a[1] + b[1]);
      CHECK(edgeOnFace(edgeBetween(q[i], q[(i + 1) % 4]), f));
    }
    CHECK(normal[n] * (side ? 1 : -1) > 0);
  }
}

TEST_CASE("every sign-changing edge is on exactly one sheet, and loops close through faces", "[sheets]") {
  for (int m = 0; m < 256; ++m) {
    CAPTURE(m);
    const CellSheets& s = cellSheets(std::uint8_t(m));
    const std::uint16_t changing = changingEdges(std::uint8_t(m));
    std::uint16_t all = 0;
    REQUIRE(s.count <= kMaxCellSheets);
    for (int k = 0; k < s.count; ++k) {
      CHECK((all & s.edges[k]) == 0);
      all = std::uint16_t(all | s.edges[k]);
      REQUIRE(s.loopLength[k] >= 3);
      std::uint16_t fromLoop = 0;
      for (int i = 0; i < s.loopLength[k]; ++i) {
        const int e = s.loop[k][i], f = s.loop[k][(i + 1) % s.loopLength[k]];
        fromLoop = std::uint16_t(fromLoop | (1u << e));
        CHECK(s.edgeSheet[e] == k);
        // Consecutive edges of a loop lie on a common face.
        bool common = false;
        for (int face = 0; face < 6; ++face) common = common || (edgeOnFace(e, face) && edgeOnFace(f, face));
        CHECK(common);
      }
      CHECK(fromLoop == s.edges[k]);
      CHECK(__builtin_popcount(s.edges[k]) == s.loopLength[k]);
      // Loop order: the polygon through the midpoints faces from inside to outside.
      double normal[3] = {0, 0, 0};
      for (int i = 0; i < s.loopLength[k]; ++i) {
        const auto a = edgeMid(s.loop[k][i]), b = edgeMid(s.loop[k][(i + 1) % s.loopLength[k]]);
        normal[0] += (a[1] - b[1]) * (a[2] + b[2]);
        normal[1] += (a[2] - b[2]) * (a[0] + b[0]);
        normal[2] += (a[0] - b[0]) * (a[1] + b[1]);
      }
      double outward = 0;
      for (int i = 0; i < s.loopLength[k]; ++i) {
        const int e = s.loop[k][i];
        const int in = (m >> edgeCorner0(e)) & 1 ? edgeCorner0(e) : edgeCorner1(e);
        const int out = in == edgeCorner0(e) ? edgeCorner1(e) : edgeCorner0(e);
        const auto pi = cornerPos(in), po = cornerPos(out);
        for (int d = 0; d < 3; ++d) outward += normal[d] * (po[d] - pi[d]);
      }
      CHECK(outward > 0);
    }
    CHECK(all == changing);
    for (int e = 0; e < 12; ++e) CHECK((s.edgeSheet[e] >= 0) == bool((changing >> e) & 1));
  }
}

TEST_CASE("sheet counts equal the adjacent inside/outside corner group pairs", "[sheets]") {
  int histogram[5] = {0, 0, 0, 0, 0};
  for (int m = 0; m < 256; ++m) {
    CAPTURE(m);
    CHECK(int(cellSheets(std::uint8_t(m)).count) == cellLoopCount(std::uint8_t(m)));
    ++histogram[cellSheets(std::uint8_t(m)).count];
  }
  // Homogeneous: 2; four sheets only for the two checkerboards (four
  // inside corners, no two joined by an edge).
  CHECK(histogram[0] == 2);
  CHECK(histogram[4] == 2);
}

TEST_CASE("the sheet table is invariant under the 48 symmetries of the cube", "[sheets]") {
  for (const Symmetry& g : symmetries())
    for (int m = 0; m < 256; ++m) {
      CAPTURE(m, g.perm[0], g.perm[1], g.perm[2], g.flip[0], g.flip[1], g.flip[2]);
      const CellSheets& a = cellSheets(std::uint8_t(m));
      const CellSheets& b = cellSheets(g.pattern(std::uint8_t(m)));
      REQUIRE(a.count == b.count);
      for (int e = 0; e < 12; ++e)
        for (int f = 0; f < 12; ++f)
          if (a.edgeSheet[e] >= 0 && a.edgeSheet[f] >= 0)
            CHECK((a.edgeSheet[e] == a.edgeSheet[f]) == (b.edgeSheet[g.edge(e)] == b.edgeSheet[g.edge(f)]));
      // Rotations keep the direction of each loop, reflections reverse it.
      for (int k = 0; k < a.count; ++k) {
        const int n = a.loopLength[k];
        const int kb = b.edgeSheet[g.edge(a.loop[k][0])];
        int start = -1;
        for (int i = 0; i < n; ++i)
          if (b.loop[kb][i] == g.edge(a.loop[k][0])) start = i;
        REQUIRE(start >= 0);
        const int step = g.rotation() ? 1 : n - 1;
        for (int i = 0; i < n; ++i) CHECK(b.loop[kb][(start + i * step) % n] == g.edge(a.loop[k][i]));
      }
    }
}

TEST_CASE("double crossings are exactly the sheets holding all four edges of an ambiguous face", "[sheets]") {
  int doubleCrossing = 0;
  for (int m = 0; m < 256; ++m) {
    const CellSheets& s = cellSheets(std::uint8_t(m));
    for (int f = 0; f < 6; ++f) {
      const std::array<int, 4> q = faceCorners(f);
      for (int k = 0; k < s.count; ++k) {
        int onFace = 0;
        for (int i = 0; i < 4; ++i) onFace += s.edgeSheet[edgeBetween(q[i], q[(i + 1) % 4])] == k;
        CHECK(bool((s.doubleCrossFaces[k] >> f) & 1) == (onFace == 4));
        if (onFace == 4) {
          CHECK(faceAmbiguous(std::uint8_t(m), f));
          ++doubleCrossing;
        }
      }
    }
  }
  CHECK(doubleCrossing > 0);
  // Example: corners 4, 7 (diagonal on face z = 1) joined below through 0, 1, 3.
  const std::uint8_t m = (1 << 4) | (1 << 7) | (1 << 0) | (1 << 1) | (1 << 3);
  CHECK(cellSheets(m).count == 1);
  CHECK(cellSheets(m).doubleCrossFaces[0] == (1 << 5));
}
