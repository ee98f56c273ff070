// decodeSurfaceByBricks: the mesh of a whole stream without the whole octree.
//
// Each brick, as soon as decodeStreamBricks has decoded it (in parallel),
// is meshed on its own (contourBrick: the minimal edges whose four cells it
// holds) and reduced to what the rest of the mesh needs from it:
//   * its vertex positions, in world coordinates, and polygons (brick-local
//     vertex ids);
//   * its polygons that may use a doubled dual edge, set apart;
//   * its surface unit cells on the brick faces ("seam cells");
//   * its six faces as small octrees (brickFaces), for the seam sign check;
// then the brick's octree is dropped. Once every brick is done, vertex ids
// become global (brick b's first vertex is the number of vertices of the
// bricks before it: the whole octree's finest level is the concatenation of
// the bricks' finest levels, so this is decodeSurface's vertex order), the
// signs on shared faces are compared, the seam edges (minimal edges on brick
// faces, whose cells lie in two or four bricks) get their polygons from the
// seam cells, and the doubled dual edges are split among all set-apart
// polygons at once, as dualContour does (same face vertices, same order).
#include <algorithm>
#include <array>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>

#include "isoz/core/codec/decode_bricks.h"
#include "isoz/core/codec/decode_checks.h"
#include "isoz/core/octree/bricks.h"
#include "isoz/core/octree/cell_sheets.h"
#include "isoz/core/octree/point_signs.h"
#include "isoz/core/util/flat_map.h"
#include "isoz/decoder.h"

