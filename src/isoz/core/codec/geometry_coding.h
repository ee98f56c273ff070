// The geometry of one octree (a brick, in format 2) as two byte strings: the
// normal substream and the tangent substream, coded with parameters (bins and
// residual ranges) shared by every brick of the stream, which the 'N' chunk
// carries once. docs/FORMAT.md, "The geometry streams".
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "isoz/codec.h"
#include "isoz/core/codec/geometry_params.h"
#include "isoz/core/codec/tangent_flags.h"
#include "isoz/core/format/substreams.h"
#include "isoz/core/reference/motion_field.h"
#include "isoz/core/reference/smooth_motion.h"
#include "isoz/core/reference/vertex_reference.h"

namespace isoz {

// Step 1 of encoding: each vertex's residual in its local frame, and their range.
struct GeometryResiduals {
  std::vector<SurfaceVertex> vertices;  // surfaceVertices(octree)
  std::vector<Vec3> residual;
  Vec3 lo{0, 0, 0}, hi{0, 0, 0};  // per axis, over the vertices (zeros when there are none)
};

// `positions`: lattice coordinates of surfaceVertices(octree), in that order.
GeometryResiduals geometryResiduals(const SignOctree& octree, const std::vector<Vec3>& positions);

// The extent of a brick's residuals: all the stream's parameters depend on.
struct ResidualRange {
  bool any = false;  // the brick has vertices
  Vec3 lo{0, 0, 0}, hi{0, 0, 0};
};
ResidualRange residualRange(const GeometryResiduals& residuals);

// Step 2: the parameters of the whole stream, from every brick's residuals.
GeometryParams chooseGeometryParams(const EncodeOptions& options, const std::vector<GeometryResiduals>& bricks);
GeometryParams chooseGeometryParams(const EncodeOptions& options, const std::vector<ResidualRange>& bricks);

// The previous frame's vertices for an inter frame's geometry
// (geometry_traversal.h); `offset`: the index-space point of the coded
// octree's lattice origin (its domain origin, plus the brick's offset);
// `motion`, when given, moves each vertex's look-up by its block's
// displacement, as it moves the sign reference.
// `referenceTangents` (format 3.1): a vertex whose moved unit cell holds
// previous vertices takes the tangent coordinates of the nearest of them
// (in its own local frame, clamped to the tangent bins' range) and sends
// only its normal bin.
struct GeometryReference {
  const VertexReference* frame = nullptr;
  Vec3 offset{0, 0, 0};
  const MotionField* motion = nullptr;
  bool referenceTangents = false;
  // Encoder only: the input surface's normals at the brick's vertices (its
  // order), for the referenced vertices' normal bins; empty: fitted planes.
  std::vector<Vec3> inputNormals;
  // Format 3.2, with referenceTangents: such vertices code a flag first
  // (tangent_flags.h); the encoder sets it where this rule says.
  bool tangentFlags = false;
  TangentFlagRule tangentFlagRule;
  // 3.2 (smooth_motion.h): moves a referenced vertex's normal context by
  // the frame's smooth motion; null keeps 3.1's bins. Encoder only, `pairs`
  // (without `smooth`): receives what the field is fitted to.
  const SmoothMotionPrediction* smooth = nullptr;
  SmoothMotionPairs* pairs = nullptr;
  // Format 3.3, with referenceTangents: refined references (refined_references.h).
  bool refinedReferences = false;
  // Format 3.4, with referenceTangents: such vertices stay inside their own
  // cell (clamped_tangents.h).
  bool clampTangents = false;
};
// The reference of the brick `brick` of a stream over `whole`, the same rule
// in both directions: the previous frame's vertices when the stream's
// geometry refers to them (features.geometryReference), moved by the sign
// reference's motion; none for a stand-alone stream.
GeometryReference brickGeometryReference(const InterReference& inter, const FormatFeatures& features,
                                         const Domain& whole, const Domain& brick);

struct GeometryStreams {
  std::vector<std::uint8_t> normal;   // normal bins
  std::vector<std::uint8_t> tangent;  // tangent bins
};

// The rate-distortion lambdas of the bins (EncodeOptions::rdoNormal,
// rdoTangent, rdoReferencedNormal; 0: nearest bins).
struct BinLambdas {
  double normal = 0;            // the normal bins
  double tangent = 0;           // the tangent bins
  double referencedNormal = 0;  // the normal bins of vertices that take their reference's tangents
  bool any() const { return normal > 0 || tangent > 0 || referencedNormal > 0; }
};

// Step 3: one octree's bins, chosen with `lambdas`. `decoded`, when given, receives what a decoder
// reconstructs (lattice coordinates). With threads > 1 the normal and the
// tangent substreams are coded at once (their models are disjoint); the
// bytes are the same.
GeometryStreams encodeGeometry(const SignOctree& octree, ContextScheme scheme, const GeometryParams& params,
                               const GeometryResiduals& residuals, std::vector<Vec3>* decoded,
                               const GeometryReference& reference = {}, int threads = 1,
                               const BinLambdas& lambdas = {});

struct DecodedGeometry {
  std::vector<SurfaceVertex> vertices;  // surfaceVertices(octree)
  std::vector<Vec3> positions;          // lattice coordinates; predicted where residuals did not arrive
  std::size_t normals = 0;              // vertices whose normal residual arrived
  std::size_t tangents = 0;             // ... and whose tangent residuals arrived
};

// Decodes as much as the spans hold (no parameters, or empty spans: every
// vertex at its predicted position). Tangents count only when every normal
// arrived. With threads > 1, an intra frame's tangents (whose contexts do
// not involve the normals) are decoded while the normals are; an inter
// frame's tangent contexts read the decoded normals, so they wait.
DecodedGeometry decodeGeometry(const SignOctree& octree, ContextScheme scheme, const GeometryParams* params,
                               const ByteSpan& normal, const ByteSpan& tangent, const GeometryReference& reference = {},
                               int threads = 1);

}  // namespace isoz
