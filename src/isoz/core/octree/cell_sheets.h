// The surface sheets of a unit cell: which sign-changing edges of a cell
// belong to the same piece of surface, for each of the 256 sign patterns.
//
// Topology convention (the one the whole decoder uses):
//   * inside points (sign 1) are 6-connected, outside points 18-connected;
//   * on an ambiguous face (two diagonal corners inside, the other two
//     outside) the two inside corners are apart: the surface cuts off each
//     inside corner, and the two outside corners are joined across the face;
//   * inside a cell there are no tunnels: every loop of face segments bounds
//     its own disk (so two inside corners of a cell are in one piece of
//     inside exactly when cell edges with both ends inside join them).
// A sheet is one such loop (one boundary loop of the cell's Marching Cubes
// polygons). Dual Contouring gives each sheet of a unit cell its own vertex,
// which is what makes the final mesh a 2-manifold.
//
// Numbering:
//   corner c   offset (c&1, (c>>1)&1, (c>>2)&1), as in cell_key.h; bit c of a
//              sign pattern is corner c, 1 = inside.
//   edge e     e = 4*axis + k, axis 0 = x, 1 = y, 2 = z; the other two axes in
//              increasing order (x edges: y, z; y edges: x, z; z edges: x, y)
//              and k = (offset along the first) + 2*(offset along the second).
//              So edges 0..3 are along x at (y,z) = (0,0),(1,0),(0,1),(1,1);
//              4..7 along y at (x,z) = (0,0),(1,0),(0,1),(1,1); 8..11 along z
//              at (x,y) = (0,0),(1,0),(0,1),(1,1). Edge e runs from corner
//              edgeCorner0(e) to edgeCorner1(e) = edgeCorner0(e) | 1 << axis.
//   face f     f = 2*axis + side: the face whose points have coordinate
//              `side` (0 or 1) along `axis`.
//   sheet s    0 .. count-1, numbered by their lowest edge index.
//
// The table is built at compile time from these rules (face segments, then
// loops), not typed in; cell_sheets_test.cpp checks it against an
// independent count (adjacent pairs of inside / outside corner groups).
#pragma once

#include <array>
#include <cstdint>

