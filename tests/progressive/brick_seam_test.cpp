// Format 2 seen as surfaces: shapes that cross brick boundaries, prefixes cut
// inside a brick's substream, and region-of-interest decodes. Each mesh must
// be watertight and manifold; the complete one must have the topology the
// signs say; a region decode must equal the full decode inside its bricks.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <tuple>

#include "dc/mesh_checks.h"
#include "isoz/core/mesh/sign_topology.h"
#include "isoz/core/octree/bricks.h"
#include "isoz/topology.h"
#include "progressive_support.h"
#include "support/shapes.h"

using namespace isoz;
using namespace isoz::test;

namespace {

// A synthetic stream with geometry and bricks at level B.
std::vector<std::uint8_t> brickedStream(const SignOctree& octree, int B, std::vector<Vec3>* quantised = nullptr) {
  EncodeOptions opt;
  opt.brickLevel = B;
  const std::vector<std::uint8_t> plain = encodeStream(octree, {}, opt);
  std::vector<Vec3> positions = decodeStream(plain.data(), plain.size()).vertexPositions;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> off(-0.3, 0.3);
  for (Vec3& p : positions)
    for (double& c : p) c += off(rng);
  return encodeStream(octree, {}, opt, nullptr, &positions, quantised);
}

// Empty (an early prefix: everything still outside) or closed and manifold.
void requireClosedManifold(const DecodedSurface& s) {
  const isoz::MeshTopology t = computeTopology(s.mesh);
  if (s.mesh.faceCount() == 0 && !s.decoded.complete) return;
  INFO("faces " << t.faces << " boundary " << t.boundaryEdges << " non-manifold edges " << t.nonmanifoldEdges
                << " vertices " << t.nonmanifoldVertices);
  REQUIRE(t.faces > 0);
  REQUIRE(t.watertight);
  REQUIRE(t.manifold);
  REQUIRE(t.oriented);
}

}  // namespace

TEST_CASE("surfaces crossing brick boundaries: complete decodes have the signs' topology", "[bricks]") {
  // Centred shapes cross the level-1 and level-2 brick faces (x, y, z = 32, 16, 48).
  const std::vector<std::pair<const char*, InsideFn>> shapes = {
      {"sphere through the centre", sphere(32.0, 32.0, 32.0, 20.5)},
      {"torus", torus(32, 32, 32, 18, 6.5)},
      {"gyroid (many handles)", gyroid(32, 29, 16)},
  };
  for (const auto& [name, inside] : shapes) {
    const SignOctree octree = implicitOctree(6, inside);
    const std::int64_t chi = surfaceEulerCharacteristic(octree);
    for (int B : {0, 1, 2, 3}) {
      CAPTURE(name, B);
      const std::vector<std::uint8_t> bytes = brickedStream(octree, B);
      const DecodedSurface s = decodeSurface(bytes.data(), bytes.size());
      REQUIRE(s.decoded.complete);
      requireClosedManifold(s);
      CHECK(computeTopology(s.mesh).eulerCharacteristic == chi);
      // The same mesh as one brick: bricks change the bytes, not the surface's connectivity.
      const std::vector<std::uint8_t> one = brickedStream(octree, 0);
      const DecodedSurface s0 = decodeSurface(one.data(), one.size());
      CHECK(s.mesh.faceVertices == s0.mesh.faceVertices);
      CHECK(s.mesh.faceStart == s0.mesh.faceStart);
    }
  }
}

