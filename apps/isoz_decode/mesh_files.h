// Mesh files of isoz-decode: the format by the file name's extension, then
// isoz/core/mesh/mesh_writer.h (the writer both builds use; the full build's
// `isoz decode` also writes .gz and .vdb).
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

#include "isoz/core/mesh/mesh_writer.h"
#include "isoz/core/mesh/polygon_mesh.h"

namespace isoz::decode_cli {

class MeshFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The format of a file name by its extension; MeshFileError for another one.
MeshFileFormat meshFileFormat(const std::string& path);

// Writes `count` pieces as one mesh. ascii applies to PLY (OBJ and OFF are
// always text). MeshFileError for an unknown extension; MeshWriteError when
// the file cannot be written, or a face has more than 255 vertices for a PLY.
void writeMeshFile(const PolygonMesh* pieces, std::size_t count, const std::string& path, bool ascii);

}  // namespace isoz::decode_cli
