// Test support: a whole decode against the surface its input came from (the
// original mesh of a scan-converted level set, OpenVDB's mesh of the same
// grid), both ways, the largest distance and the RMS, with bounds derived
// from the two errors the pipeline adds (so that a bug in the decoder cannot
// hide behind the encoder's own reconstruction):
//
// - The Dual Contouring placement error P: the encoder's input positions
//   (before quantisation) on the decoded connectivity, the "unquantised
//   mesh" U, measured against the source S. It does not involve the stream.
// - The quantisation error: |decoded_i - input_i| <= dq for every vertex
//   (quantisation_bound.h, from the bins the stream carries).
//
// The decoded mesh D and U share their triangles (D triangulated once, U
// takes its diagonals), so a point x = sum l_j d_j of a triangle of D has the
// twin x' = sum l_j u_j on U, |x - x'| <= sum l_j |d_j - u_j| <= dq, and the
// distance to a surface is 1-Lipschitz:
//   D -> S: d(x, S) <= d(x', S) + dq, so max(D -> S) <= max(U -> S) + dq;
//   S -> D: d(y, D) <= d(y, U) + dq for every point y of S, so the same for the max.
// RMS: by Minkowski's inequality, rms(d(., S)) <= rms(d(twin, S)) + rms|x - x'|,
// and by convexity |x - x'|^2 <= sum l_j |d_j - u_j|^2, so the last term is at
// most the RMS of the vertex errors (the surface weights vertices by their
// triangles' areas, nearly uniform on a DC mesh: an equality to sampling
// noise), and that is at most q, its derived bound (checkVertexErrors): an
// error that is uniform in its bin has the RMS w / sqrt(12) on an axis of bin
// width w.
// Hence rms(D -> S) <= rms(U -> S) + q (and the same for S -> D).
//
// The samples: S -> D and S -> U sample the same points of S (the same mesh,
// the same seed), so those bounds hold sample by sample; D -> S and U -> S
// sample two meshes whose triangles differ by dq at most, and both maxima are
// approximations of the same supremum from below: `slack` (0.02 h; on the
// data of prefix_test the decoded maximum never exceeded the unquantised one
// by more than 0.02 h, far from the dq allowed) absorbs that.
//
// A whole-voxel shift of every decoded vertex adds up to a voxel to most
// points' distances (RMS about h / sqrt(3)); dq and q are a fraction of one,
// so both the max and the RMS checks fail. A half-bin bias of the decoder's
// dequantiser moves every vertex error off its bin's centre: checkVertexErrors
// fails (its RMS doubles, its nearest-bin maxima are exceeded).
#pragma once

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "isoz/decoder.h"
#include "isoz/distance.h"
#include "support/quantisation_bound.h"

