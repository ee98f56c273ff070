// Options that apply to one input kind (a mesh's --sign, a raw volume's
// --dims, a .vdb's --grid): given with an input of another kind they would do
// nothing, so they are an error that names the option and the kind it is for.
// The CLI (isoz encode) and the Python module share this check.
#pragma once

#include <filesystem>
#include <string>

#include "isoz/input.h"
#include "isoz/input/path_util.h"

namespace isoz::input {

// The kind a file name says; Auto when it says none (loadInput reports that).
inline InputKind kindFromName(const std::string& path) {
  const std::string ext = innerExtension(path);
  if (ext == ".vdb") return InputKind::Vdb;
  if (ext == ".raw") return InputKind::Raw;
  if (ext == ".ply" || ext == ".obj" || ext == ".off" || ext == ".stl") return InputKind::Mesh;
  return InputKind::Auto;
}

inline const char* inputKindText(InputKind k) {
  switch (k) {
    case InputKind::Vdb:
      return ".vdb files";
    case InputKind::Raw:
      return "raw volumes (.raw, .raw.gz)";
    case InputKind::Mesh:
      return "meshes (.ply, .obj, .off, .stl)";
    case InputKind::Auto:
      break;
  }
  return "inputs of another kind";
}

// InputError when `option` (for inputs of kind `appliesTo`) is given with
// `path`, a file of another kind. A name of no known kind passes: loadInput
// says the format is unknown.
inline void requireOptionKind(const std::string& path, InputKind appliesTo, const std::string& option) {
  const InputKind k = kindFromName(path);
  if (k == InputKind::Auto || k == appliesTo) return;
  const char* isA = k == InputKind::Vdb ? "a .vdb file" : k == InputKind::Raw ? "a raw volume" : "a mesh";
  throw InputError(option + " applies to " + inputKindText(appliesTo) + " only; " +
                   std::filesystem::path(path).filename().string() + " is " + isA);
}

}  // namespace isoz::input
