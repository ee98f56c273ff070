// The tools module's entry point (tools_module.h): the commands and helpers
// that need OpenVDB, TBB or Embree.
#include "tools_module.h"

#include "isoz/input/level_set_output.h"
#include "isoz/version.h"

namespace isoz::cli {
namespace {

std::string versions() { return dependencyVersions(); }

const std::string& version() {
  static const std::string v = versionString();
  return v;
}

}  // namespace
}  // namespace isoz::cli

extern "C" __attribute__((visibility("default"))) const isoz::cli::ToolsModule* isoz_tools_module() {
  using namespace isoz::cli;
  static const ToolsModule module{kToolsModuleInterface, version().c_str(), &addEncodeCommand, &addDistanceCommand,
                                  &addRdCommand,         &addRenderCommand, &isoz::writeLevelSetVdb, &versions};
  return &module;
}
