// The surface cells of an inside mask, found without visiting the whole volume.
#pragma once

#include <vector>

#include <openvdb/openvdb.h>

#include "isoz/core/octree/cell_key.h"

namespace isoz::input {

// Keys (lattice coordinates = index - origin) of every unit cell whose 8
// corners are not all inside or all outside, each exactly once. `origin`
// must be at or below every inside point minus one on each axis, so keys are
// non-negative; the key range is checked by the caller's domain.
std::vector<Key> findSurfaceCells(const openvdb::MaskTree& inside, const openvdb::Coord& origin);

}  // namespace isoz::input