namespace isoz {
namespace {

// A surface unit cell on a brick face.
struct SeamCell {
  Key key = 0;                    // whole-octree finest-level coordinates
  std::uint32_t firstVertex = 0;  // brick-local, then global
  std::uint8_t corners = 0;
  std::uint8_t lowFaces = 0;  // bit a: on the brick's low face of axis a (local coordinate 0)
};

// A vertex of a set-apart polygon: which unit sheet it is.
struct SheetOrigin {
  std::uint32_t vertex = 0;  // brick-local, then global
  Key cell = 0;              // whole-octree coordinates
  std::uint8_t sheet = 0;
  std::uint8_t candidate = 0;
};

struct BrickPart {
  std::vector<Vec3> positions;  // world coordinates
  PolygonMesh faces;            // brick-local vertex ids, no positions
  ContourPolygons deferred;     // brick-local vertex ids, whole-octree edge records
  std::vector<SheetOrigin> deferredSheets;
  std::vector<SeamCell> seam;
  std::array<std::array<SignOctree, 2>, 3> face;  // brickFaces
  std::uint32_t vertexCount = 0;
  // When the brick's own polygons went to a sink: the brick-local ids (sorted)
  // and positions of the vertices the seams and set-apart polygons may use.
  std::vector<std::uint32_t> keptIds;
  std::vector<Vec3> keptPositions;
};

Key shiftKey(Key k, const std::array<std::uint32_t, 3>& by) {
  return packKey(keyX(k) + by[0], keyY(k) + by[1], keyZ(k) + by[2]);
}

// Dual Contouring's position of a unit sheet without geometry: the mean of
// the midpoints of the sign-changing edges it serves, summed (exactly: half
// integers) and scaled as dualContour does, so the result is bit-identical.
void barycenters(std::uint8_t corners, const std::array<std::uint32_t, 3>& cell, Vec3* out) {
  const CellSheets& cs = cellSheets(corners);
  double sum[kMaxCellSheets][3] = {};
  int served[kMaxCellSheets] = {};
  const std::uint16_t mask = changingEdges(corners);
  for (int e = 0; e < kCellEdgeCount; ++e) {
    if (!((mask >> e) & 1)) continue;
    const int c0 = edgeCorner0(e), s = cs.edgeSheet[e];
    double m[3] = {double(cell[0] + std::uint32_t(cornerDx(c0))), double(cell[1] + std::uint32_t(cornerDy(c0))),
                   double(cell[2] + std::uint32_t(cornerDz(c0)))};
    m[edgeAxis(e)] += 0.5;
    for (int a = 0; a < 3; ++a) sum[s][a] += m[a];
    ++served[s];
  }
  for (int s = 0; s < cs.count; ++s) {
    const double w = served[s] ? 1.0 / served[s] : 0.0;
    out[s] = {sum[s][0] * w, sum[s][1] * w, sum[s][2] * w};
  }
}

BrickPart reduceBrick(const DecodedBrick& d) {
  const bool hasGeometry = d.streamHasGeometry;
  const SignOctree& t = *d.octree;
  const int n = t.depth();
  const std::uint32_t last = (std::uint32_t(1) << n) - 1;
  const std::array<std::uint32_t, 3> offset = {std::uint32_t(d.offset[0]), std::uint32_t(d.offset[1]),
                                               std::uint32_t(d.offset[2])};
  BrickPart p;
  BrickContour c = contourBrick(t);
  p.vertexCount = c.vertexCount;
  p.faces = std::move(c.faces);
  const OctreeLevel& unit = t.level(n);

  // Positions: decoded, or Dual Contouring's.
  if (hasGeometry) {
    if (d.geometry->positions.size() != c.vertexCount)
      throw FormatError("corrupted stream: brick " + std::to_string(d.index) + " has " +
                        std::to_string(d.geometry->positions.size()) + " vertex positions for " +
                        std::to_string(c.vertexCount) + " vertices");
    // Taken, not copied: a fresh array as large as the brick's mesh, first
    // touched, cost more than the copy.
    p.positions = std::move(d.geometry->positions);
    for (Vec3& q : p.positions) q = {q[0] + d.offset[0], q[1] + d.offset[1], q[2] + d.offset[2]};
  } else {
    p.positions.resize(c.vertexCount);
    for (std::size_t i = 0; i < unit.size(); ++i)
      if (!unit[i].homogeneous())
        barycenters(unit[i].corners, unpackKey(shiftKey(unit[i].key, offset)), &p.positions[c.unitBase[i]]);
  }
  // To world coordinates here, in the decoding threads (latticeToWorld's
  // arithmetic, so the same bits), not in one pass over the joined mesh.
  {
    const auto& o = d.header->domain.origin;
    for (Vec3& q : p.positions) q = d.header->transform.apply(q[0] + o[0], q[1] + o[1], q[2] + o[2]);
  }

  // Seam cells.
  for (std::size_t i = 0; i < unit.size(); ++i) {
    const OctreeCell& cell = unit[i];
    if (cell.homogeneous()) continue;
    const std::array<std::uint32_t, 3> k = unpackKey(cell.key);
    std::uint8_t low = 0;
    bool onFace = false;
    for (int a = 0; a < 3; ++a) {
      if (k[std::size_t(a)] == 0) low |= std::uint8_t(1 << a), onFace = true;
      if (k[std::size_t(a)] == last) onFace = true;
    }
    if (onFace) p.seam.push_back(SeamCell{shiftKey(cell.key, offset), c.unitBase[i], cell.corners, low});
  }

  // Set-apart polygons: edge records in whole-octree coordinates, and the
  // sheets they use.
  p.deferred = std::move(c.deferred);
  for (EdgeRecord& r : p.deferred.edges) r.start = shiftKey(r.start, offset);
  std::vector<std::uint32_t> used(p.deferred.faceVertices);
  std::sort(used.begin(), used.end());
  used.erase(std::unique(used.begin(), used.end()), used.end());
  for (std::uint32_t v : used) {
    const std::size_t i =
        std::size_t(std::upper_bound(c.unitBase.begin(), c.unitBase.end(), v) - c.unitBase.begin()) - 1;
    const std::uint8_t sheet = std::uint8_t(v - c.unitBase[i]);
    p.deferredSheets.push_back(SheetOrigin{v, shiftKey(unit[i].key, offset), sheet,
                                           std::uint8_t(cellSheets(unit[i].corners).doubleCrossFaces[sheet] != 0)});
  }

  p.face = brickFaces(t);
  return p;
}

// Hands the brick's own polygons (and all its positions) to the sink and
// keeps only the positions of the vertices used after all bricks: those of
// its seam cells' sheets and of its set-apart polygons.
void sinkBrick(BrickPart& p, const SurfacePieceSink& sink) {
  std::vector<std::uint32_t>& kept = p.keptIds;
  for (const SeamCell& c : p.seam)
    for (int k = 0; k < cellSheets(c.corners).count; ++k) kept.push_back(c.firstVertex + std::uint32_t(k));
  for (const SheetOrigin& o : p.deferredSheets) kept.push_back(o.vertex);
  std::sort(kept.begin(), kept.end());
  kept.erase(std::unique(kept.begin(), kept.end()), kept.end());
  p.keptPositions.reserve(kept.size());
  for (std::uint32_t v : kept) {
    if (v >= p.positions.size()) throw std::logic_error("decodeSurfaceByBricks: a seam vertex beyond its brick");
    p.keptPositions.push_back(p.positions[v]);
  }
  PolygonMesh m = std::move(p.faces);
  m.positions = std::move(p.positions);
  p.faces = PolygonMesh();
  p.positions = std::vector<Vec3>();
  sink(std::move(m));
}

// The last piece for a sink: the seam and set-apart polygons with their own
// vertices (positions from the bricks' kept ones and the face vertices).
PolygonMesh ownVerticesPiece(const PolygonMesh& faces, const std::vector<std::unique_ptr<BrickPart>>& parts,
                             const std::vector<std::uint32_t>& base, const std::vector<Vec3>& worldFacePositions) {
  const std::uint32_t total = base.back();
  std::vector<std::uint32_t> ids(faces.faceVertices);
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  PolygonMesh out;
  out.positions.reserve(ids.size());
  for (std::uint32_t v : ids) {
    if (v >= total) {
      if (v - total >= worldFacePositions.size()) throw std::logic_error("decodeSurfaceByBricks: unknown face vertex");
      out.positions.push_back(worldFacePositions[v - total]);
      continue;
    }
    const std::size_t b = std::size_t(std::upper_bound(base.begin(), base.end(), v) - base.begin()) - 1;
    const std::vector<std::uint32_t>& kept = parts[b]->keptIds;
    const auto it = std::lower_bound(kept.begin(), kept.end(), v - base[b]);
    if (it == kept.end() || *it != v - base[b])
      throw std::logic_error("decodeSurfaceByBricks: a seam vertex was not kept");
    out.positions.push_back(parts[b]->keptPositions[std::size_t(it - kept.begin())]);
  }
  out.faceStart = faces.faceStart;
  out.faceVertices.resize(faces.faceVertices.size());
  for (std::size_t i = 0; i < faces.faceVertices.size(); ++i)
    out.faceVertices[i] = std::uint32_t(std::lower_bound(ids.begin(), ids.end(), faces.faceVertices[i]) - ids.begin());
  return out;
}

}  // namespace

namespace {

// Phase 1, in the decoding threads: each brick reduced (reduceBrick) and
// kept under a lock, its inside points added, and the signs on each face it
// shares with a brick reduced before it compared (decodeStream's check, on
// faces, by whichever of the two bricks is reduced second: after all bricks
// it was a serial tenth of a 2048^3 decode).
class BrickParts {
 public:
  BrickParts(SparseBitGrid* insidePoints, const SurfacePieceSink* sink) : insidePoints_(insidePoints), sink_(sink) {}

