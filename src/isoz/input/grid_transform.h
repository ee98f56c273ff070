// An OpenVDB grid's transform as the stream's GridTransform (row-major 3x4,
// column vectors); levelset/vdb_transform.h converts back.
#pragma once

#include <openvdb/openvdb.h>

#include "isoz/core/format/stream_format.h"

namespace isoz::input {

// Throws InputError when the grid's transform is not affine (e.g. a frustum).
GridTransform gridTransform(const openvdb::GridBase& grid);

}  // namespace isoz::input
