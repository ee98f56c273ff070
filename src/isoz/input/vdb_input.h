// .vdb files: open, pick a float grid, read it whole.
#pragma once

#include <string>

#include "isoz/input.h"

namespace isoz::input {

// Loads options.gridName (default: the first float grid in the order OpenVDB
// lists a file's grids, by name, as vdb_print does). Level sets and
// other grids both default to iso 0, inside below.
InputGrid loadVdb(const std::string& path, const InputOptions& options);

}  // namespace isoz::input