  void take(const DecodedBrick& d) {
    auto p = std::make_unique<BrickPart>(reduceBrick(d));
    if (sink_) sinkBrick(*p, *sink_);
    std::call_once(setUp_, [&] { index(*d.brickKeys); });
    Seam seams[6];
    const int seamCount = keep(d, std::move(p), seams);
    for (int i = 0; i < seamCount; ++i) {
      const Seam& m = seams[i];
      seamFailure_[3 * m.low + std::size_t(m.axis)] = brickSeamFailure(
          d.header->brickLevel, m.low, m.high, m.axis, m.lowPart->face[m.axis][1], m.highPart->face[m.axis][0]);
    }
  }

  // Once every brick is decoded: all of them, their seams agreeing (the
  // first failure in brick order is thrown, as checkBrickSeams would).
  std::vector<std::unique_ptr<BrickPart>> finish(const Decoded& dec) {
    const std::vector<Key> keys = brickKeys(dec.octree, dec.header.brickLevel);
    if (parts_.size() != keys.size()) throw std::logic_error("decodeSurfaceByBricks: a brick was not handed over");
    for (const auto& p : parts_)
      if (!p) throw std::logic_error("decodeSurfaceByBricks: a brick was not handed over");
    if (insidePoints_) addInsidePoints(dec.octree, {0, 0, 0}, *insidePoints_);  // the top's cells above the bricks
    for (const std::string& f : seamFailure_)
      if (!f.empty()) throw FormatError(f);
    for (auto& p : parts_)
      for (auto& f : p->face) f[0] = SignOctree(), f[1] = SignOctree();
    return std::move(parts_);
  }

