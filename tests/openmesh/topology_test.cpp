#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>

#include "isoz/topology.h"
#include "openmesh/test_meshes.h"

using namespace isoz;
using namespace isoz::test;

TEST_CASE("cube: 8 vertices, 12 edges, 6 quads, genus 0, watertight", "[topology]") {
  const MeshTopology t = computeTopology(cube());
  CHECK(t.vertices == 8);
  CHECK(t.unreferencedVertices == 0);
  CHECK(t.edges == 12);
  CHECK(t.faces == 6);
  CHECK(t.quads == 6);
  CHECK(t.triangles == 0);
  CHECK(t.components == 1);
  CHECK(t.eulerCharacteristic == 2);
  REQUIRE(t.genus);
  CHECK(*t.genus == 0);
  CHECK(t.boundaryEdges == 0);
  CHECK(t.nonmanifoldEdges == 0);
  CHECK(t.nonmanifoldVertices == 0);
  CHECK(t.manifold);
  CHECK(t.watertight);
  CHECK(t.oriented);
  CHECK(t.orientable);
  CHECK(!t.bbox.empty);
  CHECK(t.bbox.min == Vec3{0, 0, 0});
  CHECK(t.bbox.max == Vec3{1, 1, 1});
  CHECK(t.bbox.diagonal == Approx(std::sqrt(3.0)));
}

TEST_CASE("the same cube triangulated has the same topology", "[topology]") {
  const MeshTopology t = computeTopology(triangulated(cube()));
  CHECK(t.vertices == 8);
  CHECK(t.edges == 18);  // 12 + one diagonal per quad
  CHECK(t.faces == 12);
  CHECK(t.triangles == 12);
  REQUIRE(t.genus);
  CHECK(*t.genus == 0);
  CHECK(t.watertight);
  CHECK(t.oriented);
}

TEST_CASE("torus grid: genus 1", "[topology]") {
  const int n = 24, m = 12;
  const MeshTopology t = computeTopology(torusGrid(n, m));
  CHECK(t.vertices == std::size_t(n * m));
  CHECK(t.edges == std::size_t(2 * n * m));
  CHECK(t.faces == std::size_t(n * m));
  CHECK(t.eulerCharacteristic == 0);
  CHECK(t.components == 1);
  REQUIRE(t.genus);
  CHECK(*t.genus == 1);
  CHECK(t.watertight);
  CHECK(t.oriented);
}

TEST_CASE("two disjoint cubes: 2 components of genus 0", "[topology]") {
  PolygonMesh m = cube();
  append(m, cube(1, {3, 0, 0}));
  const MeshTopology t = computeTopology(m);
  CHECK(t.vertices == 16);
  CHECK(t.edges == 24);
  CHECK(t.faces == 12);
  CHECK(t.components == 2);
  CHECK(t.eulerCharacteristic == 4);
  REQUIRE(t.genus);
  CHECK(*t.genus == 0);
  CHECK(t.watertight);
  CHECK(t.bbox.max == Vec3{4, 1, 1});
}

TEST_CASE("genus sums over components: a cube and a torus have genus 1", "[topology]") {
  PolygonMesh m = torusGrid(16, 8);
  append(m, cube(1, {10, 10, 10}));
  const MeshTopology t = computeTopology(m);
  CHECK(t.components == 2);
  CHECK(t.eulerCharacteristic == 2);
  REQUIRE(t.genus);
  CHECK(*t.genus == 1);
}

TEST_CASE("two cubes sharing one corner: components count edge-connectivity", "[topology]") {
  // Cube 2 is shifted by (1,1,1), so its vertex 0 is cube 1's vertex 7.
  PolygonMesh m = cube();
  append(m, cube(1, {1, 1, 1}));
  // Glue: every use of the second cube's corner 0 (index 8) becomes index 7.
  for (std::uint32_t& v : m.faceVertices)
    if (v == 8) v = 7;
  const MeshTopology t = computeTopology(m);
  CHECK(t.vertices == 15);
  CHECK(t.unreferencedVertices == 1);  // the old index 8
  CHECK(t.edges == 24);
  CHECK(t.components == 2);           // shared vertex only: not edge-connected
  CHECK(t.nonmanifoldVertices == 1);  // vertex 7: two separate fans
  CHECK(t.nonmanifoldEdges == 0);
  CHECK(t.boundaryEdges == 0);
  CHECK(!t.manifold);
  CHECK(!t.watertight);
  CHECK(!t.genus);
}

TEST_CASE("open grid patch: boundary edges are the perimeter, no genus", "[topology]") {
  const int n = 7, m = 4;
  const MeshTopology t = computeTopology(gridPatch(n, m));
  CHECK(t.vertices == std::size_t((n + 1) * (m + 1)));
  CHECK(t.faces == std::size_t(n * m));
  CHECK(t.edges == std::size_t(n * (m + 1) + m * (n + 1)));
  CHECK(t.boundaryEdges == std::size_t(2 * (n + m)));
  CHECK(t.nonmanifoldEdges == 0);
  CHECK(t.nonmanifoldVertices == 0);  // boundary vertices have a path as link
  CHECK(t.components == 1);
  CHECK(t.eulerCharacteristic == 1);  // a disk
  CHECK(t.manifold);
  CHECK(!t.watertight);
  CHECK(t.oriented);
  CHECK(!t.genus);
}

