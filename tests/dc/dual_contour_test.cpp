#include <catch2/catch.hpp>

#include <algorithm>
#include <random>

#include "dc/dc_cases.h"
#include "dc/mesh_checks.h"
#include "isoz/codec.h"
#include "isoz/core/mesh/dual_contour.h"
#include "isoz/core/mesh/sign_topology.h"
#include "isoz/core/octree/cell_sheets.h"

using namespace isoz;
using namespace isoz::test;

namespace {

// Everything the final mesh of a complete octree must satisfy.
void checkFinalMesh(const SignOctree& t, const DcCase& c, std::size_t* faceVertices = nullptr) {
  DualContourStats stats;
  const DualContourMesh dc = dualContour(t, DualContourOptions(), &stats);
  const MeshTopology topo = analyze(dc.mesh);
  INFO(topo.summary());
  CHECK(topo.closedOrientedManifold());
  CHECK(topo.volume > 0);
  REQUIRE(dc.origins.size() == dc.mesh.vertexCount());
  // One vertex per sheet of every surface cell, plus the face vertices.
  std::size_t sheets = 0, faceVerts = 0;
  for (const OctreeCell& cell : t.level(t.depth()).cells()) sheets += cellSheets(cell.corners).count;
  for (const VertexOrigin& o : dc.origins) faceVerts += o.faceVertex;
  CHECK(dc.mesh.vertexCount() == sheets + faceVerts);
  CHECK(faceVerts == stats.faceVertices);
  // The count without meshing (the encoder's rate denominator) agrees.
  CHECK(meshVertexCount(t) == dc.mesh.vertexCount());
  {
    // ... and so does the count from the surface cells alone, in any order
    // (the encoder counts before it builds the octree).
    std::vector<Key> cells;
    std::vector<std::uint8_t> corners;
    for (const OctreeCell& cell : t.level(t.depth()).cells())
      if (!cell.homogeneous()) cells.push_back(cell.key), corners.push_back(cell.corners);
    std::reverse(cells.begin(), cells.end());
    std::reverse(corners.begin(), corners.end());
    CHECK(meshVertexCount(t.depth(), cells, corners) == dc.mesh.vertexCount());
  }
  if (faceVertices) *faceVertices += faceVerts;
  // Topology from the signs alone.
  const std::int64_t chi = surfaceEulerCharacteristic(t);
  CHECK(topo.euler() == chi);
  const SignComponents comp = signComponents(denseSigns(t));
  CHECK(topo.components == comp.surfaces);
  if (c.components >= 0) {
    CHECK(topo.components == std::size_t(c.components));
    CHECK(totalGenus(topo.components, topo.euler()) == c.genus);
  }
  // Vertices of unit sheets lie in their cells.
  for (std::size_t v = 0; v < dc.origins.size(); ++v) {
    const VertexOrigin& o = dc.origins[v];
    const Vec3& p = dc.mesh.positions[v];
    const double x = keyX(o.cell), y = keyY(o.cell), z = keyZ(o.cell);
    CHECK(o.level == t.depth());
    CHECK((p[0] >= x && p[0] <= x + 1 && p[1] >= y && p[1] <= y + 1 && p[2] >= z && p[2] <= z + 1));
  }
}

std::size_t prefixAtLevel(const StreamStats& st, int l) {
  std::size_t bytes = st.headerBytes;
  for (int k = 0; k < l && k < int(st.levels.size()); ++k) bytes += st.levels[k].chunkBytes;
  return bytes;
}

// What the partial meshes exercised.
struct PrefixTally {
  int meshes = 0;
  std::size_t coarseVertices = 0;       // vertices of leaves coarser than unit cells
  std::size_t faceVertices = 0;         // doubled edges split
  std::size_t nonManifoldVertices = 0;  // allowed before the last level (information only)
};

// Meshes of partly decoded octrees: watertight (every edge of exactly two
// faces) and consistently oriented.
void checkPrefixes(const SignOctree& t, int randomCuts, std::uint32_t seed, PrefixTally& tally) {
  StreamStats st;
  const std::vector<std::uint8_t> bytes = encodeStream(t, {}, {}, &st);
  std::vector<std::size_t> cuts;
  for (int l = 0; l <= t.depth(); ++l) cuts.push_back(prefixAtLevel(st, l));
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(st.headerBytes, bytes.size());
  for (int k = 0; k < randomCuts; ++k) cuts.push_back(pick(rng));
  for (std::size_t k = 0; k < cuts.size(); ++k) {
    const std::size_t cut = cuts[k];
    CAPTURE(cut, bytes.size());
    DecodeOptions opt;
    opt.maxBytes = cut;
    const Decoded d = decodeStream(bytes.data(), bytes.size(), opt);
    if (k <= std::size_t(t.depth())) CHECK(d.levelsComplete == int(k));  // the cuts after each level
    DualContourStats stats;
    const DualContourMesh dc = dualContour(d.octree, DualContourOptions(), &stats);
    const MeshTopology topo = analyze(dc.mesh);
    INFO(topo.summary() << " levelsComplete=" << d.levelsComplete);
    CHECK(topo.watertight());
    CHECK(topo.unusedVertices == 0);
    CHECK(topo.repeatedHalfEdges == 0);
    if (d.complete) CHECK(topo.closedOrientedManifold());
    ++tally.meshes;
    for (const VertexOrigin& o : dc.origins) tally.coarseVertices += o.level < t.depth();
    tally.faceVertices += stats.faceVertices;
    tally.nonManifoldVertices += topo.nonManifoldVertices;
  }
}

}  // namespace

