// The isoz executable and its tools module.
//
// `isoz decode`, `isoz info` and `isoz stats` need only the decoder, the
// mesh writers and OpenMesh. Everything that reads or writes OpenVDB grids
// (encode, decode -o x.vdb) or measures distances (distance, rd, render,
// with Embree) lives in a module, libisoz_tools.so, which the executable
// loads only for them. Loading libopenvdb costs its 69,000 symbol
// relocations: 50-60 ms before main() on the project's machine, a fifth of
// decoding the bonsai scan, paid by every decode that did not need it.
//
// The module and the executable are built from one tree and must match:
// the module reports the interface version and isoz version it was built
// with, and a mismatch is refused.
#pragma once

#include <string>

#include "command.h"
#include "isoz/core/format/stream_format.h"
#include "isoz/core/mesh/polygon_mesh.h"
#include "isoz/core/util/sparse_bit_grid.h"

namespace isoz::cli {

constexpr int kToolsModuleInterface = 2;

struct ToolsModule {
  int interfaceVersion;
  const char* isozVersion;
  // Registers the module's commands.
  void (*addEncodeCommand)(CommandRegistry&);
  void (*addDistanceCommand)(CommandRegistry&);
  void (*addRdCommand)(CommandRegistry&);
  void (*addRenderCommand)(CommandRegistry&);
  // isoz/input/level_set_output.h
  void (*writeLevelSetVdb)(const PolygonMesh& worldMesh, const StreamHeader& header, const std::string& path,
                           const SparseBitGrid* insidePoints);
  // isoz/version.h: OpenVDB, TBB and OpenMesh versions, for --version.
  std::string (*dependencyVersions)();
};

// The module, loaded on first use from beside the executable (build tree)
// or from its install folder; null when it cannot be loaded, with the reason
// in *why.
const ToolsModule* findToolsModule(std::string* why);
// The same, or a UsageError saying what `need` cannot do without it.
const ToolsModule& toolsModule(const std::string& need);

}  // namespace isoz::cli

// The module's one exported symbol.
extern "C" const isoz::cli::ToolsModule* isoz_tools_module();
