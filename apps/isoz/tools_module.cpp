// The tools module's entry point (tools_module.h): the commands and helpers
// that need OpenVDB, TBB or Embree.
#include "tools_module.h"

#include <optional>

#include <tbb/global_control.h>

#include "isoz/levelset/level_set_output.h"
#include "isoz/version.h"
#include "process_stats.h"

namespace isoz::cli {
namespace {

std::string versions() { return dependencyVersions(); }

LevelSetWritten decodeToLevelSetVdb(const std::uint8_t* data, std::size_t size, const DecodeOptions& decodeOptions,
                                    const LevelSetOptions& options, const std::string& path) {
  // --threads holds the band's TBB loops too, not only the decoding threads.
  std::optional<tbb::global_control> threads;
  if (decodeOptions.threads > 0)
    threads.emplace(tbb::global_control::max_allowed_parallelism, std::size_t(decodeOptions.threads));
  Stopwatch t;
  DecodedLevelSet d = decodeLevelSet(data, size, decodeOptions, options);
  LevelSetWritten w;
  w.decodeSeconds = t.seconds();
  t.restart();
  writeLevelSetFile(d.grid, path, options);
  w.writeSeconds = t.seconds();
  // Tree::clear frees the leaves in a TBB loop, the grid's destructor one by
  // one on this thread (0.1-0.2 s of CPU on the 2048^3 sphere).
  d.grid->tree().clear();
  w.surface = std::move(d.surface);
  w.vertices = d.vertices, w.faces = d.faces, w.local = d.local;
  w.compression = levelSetCompression(options);
  return w;
}

const std::string& version() {
  static const std::string v = versionString();
  return v;
}

}  // namespace
}  // namespace isoz::cli

extern "C" __attribute__((visibility("default"))) const isoz::cli::ToolsModule* isoz_tools_module() {
  using namespace isoz::cli;
  static const ToolsModule module{kToolsModuleInterface,   version().c_str(),    &addEncodeCommand,
                                  &addDistanceCommand,     &addRdCommand,        &addRenderCommand,
                                  &isoz::writeLevelSetVdb, &decodeToLevelSetVdb, &versions};
  return &module;
}