TEST_CASE("final meshes of synthetic shapes are closed oriented manifolds with the right topology", "[dc]") {
  for (const DcCase& c : shapeCases()) {
    CAPTURE(c.name);
    checkFinalMesh(implicitOctree(c.levels, c.inside), c);
  }
}

TEST_CASE("a single voxel gives a small closed cube (the dual of Marching Cubes' octahedron)", "[dc]") {
  const SignOctree t = implicitOctree(4, box(5, 9, 3, 5, 9, 3));
  const DualContourMesh dc = dualContour(t);
  const MeshTopology topo = analyze(dc.mesh);
  CHECK(topo.vertices == 8);
  CHECK(topo.edges == 12);
  CHECK(topo.faces == 6);
  CHECK(topo.closedOrientedManifold());
  // Each of the 8 cells around the voxel serves its 3 edges that end at the
  // voxel: the barycenter of their midpoints is 1/6 away along every axis.
  for (const Vec3& p : dc.mesh.positions) {
    CHECK(std::fabs(p[0] - 5) == Approx(1.0 / 6));
    CHECK(std::fabs(p[1] - 9) == Approx(1.0 / 6));
    CHECK(std::fabs(p[2] - 3) == Approx(1.0 / 6));
  }
  CHECK(topo.volume == Approx(1.0 / 27));
  // Faces are quads with the outward normal pointing away from the voxel.
  for (std::size_t f = 0; f < dc.mesh.faceCount(); ++f) {
    REQUIRE(dc.mesh.faceSize(f) == 4);
    const std::uint32_t* v = dc.mesh.face(f);
    double n[3] = {0, 0, 0}, c[3] = {0, 0, 0};
    for (int i = 0; i < 4; ++i) {
      const Vec3 &a = dc.mesh.positions[v[i]], &b = dc.mesh.positions[v[(i + 1) % 4]];
      n[0] += (a[1] - b[1]) * (a[2] + b[2]);
      n[1] += (a[2] - b[2]) * (a[0] + b[0]);
      n[2] += (a[0] - b[0]) * (a[1] + b[1]);
      for (int k = 0; k < 3; ++k) c[k] += a[k] / 4;
    }
    CHECK(n[0] * (c[0] - 5) + n[1] * (c[1] - 9) + n[2] * (c[2] - 3) > 0);
  }
}

TEST_CASE("random sign fields: manifold, Euler characteristic and components from the signs", "[dc][random]") {
  std::size_t faceVertices = 0;
  for (const DcCase& c : randomCases(150, 4)) {
    CAPTURE(c.name);
    checkFinalMesh(implicitOctree(c.levels, c.inside), c, &faceVertices);
  }
  for (const DcCase& c : randomCases(8, 5)) {
    CAPTURE(c.name);
    checkFinalMesh(implicitOctree(c.levels, c.inside), c, &faceVertices);
  }
  // Random fields do produce doubled edges, so the split is exercised.
  CHECK(faceVertices > 0);
  WARN("face vertices in random fields: " << faceVertices);
}

