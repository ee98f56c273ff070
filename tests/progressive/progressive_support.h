// Helpers of the progressive-decoding tests: streams of synthetic shapes and
// of the shipped data, and the checks every prefix must pass.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "isoz/codec.h"
#include "isoz/core/codec/surface_vertices.h"
#include "isoz/decoder.h"
#include "support/implicit_octree.h"

namespace isoz::test {

struct TestStream {
  std::vector<std::uint8_t> bytes;
  SignOctree octree;  // the complete octree that was encoded
};

// A synthetic shape's stream, with geometry: every surface vertex moved off
// its predicted position by a deterministic offset of up to 0.3 cells.
inline TestStream syntheticStream(int levels, InsideFn inside, ContextScheme scheme = ContextScheme::Isoz,
                                  bool geometry = true) {
  TestStream t;
  t.octree = implicitOctree(levels, std::move(inside));
  StreamHeader header;
  header.gridName = "synthetic";
  EncodeOptions opt;
  opt.scheme = scheme;
  if (!geometry) {
    t.bytes = encodeStream(t.octree, header, opt);
    return t;
  }
  const std::vector<std::uint8_t> plain = encodeStream(t.octree, header, opt);
  std::vector<Vec3> positions = decodeStream(plain.data(), plain.size()).vertexPositions;  // predicted
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> off(-0.3, 0.3);
  for (Vec3& p : positions)
    for (double& c : p) c += off(rng);
  t.bytes = encodeStream(t.octree, header, opt, nullptr, &positions);
  return t;
}

// Where every chunk ends in a whole stream.
inline std::vector<std::size_t> chunkEnds(const std::vector<std::uint8_t>& bytes) {
  const ParsedStream p = parseStream(bytes.data(), bytes.size());
  std::vector<std::size_t> ends;
  for (const ChunkView& c : p.chunks) ends.push_back(c.offset + c.length);
  return ends;
}

// Lattice points to compare signs at: random ones, and the corners of the
// full octree's surface cells (where signs are hardest), `count` of each.
inline std::vector<std::array<std::uint32_t, 3>> signSamplePoints(const SignOctree& full, std::size_t count,
                                                                  std::uint32_t seed) {
  std::vector<std::array<std::uint32_t, 3>> pts;
  const std::uint32_t n = std::uint32_t(1) << full.depth();
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::uint32_t> coord(0, n);
  for (std::size_t i = 0; i < count; ++i) pts.push_back({coord(rng), coord(rng), coord(rng)});
  std::vector<Key> surface;
  for (const OctreeCell& c : full.level(full.depth()).cells())
    if (!c.homogeneous()) surface.push_back(c.key);
  if (!surface.empty()) {
    std::uniform_int_distribution<std::size_t> pick(0, surface.size() - 1);
    for (std::size_t i = 0; i < count; ++i) {
      const Key k = surface[pick(rng)];
      const int c = int(rng() % 8);
      pts.push_back({keyX(k) + std::uint32_t(cornerDx(c)), keyY(k) + std::uint32_t(cornerDy(c)),
                     keyZ(k) + std::uint32_t(cornerDz(c))});
    }
  }
  return pts;
}

// Mean squared distance between corresponding positions (lattice units).
inline double meanSquaredError(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (int k = 0; k < 3; ++k) s += (a[i][k] - b[i][k]) * (a[i][k] - b[i][k]);
  return a.empty() ? 0 : s / double(a.size());
}

inline bool sameMesh(const PolygonMesh& a, const PolygonMesh& b) {
  return a.positions == b.positions && a.faceStart == b.faceStart && a.faceVertices == b.faceVertices;
}

}  // namespace isoz::test