namespace isoz {

constexpr int kCellEdgeCount = 12;
constexpr int kCellFaceCount = 6;
constexpr int kMaxCellSheets = 4;

constexpr int edgeAxis(int e) { return e >> 2; }
// The two axes other than `axis`, in increasing order.
constexpr int otherAxis1(int axis) { return axis == 0 ? 1 : 0; }
constexpr int otherAxis2(int axis) { return axis == 2 ? 1 : 2; }
// Edge along `axis` whose start corner has offsets o1, o2 along the two other axes (increasing order).
constexpr int cellEdge(int axis, int o1, int o2) { return 4 * axis + o1 + 2 * o2; }
constexpr int edgeCorner0(int e) {
  return (((e & 1)) << otherAxis1(edgeAxis(e))) | (((e >> 1) & 1) << otherAxis2(edgeAxis(e)));
}
constexpr int edgeCorner1(int e) { return edgeCorner0(e) | (1 << edgeAxis(e)); }
// Counter-clockwise order of the four cells around an edge along +axis, as
// offsets (j1, j2) along the two other axes in increasing order: CCW in the
// right-handed plane (b, c) = (axis+1, axis+2), where for axis y b = z, c = x.
// (Dual Contouring's polygon order; slot 2, (1, 1), is the cell whose corner 0
// starts the edge.)
inline constexpr int kSlotJ[3][4][2] = {
    {{0, 0}, {1, 0}, {1, 1}, {0, 1}},  // x: (b, c) = (y, z)
    {{0, 0}, {0, 1}, {1, 1}, {1, 0}},  // y: (b, c) = (z, x), (j1, j2) = (jx, jz)
    {{0, 0}, {1, 0}, {1, 1}, {0, 1}},  // z: (b, c) = (x, y)
};
// The edge joining two corners that differ in one coordinate.
constexpr int edgeBetween(int c0, int c1) {
  const int d = c0 ^ c1;
  const int axis = d == 1 ? 0 : d == 2 ? 1 : 2;
  const int low = c0 & c1;
  return cellEdge(axis, (low >> otherAxis1(axis)) & 1, (low >> otherAxis2(axis)) & 1);
}
// Corners of face f in counter-clockwise order seen from outside the cell.
constexpr std::array<int, 4> faceCorners(int f) {
  const int n = f >> 1, side = f & 1;
  const int u = (n + 1) % 3, v = (n + 2) % 3;  // (n, u, v) right-handed
  const int base = side << n;
  const int c00 = base, c10 = base | (1 << u), c11 = base | (1 << u) | (1 << v), c01 = base | (1 << v);
  if (side) return {c00, c10, c11, c01};
  return {c00, c01, c11, c10};
}
// Mask of the sign-changing edges of a sign pattern.
constexpr std::uint16_t changingEdges(std::uint8_t corners) {
  std::uint16_t mask = 0;
  for (int e = 0; e < kCellEdgeCount; ++e)
    if (((corners >> edgeCorner0(e)) & 1) != ((corners >> edgeCorner1(e)) & 1)) mask |= std::uint16_t(1u << e);
  return mask;
}
// True when face f is ambiguous (diagonal corners agree, neighbours disagree).
constexpr bool faceAmbiguous(std::uint8_t corners, int f) {
  const std::array<int, 4> q = faceCorners(f);
  const int s0 = (corners >> q[0]) & 1, s1 = (corners >> q[1]) & 1, s2 = (corners >> q[2]) & 1,
            s3 = (corners >> q[3]) & 1;
  return s0 == s2 && s1 == s3 && s0 != s1;
}

struct CellSheets {
  std::uint8_t count = 0;  // number of sheets (0 for a homogeneous cell)
  // Sheet of each edge, -1 when the edge's ends agree.
  std::array<std::int8_t, kCellEdgeCount> edgeSheet{-1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1};
  // Per sheet: bit e set when edge e belongs to it (its sign-changing edges).
  std::array<std::uint16_t, kMaxCellSheets> edges{};
  // Per sheet: its edges in loop order, counter-clockwise seen from outside
  // (so the polygon through the edge midpoints has an outward normal); it
  // starts at the sheet's lowest edge.
  std::array<std::uint8_t, kMaxCellSheets> loopLength{};
  std::array<std::array<std::uint8_t, kCellEdgeCount>, kMaxCellSheets> loop{};
  // Per sheet: bit f set when the sheet crosses face f twice (it holds all
  // four edges of that ambiguous face). Only such sheets can meet a
  // neighbour's sheet along two separate crossings (a "doubled edge").
  std::array<std::uint8_t, kMaxCellSheets> doubleCrossFaces{};
};

namespace detail {

constexpr CellSheets buildCellSheets(int corners) {
  CellSheets s;
  // next[e]: the edge that follows e along its loop; each face contributes
  // segments from the edge where a counter-clockwise walk around the face
  // enters a run of inside corners to the edge where it leaves it (inside
  // corners on the segment's right seen from outside). This cuts off each
  // inside corner of an ambiguous face.
  std::array<int, kCellEdgeCount> next{-1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1};
  for (int f = 0; f < kCellFaceCount; ++f) {
    const std::array<int, 4> q = faceCorners(f);
    for (int i = 0; i < 4; ++i) {
      const int a = (corners >> q[i]) & 1, b = (corners >> q[(i + 1) & 3]) & 1;
      if (a != 0 || b != 1) continue;  // not entering
      for (int k = 1; k < 4; ++k) {
        const int j = (i + k) & 3;
        const int c = (corners >> q[j]) & 1, d = (corners >> q[(j + 1) & 3]) & 1;
        if (c == 1 && d == 0) {
          next[edgeBetween(q[i], q[(i + 1) & 3])] = edgeBetween(q[j], q[(j + 1) & 3]);
          break;
        }
      }
    }
  }
  const std::uint16_t changing = changingEdges(std::uint8_t(corners));
  for (int e = 0; e < kCellEdgeCount; ++e) {
    if (!((changing >> e) & 1) || s.edgeSheet[e] >= 0) continue;
    const int sheet = s.count++;
    int len = 0;
    for (int x = e; x >= 0 && s.edgeSheet[x] < 0; x = next[x]) {
      s.edgeSheet[x] = std::int8_t(sheet);
      s.edges[sheet] = std::uint16_t(s.edges[sheet] | (1u << x));
      s.loop[sheet][len++] = std::uint8_t(x);
    }
    s.loopLength[sheet] = std::uint8_t(len);
  }
  for (int f = 0; f < kCellFaceCount; ++f) {
    if (!faceAmbiguous(std::uint8_t(corners), f)) continue;
    const std::array<int, 4> q = faceCorners(f);
    const int e0 = edgeBetween(q[0], q[1]);
    bool same = true;
    for (int i = 1; i < 4; ++i) same = same && s.edgeSheet[edgeBetween(q[i], q[(i + 1) & 3])] == s.edgeSheet[e0];
    if (same) s.doubleCrossFaces[s.edgeSheet[e0]] = std::uint8_t(s.doubleCrossFaces[s.edgeSheet[e0]] | (1u << f));
  }
  return s;
}

constexpr std::array<CellSheets, 256> buildCellSheetTable() {
  std::array<CellSheets, 256> t{};
  for (int c = 0; c < 256; ++c) t[c] = buildCellSheets(c);
  return t;
}

}  // namespace detail

// The 256 sign patterns, indexed by the corner bits.
inline constexpr std::array<CellSheets, 256> kCellSheetTable = detail::buildCellSheetTable();

constexpr const CellSheets& cellSheets(std::uint8_t corners) { return kCellSheetTable[corners]; }

// A few facts that follow from the convention (the tests check all 256).
static_assert(kCellSheetTable[0x00].count == 0 && kCellSheetTable[0xFF].count == 0, "homogeneous cells have no sheet");
static_assert(kCellSheetTable[0x01].count == 1 && kCellSheetTable[0x01].loopLength[0] == 3, "one corner: a triangle");
static_assert(kCellSheetTable[0x09].count == 2, "ambiguous face: inside corners apart");
static_assert(kCellSheetTable[0xF6].count == 1, "ambiguous face: outside corners joined");
static_assert(kCellSheetTable[0x69].count == 4, "checkerboard: four corners cut off");
static_assert(kCellSheetTable[0x7E].count == 2, "two opposite outside corners: two sheets, no tunnel");

}  // namespace isoz
