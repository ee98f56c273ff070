// Test support: how far a decoded vertex may be from the encoder's INPUT
// position, derived from the quantiser alone (docs/FORMAT.md, "The geometry
// streams"), so that a test compares the decoder with the input and not
// with the encoder's own reconstruction (a bug both share would pass that).
//
// With expert bins (EncodeOptions::normalError == 0) an axis's residuals span
// [lo, hi] with hi - lo <= 2 rmax, rmax = max |input - predicted| (the local
// frame is orthonormal, so each coordinate of a residual is at most its
// length). A bin is (hi - lo) / B <= 2 rmax / B wide; the nearest bin's centre
// is within half a bin, the rate-distortion optimised tangent bins
// (EncodeOptions::rdoTangent, mixed geometry) within one and a half. Hence
// |decoded - input| <= rmax sqrt(2 (2 ft / Bt)^2 + (2 fn / Bn)^2), f the
// fraction of a bin (1/2 or 3/2), times 1 + 1e-6 for lo / hi rounded outward
// to f32.
#pragma once

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "isoz/codec.h"
#include "isoz/core/codec/geometry_params.h"
#include "isoz/core/format/byte_io.h"
#include "isoz/core/format/stream_format.h"
#include "isoz/core/format/substreams.h"

namespace isoz::test {

inline double distance(const Vec3& a, const Vec3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

// The largest |a[i] - b[i]|; the sizes must match (checked by the caller).
inline double largestDistance(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double d = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) d = std::max(d, distance(a[i], b[i]));
  return d;
}

// The decoder's predicted positions of `octree`'s surface vertices (a stream
// without residuals), lattice coordinates.
inline std::vector<Vec3> predictedPositions(const SignOctree& octree) {
  const std::vector<std::uint8_t> plain = encodeStream(octree, {});
  return decodeStream(plain.data(), plain.size()).vertexPositions;
}

// rmax: the largest |input - predicted|.
inline double residualReach(const SignOctree& octree, const std::vector<Vec3>& input) {
  return largestDistance(input, predictedPositions(octree));
}

// Whether `o` lets a tangent residual take the nearest bin's neighbour.
inline bool optimisedTangentBins(const EncodeOptions& o) { return o.rdoTangent > 0 && o.scheme == ContextScheme::Isoz; }

// The bound above, lattice units, for expert bins.
inline double quantisationBound(double rmax, const EncodeOptions& o) {
  const double ft = optimisedTangentBins(o) ? 1.5 : 0.5;
  const double fn = o.rdoNormal > 0 && o.scheme == ContextScheme::Isoz ? 1.5 : 0.5;
  const double t = 2 * ft / o.binsTangent, n = 2 * fn / o.binsNormal;
  return rmax * std::sqrt(2 * t * t + n * n) * (1 + 1e-6);
}

// The geometry parameters a complete stream carries (the 'N' chunk's shared
// part, docs/FORMAT.md); `bricks`: the stream's brick count (a decode's
// stats.bricks).
inline GeometryParams streamGeometryParams(const std::vector<std::uint8_t>& bytes, std::size_t bricks) {
  const ParsedStream parsed = parseStream(bytes.data(), bytes.size());
  for (const ChunkView& v : parsed.chunks)
    if (v.type == ChunkType::GeometryNormal) {
      const SubstreamTable t =
          readSubstreams(bytes.data() + v.offset, v.available, v.length, bricks, "geometry normals");
      ByteReader r(t.shared.data, t.shared.length, "geometry parameters");
      return GeometryParams::read(r);
    }
  throw std::runtime_error("the stream has no geometry");
}

// The tighter bound from the bins the stream uses: each axis within f of
// its bin width (hi - lo) / B, f as above.
inline double quantisationBound(const GeometryParams& p, const EncodeOptions& o) {
  const double ft = optimisedTangentBins(o) ? 1.5 : 0.5;
  const double fn = o.rdoNormal > 0 && o.scheme == ContextScheme::Isoz ? 1.5 : 0.5;
  double sum = 0;
  for (int a = 0; a < 3; ++a) {
    const double w = (double(p.hi[std::size_t(a)]) - double(p.lo[std::size_t(a)])) / p.bins(a) * (a == 2 ? fn : ft);
    sum += w * w;
  }
  return std::sqrt(sum) * (1 + 1e-9);
}

}  // namespace isoz::test
