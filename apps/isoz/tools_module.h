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
#include "isoz/decoder.h"
#include "isoz/levelset/level_set_options.h"

namespace isoz::cli {

constexpr int kToolsModuleInterface = 3;

// What decodeToLevelSetVdb did.
struct LevelSetWritten {
  DecodedSurface surface;  // header and statistics; no mesh
  std::size_t vertices = 0, faces = 0;
  double decodeSeconds = 0;  // decode, mesh and band (they overlap)
  double writeSeconds = 0;
  std::string compression;  // "blosc", "zip" or "none"
  bool local = true;        // false: OpenVDB's meshToLevelSet of the whole mesh (a wide band)
};

struct ToolsModule {
  int interfaceVersion;
  const char* isozVersion;
  // Registers the module's commands.
  void (*addEncodeCommand)(CommandRegistry&);
  void (*addDistanceCommand)(CommandRegistry&);
  void (*addRdCommand)(CommandRegistry&);
  void (*addRenderCommand)(CommandRegistry&);
  // isoz/levelset/level_set_output.h: a mesh's level set, and a whole
  // stream's, decoded brick by brick into the band (decodeLevelSet).
  void (*writeLevelSetVdb)(const PolygonMesh& worldMesh, const StreamHeader& header, const std::string& path,
                           const SparseBitGrid* insidePoints, const LevelSetOptions& options);
  LevelSetWritten (*decodeToLevelSetVdb)(const std::uint8_t* data, std::size_t size, const DecodeOptions& decodeOptions,
                                         const LevelSetOptions& options, const std::string& path);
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