TEST_CASE("prefixes cut inside brick substreams are watertight", "[bricks]") {
  const SignOctree octree = implicitOctree(6, torus(32, 32, 32, 18, 6.5));
  const std::vector<std::uint8_t> bytes = brickedStream(octree, 2);
  const ParsedStream parsed = parseStream(bytes.data(), bytes.size());
  REQUIRE(parsed.header.brickLevel == 2);
  // Cuts in the middle of each brick-level chunk (inside some brick's
  // substream) and at quarter points, plus every chunk end.
  std::vector<std::size_t> cuts;
  for (const ChunkView& c : parsed.chunks) {
    cuts.push_back(c.offset + c.length);
    for (int q = 1; q < 4; ++q) cuts.push_back(c.offset + c.length * std::size_t(q) / 4);
  }
  for (std::size_t cut : cuts) {
    CAPTURE(cut);
    DecodeOptions opt;
    opt.maxBytes = cut;
    const DecodedSurface s = decodeSurface(bytes.data(), bytes.size(), opt);
    requireClosedManifold(s);
    // An octree that calls itself complete is the source's, whole.
    if (s.decoded.octree.complete()) CHECK(s.decoded.octree == octree);
    // Every sign the prefix claims agrees with the source octree.
    for (const auto& p : signSamplePoints(octree, 300, std::uint32_t(cut))) {
      const int sign = s.decoded.octree.pointSign(p[0], p[1], p[2]);
      if (sign >= 0) REQUIRE(sign == octree.pointSign(p[0], p[1], p[2]));
    }
  }
}

TEST_CASE("a region decode equals the full decode inside the bricks it meets", "[bricks]") {
  const SignOctree octree = implicitOctree(6, gyroid(32, 29, 16));
  std::vector<Vec3> quantised;
  const std::vector<std::uint8_t> bytes = brickedStream(octree, 2, &quantised);
  const DecodedSurface full = decodeSurface(bytes.data(), bytes.size());
  // Index space is lattice space here (origin 0): bricks are 16 cells wide.
  DecodeOptions opt;
  opt.region = DecodeOptions::Box{{20, 3, 40}, {30, 12, 60}};
  const DecodedSurface part = decodeSurface(bytes.data(), bytes.size(), opt);
  requireClosedManifold(part);
  // Worked out by hand, not with the decoder's formula: bricks start at 0,
  // 16, 32, 48 on each axis; x in [20, 30] meets the brick at 16, y in [3, 12]
  // the one at 0, z in [40, 60] those at 32 and 48. (An origin other than 0:
  // tests/cli/cli_test.cpp, "decode --bbox".)
  const BrickSplit split = splitIntoBricks(octree, 2);
  std::size_t expected = 0;
  for (const SignOctree& b : split.bricks) {
    const auto& o = b.domain().origin;
    expected += o[0] == 16 && o[1] == 0 && (o[2] == 32 || o[2] == 48);
  }
  CHECK(expected == 2);  // both hold some of the gyroid
  CHECK(part.decoded.bricksDecoded == expected);
  CHECK(part.decoded.bricksDecoded < part.decoded.stats.bricks);
  CHECK_FALSE(part.decoded.complete);
  // The bricks left out are coarse: the region's octree does not give every
  // point's sign (isoz decode --bbox -o x.vdb signs its band by the mesh).
  CHECK(full.decoded.octree.complete());
  CHECK_FALSE(part.decoded.octree.complete());
  // Unit-cell vertices (one per sheet) of the decoded bricks sit exactly where
  // the full decode puts them.
  std::map<std::tuple<Key, int>, Vec3> fullVertex;
  for (std::size_t v = 0; v < full.lattice.origins.size(); ++v) {
    const VertexOrigin& o = full.lattice.origins[v];
    if (o.level == octree.depth() && !o.faceVertex) fullVertex[{o.cell, o.sheet}] = full.lattice.mesh.positions[v];
  }
  std::size_t unitVertices = 0;
  for (std::size_t v = 0; v < part.lattice.origins.size(); ++v) {
    const VertexOrigin& o = part.lattice.origins[v];
    if (o.level != octree.depth() || o.faceVertex) continue;
    ++unitVertices;
    const auto it = fullVertex.find({o.cell, o.sheet});
    REQUIRE(it != fullVertex.end());
    REQUIRE(part.lattice.mesh.positions[v] == it->second);
    // ... and inside a brick that meets the box.
    const double x = keyX(o.cell), y = keyY(o.cell), z = keyZ(o.cell);
    CHECK((x >= 16 && x < 32 && y >= 0 && y < 16 && z >= 32 && z < 64));
  }
  CHECK(unitVertices > 100);
  CHECK(unitVertices < fullVertex.size());
}

