#include "isoz/input/vdb_input.h"

#include <filesystem>
#include <sstream>

#include "isoz/input/vdb_sandbox.h"

namespace isoz::input {
namespace {

std::string floatGridList(const openvdb::GridPtrVec& grids) {
  std::string list;
  for (const auto& g : grids)
    if (g->isType<openvdb::FloatGrid>()) list += (list.empty() ? "" : ", ") + ("'" + g->getName() + "'");
  return list.empty() ? "none" : list;
}

std::string allGridList(const openvdb::GridPtrVec& grids) {
  std::string list;
  for (const auto& g : grids) list += (list.empty() ? "" : ", ") + ("'" + g->getName() + "' (" + g->valueType() + ")");
  return list;
}

// Opens `path` and reads the chosen grid. Throws InputError, or std::bad_alloc
// as it is (the limited read tells running out of memory from other errors).
openvdb::FloatGrid::Ptr readFloatGrid(const std::string& path, const InputOptions& options) {
  openvdb::initialize();
  openvdb::io::File file(path);
  openvdb::GridBase::Ptr base;
  openvdb::GridPtrVecPtr metas;
  try {
    file.open(/*delayLoad=*/false);  // read everything now: timing is honest and later access thread-safe
    metas = file.readAllGridMetadata();
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError("cannot read the VDB file " + path + ": " + e.what());
  }
  if (!metas || metas->empty()) throw InputError(path + " holds no grids");

  openvdb::GridBase::Ptr chosen;
  if (!options.gridName.empty()) {
    for (const auto& g : *metas)
      if (g->getName() == options.gridName) {
        chosen = g;
        break;
      }
    if (!chosen)
      throw InputError("no grid named '" + options.gridName + "' in " + path + "; its float grids: " + floatGridList(*metas));
    if (!chosen->isType<openvdb::FloatGrid>())
      throw InputError("grid '" + options.gridName + "' in " + path + " holds " + chosen->valueType() +
                       " values, not float; its float grids: " + floatGridList(*metas));
  } else {
    for (const auto& g : *metas)
      if (g->isType<openvdb::FloatGrid>()) {
        chosen = g;
        break;
      }
    if (!chosen) throw InputError(path + " has no float grid; its grids: " + allGridList(*metas));
  }

  try {
    base = file.readGrid(chosen->getName());
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError("cannot read grid '" + chosen->getName() + "' from " + path + ": " + e.what());
  }
  file.close();

  openvdb::FloatGrid::Ptr grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
  if (!grid) throw InputError("grid '" + chosen->getName() + "' in " + path + " is not a float grid");
  grid->setName(chosen->getName());
  return grid;
}

}  // namespace

InputGrid loadVdb(const std::string& path, const InputOptions& options) {
  if (options.vdbLimits) {
    std::error_code ec;
    const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
    if (!ec) runLimited(path, resolvedLimits(*options.vdbLimits, bytes), [&] { readFloatGrid(path, options); });
  }
  openvdb::FloatGrid::Ptr grid;
  try {
    grid = readFloatGrid(path, options);
  } catch (const std::bad_alloc&) {
    throw InputError("not enough memory to read " + path);
  }
  if (grid->tree().empty()) throw InputError("grid '" + grid->getName() + "' in " + path + " is empty");
  return floatGridInput(grid, options, " from " + path);
}

InputGrid floatGridInput(openvdb::FloatGrid::Ptr grid, const InputOptions& options, const std::string& from) {
  InputGrid in;
  in.grid = std::move(grid);
  const bool levelSet = in.grid->getGridClass() == openvdb::GRID_LEVEL_SET;
  in.source = levelSet ? SourceKind::LevelSet : SourceKind::FogVolume;
  in.iso = options.iso.value_or(0.0);
  in.inside = options.inside.value_or(Inside::Below);
  in.name = in.grid->getName();

  std::ostringstream s;
  s << (levelSet ? "level set" : "float grid") << " '" << in.name << "'" << from << ", voxel size "
    << in.grid->voxelSize()[0] << ", " << in.grid->activeVoxelCount() << " active voxels, iso " << in.iso
    << " (inside " << (in.inside == Inside::Above ? "above" : "below") << ")";
  in.description = s.str();
  return in;
}

}  // namespace isoz::input
