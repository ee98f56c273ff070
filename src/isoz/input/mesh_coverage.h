// How much of a mesh's surface the encoded lattice keeps: the share of the
// mesh's area (area-weighted samples) that lies within `radius` voxels of a
// change of sign between lattice points, i.e. of the encoded surface, which
// crosses every such change. A hole left open, a speck-sized remnant or a
// dropped sheet shows as coverage well below 1.
#pragma once

#include <cstddef>

#include <openvdb/openvdb.h>

#include "isoz/input.h"
#include "isoz/input/inside_mask.h"
#include "isoz/input/mesh_input.h"

namespace isoz::input {

constexpr double kCoverageWanted = 0.99;  // below this, a warning (--strict: an error)

struct Coverage {
  double fraction = 1;      // of the area; 1 for a mesh with no area
  std::size_t samples = 0;  // area samples taken
};

Coverage meshCoverage(const TriangleSoup& soup, const openvdb::FloatGrid& grid, const InsideTest& inside,
                      double radiusVoxels = 2.0, std::size_t samples = 100000);

// Sets in.coverage for the mesh `in` was made of (within 2 voxels) and, below
// 99%, a warning that names the fraction.
void reportCoverage(const TriangleSoup& soup, InputGrid& in);

}  // namespace isoz::input
