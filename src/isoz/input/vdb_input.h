// .vdb files: open, pick a float grid, read it whole.
#pragma once

#include <string>

#include "isoz/input.h"

namespace isoz::input {

// Loads options.gridName (default: the first float grid in the order OpenVDB
// lists a file's grids, by name, as vdb_print does). Level sets and
// other grids both default to iso 0, inside below.
InputGrid loadVdb(const std::string& path, const InputOptions& options);

// The InputGrid of a float grid (shared, not copied): iso and inside from the
// options (default 0, below), source from the grid class, name from the grid.
// `from` ends the description, e.g. " from bunny.vdb".
InputGrid floatGridInput(openvdb::FloatGrid::Ptr grid, const InputOptions& options, const std::string& from);

}  // namespace isoz::input