namespace isoz::test {

// RMS of |a_i - b_i| (lattice units); the sizes must match.
inline double rmsDistance(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += distance(a[i], b[i]) * distance(a[i], b[i]);
  return a.empty() ? 0 : std::sqrt(s / double(a.size()));
}

// The RMS a vertex error has when each frame coordinate's error is uniform in
// its bin (the nearest bin's centre, the input anywhere in the bin): w / sqrt(12)
// per axis, w = (hi - lo) / B; lattice units. The rate-distortion optimised
// tangent bins move a residual to the neighbouring bin only when it lies near
// the boundary between the two (its error then between half a bin and a bin
// and a half, but on a few residuals): `optimisedMargin` covers that excess
// for the tangent axes (measured on the data of prefix_test: the RMS is at
// most 1.36 of the uniform one; 1.5 is used; a half-bin bias gives 1.9 to 2.6).
inline double uniformBinRms(const GeometryParams& p, const EncodeOptions& o, double optimisedMargin = 1.5) {
  double sum = 0;
  for (int a = 0; a < 3; ++a) {
    const double w = (double(p.hi[std::size_t(a)]) - double(p.lo[std::size_t(a)])) / p.bins(a);
    const double m = a < 2 && optimisedTangentBins(o) ? optimisedMargin : 1.0;
    sum += m * m * w * w / 12;
  }
  return std::sqrt(sum) * (1 + 1e-9);
}

// The vertex errors of a whole decode against the encoder's input: every one
// within the quantisation bound (the largest), and their RMS within the
// uniform-bin RMS above. Returns the RMS (lattice units).
inline double checkVertexErrors(const std::vector<Vec3>& decoded, const std::vector<Vec3>& input,
                                const GeometryParams& p, const EncodeOptions& o) {
  REQUIRE(decoded.size() == input.size());
  const double worst = largestDistance(decoded, input), rms = rmsDistance(decoded, input);
  const double maxBound = quantisationBound(p, o), rmsBound = uniformBinRms(p, o);
  CAPTURE(worst, maxBound, rms, rmsBound);
  CHECK(worst <= maxBound);
  CHECK(rms <= rmsBound);
  return rms;
}

// U: the triangulated decoded mesh with each vertex moved back to the
// encoder's input position (world = decoded world + A (input - decoded), A the
// transform's linear part, a scale for the grids here). The mesh's first
// vertices are the stream's, in its order; the face vertices Dual Contouring
// adds after them (dual_contour.h) stay where they are (an error of 0, so the
// bounds of the header comment hold as they are).
inline PolygonMesh unquantisedTwin(const PolygonMesh& decodedTriangles, const std::vector<Vec3>& decodedLattice,
                                   const std::vector<Vec3>& inputLattice, const GridTransform& tr) {
  REQUIRE(tr.isScaleTranslate());
  REQUIRE(decodedTriangles.positions.size() >= inputLattice.size());
  REQUIRE(decodedLattice.size() == inputLattice.size());
  PolygonMesh u = decodedTriangles;
  const double scale[3] = {tr.affine[0], tr.affine[5], tr.affine[10]};
  for (std::size_t i = 0; i < inputLattice.size(); ++i)
    for (int k = 0; k < 3; ++k) u.positions[i][k] += scale[k] * (inputLattice[i][k] - decodedLattice[i][k]);
  return u;
}

struct SourceDistance {
  DistanceReport decoded, unquantised;  // a: the mesh, b: the source
  double h = 0, dq = 0, q = 0;          // world units; q: the vertex errors' derived RMS bound
};

// The checks of the header comment for a complete stream `bytes` whose
// encoder placed `input` (lattice), against the source surface `source`.
inline SourceDistance checkAgainstSource(const std::string& label, const std::vector<std::uint8_t>& bytes,
                                         const DecodedSurface& full, const std::vector<Vec3>& input,
                                         const PolygonMesh& source, double slackVoxels = 0.02) {
  SourceDistance s;
  const GridTransform& tr = full.decoded.header.transform;
  REQUIRE(tr.isScaleTranslate());
  s.h = std::max({std::fabs(tr.affine[0]), std::fabs(tr.affine[5]), std::fabs(tr.affine[10])});
  const GeometryParams p = streamGeometryParams(bytes, full.decoded.stats.bricks);
  const EncodeOptions defaults;
  s.dq = quantisationBound(p, defaults) * s.h;
  checkVertexErrors(full.decoded.vertexPositions, input, p, defaults);
  s.q = uniformBinRms(p, defaults) * s.h;  // the bound, not the measured RMS (a broken decoder would raise that)
  const PolygonMesh d = triangulated(full.mesh);
  const PolygonMesh u = unquantisedTwin(d, full.decoded.vertexPositions, input, tr);
  DistanceOptions opt;
  opt.samples = 20000;
  opt.dropDegenerateFaces = true;
  s.decoded = surfaceDistance(d, source, opt);
  s.unquantised = surfaceDistance(u, source, opt);
  const double slack = slackVoxels * s.h;
  const DistanceStats &da = s.decoded.aToB, &db = s.decoded.bToA, &ua = s.unquantised.aToB, &ub = s.unquantised.bToA;
  CAPTURE(label, s.h, s.dq, s.q, da.max, ua.max, db.max, ub.max, da.rms, ua.rms, db.rms, ub.rms);
  CHECK(da.max <= ua.max + s.dq + slack);
  CHECK(db.max <= ub.max + s.dq);
  CHECK(da.rms <= ua.rms + s.q + slack);
  CHECK(db.rms <= ub.rms + s.q);
  CHECK(da.max > 0);  // a lossy pipeline, measured
  std::printf(
      "%-42s decoded -> source max %.3f h rms %.4f h (placement %.3f / %.4f h; dq %.3f h, q %.4f h); "
      "source -> decoded max %.3f h rms %.4f h (placement %.3f / %.4f h)\n",
      label.c_str(), da.max / s.h, da.rms / s.h, ua.max / s.h, ua.rms / s.h, s.dq / s.h, s.q / s.h, db.max / s.h,
      db.rms / s.h, ub.max / s.h, ub.rms / s.h);
  return s;
}

}  // namespace isoz::test
