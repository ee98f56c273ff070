// Dual Contouring of a sign octree, as plain arrays.
//
// Instead of the cellProc / faceProc / edgeProc recursion of Ju et al. the
// minimal edges are enumerated directly, which gives the same polygons:
//
//   * a cell "acts as a leaf" when its children are not in the octree (leaf,
//     Pending, or Refined with children not decoded yet); children always
//     come in full sets of eight;
//   * an edge of a leaf at level l is minimal iff every level-l cell around
//     it that exists is a leaf (a refined neighbour would split it); it is
//     emitted once, by the first existing level-l cell around it in a fixed
//     order, and its signs are that leaf's corners;
//   * the four slots around a minimal edge hold, each, the level-l cell there
//     or the deepest existing ancestor (a coarser leaf); one polygon joins
//     their vertices (a triangle when a coarser leaf fills two slots).
//
// Vertices: each sheet of a unit cell (cell_sheets.h), each coarser leaf that
// serves a sign-changing minimal edge. A dual edge between two vertices is
// used by as many polygons as there are sign changes along the boundary of
// the two cells' shared face (for unit sheets: those on the sheets). When
// that is more than two, the crossings are told apart (each encloses a run
// of inside points along the face boundary, the face rule of cell_sheets.h)
// and each gets a face vertex that the crossing's two polygons pass through.
//
// A complete octree of moderate depth is meshed by a faster sweep over z
// slabs of unit cells; it produces the same vertices in the same order and
// the same polygons (possibly in another order).
#include "isoz/core/mesh/dual_contour.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

#include "isoz/core/format/byte_io.h"
#include "isoz/core/octree/cell_sheets.h"

namespace isoz {
namespace {

// Polygons as they are produced, before face vertices.
struct Builder {
  std::vector<std::uint32_t> faceStart{0};
  std::vector<std::uint32_t> faceVertices;
  // Edge records of the polygons that may need a face vertex (with two
  // consecutive candidate vertices), by increasing polygon index.
  std::vector<std::pair<std::uint32_t, EdgeRecord>> edges;
  std::vector<Vec3> sum;                                 // per vertex: sum of served midpoints
  std::vector<std::uint32_t> served;                     // per vertex: number of served edges
  const std::vector<std::uint8_t>* candidate = nullptr;  // unit vertices; later ids (coarse) are candidates
  // Meshing a brick (contourBrick): no barycenters, and the polygons that may
  // use a doubled dual edge go to `deferred` instead, for the seam stage.
  bool brick = false;
  ContourPolygons* deferred = nullptr;

  bool isCandidate(std::uint32_t v) const { return v >= candidate->size() || (*candidate)[v]; }

  void addPolygon(const std::uint32_t* v, int n, const EdgeRecord& rec) {
    // Midpoint of the edge, added once to each distinct vertex.
    double m[3] = {double(keyX(rec.start)), double(keyY(rec.start)), double(keyZ(rec.start))};
    m[rec.axis] += 0.5 * double(std::uint32_t(1) << rec.shift);
    std::uint32_t out[4];
    int k = 0;
    for (int i = 0; i < n; ++i) {
      const std::uint32_t x = v[i];
      if (k > 0 && out[k - 1] == x) continue;
      out[k++] = x;
    }
    if (k > 1 && out[k - 1] == out[0]) --k;
    bool mayDouble = false;
    for (int i = 0; i < k; ++i) {
      if (!brick) {
        Vec3& s = sum[out[i]];
        s[0] += m[0], s[1] += m[1], s[2] += m[2];
        ++served[out[i]];
      }
      mayDouble = mayDouble || (isCandidate(out[i]) && isCandidate(out[(i + 1) % k]));
    }
    if (mayDouble && brick) {
      deferred->add(out, std::size_t(k), rec);
      return;
    }
    if (mayDouble) edges.push_back({std::uint32_t(faceStart.size() - 1), rec});
    faceVertices.insert(faceVertices.end(), out, out + k);
    faceStart.push_back(std::uint32_t(faceVertices.size()));
  }
};

struct LevelInfo {
  std::vector<std::uint8_t> leaf;    // acts as a leaf
  std::vector<std::int32_t> vertex;  // coarse levels: vertex id or -1
};

std::uint8_t sheetOf(std::uint8_t corners, int edge) { return std::uint8_t(cellSheets(corners).edgeSheet[edge]); }

// ---------------------------------------------------------------------------
// General path: any octree.

class GeneralMesher {
 public:
  GeneralMesher(const SignOctree& octree, Builder& b, std::vector<VertexOrigin>& origins)
      : t_(octree), b_(b), origins_(origins), L_(octree.depth()), info_(std::size_t(L_) + 1) {}

