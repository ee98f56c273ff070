// isoz public API: from stream bytes to a surface (standard C++ only).
//
//   isoz::DecodedSurface s = isoz::decodeSurface(bytes.data(), bytes.size());
//   // s.mesh: world-space polygons, watertight; manifold when s.decoded.complete
//
// This is the whole decoder: format, octree, geometry and Dual Contouring. It
// links isoz_core and isoz_dc only.
#pragma once

#include <functional>
#include <string>

#include "isoz/codec.h"
#include "isoz/core/mesh/dual_contour.h"
#include "isoz/core/util/sparse_bit_grid.h"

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
// decodeSurface's second half, for a caller that has decoded already
// (StreamDecoder): the surface of `decoded`, which it takes over.
DecodedSurface surfaceOf(Decoded&& decoded);

// decodeSurface for a whole stream (std::invalid_argument for a prefix or a
// region), meshed brick by brick: every brick is decoded, meshed and dropped
// in parallel, and only the seams between bricks are meshed at the end, so
// memory holds the mesh and the bricks in flight, never the whole octree
// (brick_surface.cpp). The mesh is decodeSurface's: the same vertices in the
// same order, the same polygons in another order (each brick's, then the
// seams'). `decoded` has the top of the octree only (levels 0..B) and no
// vertex list (decoded.surfaceVertices counts them); `lattice` is empty.
// With `pieces`, the mesh is left there instead of in the result's `mesh`:
// one piece per brick and one for the seams, whose vertex ids count across
// the pieces (joinPieces gives the mesh; writeMesh writes them as they are),
// which saves holding the mesh twice while it is joined.
// With `insidePoints`, it is also set to the whole octree's inside lattice
// points (point_signs.h), gathered from each brick before it is dropped:
// what the .vdb output signs its voxels by.
DecodedSurface decodeSurfaceByBricks(const std::uint8_t* data, std::size_t size, const DecodeOptions& options = {},
                                     std::vector<PolygonMesh>* pieces = nullptr, SparseBitGrid* insidePoints = nullptr);

// Receives a surface piece by piece: a self-contained mesh (its own
// vertices, world coordinates, ids local to the piece).
using SurfacePieceSink = std::function<void(PolygonMesh&& piece)>;

// decodeSurfaceByBricks, with the mesh handed to `sink` as it is made and
// never held whole: each brick's own polygons with all its vertices, from the
// decoding threads as each brick is meshed (so the sink must be thread
// safe), then, after every brick, one piece with the seam and set-apart
// polygons (on the calling thread; its vertices repeat the bricks' that it
// uses). Together the pieces' polygons are decodeSurface's, each once. The
// result holds no mesh; its vertex count is decoded.surfaceVertices +
// meshing.faceVertices. For consumers whose output is local, as a level
// set's narrow band (src/isoz/levelset/).
DecodedSurface decodeSurfaceToSink(const std::uint8_t* data, std::size_t size, const SurfacePieceSink& sink,
                                   const DecodeOptions& options = {}, SparseBitGrid* insidePoints = nullptr);

// What salvageSurface kept of a damaged stream.
struct SalvagedSurface {
  DecodedSurface surface;
  bool salvaged = false;       // the stream did not decode whole; `surface` is a prefix's
  std::size_t bytesKept = 0;   // the prefix decoded
  std::size_t chunksKept = 0;  // whole chunks in it, of chunksTotal
  std::size_t chunksTotal = 0;
  // What the last whole chunk kept holds, by the stream's layout
  // (stream_layout.h): "octree level 4", "geometry normals"; empty when no
  // chunk is whole.
  std::string lastChunkKept;
  std::string error;  // why the whole stream did not decode
};

// decodeSurface, and when the stream is corrupt or cut short, the surface of
// its longest intact prefix instead: all of it as a prefix if that decodes
// (a cut file), else the prefix that ends after the last chunk that decodes
// (a chunk with a bad CRC or contents is dropped, with everything after it).
// Like any prefix, the surface is watertight. A corrupt header, and a
// LimitError, still throw: there is nothing to salvage.
SalvagedSurface salvageSurface(const std::uint8_t* data, std::size_t size, const DecodeOptions& options = {});

// Puts the surface vertices of a complete octree at `positions` (lattice
// coordinates, in surfaceVertices order: the first vertices of a DC mesh).
void applyVertexPositions(DualContourMesh& mesh, const std::vector<Vec3>& positions);

}  // namespace isoz
