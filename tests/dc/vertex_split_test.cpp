#include <catch2/catch.hpp>

#include "dc_cases.h"
#include "isoz/codec.h"
#include "isoz/core/mesh/dual_contour.h"
#include "isoz/core/mesh/vertex_split.h"
#include "mesh_checks.h"
#include "support/implicit_octree.h"

using namespace isoz;
using namespace isoz::test;

namespace {

// A closed cube of 6 quads with outward faces, corner at (x, y, z).
void addCube(PolygonMesh& m, double x, double y, double z, std::uint32_t shared = ~0u) {
  std::uint32_t v[8];
  for (int c = 0; c < 8; ++c)
    v[c] = (c == 0 && shared != ~0u) ? shared : m.addVertex({x + (c & 1), y + ((c >> 1) & 1), z + ((c >> 2) & 1)});
  m.addFace({v[0], v[2], v[3], v[1]});
  m.addFace({v[4], v[5], v[7], v[6]});
  m.addFace({v[0], v[1], v[5], v[4]});
  m.addFace({v[2], v[6], v[7], v[3]});
  m.addFace({v[0], v[4], v[6], v[2]});
  m.addFace({v[1], v[3], v[7], v[5]});
}

}  // namespace

TEST_CASE("two closed cubes sharing one corner vertex split into two manifold cubes", "[dc][split]") {
  PolygonMesh m;
  addCube(m, 0, 0, 0);
  addCube(m, -1, -1, -1);  // its corner 7 is at (0,0,0): share vertex 0 of the first cube
  // Rewire: make the second cube's corner at the origin the first cube's vertex 0.
  for (auto& v : m.faceVertices)
    if (v == 8 + 7) v = 0;
  const MeshTopology before = analyze(m);
  REQUIRE(before.watertight());
  REQUIRE(before.nonManifoldVertices == 1);
  std::vector<std::uint32_t> copyOf;
  CHECK(splitNonManifoldVertices(m, &copyOf) == 1);
  REQUIRE(copyOf == std::vector<std::uint32_t>{0});
  const MeshTopology after = analyze(m);
  CHECK(after.unusedVertices == 1);  // the second cube's own corner, no longer used
  CHECK(after.watertight());
  CHECK(after.nonManifoldVertices == 0);
  CHECK(after.components == 2);
  CHECK(after.euler() == 4);
  CHECK(m.positions.back() == m.positions[0]);
}

TEST_CASE("a manifold mesh is left as it is", "[dc][split]") {
  PolygonMesh m;
  addCube(m, 0, 0, 0);
  const PolygonMesh copy = m;
  CHECK(splitNonManifoldVertices(m) == 0);
  CHECK(m.faceVertices == copy.faceVertices);
  CHECK(m.positions == copy.positions);
}

TEST_CASE("every prefix mesh becomes a watertight manifold after splitting", "[dc][split][progressive]") {
  std::size_t splits = 0, meshes = 0;
  for (const DcCase& c : shapeCases()) {
    const SignOctree octree = implicitOctree(c.levels, c.inside);
    const std::vector<std::uint8_t> bytes = encodeStream(octree, {});
    // Every cut after the header (a cut inside it is an error, not a prefix).
    const std::size_t header = parseStream(bytes.data(), bytes.size()).headerBytes;
    for (std::size_t cut = header; cut < bytes.size(); cut += std::max<std::size_t>(1, bytes.size() / 20)) {
      DecodeOptions opt;
      opt.maxBytes = cut;
      DualContourMesh dc = dualContour(decodeStream(bytes.data(), bytes.size(), opt).octree);
      const MeshTopology before = analyze(dc.mesh);
      splits += splitNonManifoldVertices(dc.mesh);
      const MeshTopology after = analyze(dc.mesh);
      CAPTURE(c.name, cut, before.summary(), after.summary());
      REQUIRE(after.watertight());
      REQUIRE(after.nonManifoldVertices == 0);
      REQUIRE(after.repeatedHalfEdges == 0);
      REQUIRE(after.faces == before.faces);
      REQUIRE(after.edges == before.edges);
      ++meshes;
    }
  }
  CHECK(meshes > 50);
  CHECK(splits > 0);  // the prefixes did have vertices shared by several sheets
}

TEST_CASE("triangulation never doubles an edge that two quads share as a diagonal", "[dc][triangulate]") {
  // Two quads a b c d and a e c f share the opposite corners a and c, and the
  // diagonal a-c is the shorter one of both: splitting both along it would
  // give an edge with four triangles.
  PolygonMesh m;
  const std::uint32_t a = m.addVertex({0, 0, 0}), b = m.addVertex({1, -1, 0}), c = m.addVertex({0.2, 0, 0}),
                      d = m.addVertex({1, 1, 0}), e = m.addVertex({-1, 0, 1}), f = m.addVertex({-1, 0, -1});
  m.addFace({a, b, c, d});
  m.addFace({a, e, c, f});
  const MeshTopology t = analyze(triangulated(m));
  CHECK(t.faces == 4);
  CHECK(t.overusedEdges == 0);
}

TEST_CASE("triangulated final meshes stay closed oriented manifolds", "[dc][triangulate]") {
  for (const DcCase& c : shapeCases()) {
    const DualContourMesh dc = dualContour(implicitOctree(c.levels, c.inside));
    const MeshTopology t = analyze(triangulated(dc.mesh));
    CAPTURE(c.name, t.summary());
    CHECK(t.closedOrientedManifold());
  }
}
