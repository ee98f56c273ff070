// The shared real meshes against the counts in the shared data's MANIFEST.md.
// Only what the MANIFEST states is checked: V is the file's vertex count, F its
// face count; "closed manifold: yes" means watertight; components and genus
// where given.
#include <catch2/catch.hpp>

#include <cmath>
#include <optional>
#include <string>

#include "isoz/mesh_io.h"
#include "isoz/topology.h"
#include "openmesh/test_meshes.h"

using namespace isoz;
using namespace isoz::test;

namespace {

struct Expected {
  const char* file;
  const char* format;
  std::size_t vertices;  // in the file (referenced or not)
  std::size_t faces;     // triangles, all of them
  bool closed;
  std::optional<long> genus;
  std::optional<std::size_t> components;
};

MeshTopology check(const Expected& e) {
  CAPTURE(e.file);
  MeshReadInfo info;
  const PolygonMesh mesh = readMesh(sharedMesh(e.file), &info);
  CHECK(info.format == e.format);
  CHECK(info.skippedFaces == 0);
  CHECK(mesh.vertexCount() == e.vertices);
  CHECK(mesh.faceCount() == e.faces);
  const MeshTopology t = computeTopology(mesh);
  CHECK(t.faces == e.faces);
  CHECK(t.triangles == e.faces);
  CHECK(t.vertices + t.unreferencedVertices == e.vertices);
  CHECK(t.watertight == e.closed);
  if (e.closed) {
    CHECK(t.manifold);
    CHECK(t.boundaryEdges == 0);
    CHECK(t.nonmanifoldEdges == 0);
    CHECK(t.nonmanifoldVertices == 0);
    CHECK(t.degenerateFaces == 0);
    // Every edge of a closed triangle mesh has two faces: E = 3F / 2.
    CHECK(2 * t.edges == 3 * t.faces);
  }
  CHECK(t.genus == e.genus);
  if (e.components) CHECK(t.components == *e.components);
  CHECK(!t.bbox.empty);
  CHECK(t.bbox.diagonal > 0);
  return t;
}

}  // namespace

TEST_CASE("shipped closed meshes: V, F, watertight and genus as in the MANIFEST", "[shipped]") {
  const Expected table[] = {
      {"horse.ply.gz", "ply", 48485, 96966, true, 0, 1},
      {"dragon_10k.obj", "obj", 10000, 20000, true, 1, std::nullopt},
      {"happy_buddha_10k.obj", "obj", 9990, 20000, true, 6, std::nullopt},
      {"feline_5k.obj", "obj", 4998, 10000, true, 2, std::nullopt},
      {"eight.off", "off", 315, 634, true, 2, std::nullopt},
      {"triceratops.off", "off", 2832, 5660, true, 0, std::nullopt},
      {"sphere_162v.off", "off", 162, 320, true, 0, std::nullopt},
      {"fandisk.off", "off", 6475, 12946, true, 0, std::nullopt},
      {"armadillo_26k.off.gz", "off", 26002, 52000, true, 0, std::nullopt},
      {"bunny_watertight_30k.obj.gz", "obj", 29834, 59664, true, 0, std::nullopt},
  };
  for (const Expected& e : table) check(e);
}

TEST_CASE("bun_zipper.ply.gz: 223 boundary edges, 1,113 unreferenced vertices", "[shipped]") {
  const MeshTopology t = check({"bun_zipper.ply.gz", "ply", 35947, 69451, false, std::nullopt, std::nullopt});
  CHECK(t.boundaryEdges == 223);
  CHECK(t.unreferencedVertices == 1113);
  CHECK(t.vertices == 35947 - 1113);
  CHECK(!t.genus);
}

TEST_CASE("dragon_vrip.ply.gz: 4,270 boundary edges, 151 components", "[shipped]") {
  const MeshTopology t = check({"dragon_vrip.ply.gz", "ply", 437645, 871414, false, std::nullopt, 151});
  CHECK(t.boundaryEdges == 4270);
}

TEST_CASE("signed volume of shipped closed meshes: translation invariant, flips with the faces", "[shipped]") {
  // Not in the MANIFEST, so no sign is expected: horse, dragon_10k, feline_5k
  // and happy_buddha_10k come out negative (faces clockwise seen from outside).
  for (const char* file : {"sphere_162v.off", "eight.off", "horse.ply.gz", "feline_5k.obj"}) {
    CAPTURE(file);
    PolygonMesh m = readMesh(sharedMesh(file));
    const MeshTopology t = computeTopology(m);
    REQUIRE(t.watertight);
    REQUIRE(t.oriented);
    const double v = signedVolume(m);
    CHECK(std::abs(v) > 0);
    CHECK(signedVolume(reversed(m)) == Approx(-v).epsilon(1e-9));
    for (Vec3& p : m.positions) p[0] += 100 * t.bbox.diagonal;
    CHECK(signedVolume(m) == Approx(v).epsilon(1e-6));
  }
}

TEST_CASE("sphere_162v.off: volume just below the ball of its bounding box", "[shipped]") {
  // An icosphere's vertices lie on the sphere, so the polyhedron is inscribed:
  // its volume is below 4/3 pi r^3 with r = half the box side, and close to it.
  const PolygonMesh m = readMesh(sharedMesh("sphere_162v.off"));
  const MeshTopology t = computeTopology(m);
  const double r = (t.bbox.max[0] - t.bbox.min[0]) / 2;
  const double ball = 4.0 / 3.0 * std::acos(-1.0) * r * r * r;
  const double v = std::abs(signedVolume(m));
  CHECK(v < ball);
  CHECK(v > 0.95 * ball);
}
