// The geometry of one octree (a brick, in format 2) as two byte strings: the
// normal substream (geometry parameters, then the normal bins) and the
// tangent substream. docs/FORMAT.md, "The geometry streams".
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "isoz/codec.h"
#include "isoz/core/format/substreams.h"

namespace isoz {

struct GeometryStreams {
  std::vector<std::uint8_t> normal;   // parameters + normal bins
  std::vector<std::uint8_t> tangent;  // tangent bins
};

// `positions`: lattice coordinates of surfaceVertices(octree), in that order.
// `decoded`, when given, receives what a decoder reconstructs.
GeometryStreams encodeGeometry(const SignOctree& octree, const EncodeOptions& options, const std::vector<Vec3>& positions,
                               std::vector<Vec3>* decoded);

struct DecodedGeometry {
  std::vector<SurfaceVertex> vertices;  // surfaceVertices(octree)
  std::vector<Vec3> positions;          // lattice coordinates; predicted where residuals did not arrive
  std::size_t normals = 0;              // vertices whose normal residual arrived
  std::size_t tangents = 0;             // ... and whose tangent residuals arrived
};

// Decodes as much as the spans hold (empty spans: every vertex at its
// predicted position). Tangents are read only after every normal arrived.
DecodedGeometry decodeGeometry(const SignOctree& octree, ContextScheme scheme, const ByteSpan& normal,
                               const ByteSpan& tangent);

}  // namespace isoz
