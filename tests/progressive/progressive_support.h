// Helpers of the progressive-decoding tests: streams of synthetic shapes and
// of the shipped data, and the checks every prefix must pass.
#pragma once

#include <algorithm>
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
  SignOctree octree;            // the complete octree that was encoded
  std::vector<Vec3> positions;  // the encoder's vertex positions (lattice); empty without geometry
  std::vector<Vec3> predicted;  // the decoder's predicted positions (before any residual)
  int binsTangent = 6, binsNormal = 20;
};

// The largest quantisation error a vertex can get (lattice units). Every
// residual (position minus predicted point, in the orthonormal local frame)
// has coordinates of magnitude at most maxR = max |position - predicted|, so
// each axis' global range is at most 2 maxR wide and its error (to the bin
// centre) at most maxR / bins.
inline double quantisationBound(const TestStream& t) {
  double maxR = 0;
  for (std::size_t i = 0; i < t.positions.size(); ++i) {
    double r2 = 0;
    for (int k = 0; k < 3; ++k) r2 += (t.positions[i][k] - t.predicted[i][k]) * (t.positions[i][k] - t.predicted[i][k]);
    maxR = std::max(maxR, std::sqrt(r2));
  }
  // Half a bin on the normal axis; on each tangent axis a bin and a half, since
  // the encoder's default rate-distortion optimised tangent bins may take the
  // nearest bin's neighbour (EncodeOptions::rdoTangent).
  const double bt = t.binsTangent / 3.0, bn = t.binsNormal;
  return maxR * std::sqrt(2 / (bt * bt) + 1 / (bn * bn)) * (1 + 1e-6) + 1e-9;  // float storage of lo, hi
}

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
  t.predicted = decodeStream(plain.data(), plain.size()).vertexPositions;
  t.positions = t.predicted;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> off(-0.3, 0.3);
  for (Vec3& p : t.positions)
    for (double& c : p) c += off(rng);
  t.bytes = encodeStream(t.octree, header, opt, nullptr, &t.positions);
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

// Closed and consistently oriented, counted from the face arrays alone: every
// directed edge (a, b) of a face occurs once, and its twin (b, a) occurs too.
// So every edge has exactly two faces (no boundary, no edge with more), whose
// orientations agree. Also no face repeats a vertex. `faces` > 0 is reported
// separately (an empty prefix is allowed).
struct EdgeCount {
  std::size_t faces = 0, boundary = 0, repeated = 0, faceRepeats = 0;
  bool closed() const { return boundary == 0 && repeated == 0 && faceRepeats == 0; }
};
inline EdgeCount countEdges(const PolygonMesh& m) {
  EdgeCount c;
  c.faces = m.faceCount();
  std::vector<std::uint64_t> half;
  half.reserve(m.faceVertices.size());
  for (std::size_t f = 0; f < m.faceCount(); ++f) {
    const std::uint32_t* v = m.face(f);
    const std::size_t n = m.faceSize(f);
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t a = v[i], b = v[(i + 1) % n];
      for (std::size_t j = i + 1; j < n; ++j) c.faceRepeats += v[j] == a;
      half.push_back((std::uint64_t(a) << 32) | b);
    }
  }
  std::sort(half.begin(), half.end());
  for (std::size_t i = 0; i < half.size(); ++i) {
    if (i && half[i] == half[i - 1]) ++c.repeated;
    const std::uint64_t twin = (half[i] << 32) | (half[i] >> 32);
    if (!std::binary_search(half.begin(), half.end(), twin)) ++c.boundary;
  }
  return c;
}

inline bool sameConnectivity(const PolygonMesh& a, const PolygonMesh& b) {
  return a.faceStart == b.faceStart && a.faceVertices == b.faceVertices;
}

inline bool sameMesh(const PolygonMesh& a, const PolygonMesh& b) {
  return a.positions == b.positions && a.faceStart == b.faceStart && a.faceVertices == b.faceVertices;
}

}  // namespace isoz::test
