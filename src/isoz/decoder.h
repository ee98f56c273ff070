// isoz public API: from stream bytes to a surface (standard C++ only).
//
//   isoz::DecodedSurface s = isoz::decodeSurface(bytes.data(), bytes.size());
//   // s.mesh: world-space polygons, watertight; manifold when s.decoded.complete
//
// This is the whole decoder: format, octree, geometry and Dual Contouring. It
// links isoz_core and isoz_dc only.
#pragma once

#include "isoz/codec.h"
#include "isoz/core/mesh/dual_contour.h"

namespace isoz {

struct DecodedSurface {
  Decoded decoded;          // header, octree, statistics, surface vertices
  DualContourMesh lattice;  // the mesh in lattice coordinates, with vertex origins
  PolygonMesh mesh;         // the same mesh in world coordinates
  DualContourStats meshing;
  std::size_t splitVertices = 0;  // copies made by splitNonManifoldVertices (prefixes only)
};

// Decodes (a prefix of) a stream and meshes it. Where the stream has geometry,
// the finest-level vertices take their decoded positions (predicted ones where
// residuals did not arrive). The mesh of a prefix is watertight; its vertices
// where several sheets meet in one coarse cell are split (vertex_split.h), so
// every decode is a 2-manifold. Throws FormatError like decodeStream.
DecodedSurface decodeSurface(const std::uint8_t* data, std::size_t size, const DecodeOptions& options = {});

// Puts the surface vertices of a complete octree at `positions` (lattice
// coordinates, in surfaceVertices order: the first vertices of a DC mesh).
void applyVertexPositions(DualContourMesh& mesh, const std::vector<Vec3>& positions);

}  // namespace isoz
