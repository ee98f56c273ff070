#include "list_grids.h"

#include <algorithm>
#include <iomanip>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "command.h"
#include "format_util.h"
#include "isoz/input/path_util.h"
#include "isoz/input/vdb_grid_choice.h"
#include "isoz/report/json_builder.h"

namespace isoz::cli {
namespace {

std::string voxelText(const std::array<double, 3>& v) {
  std::ostringstream s;
  s << v[0];
  if (v[1] != v[0] || v[2] != v[0]) s << " x " << v[1] << " x " << v[2];
  return s.str();
}

}  // namespace

int listGrids(const EncodeArgs& a) {
  if (a.inputs.size() != 1) throw UsageError("--list-grids takes one .vdb file");
  const std::string& path = a.inputs[0];
  if (input::innerExtension(path) != ".vdb")
    throw UsageError("--list-grids lists the grids of a .vdb file, not '" + path + "'");
  checkOptionsApply(a, path);
  const InputOptions opt = inputOptions(a);  // the same read limits as encoding
  const std::vector<VdbGridInfo> grids = listVdbGrids(path, opt.vdbLimits);
  std::string chosen;
  try {
    chosen = input::chooseVdbGrid(grids, "", path).name;
  } catch (const InputError&) {
    // No float grid: nothing would be encoded by default.
  }
  if (a.json) {
    nlohmann::json j = nlohmann::json::array();
    for (const VdbGridInfo& g : grids) {
      nlohmann::json e = {{"name", g.name},
                          {"class", g.gridClass},
                          {"type", g.valueType},
                          {"voxel_size", g.voxelSize},
                          {"default", g.name == chosen}};
      e["active_voxels"] = g.activeVoxels ? nlohmann::json(*g.activeVoxels) : nlohmann::json(nullptr);
      j.push_back(e);
    }
    std::cout << report::jsonDump(j, 2) << "\n";
    return 0;
  }
  std::size_t nameWidth = 4;
  for (const VdbGridInfo& g : grids) nameWidth = std::max(nameWidth, g.name.size());
  std::cout << path << ": " << grids.size() << (grids.size() == 1 ? " grid" : " grids") << "\n";
  auto row = [&](const std::string& mark, const std::string& name, const std::string& cls, const std::string& type,
                 const std::string& voxel, const std::string& active) {
    std::cout << mark << std::left << std::setw(int(nameWidth) + 2) << name << std::setw(12) << cls << std::setw(8)
              << type << std::setw(14) << voxel << active << "\n";
  };
  row("  ", "name", "class", "type", "voxel size", "active voxels");
  for (const VdbGridInfo& g : grids)
    row(g.name == chosen ? "* " : "  ", g.name, g.gridClass, g.valueType, voxelText(g.voxelSize),
        g.activeVoxels ? withCommas(*g.activeVoxels) : "(not stated)");
  if (!chosen.empty())
    std::cout << "* encoded by default; --grid NAME encodes another float grid\n";
  else
    std::cout << "no float grid: isoz encodes float grids\n";
  return 0;
}

}  // namespace isoz::cli