TEST_CASE("the general path gives the same mesh as the complete-octree sweep", "[dc]") {
  std::vector<DcCase> cases = shapeCases();
  for (DcCase& c : randomCases(20, 4)) cases.push_back(c);
  for (const DcCase& c : cases) {
    CAPTURE(c.name);
    const SignOctree t = implicitOctree(c.levels, c.inside);
    DualContourStats fastStats, generalStats;
    const DualContourMesh fast = dualContour(t, DualContourOptions(), &fastStats);
    DualContourOptions opt;
    opt.completeFastPath = false;
    const DualContourMesh general = dualContour(t, opt, &generalStats);
    CHECK(fastStats.fastPath);
    CHECK(!generalStats.fastPath);
    REQUIRE(fast.mesh.vertexCount() == general.mesh.vertexCount());
    CHECK(fast.mesh.positions == general.mesh.positions);
    for (std::size_t v = 0; v < fast.origins.size(); ++v) {
      CHECK(fast.origins[v].cell == general.origins[v].cell);
      CHECK(fast.origins[v].sheet == general.origins[v].sheet);
      CHECK(fast.origins[v].faceVertex == general.origins[v].faceVertex);
    }
    CHECK(canonicalFaces(fast.mesh) == canonicalFaces(general.mesh));
  }
}

TEST_CASE("meshes of partly decoded octrees are watertight after every level and at random prefixes",
          "[dc][progressive]") {
  PrefixTally tally;
  std::uint32_t seed = 1;
  for (const DcCase& c : shapeCases()) {
    CAPTURE(c.name);
    checkPrefixes(implicitOctree(c.levels, c.inside), 25, seed++, tally);
  }
  for (const DcCase& c : randomCases(4, 4)) {
    CAPTURE(c.name);
    checkPrefixes(implicitOctree(c.levels, c.inside), 8, seed++, tally);
  }
  // The prefixes did mix cell sizes and split doubled coarse edges.
  CHECK(tally.coarseVertices > 0);
  CHECK(tally.faceVertices > 0);
  WARN(tally.meshes << " partial meshes: " << tally.coarseVertices << " coarse-leaf vertices, " << tally.faceVertices
                    << " face vertices, " << tally.nonManifoldVertices << " non-manifold vertices");
}

TEST_CASE("a partial octree with coarse inhomogeneous leaves still meshes crack-free", "[dc][progressive]") {
  // Hand-built from a complete octree: levels up to `cut` are kept whole;
  // below it only the half x < 32 is refined further. In the other half the
  // refined level-`cut` cells are leaves for meshing: Refined cells whose
  // children are missing, or (odd y) Pending cells. Both halves meet at
  // x = 32 with cells of every size.
  for (const DcCase& c : shapeCases()) {
    const SignOctree full = implicitOctree(c.levels, c.inside);
    const int L = full.depth();
    for (int cut = 1; cut < L; ++cut) {
      CAPTURE(c.name, cut);
      SignOctree t(full.domain());
      const std::uint32_t half = std::uint32_t(1) << (L - 1);
      for (int l = 0; l <= L; ++l)
        for (const OctreeCell& cell : full.level(l).cells()) {
          if (l > 0) {
            const OctreeCell* parent = t.find(l - 1, parentKey(cell.key));
            if (!parent || parent->state != CellState::Refined) continue;
            if (l > cut && (keyX(cell.key) << (L - l)) >= half) continue;
          }
          OctreeCell copy = cell;
          if (l == cut && copy.state == CellState::Refined && (keyX(cell.key) << (L - l)) >= half &&
              (keyY(cell.key) & 1))
            copy.state = CellState::Pending;
          t.level(l).add(copy);
        }
      const DualContourMesh dc = dualContour(t);
      const MeshTopology topo = analyze(dc.mesh);
      INFO(topo.summary());
      CHECK(topo.watertight());
      CHECK(topo.unusedVertices == 0);
      CHECK(topo.repeatedHalfEdges == 0);
    }
  }
}