  void run(const std::vector<std::uint32_t>& unitBase, std::uint32_t unitVertices) {
    unitBase_ = &unitBase;
    for (int l = 0; l <= L_; ++l) {
      const OctreeLevel& lev = t_.level(l);
      LevelInfo& li = info_[l];
      li.leaf.assign(lev.size(), 1);
      if (l < L_) {
        li.vertex.assign(lev.size(), -1);
        const OctreeLevel& next = t_.level(l + 1);
        if (next.size())
          for (std::size_t i = 0; i < lev.size(); ++i) li.leaf[i] = next.find(childKey(lev[i].key, 0)) < 0;
      }
    }
    nextVertex_ = unitVertices;
    for (int l = 0; l <= L_; ++l) {
      const OctreeLevel& lev = t_.level(l);
      for (std::size_t i = 0; i < lev.size(); ++i) {
        if (!info_[l].leaf[i] || lev[i].homogeneous()) continue;
        const std::uint16_t mask = changingEdges(lev[i].corners);
        if (!mask) continue;
        for (int e = 0; e < kCellEdgeCount; ++e)
          if ((mask >> e) & 1) edge(l, i, e);
      }
    }
  }

  // Coarse vertices were numbered by first use; renumber them by (level, cell).
  void renumber(std::uint32_t unitVertices) {
    std::vector<std::uint32_t> remap(nextVertex_ - unitVertices);
    std::uint32_t id = unitVertices;
    std::vector<VertexOrigin> coarse(remap.size());
    for (int l = 0; l < L_; ++l) {
      const OctreeLevel& lev = t_.level(l);
      for (std::size_t i = 0; i < lev.size(); ++i) {
        const std::int32_t v = info_[l].vertex[i];
        if (v < 0) continue;
        remap[std::uint32_t(v) - unitVertices] = id;
        coarse[id - unitVertices] = VertexOrigin{l, lev[i].key, 0, false};
        ++id;
      }
    }
    auto map = [&](std::uint32_t v) { return v < unitVertices ? v : remap[v - unitVertices]; };
    for (std::uint32_t& v : b_.faceVertices) v = map(v);
    std::vector<Vec3> sum(b_.sum.size());
    std::vector<std::uint32_t> served(b_.served.size());
    for (std::uint32_t v = 0; v < b_.sum.size(); ++v) sum[map(v)] = b_.sum[v], served[map(v)] = b_.served[v];
    b_.sum.swap(sum);
    b_.served.swap(served);
    origins_.insert(origins_.end(), coarse.begin(), coarse.end());
  }

 private:
  std::uint32_t coarseVertex(int l, std::size_t i) {
    std::int32_t& v = info_[l].vertex[i];
    if (v < 0) {
      v = std::int32_t(nextVertex_++);
      b_.sum.push_back({0, 0, 0});
      b_.served.push_back(0);
    }
    return std::uint32_t(v);
  }

  void edge(int l, std::size_t i, int e) {
    const OctreeCell& cell = t_.level(l)[i];
    const int a = edgeAxis(e), a1 = otherAxis1(a), a2 = otherAxis2(a);
    const int o1 = e & 1, o2 = (e >> 1) & 1;
    const std::int64_t limit = std::int64_t(1) << l;
    const std::int64_t c[3] = {keyX(cell.key), keyY(cell.key), keyZ(cell.key)};
    // Per slot: the leaf's level and index, and the edge's local index in it.
    int level[4];
    std::size_t index[4];
    int local[4];
    int self = -1;
    for (int s = 0; s < 4; ++s)
      if (kSlotJ[a][s][0] == 1 - o1 && kSlotJ[a][s][1] == 1 - o2) self = s;
    // Earlier slots must not hold a level-l cell (else that cell emits the
    // edge, or the edge is not minimal), later ones must hold leaves if any.
    for (int s = 0; s < 4; ++s) {
      const int j1 = kSlotJ[a][s][0], j2 = kSlotJ[a][s][1];
      local[s] = cellEdge(a, 1 - j1, 1 - j2);
      if (s == self) {
        level[s] = l, index[s] = i;
        continue;
      }
      std::int64_t p[3] = {c[0], c[1], c[2]};
      p[a1] += o1 - 1 + j1;
      p[a2] += o2 - 1 + j2;
      if (p[a1] < 0 || p[a2] < 0 || p[a1] >= limit || p[a2] >= limit) return;  // on the domain boundary
      Key k = packKey(std::uint32_t(p[0]), std::uint32_t(p[1]), std::uint32_t(p[2]));
      const std::int64_t idx = t_.level(l).find(k);
      if (idx >= 0) {
        if (s < self || !info_[l].leaf[std::size_t(idx)]) return;
        level[s] = l, index[s] = std::size_t(idx);
        continue;
      }
      // Covered by a coarser leaf: the deepest existing ancestor.
      int m = l - 1;
      std::int64_t found = -1;
      for (; m >= 0; --m) {
        k = parentKey(k);
        found = t_.level(m).find(k);
        if (found >= 0) break;
      }
      if (found < 0) return;  // not in the octree at all (malformed)
      level[s] = m, index[s] = std::size_t(found);
    }
    std::uint32_t v[4];
    for (int s = 0; s < 4; ++s)
      v[s] = level[s] == L_ ? (*unitBase_)[index[s]] + sheetOf(t_.level(L_)[index[s]].corners, local[s])
                            : coarseVertex(level[s], index[s]);
    const int shift = L_ - l;
    const int c0 = edgeCorner0(e);
    const std::uint32_t sx = std::uint32_t(c[0] + (c0 & 1)) << shift;
    const std::uint32_t sy = std::uint32_t(c[1] + ((c0 >> 1) & 1)) << shift;
    const std::uint32_t sz = std::uint32_t(c[2] + ((c0 >> 2) & 1)) << shift;
    EdgeRecord rec{packKey(sx, sy, sz), std::uint8_t(a), std::uint8_t(shift), std::uint8_t((cell.corners >> c0) & 1)};
    if (!rec.startInside) std::swap(v[1], v[3]);
    b_.addPolygon(v, 4, rec);
  }

