// loadInput: picks the reader from the options or the file name.
#include <cmath>
#include <filesystem>
#include <new>

#include "isoz/input.h"
#include "isoz/input/mesh_input.h"
#include "isoz/input/path_util.h"
#include "isoz/input/raw_volume.h"
#include "isoz/input/vdb_input.h"

namespace isoz {

InputGrid loadInput(const std::string& path, const InputOptions& options) {
  namespace fs = std::filesystem;
  InputKind kind = options.kind;
  const std::string ext = input::innerExtension(path);
  if (kind == InputKind::Auto) {
    if (ext == ".vdb")
      kind = InputKind::Vdb;
    else if (ext == ".raw")
      kind = InputKind::Raw;
    else if (ext == ".ply" || ext == ".obj" || ext == ".off" || ext == ".stl")
      kind = InputKind::Mesh;
    else
      throw InputError("unknown input format '" + fs::path(path).filename().string() +
                       "': use .vdb, .raw or .raw.gz, or a mesh (.ply, .obj, .off, .stl, optionally .gz)");
  }
  if (kind == InputKind::Vdb && input::hasGzSuffix(path))
    throw InputError("OpenVDB cannot read gzip-compressed files: gunzip " + fs::path(path).filename().string() +
                     " first (.vdb files are compressed inside already)");
  if (options.iso && !std::isfinite(*options.iso)) throw InputError("the iso value must be a finite number");
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError("cannot open " + path + ": no such file");
  if (fs::is_directory(path, ec)) throw InputError("cannot open " + path + ": it is a directory");
  try {
    switch (kind) {
      case InputKind::Vdb:
        return input::loadVdb(path, options);
      case InputKind::Raw:
        return input::loadRawVolume(path, options);
      case InputKind::Mesh:
        if (ext != ".ply" && ext != ".obj" && ext != ".off" && ext != ".stl")
          throw InputError("meshes are read from .ply, .obj, .off or .stl files (optionally .gz), not '" +
                           fs::path(path).filename().string() + "'");
        return input::loadMesh(path, options);
      case InputKind::Auto:
        break;
    }
  } catch (const InputError&) { throw; } catch (const std::bad_alloc&) {
    throw InputError("out of memory while reading " + path);
  } catch (const std::exception& e) {
    // OpenVDB, OpenMesh and the file system report in their own types.
    throw InputError("cannot read " + path + ": " + e.what());
  }
  throw InputError("unknown input kind");
}

InputGrid inputFromGrid(openvdb::FloatGrid::Ptr grid, const InputOptions& options) {
  if (!grid) throw InputError("no grid given");
  if (options.iso && !std::isfinite(*options.iso)) throw InputError("the iso value must be a finite number");
  return input::floatGridInput(std::move(grid), options, "");
}

}  // namespace isoz