TEST_CASE("bowtie: one non-manifold vertex, two edge components", "[topology]") {
  const MeshTopology t = computeTopology(bowtie());
  CHECK(t.vertices == 5);
  CHECK(t.edges == 6);
  CHECK(t.faces == 2);
  CHECK(t.boundaryEdges == 6);
  CHECK(t.nonmanifoldEdges == 0);
  CHECK(t.nonmanifoldVertices == 1);
  CHECK(t.components == 2);
  CHECK(!t.manifold);
  CHECK(!t.watertight);
  CHECK(t.oriented);
  CHECK(!t.genus);
}

TEST_CASE("an edge shared by four faces is counted exactly", "[topology]") {
  const MeshTopology t = computeTopology(fourFacesOnAnEdge());
  CHECK(t.vertices == 6);
  CHECK(t.faces == 4);
  CHECK(t.edges == 9);             // the shared edge + 2 per apex
  CHECK(t.nonmanifoldEdges == 1);  // used 4 times
  CHECK(t.boundaryEdges == 8);
  CHECK(t.nonmanifoldVertices == 2);  // both ends of the shared edge
  CHECK(t.components == 1);
  CHECK(!t.manifold);
  CHECK(!t.watertight);
  CHECK(!t.oriented);  // four faces, all traverse 0 -> 1
  CHECK(!t.genus);
}

TEST_CASE("one flipped face: not oriented, still orientable and genus 0", "[topology]") {
  PolygonMesh m = cube();
  // Reverse the +x face.
  PolygonMesh flipped;
  flipped.positions = m.positions;
  for (std::size_t f = 0; f < m.faceCount(); ++f) {
    const std::uint32_t* v = m.face(f);
    if (f == 5)
      flipped.addFace({v[3], v[2], v[1], v[0]});
    else
      flipped.addFace(v, m.faceSize(f));
  }
  const MeshTopology t = computeTopology(flipped);
  CHECK(!t.oriented);
  CHECK(t.orientable);
  CHECK(t.manifold);
  CHECK(t.watertight);
  REQUIRE(t.genus);
  CHECK(*t.genus == 0);
}

TEST_CASE("Moebius strip: not orientable", "[topology]") {
  const int n = 10;
  const MeshTopology t = computeTopology(moebius(n));
  CHECK(t.vertices == std::size_t(2 * n));
  CHECK(t.edges == std::size_t(3 * n));
  CHECK(t.boundaryEdges == std::size_t(2 * n));
  CHECK(t.eulerCharacteristic == 0);
  CHECK(t.manifold);
  CHECK(!t.orientable);
  CHECK(!t.oriented);
  CHECK(!t.genus);
}

TEST_CASE("unreferenced vertices and degenerate faces are reported apart", "[topology]") {
  PolygonMesh m = cube();
  m.addVertex({5, 5, 5});  // unreferenced, outside the bounding box of the surface
  m.addFace({0, 1, 0});    // degenerate: repeated vertex
  m.addFace({2, 3});       // degenerate: two vertices
  const std::uint32_t lone = m.addVertex({0.5, 0.5, 0.5});
  m.addFace({lone, lone, 0});  // degenerate: its vertex 'lone' is in no other face
  const MeshTopology t = computeTopology(m);
  CHECK(t.vertices == 9);  // 'lone' is referenced, if only by a degenerate face
  CHECK(t.unreferencedVertices == 1);
  CHECK(t.faces == 9);
  CHECK(t.degenerateFaces == 3);
  CHECK(t.edges == 12);
  CHECK(t.eulerCharacteristic == 2);  // the cube's: degenerate faces are left out
  CHECK(!t.manifold);
  CHECK(!t.watertight);
  CHECK(t.bbox.max == Vec3{1, 1, 1});  // the unreferenced vertex is not in the box
}

TEST_CASE("empty mesh", "[topology]") {
  const MeshTopology t = computeTopology(PolygonMesh{});
  CHECK(t.vertices == 0);
  CHECK(t.faces == 0);
  CHECK(t.components == 0);
  CHECK(t.bbox.empty);
  CHECK(t.bbox.diagonal == 0);
  CHECK(!t.watertight);
  CHECK(!t.genus);
  CHECK(signedVolume(PolygonMesh{}) == 0);
}

TEST_CASE("a face index out of range throws", "[topology]") {
  PolygonMesh m = cube();
  m.addFace({0, 1, 8});
  CHECK_THROWS_AS(computeTopology(m), std::invalid_argument);
  CHECK_THROWS_AS(signedVolume(m), std::invalid_argument);
}

TEST_CASE("signed volume: positive outward, negative reversed, translation invariant when closed", "[topology]") {
  CHECK(signedVolume(cube()) == Approx(1.0));
  CHECK(signedVolume(cube(2.5, {1e6, -3e6, 7e5})) == Approx(2.5 * 2.5 * 2.5).epsilon(1e-9));
  CHECK(signedVolume(reversed(cube(2))) == Approx(-8.0));
  PolygonMesh two = cube();
  append(two, cube(2, {5, 5, 5}));
  CHECK(signedVolume(two) == Approx(9.0));

  // Polyhedral torus: close to 2 pi^2 R r^2, below it (inscribed polygons).
  const double pi = std::acos(-1.0);
  const double exact = 2 * pi * pi * 3 * 1 * 1;
  const double v = signedVolume(torusGrid(128, 64, 3, 1));
  CHECK(v < exact);
  CHECK(v == Approx(exact).epsilon(0.01));
}