  const SignOctree& t_;
  Builder& b_;
  std::vector<VertexOrigin>& origins_;
  int L_;
  std::vector<LevelInfo> info_;
  const std::vector<std::uint32_t>* unitBase_ = nullptr;
  std::uint32_t nextVertex_ = 0;

 public:
  std::uint32_t vertexCount() const { return nextVertex_; }
};

// ---------------------------------------------------------------------------
// Fast path: a complete octree (every sign-changing minimal edge is a unit
// edge between four surface cells). Sweeps z slabs of unit cells; each edge
// through corner 0 of a cell is emitted by that cell, its other three cells
// lie at -x/-y/-z, all in this slab or the previous one.

constexpr int kMaxFastLevels = 11;  // slabs of 2^11 x 2^11 cells, 16 MB each

// Complete: every refined cell has its children, every coarser leaf is
// homogeneous, and nothing is pending (so every sign-changing minimal edge
// is a unit edge between four surface cells).
bool isComplete(const SignOctree& t) {
  const int L = t.depth();
  if (L < 1) return false;
  for (int l = 0; l < L; ++l) {
    std::size_t refined = 0;
    for (const OctreeCell& c : t.level(l).cells()) {
      if (c.state == CellState::Pending) return false;
      if (c.state == CellState::Refined)
        ++refined;
      else if (!c.homogeneous())
        return false;
    }
    if (refined * 8 != t.level(l + 1).size()) return false;
  }
  for (const OctreeCell& c : t.level(L).cells())
    if (c.state == CellState::Pending) return false;
  return true;
}

bool fastPathApplies(const SignOctree& t) {
  const int L = t.depth();
  if (L < 1 || L > kMaxFastLevels) return false;
  // The slabs cost 8 n^2 bytes whatever the surface. Beyond 2 MB (L > 9)
  // they are worth it only for a surface that fills its domain somewhat (a
  // 2048^3 sphere has 14 unit cells a slab cell), so that memory follows the
  // surface, not the domain: a tiny octree in a stream that claims 11 levels
  // must not cost 32 MB.
  const std::size_t n = std::size_t(1) << L;
  if (n * n > (std::size_t(1) << 18) && n * n > 16 * t.level(L).size()) return false;
  return isComplete(t);
}

// Returns false (and leaves `b` to be discarded) if the octree turns out not
// to be what fastPathApplies promised.
bool fastMesh(const SignOctree& t, const std::vector<std::uint32_t>& unitBase, Builder& b) {
  const int L = t.depth();
  const std::uint32_t n = std::uint32_t(1) << L;
  const OctreeLevel& lev = t.level(L);
  // Surface cells bucketed by z (counting sort, BFS order within a slab).
  std::vector<std::uint32_t> zStart(n + 1, 0);
  std::size_t surface = 0;
  for (const OctreeCell& c : lev.cells())
    if (!c.homogeneous()) ++zStart[keyZ(c.key) + 1], ++surface;
  for (std::uint32_t z = 0; z < n; ++z) zStart[z + 1] += zStart[z];
  std::vector<std::uint32_t> order(surface);
  {
    std::vector<std::uint32_t> fill(zStart.begin(), zStart.end() - 1);
    for (std::uint32_t i = 0; i < lev.size(); ++i)
      if (!lev[i].homogeneous()) order[fill[keyZ(lev[i].key)]++] = i;
  }
  // slab[z & 1][y * n + x] = cell index + 1 (0: not a surface cell).
  std::vector<std::uint32_t> slabs[2] = {std::vector<std::uint32_t>(std::size_t(n) * n, 0),
                                         std::vector<std::uint32_t>(std::size_t(n) * n, 0)};
  b.faceVertices.reserve(surface * 4);
  b.faceStart.reserve(surface + 1);
  for (std::uint32_t z = 0; z < n; ++z) {
    std::vector<std::uint32_t>& cur = slabs[z & 1];
    std::vector<std::uint32_t>& prev = slabs[(z + 1) & 1];
    // Clear the slab two back (it is `cur` now).
    if (z >= 2)
      for (std::uint32_t k = zStart[z - 2]; k < zStart[z - 1]; ++k) {
        const Key key = lev[order[k]].key;
        cur[std::size_t(keyY(key)) * n + keyX(key)] = 0;
      }
    for (std::uint32_t k = zStart[z]; k < zStart[z + 1]; ++k) {
      const Key key = lev[order[k]].key;
      cur[std::size_t(keyY(key)) * n + keyX(key)] = order[k] + 1;
    }
    for (std::uint32_t k = zStart[z]; k < zStart[z + 1]; ++k) {
      const std::uint32_t i = order[k];
      const OctreeCell& cell = lev[i];
      const std::uint8_t m = cell.corners;
      const std::uint32_t x = keyX(cell.key), y = keyY(cell.key);
      const int s0 = m & 1;
      for (int a = 0; a < 3; ++a) {
        if (((m >> (1 << a)) & 1) == s0) continue;
        // Slot (j1, j2) of the edge is the cell at offset (j1 - 1, j2 - 1)
        // along the other axes (a1, a2); this cell is slot (1, 1), local edge
        // cellEdge(a, 1 - j1, 1 - j2).
        const int a1 = otherAxis1(a), a2 = otherAxis2(a);
        // In a brick, an edge on its low faces has cells in the next brick:
        // it is a seam edge (brick_surface.cpp meshes those).
        if (b.brick) {
          const std::uint32_t c[3] = {x, y, z};
          if (c[a1] == 0 || c[a2] == 0) continue;
        }
        std::uint32_t v[4];
        for (int s = 0; s < 4; ++s) {
          const int j1 = kSlotJ[a][s][0], j2 = kSlotJ[a][s][1];
          std::int64_t p[3] = {x, y, z};
          p[a1] += j1 - 1;
          p[a2] += j2 - 1;
          if (p[0] < 0 || p[1] < 0 || p[2] < 0) return false;
          const std::uint32_t idx1 = (p[2] == z ? cur : prev)[std::size_t(p[1]) * n + std::size_t(p[0])];
          if (!idx1) return false;
          const std::uint32_t j = idx1 - 1;
          v[s] = unitBase[j] + sheetOf(lev[j].corners, cellEdge(a, 1 - j1, 1 - j2));
        }
        EdgeRecord rec{packKey(x, y, z), std::uint8_t(a), 0, std::uint8_t(s0)};
        if (!s0) std::swap(v[1], v[3]);
        b.addPolygon(v, 4, rec);
      }
    }
  }
  return true;
}

// ---------------------------------------------------------------------------
// Doubled edges: face vertices.

struct Box {
  std::int64_t lo[3], hi[3];
};

Box cellBox(const VertexOrigin& o, int L) {
  const int shift = L - o.level;
  const std::int64_t c[3] = {keyX(o.cell), keyY(o.cell), keyZ(o.cell)};
  Box b;
  for (int d = 0; d < 3; ++d) b.lo[d] = c[d] << shift, b.hi[d] = (c[d] + 1) << shift;
  return b;
}

struct Insertion {
  std::uint32_t polygon, u, v, f;
  bool operator<(const Insertion& o) const { return polygon < o.polygon; }
};

// Splits every dual edge used by more than two polygons. Only edges between
// two candidates can be: coarse vertices, and unit sheets that cross some
// face twice. Returns the number of face vertices added.
// `recordOf(p)`: the edge record of polygon p, or null. Face vertex positions
// are appended to `positions`.
template <class RecordOf>
std::size_t splitDoubled(int L, std::vector<std::uint32_t>& faceStart, std::vector<std::uint32_t>& faceVertices,
                         const RecordOf& recordOf, const std::vector<std::uint8_t>& candidate,
                         std::vector<VertexOrigin>& origins, std::vector<Vec3>& positions) {
  const std::size_t nf = faceStart.size() - 1;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> uses;
  for (std::size_t p = 0; p < nf; ++p) {
    const std::uint32_t s = faceStart[p], e = faceStart[p + 1];
    for (std::uint32_t k = s; k < e; ++k) {
      const std::uint32_t u = faceVertices[k], w = faceVertices[k + 1 < e ? k + 1 : s];
      if (!candidate[u] || !candidate[w]) continue;
      uses.push_back({(std::uint64_t(std::min(u, w)) << 32) | std::max(u, w), std::uint32_t(p)});
    }
  }
  if (uses.empty()) return 0;
  std::sort(uses.begin(), uses.end());

  std::vector<Insertion> insertions;
  std::size_t added = 0;
  struct Item {
    std::int64_t t;
    bool entering;
    std::uint32_t polygon;
    double mid[3];
    bool operator<(const Item& o) const { return t < o.t; }
  };
  std::vector<Item> items;
  for (std::size_t g0 = 0, g1; g0 < uses.size(); g0 = g1) {
    for (g1 = g0 + 1; g1 < uses.size() && uses[g1].first == uses[g0].first; ++g1) {}
    if (g1 - g0 <= 2) continue;
    const std::uint32_t u = std::uint32_t(uses[g0].first >> 32), w = std::uint32_t(uses[g0].first);
    const Box A = cellBox(origins[u], L), B = cellBox(origins[w], L);
    std::int64_t lo[3], hi[3];
    int n = -1, flat = 0;
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::max(A.lo[d], B.lo[d]), hi[d] = std::min(A.hi[d], B.hi[d]);
      if (lo[d] == hi[d]) n = d, ++flat;
    }
    if (flat != 1) continue;  // cannot happen for two cells around one edge
    const int ab = otherAxis1(n), ac = otherAxis2(n);
    // Perimeter coordinate of R's boundary, counter-clockwise in (ab, ac),
    // in doubled units so that edge midpoints are integers.
    const std::int64_t b0 = 2 * lo[ab], b1 = 2 * hi[ab], c0 = 2 * lo[ac], c1 = 2 * hi[ac];
    const std::int64_t W = b1 - b0, H = c1 - c0;
    items.clear();
    bool ok = true;
    for (std::size_t k = g0; k < g1 && ok; ++k) {
      const EdgeRecord* rp = recordOf(uses[k].second);
      if (!rp) {
        ok = false;
        break;
      }
      const EdgeRecord& r = *rp;
      std::int64_t m[3] = {2 * std::int64_t(keyX(r.start)), 2 * std::int64_t(keyY(r.start)),
                           2 * std::int64_t(keyZ(r.start))};
      m[r.axis] += std::int64_t(1) << r.shift;
      Item it;
      it.polygon = uses[k].second;
      for (int d = 0; d < 3; ++d) it.mid[d] = 0.5 * double(m[d]);
      bool forward;  // the walk runs along +axis
      if (r.axis == ab && m[ac] == c0)
        it.t = m[ab] - b0, forward = true;
      else if (r.axis == ac && m[ab] == b1)
        it.t = W + (m[ac] - c0), forward = true;
      else if (r.axis == ab && m[ac] == c1)
        it.t = W + H + (b1 - m[ab]), forward = false;
      else if (r.axis == ac && m[ab] == b0)
        it.t = 2 * W + H + (c1 - m[ac]), forward = false;
      else
        ok = false, forward = true;
      const bool firstInside = forward ? r.startInside : !r.startInside;
      it.entering = !firstInside;
      items.push_back(it);
    }
    if (!ok) continue;
    std::sort(items.begin(), items.end());
    // Sign changes alternate along the boundary; each crossing joins an
    // entering change to the next leaving one (it encloses an inside run).
    const std::size_t cnt = items.size();
    std::size_t i0 = 0;
    while (i0 < cnt && !items[i0].entering) ++i0;
    if (i0 == cnt || cnt % 2) continue;
    for (std::size_t k = 0; k < cnt; ++k) ok = ok && items[(i0 + k) % cnt].entering == (k % 2 == 0);
    if (!ok) continue;
    // The face vertex belongs to the smaller cell (the lower one if equal).
    const bool uOwns =
        origins[u].level > origins[w].level || (origins[u].level == origins[w].level && A.lo[n] < B.lo[n]);
    VertexOrigin fo = origins[uOwns ? u : w];
    fo.faceVertex = true;
    for (std::size_t k = 0; k < cnt; k += 2) {
      const Item& p = items[(i0 + k) % cnt];
      const Item& q = items[(i0 + k + 1) % cnt];
      const std::uint32_t f = std::uint32_t(origins.size());
      origins.push_back(fo);
      positions.push_back({0.5 * (p.mid[0] + q.mid[0]), 0.5 * (p.mid[1] + q.mid[1]), 0.5 * (p.mid[2] + q.mid[2])});
      insertions.push_back({p.polygon, u, w, f});
      insertions.push_back({q.polygon, u, w, f});
      ++added;
    }
  }
  if (insertions.empty()) return 0;

