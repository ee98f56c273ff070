#include <catch2/catch.hpp>

#include "isoz/openmesh/convert.h"
#include "isoz/topology.h"
#include "openmesh/test_meshes.h"

using namespace isoz;
using namespace isoz::test;

TEST_CASE("manifold meshes convert to OpenMesh without a rejected face and come back equal", "[convert]") {
  PolygonMesh two = cube();
  append(two, cube(2, {4, 0, 0}));
  for (const PolygonMesh& mesh : {cube(), triangulated(cube()), torusGrid(20, 10), gridPatch(5, 3), two}) {
    const OpenMeshConversion c = toOpenMesh(mesh);
    CHECK(c.rejectedFaces == 0);
    CHECK(c.rejected.empty());
    CHECK(c.mesh.n_vertices() == mesh.vertexCount());
    CHECK(c.mesh.n_faces() == mesh.faceCount());
    const MeshTopology t = computeTopology(mesh);
    CHECK(c.mesh.n_edges() == t.edges);
    // OpenMesh's own Euler characteristic agrees with the raw count.
    CHECK(long(c.mesh.n_vertices()) - long(c.mesh.n_edges()) + long(c.mesh.n_faces()) == t.eulerCharacteristic);
    std::size_t openMeshBoundary = 0;
    for (auto e : c.mesh.edges()) openMeshBoundary += c.mesh.is_boundary(e);
    CHECK(openMeshBoundary == t.boundaryEdges);

    const PolygonMesh back = fromOpenMesh(c.mesh);
    CHECK(back.faceStart == mesh.faceStart);
    CHECK(back.faceVertices == mesh.faceVertices);
    REQUIRE(back.vertexCount() == mesh.vertexCount());
    for (std::size_t i = 0; i < mesh.vertexCount(); ++i)
      for (int a = 0; a < 3; ++a) CHECK(back.positions[i][a] == double(float(mesh.positions[i][a])));
  }
}

TEST_CASE("an edge shared by four faces: OpenMesh rejects three and the count says so", "[convert]") {
  // All four faces run 0 -> 1: the first takes that halfedge, each later one
  // would need it too ("complex edge"), so faces 1, 2 and 3 are refused.
  const PolygonMesh mesh = fourFacesOnAnEdge();
  const OpenMeshConversion c = toOpenMesh(mesh);
  CHECK(c.rejectedFaces == 3);
  CHECK(c.rejected == std::vector<std::size_t>{1, 2, 3});
  CHECK(c.mesh.n_faces() == 1);
  // The raw count sees the whole mesh.
  CHECK(computeTopology(mesh).nonmanifoldEdges == 1);
}

TEST_CASE("Moebius strip: the face that closes it is refused", "[convert]") {
  // Face n-1 runs over the halfedge 1 -> 0 that face 0 already uses.
  const int n = 9;
  const OpenMeshConversion c = toOpenMesh(moebius(n));
  CHECK(c.rejected == std::vector<std::size_t>{std::size_t(n - 1)});
}

TEST_CASE("consistently oriented fan on an edge: exactly the faces past two are rejected", "[convert]") {
  // Faces alternate direction over the edge 0-1, so the first two fit together
  // as a 2-manifold edge and faces 3 and 4 cannot be added.
  PolygonMesh m = fourFacesOnAnEdge();
  PolygonMesh alt;
  alt.positions = m.positions;
  alt.addFace({0, 1, 2});
  alt.addFace({1, 0, 3});
  alt.addFace({0, 1, 4});
  alt.addFace({1, 0, 5});
  const OpenMeshConversion c = toOpenMesh(alt);
  CHECK(c.rejectedFaces == 2);
  CHECK(c.rejected == std::vector<std::size_t>{2, 3});
  CHECK(c.mesh.n_faces() == 2);
}

TEST_CASE("degenerate faces are rejected without asking OpenMesh", "[convert]") {
  PolygonMesh m = cube();
  m.addFace({0, 1, 0});
  m.addFace({2, 3});
  const OpenMeshConversion c = toOpenMesh(m);
  CHECK(c.rejected == std::vector<std::size_t>{6, 7});
  CHECK(c.mesh.n_faces() == 6);
}

TEST_CASE("bowtie: OpenMesh holds it (non-manifold vertex in its boundary-vertex sense)", "[convert]") {
  // OpenMesh accepts two faces meeting at a boundary vertex; the raw count still
  // reports the vertex as non-manifold.
  const OpenMeshConversion c = toOpenMesh(bowtie());
  CHECK(c.rejectedFaces == 0);
  CHECK(computeTopology(bowtie()).nonmanifoldVertices == 1);
  std::size_t omNonManifold = 0;
  for (auto v : c.mesh.vertices()) omNonManifold += !c.mesh.is_manifold(v);
  CHECK(omNonManifold == 1);
}
