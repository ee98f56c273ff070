// Mesh files from the decoder's arrays, standard C++ only: what both builds
// write (isoz-decode, and writeMesh of isoz/mesh_io.h, which adds .gz).
//
//   .ply  binary little-endian (float x y z, uchar-int face lists), or ascii
//         with the same header
//   .obj  "v x y z", "f i j k ..." 1-based
//   .off  ascii OFF
// Text numbers have 9 significant digits: they read back to the same float.
// The mesh may come in pieces back to back (vertex ids counting across them:
// decodeSurfaceByBricks), written as one mesh.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

#include "isoz/core/mesh/polygon_mesh.h"

namespace isoz {

// The file cannot be written, or a PLY face has more than 255 vertices. The
// message is one line naming the file.
class MeshWriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class MeshFileFormat { Ply, Obj, Off };

// Writes `count` pieces as one mesh to `file`; messages name `shownPath` (the
// user's name for it, when `file` is a temporary). `asciiPly` applies to PLY
// (OBJ and OFF are always text). Face indices are trusted to be in range.
void writeMeshPieces(const PolygonMesh* pieces, std::size_t count, MeshFileFormat format, bool asciiPly,
                     const std::string& file, const std::string& shownPath);

}  // namespace isoz
