// The stream's GridTransform as an OpenVDB transform, for the level sets
// written from decoded surfaces (input/grid_transform.h reads the other way).
#pragma once

#include <openvdb/openvdb.h>

#include "isoz/core/format/stream_format.h"

namespace isoz::levelset {

// The OpenVDB transform with the same index-to-world map. Throws
// std::invalid_argument when the matrix is singular.
openvdb::math::Transform::Ptr vdbTransform(const GridTransform& t);

}  // namespace isoz::levelset
