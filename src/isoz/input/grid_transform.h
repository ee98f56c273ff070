// OpenVDB transform <-> the stream's GridTransform (row-major 3x4, column vectors).
#pragma once

#include <openvdb/openvdb.h>

#include "isoz/core/format/stream_format.h"

namespace isoz::input {

// Throws InputError when the grid's transform is not affine (e.g. a frustum).
GridTransform gridTransform(const openvdb::GridBase& grid);

// The OpenVDB transform with the same index-to-world map. Throws
// std::invalid_argument when the matrix is singular.
openvdb::math::Transform::Ptr vdbTransform(const GridTransform& t);

}  // namespace isoz::input
