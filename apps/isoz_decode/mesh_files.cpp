#include "mesh_files.h"

namespace isoz::decode_cli {
namespace {

bool endsWith(const std::string& s, const std::string& e) {
  return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
}

}  // namespace

MeshFileFormat meshFileFormat(const std::string& path) {
  if (endsWith(path, ".ply")) return MeshFileFormat::Ply;
  if (endsWith(path, ".obj")) return MeshFileFormat::Obj;
  if (endsWith(path, ".off")) return MeshFileFormat::Off;
  throw MeshFileError(path +
                      ": unknown mesh file extension (expected .ply, .obj or .off; the full build's "
                      "`isoz decode` also writes .gz and .vdb)");
}

void writeMeshFile(const PolygonMesh* pieces, std::size_t count, const std::string& path, bool ascii) {
  writeMeshPieces(pieces, count, meshFileFormat(path), ascii, path, path);
}

}  // namespace isoz::decode_cli
