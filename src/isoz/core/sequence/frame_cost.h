// What a frame's candidate codings (frame_candidates.h) are compared by:
// their bytes plus lambda times the distortion of their decoded vertices
// against the input, and a bound that no decoded vertex may pass.
//
// The distortion is measured along the input surface's normal: a vertex
// that slides along the surface (as a referenced vertex does when it takes
// its reference's tangents) costs nothing, one that leaves it costs its
// squared distance. The normal at a vertex is the input mesh's (Dual
// Contouring of the frame's octree at the input positions: each sheet's
// polygons join only that sheet's vertices, so a thin splash's two sheets
// keep their own normals). Encoder only.
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

#include "isoz/core/mesh/polygon_mesh.h"
#include "isoz/core/octree/sign_octree.h"
#include "isoz/core/util/surface_offset.h"
#include "isoz/core/util/vec3.h"

namespace isoz {

// The unit normal of the input surface at each vertex (surfaceVertices'
// order): the area-weighted normals of the Dual Contouring polygons around
// it, with the vertices at `positions`; {0, 0, 0} where it has none.
// `faces`, when given, receives that mesh (for zeroAreaFaces).
std::vector<Vec3> inputNormals(const SignOctree& octree, const std::vector<Vec3>& positions,
                               PolygonMesh* faces = nullptr);

// A candidate's decoded vertices against the input vertices.
struct Distortion {
  double squared = 0;      // sum of the squared distances along the input normals, voxels^2
  double largest = 0;      // the largest such distance, voxels
  std::size_t beyond = 0;  // vertices farther than the bound
  // Along the input surface (surface_offset.h's distanceAlongPlane), which
  // the squared distance does not weigh: the largest slide, voxels, and the
  // vertices that slid farther than the cost's slide rule (0 and 0, not
  // measured, without a slide rule).
  double largestSlide = 0;
  std::size_t slid = 0;
  // Faces of the decoded mesh whose vertices are on one line (zero_area_faces.h).
  std::size_t zeroAreaFaces = 0;
};
// Where a vertex has no normal, its whole distance counts (across the
// surface: it slides by nothing). distanceAlongNormal, per vertex.
Distortion measureDistortion(const std::vector<Vec3>& normals, const std::vector<Vec3>& input,
                             const std::vector<Vec3>& decoded, double bound,
                             double slide = std::numeric_limits<double>::infinity());

struct FrameCost {
  // Bytes per voxel^2 of distortion: the slope of intra coding's rate
  // against its distortion, which at --error e is kLambdaTimesError2 / e^2
  // (measured by benchmarks/sequence_lambda.py; see
  // docs/notes/2026-12-24-sequence-rd-choice.md). 0 (no --error): bytes alone.
  double lambda = 0;
  // The largest distance a decoded vertex may have from the input surface,
  // voxels: a quarter voxel, or the normal bin's width where that is wider.
  // A candidate that places any vertex farther is refused, unless no
  // candidate keeps the bound (chooseCoding: then the best one's largest
  // distance is the bound). Intra coding's normal bin is within half a bin,
  // but its tangent bins' error counts where the input normal is tilted
  // against the sheet's frame.
  double bound = std::numeric_limits<double>::infinity();

  // The slide rule (with tangent flags only; infinite: none): the farthest
  // a decoded vertex may slide along the input surface. The bound looks
  // across the surface only, so a vertex that takes its reference's
  // tangents could slide any distance along its plane unseen, which on a
  // curved or thin sheet leaves the surface (the Hausdorff distance doubled:
  // docs/notes/2026-12-24-tangent-opt-out.md). The encoder flags such
  // vertices (tangent_flags.h) and a candidate that slides one farther is
  // refused, as for the bound.
  double slide = std::numeric_limits<double>::infinity();

  static constexpr double kLambdaTimesError2 = 0.25;
  static constexpr double kQuarterVoxel = 0.25;
  // An intra vertex's tangent bins place it within the tangent error of its
  // input on each axis (half a bin); the slide rule allows a referenced
  // vertex four times that (two bins): 0.5 voxel at --error 0.05, where
  // docs/notes/2026-12-24-tangent-opt-out.md measured it (0.25 voxel flagged
  // so many vertices that the flags cost more than the tangent bins).
  static constexpr double kSlideTimesTangentError = 4;
  // normalError: EncodeOptions::normalError (0: bins chosen by count).
  static FrameCost forError(double normalError);
  // The slide rule at that error: max(a quarter voxel, 4 x the tangent
  // error), tangentError being EncodeOptions::tangentError (0: the default
  // for normalError, geometry_params.h); infinite without a normal error.
  static double slideFor(double normalError, double tangentError);

  double of(std::size_t bytes, const Distortion& d) const { return double(bytes) + lambda * d.squared; }
};

}  // namespace isoz
