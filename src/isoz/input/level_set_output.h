// Writing a decoded surface back as an OpenVDB level set (isoz decode -o out.vdb).
#pragma once

#include <string>

#include <openvdb/openvdb.h>

#include "isoz/core/format/stream_format.h"
#include "isoz/core/mesh/polygon_mesh.h"

namespace isoz {

// Scan-converts a world-space polygon mesh (polygons are triangulated) into a
// narrow-band level set (half width 3 voxels) on the lattice of
// header.transform, so an encoded .vdb decodes onto its own voxels, and
// writes it as one grid named header.gridName (or "surface"), class level
// set. Throws std::runtime_error when the file cannot be written and
// std::invalid_argument for a singular transform or an empty mesh.
void writeLevelSetVdb(const PolygonMesh& worldMesh, const StreamHeader& header, const std::string& path);

// The same level set, in memory (what writeLevelSetVdb writes). Throws
// std::invalid_argument like it.
openvdb::FloatGrid::Ptr levelSetGrid(const PolygonMesh& worldMesh, const StreamHeader& header);

}  // namespace isoz