  std::stable_sort(insertions.begin(), insertions.end());
  std::vector<std::uint32_t> start;
  std::vector<std::uint32_t> verts;
  start.reserve(faceStart.size());
  verts.reserve(faceVertices.size() + insertions.size());
  start.push_back(0);
  std::size_t ins = 0;
  std::vector<std::uint32_t> poly;
  for (std::size_t p = 0; p < nf; ++p) {
    const std::uint32_t s = faceStart[p], e = faceStart[p + 1];
    if (ins == insertions.size() || insertions[ins].polygon != p) {
      verts.insert(verts.end(), faceVertices.begin() + s, faceVertices.begin() + e);
    } else {
      poly.assign(faceVertices.begin() + s, faceVertices.begin() + e);
      for (; ins < insertions.size() && insertions[ins].polygon == p; ++ins) {
        const Insertion& x = insertions[ins];
        for (std::size_t k = 0; k < poly.size(); ++k) {
          const std::uint32_t a = poly[k], c = poly[(k + 1) % poly.size()];
          if ((a == x.u && c == x.v) || (a == x.v && c == x.u)) {
            poly.insert(poly.begin() + std::ptrdiff_t(k + 1), x.f);
            break;
          }
        }
      }
      verts.insert(verts.end(), poly.begin(), poly.end());
    }
    start.push_back(std::uint32_t(verts.size()));
  }
  faceStart.swap(start);
  faceVertices.swap(verts);
  return added;
}

std::size_t splitDoubledEdges(int L, Builder& b, const std::vector<std::uint8_t>& candidate,
                              std::vector<VertexOrigin>& origins, std::vector<Vec3>& positions) {
  const auto recordOf = [&](std::uint32_t p) -> const EdgeRecord* {
    const auto it =
        std::lower_bound(b.edges.begin(), b.edges.end(), p,
                         [](const std::pair<std::uint32_t, EdgeRecord>& x, std::uint32_t q) { return x.first < q; });
    return it == b.edges.end() || it->first != p ? nullptr : &it->second;
  };
  return splitDoubled(L, b.faceStart, b.faceVertices, recordOf, candidate, origins, positions);
}

// Unit sheets first, in breadth-first order of their cells: per finest-level
// cell its first vertex, and the number of vertices.
std::uint32_t numberUnitSheets(const OctreeLevel& unit, std::vector<std::uint32_t>& unitBase) {
  unitBase.resize(unit.size());
  std::uint32_t n = 0;
  for (std::size_t i = 0; i < unit.size(); ++i) {
    unitBase[i] = n;
    n += cellSheets(unit[i].corners).count;
  }
  return n;
}

}  // namespace