 private:
  // A face shared with a brick reduced before: `low` is the brick below it on `axis`.
  struct Seam {
    std::size_t low, high;
    int axis;
    const BrickPart *lowPart, *highPart;
  };

  void index(const std::vector<Key>& keys) {
    brickIndex_.reserve(keys.size());
    for (std::size_t b = 0; b < keys.size(); ++b) brickIndex_.insert(keys[b], std::uint32_t(b));
    ready_.assign(keys.size(), nullptr);
    seamFailure_.resize(3 * keys.size());
  }

  // Under the lock: the part kept, and its seams with the bricks ready before it.
  int keep(const DecodedBrick& d, std::unique_ptr<BrickPart> p, Seam* seams) {
    std::lock_guard<std::mutex> lock(lock_);
    if (insidePoints_)
      addInsidePoints(*d.octree, {std::uint32_t(d.offset[0]), std::uint32_t(d.offset[1]), std::uint32_t(d.offset[2])},
                      *insidePoints_);
    if (parts_.size() <= d.index) parts_.resize(d.index + 1);
    BrickPart* mine = p.get();
    parts_[d.index] = std::move(p);
    ready_[d.index] = mine;
    const std::uint32_t last = (std::uint32_t(1) << d.header->brickLevel) - 1;
    int seamCount = 0;
    for (int axis = 0; axis < 3; ++axis)
      for (int up = 0; up < 2; ++up) {
        std::uint32_t k[3] = {keyX(d.key), keyY(d.key), keyZ(d.key)};
        if (up ? k[axis] == last : k[axis] == 0) continue;
        k[axis] = up ? k[axis] + 1 : k[axis] - 1;
        const std::uint32_t* n = brickIndex_.find(packKey(k[0], k[1], k[2]));
        if (!n || !ready_[*n]) continue;
        seams[seamCount++] = up ? Seam{d.index, *n, axis, mine, ready_[*n]} : Seam{*n, d.index, axis, ready_[*n], mine};
      }
    return seamCount;
  }

