// Writing a decoded surface back as an OpenVDB level set (isoz decode -o out.vdb).
#pragma once

#include <string>

#include <openvdb/openvdb.h>

#include "isoz/core/format/stream_format.h"
#include "isoz/core/mesh/polygon_mesh.h"
#include "isoz/core/util/sparse_bit_grid.h"

namespace isoz {

// Scan-converts a world-space polygon mesh (polygons are triangulated) into a
// narrow-band level set (half width 3 voxels) on the lattice of
// header.transform, so an encoded .vdb decodes onto its own voxels, and
// writes it as one grid named header.gridName (or "surface"), class level
// set. Throws std::runtime_error when the file cannot be written and
// std::invalid_argument for a singular transform or an empty mesh.
//
// insidePoints, when given, are the inside lattice points of the octree the
// mesh was decoded from (insidePoints() or addInsidePoints(), point_signs.h;
// lattice = index - header.domain.origin). For a full decode (triangles no
// wider than a few voxels) the band is then computed by narrow_band.h and
// each voxel takes the stream's own sign: exact, so the level set's inside
// voxels are the input's; about 3x faster than OpenVDB's meshToLevelSet
// (the dragon at 1024: 8 s against 26 s on two threads), which signs by
// flood fill and is used otherwise (no points, a prefix's coarse
// triangles, a non-uniform voxel).
void writeLevelSetVdb(const PolygonMesh& worldMesh, const StreamHeader& header, const std::string& path,
                      const SparseBitGrid* insidePoints = nullptr);

// The same level set, in memory (what writeLevelSetVdb writes). Throws
// std::invalid_argument like it.
openvdb::FloatGrid::Ptr levelSetGrid(const PolygonMesh& worldMesh, const StreamHeader& header,
                                     const SparseBitGrid* insidePoints = nullptr);

}  // namespace isoz
