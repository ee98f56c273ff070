// Which grid of a .vdb file to encode. A simulation cache holds several
// (velocity, density, the surface); with no --grid the surface is wanted:
// the first level set, else the first float grid, in the order OpenVDB lists
// the grids (by name, as vdb_print does). What was taken and what
// was skipped is said, and errors about the chosen grid list the file's grids.
#pragma once

#include <string>
#include <vector>

#include "isoz/input.h"

namespace isoz::input {

struct GridChoice {
  std::string name;                // the grid to read
  std::vector<std::string> notes;  // with no --grid and several grids: which was taken, which skipped
  std::string hint;                // several grids: "the grids of F: ...; choose one with --grid NAME"
};

// The choice among `grids` (listVdbGrids of `path`) for options.gridName.
// Throws InputError, listing the grids, when the named grid is missing or not
// float, or when no grid is float.
GridChoice chooseVdbGrid(const std::vector<VdbGridInfo>& grids, const std::string& gridName, const std::string& path);

// The grids' metadata, read in this process (listVdbGrids reads it within
// limits first). Throws InputError, or std::bad_alloc as it is.
std::vector<VdbGridInfo> readGridMetadata(const std::string& path);

// A listing as text and back, to pass it from a reading process (vdb_sandbox.h).
std::string serialized(const std::vector<VdbGridInfo>& grids);
std::vector<VdbGridInfo> deserialized(const std::string& text, const std::string& path);

// "'density' (fog volume, float)".
std::string gridText(const VdbGridInfo& g);

}  // namespace isoz::input