TEST_CASE("a decode brick by brick gives decodeSurface's mesh: same vertices in order, same polygons", "[bricks]") {
  const std::vector<std::pair<const char*, InsideFn>> shapes = {
      {"sphere through the centre", sphere(32.0, 32.0, 32.0, 20.5)},
      {"gyroid (many handles, doubled edges on brick faces)", gyroid(32, 29, 16)},
      {"thin slabs crossing every brick face",
       [](double x, double y, double z) {
         return std::fabs(std::fmod(x + 0.5 * y + 0.25 * z, 7.0) - 3.5) < 0.6 && x > 2 && y > 2 && z > 2 && x < 62 &&
                y < 62 && z < 62;
       }},
  };
  std::size_t faceVertices = 0;
  for (const auto& [name, inside] : shapes) {
    const SignOctree octree = implicitOctree(6, inside);
    for (int B : {0, 1, 2, 3})
      for (ContextScheme scheme : {ContextScheme::Isoz, ContextScheme::Paper})
        for (bool geometry : {true, false}) {
          CAPTURE(name, B, int(scheme), geometry);
          EncodeOptions opt;
          opt.brickLevel = B;
          opt.scheme = scheme;
          std::vector<std::uint8_t> bytes = encodeStream(octree, {}, opt);
          if (geometry) {
            std::vector<Vec3> positions = decodeStream(bytes.data(), bytes.size()).vertexPositions;
            for (std::size_t i = 0; i < positions.size(); ++i) positions[i][i % 3] += 0.25 * double(i % 5) - 0.5;
            bytes = encodeStream(octree, {}, opt, nullptr, &positions);
          }
          const DecodedSurface whole = decodeSurface(bytes.data(), bytes.size());
          for (int threads : {1, 3}) {
            DecodeOptions d;
            d.threads = threads;
            const DecodedSurface s = decodeSurfaceByBricks(bytes.data(), bytes.size(), d);
            REQUIRE(s.mesh.positions == whole.mesh.positions);
            REQUIRE(canonicalFaces(s.mesh) == canonicalFaces(whole.mesh));
            CHECK(s.meshing.faceVertices == whole.meshing.faceVertices);
            CHECK(s.decoded.complete);
            CHECK(s.decoded.levelsComplete == whole.decoded.levelsComplete);
            CHECK(s.decoded.surfaceVertices == whole.decoded.vertices.size());
            CHECK(s.decoded.normalsDecoded == whole.decoded.normalsDecoded);
            CHECK(s.decoded.tangentsDecoded == whole.decoded.tangentsDecoded);
            CHECK(s.decoded.stats.totalBytes == whole.decoded.stats.totalBytes);
            CHECK(s.decoded.stats.bricks == whole.decoded.stats.bricks);
            // Left in pieces: the same mesh once joined.
            std::vector<PolygonMesh> pieces;
            const DecodedSurface p = decodeSurfaceByBricks(bytes.data(), bytes.size(), d, &pieces);
            CHECK(p.mesh.vertexCount() == 0);
            CHECK(pieces.size() == whole.decoded.stats.bricks + 1);
            const PolygonMesh joined = joinPieces(std::move(pieces));
            CHECK(joined.positions == s.mesh.positions);
            CHECK(joined.faceVertices == s.mesh.faceVertices);
            CHECK(joined.faceStart == s.mesh.faceStart);
          }
          faceVertices += whole.meshing.faceVertices;
        }
  }
  // The shapes do make doubled dual edges, the case that needs all polygons at once.
  CHECK(faceVertices > 0);
}

TEST_CASE("a decode brick by brick takes whole streams only", "[bricks]") {
  const SignOctree octree = implicitOctree(5, torus(16, 16, 16, 8, 3.5));
  const std::vector<std::uint8_t> bytes = brickedStream(octree, 1);
  DecodeOptions prefix;
  prefix.allowPrefix = true;
  CHECK_THROWS_AS(decodeSurfaceByBricks(bytes.data(), bytes.size(), prefix), std::invalid_argument);
  DecodeOptions region;
  region.region = DecodeOptions::Box{{0, 0, 0}, {8, 8, 8}};
  CHECK_THROWS_AS(decodeSurfaceByBricks(bytes.data(), bytes.size(), region), std::invalid_argument);
  CHECK_THROWS_AS(decodeSurfaceByBricks(bytes.data(), bytes.size() - 1), FormatError);
}
