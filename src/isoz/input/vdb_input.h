// .vdb files: open, pick a float grid, read it whole.
#pragma once

#include <string>

#include "isoz/input.h"

namespace isoz::input {

// Loads options.gridName (default: vdb_grid_choice.h's choice, the first
// level set, else the first float grid, in the order OpenVDB lists a file's
// grids, as vdb_print does). Level sets and other grids default to iso 0,
// inside below; fog volumes to iso 0.5, inside above.
InputGrid loadVdb(const std::string& path, const InputOptions& options);

// The InputGrid of a float grid (shared, not copied): iso and inside from the
// options (default 0, below; a fog volume 0.5, above), source from the grid class, name from the grid.
// `from` ends the description, e.g. " from bunny.vdb".
InputGrid floatGridInput(openvdb::FloatGrid::Ptr grid, const InputOptions& options, const std::string& from);

}  // namespace isoz::input