  SparseBitGrid* insidePoints_;
  const SurfacePieceSink* sink_;
  std::vector<std::unique_ptr<BrickPart>> parts_;
  std::mutex lock_;
  std::once_flag setUp_;
  FlatMap<std::uint32_t> brickIndex_;  // brick key -> index
  std::vector<BrickPart*> ready_;      // by index; null until reduced
  // seamFailure_[3 b + axis]: the message for brick b's high face of `axis`.
  std::vector<std::string> seamFailure_;
};

// Phase 2: global vertex ids. base[b] is brick b's first vertex, base.back()
// the bricks' vertex count.
std::vector<std::uint32_t> globalBases(const std::vector<std::unique_ptr<BrickPart>>& parts) {
  std::vector<std::uint32_t> base(parts.size() + 1, 0);
  for (std::size_t b = 0; b < parts.size(); ++b) {
    if (std::uint64_t(base[b]) + parts[b]->vertexCount > 0xFFFFFFFFu)
      throw LimitError("the stream decodes to more than 2^32 - 1 vertices");
    base[b + 1] = base[b] + parts[b]->vertexCount;
  }
  return base;
}

// Every brick's seam cells with global ids, found by key.
struct SeamCells {
  std::vector<SeamCell> cells;
  FlatMap<std::uint32_t> index;
};
SeamCells gatherSeamCells(const std::vector<std::unique_ptr<BrickPart>>& parts,
                          const std::vector<std::uint32_t>& base) {
  SeamCells s;
  std::size_t n = 0;
  for (const auto& p : parts) n += p->seam.size();
  s.cells.reserve(n);
  for (std::size_t b = 0; b < parts.size(); ++b) {
    for (SeamCell c : parts[b]->seam) {
      c.firstVertex += base[b];
      s.cells.push_back(c);
    }
    parts[b]->seam = std::vector<SeamCell>();
  }
  s.index.reserve(s.cells.size());
  for (std::size_t i = 0; i < s.cells.size(); ++i) s.index.insert(s.cells[i].key, std::uint32_t(i));
  return s;
}

// The set-apart polygons (that may use a doubled dual edge) of every brick
// and of the seams, and the sheets they use; global ids.
struct SetApart {
  ContourPolygons polygons;
  std::vector<SheetOrigin> sheets;
};
void gatherSetApart(const std::vector<std::unique_ptr<BrickPart>>& parts, const std::vector<std::uint32_t>& base,
                    SetApart& out) {
  for (std::size_t b = 0; b < parts.size(); ++b) {
    const ContourPolygons& d = parts[b]->deferred;
    for (std::size_t f = 0; f < d.size(); ++f) {
      std::uint32_t v[4];  // a complete brick's polygons are quads
      const std::uint32_t n = d.faceStart[f + 1] - d.faceStart[f];
      if (n > 4) throw std::logic_error("decodeSurfaceByBricks: a brick polygon with more than 4 vertices");
      for (std::uint32_t k = 0; k < n; ++k) v[k] = d.faceVertices[d.faceStart[f] + k] + base[b];
      out.polygons.add(v, n, d.edges[f]);
    }
    for (SheetOrigin o : parts[b]->deferredSheets) {
      o.vertex += base[b];
      out.sheets.push_back(o);
    }
    parts[b]->deferred = ContourPolygons();
    parts[b]->deferredSheets = std::vector<SheetOrigin>();
  }
}

// Phase 3, seam polygons: each minimal edge on a brick face is emitted by the
// cell whose corner 0 starts it, as dualContour's sweep does; that cell is on
// a low face of its brick across the edge's other axes. The polygons that
// may use a doubled dual edge are set apart, the others returned.
PolygonMesh seamPolygons(const SeamCells& seam, SetApart& setApart) {
  PolygonMesh faces;
  for (const SeamCell& c : seam.cells) {
    if (!c.lowFaces) continue;
    const std::uint8_t m = c.corners;
    const int s0 = m & 1;
    const std::uint32_t at[3] = {keyX(c.key), keyY(c.key), keyZ(c.key)};
    for (int a = 0; a < 3; ++a) {
      if (((m >> (1 << a)) & 1) == s0) continue;
      const int a1 = otherAxis1(a), a2 = otherAxis2(a);
      if (!((c.lowFaces >> a1) & 1) && !((c.lowFaces >> a2) & 1)) continue;  // inside the brick
      if (at[a1] == 0 || at[a2] == 0) continue;                              // on the domain boundary
      std::uint32_t v[4];
      const SeamCell* cells[4];
      for (int k = 0; k < 4; ++k) {
        const int j1 = kSlotJ[a][k][0], j2 = kSlotJ[a][k][1];
        std::uint32_t q[3] = {at[0], at[1], at[2]};
        q[a1] += std::uint32_t(j1) - 1;
        q[a2] += std::uint32_t(j2) - 1;
        const std::uint32_t* i = seam.index.find(packKey(q[0], q[1], q[2]));
        if (!i) throw FormatError("corrupted stream: a surface edge on a brick face has no cell beyond it");
        cells[k] = &seam.cells[*i];
        v[k] =
            cells[k]->firstVertex + std::uint32_t(cellSheets(cells[k]->corners).edgeSheet[cellEdge(a, 1 - j1, 1 - j2)]);
      }
      if (!s0) std::swap(v[1], v[3]), std::swap(cells[1], cells[3]);
      bool mayDouble = false;
      std::uint8_t cand[4];
      for (int k = 0; k < 4; ++k)
        cand[k] = cellSheets(cells[k]->corners).doubleCrossFaces[v[k] - cells[k]->firstVertex] != 0;
      for (int k = 0; k < 4; ++k) mayDouble = mayDouble || (cand[k] && cand[(k + 1) % 4]);
      if (!mayDouble) {
        faces.addFace(v, 4);
        continue;
      }
      setApart.polygons.add(v, 4, EdgeRecord{c.key, std::uint8_t(a), 0, std::uint8_t(s0)});
      for (int k = 0; k < 4; ++k)
        setApart.sheets.push_back(
            SheetOrigin{v[k], cells[k]->key, std::uint8_t(v[k] - cells[k]->firstVertex), cand[k]});
    }
  }
  return faces;
}

// Phase 4, doubled dual edges, among all set-apart polygons at once, in
// compact ids that keep the global order (so face vertices come out in
// dualContour's order). The new face vertices get ids from `total` on, their
// lattice positions go to `facePositions`; returns their count.
std::size_t splitSetApart(int L, std::uint32_t total, SetApart& s, std::vector<Vec3>& facePositions) {
  std::vector<SheetOrigin>& sheets = s.sheets;
  std::sort(sheets.begin(), sheets.end(),
            [](const SheetOrigin& x, const SheetOrigin& y) { return x.vertex < y.vertex; });
  sheets.erase(std::unique(sheets.begin(), sheets.end(),
                           [](const SheetOrigin& x, const SheetOrigin& y) { return x.vertex == y.vertex; }),
               sheets.end());
  std::vector<std::uint8_t> candidate(sheets.size());
  std::vector<VertexOrigin> origins(sheets.size());
  for (std::size_t i = 0; i < sheets.size(); ++i) {
    candidate[i] = sheets[i].candidate;
    origins[i] = VertexOrigin{L, sheets[i].cell, sheets[i].sheet, false};
  }
  const auto compact = [&](std::uint32_t v) {
    const auto it = std::lower_bound(sheets.begin(), sheets.end(), v,
                                     [](const SheetOrigin& x, std::uint32_t w) { return x.vertex < w; });
    if (it == sheets.end() || it->vertex != v) throw std::logic_error("decodeSurfaceByBricks: unknown sheet");
    return std::uint32_t(it - sheets.begin());
  };
  ContourPolygons& polygons = s.polygons;
  for (std::uint32_t& v : polygons.faceVertices) v = compact(v);
  const std::size_t faceVertices = splitDoubledEdges(L, polygons, candidate, origins, facePositions);
  const std::uint32_t nc = std::uint32_t(sheets.size());
  for (std::uint32_t& v : polygons.faceVertices) v = v < nc ? sheets[v].vertex : total + (v - nc);
  return faceVertices;
}

// The seam polygons, then the set-apart ones.
PolygonMesh afterBrickFaces(PolygonMesh seamFaces, const ContourPolygons& setApart) {
  PolygonMesh faces;
  faces.faceStart = std::move(seamFaces.faceStart);
  faces.faceVertices = std::move(seamFaces.faceVertices);
  for (std::size_t f = 0; f < setApart.size(); ++f)
    faces.addFace(setApart.faceVertices.data() + setApart.faceStart[f],
                  setApart.faceStart[f + 1] - setApart.faceStart[f]);
  return faces;
}

DecodedSurface bricksToSurface(const std::uint8_t* data, std::size_t size, const DecodeOptions& options,
                               std::vector<PolygonMesh>* pieces, SparseBitGrid* insidePoints,
                               const SurfacePieceSink* sink) {
  DecodedSurface s;
  BrickParts collect(insidePoints, sink);
  // The whole lattice's inside points; the header gives its depth (and is checked again by the decode).
  if (insidePoints) *insidePoints = SparseBitGrid(std::max(1, parseStreamHeader(data, size).domain.levels));
  s.decoded = decodeStreamBricks(data, size, options, [&](const DecodedBrick& d) { collect.take(d); });
  const Decoded& dec = s.decoded;
  std::vector<std::unique_ptr<BrickPart>> parts = collect.finish(dec);

  const std::vector<std::uint32_t> base = globalBases(parts);
  SetApart setApart;
  PolygonMesh seamFaces;
  {
    const SeamCells seam = gatherSeamCells(parts, base);
    gatherSetApart(parts, base, setApart);
    seamFaces = seamPolygons(seam, setApart);
  }
  std::vector<Vec3> facePositions;
  s.meshing.faceVertices = splitSetApart(dec.header.domain.levels, base.back(), setApart, facePositions);
  PolygonMesh rest = afterBrickFaces(std::move(seamFaces), setApart.polygons);
  setApart = SetApart();

  if (sink) {
    PolygonMesh world;
    world.positions = std::move(facePositions);
    latticeToWorld(world, dec.header);
    PolygonMesh last = ownVerticesPiece(rest, parts, base, world.positions);
    parts.clear();
    (*sink)(std::move(last));
    return s;
  }

  // The mesh: the bricks' vertices in order, then the face vertices; the
  // bricks' polygons, the seams', the set-apart ones. As pieces (each
  // brick's arrays, ids made global in place, then one piece for the rest)
  // or joined.
  std::vector<PolygonMesh> own;
  std::vector<PolygonMesh>& out = pieces ? *pieces : own;
  out.clear();
  out.reserve(parts.size() + 1);
  for (std::size_t b = 0; b < parts.size(); ++b) {
    BrickPart& p = *parts[b];
    PolygonMesh m = std::move(p.faces);
    m.positions = std::move(p.positions);
    for (std::uint32_t& v : m.faceVertices) v += base[b];
    parts[b].reset();
    out.push_back(std::move(m));  // positions in world coordinates already (reduceBrick)
  }
  rest.positions = std::move(facePositions);
  latticeToWorld(rest, dec.header);
  out.push_back(std::move(rest));
  if (!pieces) s.mesh = joinPieces(std::move(own));
  return s;
}

}  // namespace

DecodedSurface decodeSurfaceByBricks(const std::uint8_t* data, std::size_t size, const DecodeOptions& options,
                                     std::vector<PolygonMesh>* pieces, SparseBitGrid* insidePoints) {
  return bricksToSurface(data, size, options, pieces, insidePoints, nullptr);
}

DecodedSurface decodeSurfaceToSink(const std::uint8_t* data, std::size_t size, const SurfacePieceSink& sink,
                                   const DecodeOptions& options, SparseBitGrid* insidePoints) {
  return bricksToSurface(data, size, options, nullptr, insidePoints, &sink);
}

}  // namespace isoz