std::size_t splitDoubledEdges(int L, ContourPolygons& polygons, const std::vector<std::uint8_t>& candidate,
                              std::vector<VertexOrigin>& origins, std::vector<Vec3>& facePositions) {
  const auto recordOf = [&](std::uint32_t p) -> const EdgeRecord* {
    return p < polygons.edges.size() ? &polygons.edges[p] : nullptr;
  };
  return splitDoubled(L, polygons.faceStart, polygons.faceVertices, recordOf, candidate, origins, facePositions);
}

namespace {

// The unit cells meshVertexCount reads: a complete octree's finest level, or
// its surface cells alone (the homogeneous cells have no sheets and lie
// around no sign-changing edge).
struct LevelUnitCells {
  const OctreeLevel& level;
  std::size_t size() const { return level.size(); }
  Key key(std::size_t i) const { return level[i].key; }
  std::uint8_t corners(std::size_t i) const { return level[i].corners; }
};
struct SurfaceUnitCells {
  const std::vector<Key>& keys;
  const std::vector<std::uint8_t>& cornerSigns;
  std::size_t size() const { return keys.size(); }
  Key key(std::size_t i) const { return keys[i]; }
  std::uint8_t corners(std::size_t i) const { return cornerSigns[i]; }
};

// meshVertexCount of a complete octree of depth L from its unit cells; false
// when a cell around a doubled edge is missing (not a complete octree).
template <class Unit>
bool countMeshVertices(const Unit& unit, int L, std::size_t& count) {
  const std::int64_t n = std::int64_t(1) << L;
  std::size_t sheets = 0;
  // Minimal edges that may have a doubled dual edge: sign-changing unit
  // edges served by a candidate sheet (a polygon with two consecutive
  // candidates has a candidate at each end). Keyed by (start, axis).
  std::vector<std::pair<Key, std::uint8_t>> edges;
  for (std::size_t i = 0; i < unit.size(); ++i) {
    const OctreeCell c{unit.key(i), unit.corners(i), CellState::Leaf};
    const CellSheets& cs = cellSheets(c.corners);
    sheets += std::size_t(cs.count);
    bool any = false;
    for (int k = 0; k < cs.count; ++k) any = any || cs.doubleCrossFaces[k];
    if (!any) continue;
    const std::uint16_t mask = changingEdges(c.corners);
    for (int e = 0; e < kCellEdgeCount; ++e) {
      if (!((mask >> e) & 1) || !cs.doubleCrossFaces[cs.edgeSheet[e]]) continue;
      const int c0 = edgeCorner0(e);
      edges.push_back({packKey(keyX(c.key) + std::uint32_t(cornerDx(c0)), keyY(c.key) + std::uint32_t(cornerDy(c0)),
                               keyZ(c.key) + std::uint32_t(cornerDz(c0))),
                       std::uint8_t(edgeAxis(e))});
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  // The unit cells around those edges, found in one pass over the level: a
  // key index of the whole level would cost more than the few look-ups.
  FlatMap<std::uint32_t> around;
  for (const auto& [start, a] : edges)
    for (int s = 0; s < 4; ++s) {
      const int a1 = otherAxis1(a), a2 = otherAxis2(a);
      std::int64_t q[3] = {keyX(start), keyY(start), keyZ(start)};
      q[a1] += kSlotJ[a][s][0] - 1;
      q[a2] += kSlotJ[a][s][1] - 1;
      if (q[a1] >= 0 && q[a2] >= 0 && q[a1] < n && q[a2] < n)
        around.insert(packKey(std::uint32_t(q[0]), std::uint32_t(q[1]), std::uint32_t(q[2])), ~std::uint32_t(0));
    }
  if (!around.empty())
    for (std::size_t i = 0; i < unit.size(); ++i)
      if (std::uint32_t* at = around.find(unit.key(i))) *at = std::uint32_t(i);
  // Their polygons, as dualContour makes them, in (cell, sheet) ids.
  ContourPolygons polygons;
  std::vector<std::uint64_t> ids;  // cell index << 2 | sheet, per polygon corner
  std::vector<std::uint8_t> cornerIsCandidate;
  for (const auto& [start, a] : edges) {
    const int a1 = otherAxis1(a), a2 = otherAxis2(a);
    const std::int64_t p0[3] = {keyX(start), keyY(start), keyZ(start)};
    std::uint64_t v[4];
    std::uint8_t cand[4];
    bool inside = true;
    for (int s = 0; s < 4 && inside; ++s) {
      const int j1 = kSlotJ[a][s][0], j2 = kSlotJ[a][s][1];
      std::int64_t q[3] = {p0[0], p0[1], p0[2]};
      q[a1] += j1 - 1;
      q[a2] += j2 - 1;
      if (q[a1] < 0 || q[a2] < 0 || q[a1] >= n || q[a2] >= n) {
        inside = false;
        break;
      }
      const std::uint32_t* at = around.find(packKey(std::uint32_t(q[0]), std::uint32_t(q[1]), std::uint32_t(q[2])));
      if (!at || *at == ~std::uint32_t(0)) return false;  // not what a complete octree has
      const std::size_t i = *at;
      const std::uint8_t corners = unit.corners(i);
      const int sheet = cellSheets(corners).edgeSheet[cellEdge(a, 1 - j1, 1 - j2)];
      v[s] = (std::uint64_t(i) << 2) | std::uint64_t(sheet);
      cand[s] = cellSheets(corners).doubleCrossFaces[sheet] != 0;
    }
    if (!inside) continue;
    // Slot 2, (1, 1), is the cell whose corner 0 starts the edge.
    const std::uint8_t startInside = unit.corners(std::size_t(v[2] >> 2)) & 1;
    if (!startInside) std::swap(v[1], v[3]), std::swap(cand[1], cand[3]);
    bool mayDouble = false;
    for (int s = 0; s < 4; ++s) mayDouble = mayDouble || (cand[s] && cand[(s + 1) % 4]);
    if (!mayDouble) continue;
    std::uint32_t local[4];
    for (int s = 0; s < 4; ++s) {
      local[s] = std::uint32_t(ids.size());
      ids.push_back(v[s]);
      cornerIsCandidate.push_back(cand[s]);
    }
    polygons.add(local, 4, EdgeRecord{start, a, 0, startInside});
  }
  // Number the distinct sheets, then split as dualContour does.
  std::vector<std::uint64_t> distinct(ids);
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  std::vector<std::uint8_t> candidate(distinct.size());
  std::vector<VertexOrigin> origins(distinct.size());
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const std::uint32_t d =
        std::uint32_t(std::lower_bound(distinct.begin(), distinct.end(), ids[k]) - distinct.begin());
    candidate[d] = cornerIsCandidate[k];
    origins[d] = VertexOrigin{L, unit.key(std::size_t(ids[k] >> 2)), std::uint8_t(ids[k] & 3), false};
    polygons.faceVertices[k] = d;
  }
  std::vector<Vec3> facePositions;
  count = sheets + splitDoubledEdges(L, polygons, candidate, origins, facePositions);
  return true;
}

}  // namespace

std::size_t meshVertexCount(const SignOctree& octree) {
  if (octree.depth() < 1 || octree.level(0).size() == 0) return 0;
  std::size_t count = 0;
  if (isComplete(octree) && countMeshVertices(LevelUnitCells{octree.level(octree.depth())}, octree.depth(), count))
    return count;
  return dualContour(octree).mesh.vertexCount();
}

std::size_t meshVertexCount(int levels, const std::vector<Key>& surfaceCells,
                            const std::vector<std::uint8_t>& corners) {
  if (surfaceCells.size() != corners.size())
    throw std::invalid_argument("meshVertexCount: " + std::to_string(corners.size()) + " corner signs for " +
                                std::to_string(surfaceCells.size()) + " cells");
  std::size_t count = 0;
  if (!countMeshVertices(SurfaceUnitCells{surfaceCells, corners}, levels, count))
    throw std::invalid_argument("meshVertexCount: the surface cells are not those of a complete octree");
  return count;
}

BrickContour contourBrick(const SignOctree& brick) {
  BrickContour out;
  if (brick.depth() < 1 || brick.level(0).size() == 0) return out;
  const int L = brick.depth();
  const OctreeLevel& unit = brick.level(L);
  out.vertexCount = numberUnitSheets(unit, out.unitBase);
  std::vector<std::uint8_t> candidate;
  candidate.reserve(out.vertexCount);
  for (std::size_t i = 0; i < unit.size(); ++i) {
    const CellSheets& cs = cellSheets(unit[i].corners);
    for (int s = 0; s < cs.count; ++s) candidate.push_back(cs.doubleCrossFaces[s] != 0);
  }
  Builder b;
  b.candidate = &candidate;
  b.brick = true;
  b.deferred = &out.deferred;
  bool done = fastPathApplies(brick) && fastMesh(brick, out.unitBase, b);
  if (!done) {
    b.faceStart.assign(1, 0);
    b.faceVertices.clear();
    out.deferred = ContourPolygons();
    std::vector<VertexOrigin> unused;
    GeneralMesher g(brick, b, unused);
    g.run(out.unitBase, out.vertexCount);
    if (g.vertexCount() != out.vertexCount)
      throw FormatError("corrupted stream: a whole brick has a coarse cell with surface");
  }
  out.faces.faceStart = std::move(b.faceStart);
  out.faces.faceVertices = std::move(b.faceVertices);
  return out;
}

DualContourMesh dualContour(const SignOctree& octree) { return dualContour(octree, DualContourOptions()); }

DualContourMesh dualContour(const SignOctree& octree, const DualContourOptions& options, DualContourStats* stats) {
  DualContourMesh out;
  if (stats) *stats = DualContourStats();
  if (octree.depth() < 1 || octree.level(0).size() == 0) return out;
  const int L = octree.depth();
  const OctreeLevel& unit = octree.level(L);

  std::vector<std::uint32_t> unitBase;
  const std::uint32_t unitVertices = numberUnitSheets(unit, unitBase);
  std::vector<VertexOrigin> origins;
  origins.reserve(unitVertices);
  std::vector<std::uint8_t> candidate;
  candidate.reserve(unitVertices);
  for (std::size_t i = 0; i < unit.size(); ++i) {
    const CellSheets& cs = cellSheets(unit[i].corners);
    for (int s = 0; s < cs.count; ++s) {
      origins.push_back(VertexOrigin{L, unit[i].key, std::uint8_t(s), false});
      candidate.push_back(cs.doubleCrossFaces[s] != 0);
    }
  }

  Builder b;
  b.candidate = &candidate;
  bool done = false;
  if (options.completeFastPath && fastPathApplies(octree)) {
    b.sum.assign(unitVertices, {0, 0, 0});
    b.served.assign(unitVertices, 0);
    done = fastMesh(octree, unitBase, b);
    if (stats) stats->fastPath = done;
  }
  if (!done) {
    b.faceStart.assign(1, 0);
    b.faceVertices.clear();
    b.edges.clear();
    b.sum.assign(unitVertices, {0, 0, 0});
    b.served.assign(unitVertices, 0);
    GeneralMesher g(octree, b, origins);
    g.run(unitBase, unitVertices);
    g.renumber(unitVertices);
  }
  candidate.resize(origins.size(), 1);  // coarse vertices

  PolygonMesh& mesh = out.mesh;
  for (std::size_t v = 0; v < origins.size(); ++v) {
    const double w = b.served[v] ? 1.0 / b.served[v] : 0.0;
    for (double& x : b.sum[v]) x *= w;
  }
  mesh.positions = std::move(b.sum);
  const std::size_t faceVertices = splitDoubledEdges(L, b, candidate, origins, mesh.positions);
  if (stats) stats->faceVertices = faceVertices;
  mesh.faceStart = std::move(b.faceStart);
  mesh.faceVertices = std::move(b.faceVertices);
  out.origins = std::move(origins);
  return out;
}

}  // namespace isoz
