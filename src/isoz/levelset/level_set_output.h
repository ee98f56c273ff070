// Decoded surfaces as OpenVDB level sets (isoz decode -o out.vdb,
// isoz.decode_to_grid, sequence frames as .vdb).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include <openvdb/openvdb.h>

#include "isoz/core/format/stream_format.h"
#include "isoz/core/mesh/polygon_mesh.h"
#include "isoz/core/util/sparse_bit_grid.h"
#include "isoz/decoder.h"
#include "isoz/levelset/level_set_options.h"

namespace isoz {

// A whole stream decoded straight to a level set on the lattice of
// header.transform (so an encoded .vdb decodes onto its own voxels): the
// band is computed brick by brick as the decoder meshes it (band_grid.h,
// decodeSurfaceToSink), each voxel signed by the octree's inside set, and
// the mesh is never held whole. Half widths above kMaxLocalHalfWidth, and
// voxels that are not cubes, go through OpenVDB's meshToLevelSet of the
// whole mesh instead (signed by flood fill). Throws as decodeSurfaceByBricks
// does, and std::invalid_argument for a singular transform. An empty surface
// gives an empty level set: no voxels, the outside background.
struct DecodedLevelSet {
  openvdb::FloatGrid::Ptr grid;
  DecodedSurface surface;  // header and statistics; no mesh
  std::size_t vertices = 0, faces = 0;
  bool local = true;  // false: meshToLevelSet of the whole mesh
};
DecodedLevelSet decodeLevelSet(const std::uint8_t* data, std::size_t size, const DecodeOptions& decodeOptions,
                               const LevelSetOptions& options = {});

// A world-space polygon mesh (polygons are triangulated) as a narrow-band
// level set on the lattice of header.transform, one grid named
// header.gridName (or "surface"), class level set: OpenVDB's meshToLevelSet,
// signed by flood fill, for what decodeLevelSet cannot take (a prefix's
// coarse triangles, a --bbox region). With insidePoints (a whole decode's,
// point_signs.h) and a half width up to kMaxLocalHalfWidth, the band is
// band_grid.h's instead, signed by them. A mesh without faces gives an empty
// level set (no voxels, the outside background). Throws
// std::invalid_argument for a singular transform.
openvdb::FloatGrid::Ptr levelSetGrid(const PolygonMesh& worldMesh, const StreamHeader& header,
                                     const SparseBitGrid* insidePoints = nullptr, const LevelSetOptions& options = {});

// Writes one grid with OpenVDB's default compression (Blosc when the
// library has it, else zip; active-mask compression in both) or none.
// Throws std::runtime_error when the file cannot be written.
void writeLevelSetFile(const openvdb::FloatGrid::Ptr& grid, const std::string& path, const LevelSetOptions& options);

// "blosc", "zip" or "none": what writeLevelSetFile uses.
std::string levelSetCompression(const LevelSetOptions& options);

// levelSetGrid, then writeLevelSetFile.
void writeLevelSetVdb(const PolygonMesh& worldMesh, const StreamHeader& header, const std::string& path,
                      const SparseBitGrid* insidePoints = nullptr, const LevelSetOptions& options = {});

}  // namespace isoz
