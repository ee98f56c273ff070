// isoz encode FILE.vdb --list-grids: what a .vdb holds, to choose --grid.
#pragma once

#include <string>

#include "encode_args.h"

namespace isoz::cli {

// Prints the grids of a.input (a table, or JSON with --json) and returns 0.
int listGrids(const EncodeArgs& a);

}  // namespace isoz::cli
