// Mesh files from the decoder's arrays, standard C++ only: the decoder-only
// build's writers (the full build writes through src/isoz/openmesh).
//
//   .ply  binary little-endian (float x y z, uchar-int face lists), or ascii:
//         the same header and bytes as the full build's `isoz decode`
//   .obj  "v x y z" with 9 significant digits (reads back to the same float),
//         "f i j k ..." 1-based: the same text as the full build's
//   .off  ascii OFF, 9 significant digits (the full build's comes from
//         OpenMesh and differs in number formatting only)
// The mesh may come in pieces back to back (vertex ids counting across them:
// decodeSurfaceByBricks), written as one mesh.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

#include "isoz/core/mesh/polygon_mesh.h"

namespace isoz::decode_cli {

class MeshFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class MeshFileFormat { Ply, Obj, Off };

// The format of a file name by its extension; MeshFileError for another one.
MeshFileFormat meshFileFormat(const std::string& path);

// Writes `count` pieces as one mesh. ascii applies to PLY (OBJ and OFF are
// always text). MeshFileError when the file cannot be written, or a face has
// more than 255 vertices for a PLY (its face lists count in a uchar).
void writeMeshFile(const PolygonMesh* pieces, std::size_t count, const std::string& path, bool ascii);

}  // namespace isoz::decode_cli
