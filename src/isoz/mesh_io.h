// isoz public API: mesh files (OpenMesh's readers and writers).
//
//   isoz::PolygonMesh mesh = isoz::readMesh("horse.ply.gz");
//   isoz::writeMesh(mesh, "horse.obj", {});
//   isoz::writeMesh(mesh, "horse_tri.ply", {/*ascii*/ true, /*triangulate*/ true});
//
// Reading: .ply (ascii and binary), .obj, .off, .stl (ascii and binary), each
// also gzip-compressed (.ply.gz, ...: inflated with zlib to a temporary file
// with the inner extension, read, deleted).
//  * PLY, OBJ, STL and binary OFF: OpenMesh's reader modules parse the file,
//    but hand vertices and faces to an importer of our own that stores them
//    verbatim in the PolygonMesh. No OpenMesh connectivity is built, so no
//    face is dropped as "complex": non-manifold files keep every face (see
//    topology.h to count them). The STL reader merges equal corner points
//    into shared vertices itself.
//  * ascii OFF is parsed here (OpenMesh 9's OFF reader stops at a '#' comment
//    and reports success with an empty mesh): '#' comments, [ST][C][N]OFF,
//    extra per-vertex and per-face values ignored.
// Faces that are not read are counted in MeshReadInfo::skippedFaces: faces
// with fewer than 3 vertices (all formats), and what OpenMesh's readers drop
// before passing faces on (counted against the file's "f" lines, or the STL's
// triangle count): OpenMesh's OBJ reader removes a repeated vertex from a face
// and drops faces left with fewer than 3; its STL reader drops triangles with
// two equal corners. (PLY and OFF faces with a repeated vertex are kept as they
// are; topology.h counts them as degenerate.) Errors: a face index out of range, a PLY with
// fewer vertices or faces than its header declares (OpenMesh 9 reads a cut
// ascii PLY up to its end and reports success), a file with no vertex at all.
// Unreferenced vertices are kept. Nothing else (normals, colours) is read.
//
// Writing, chosen by extension, optionally followed by .gz: .ply (binary
// little-endian, ascii with WriteOptions::ascii), .obj and ascii .off, all
// from the arrays by core/mesh/mesh_writer.h (the decoder-only build's writer
// too; OpenMesh 9's OBJ writer prints fixed-point numbers, which loses the
// digits of small coordinates). What is written is exactly the face list
// (non-manifold meshes included). Positions are written at float precision:
// binary float, or 9 significant digits, which read back to the same float.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "isoz/core/mesh/polygon_mesh.h"

namespace isoz {

// Unknown extension, unreadable or malformed file, OpenMesh failure. The
// message is one line naming the file and what went wrong.
class MeshIOError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct MeshReadInfo {
  std::string format;            // "ply", "obj", "off" or "stl" (the inner one for .gz)
  bool gzip = false;             // the file was gzip-compressed
  std::size_t skippedFaces = 0;  // faces in the file that are not in the mesh (see above)
};

// Throws MeshIOError.
PolygonMesh readMesh(const std::string& path, MeshReadInfo* info = nullptr);

struct WriteOptions {
  bool ascii = false;        // PLY: ascii instead of binary little-endian (OBJ, OFF: always ascii)
  bool triangulate = false;  // write isoz::triangulated(mesh) instead
};

// Throws MeshIOError.
void writeMesh(const PolygonMesh& mesh, const std::string& path, const WriteOptions& options = {});

// A mesh in pieces back to back, as decodeSurfaceByBricks leaves it (vertex
// ids count across the pieces): written piece by piece, so the mesh is never
// joined (WriteOptions::triangulate joins a copy).
void writeMesh(const std::vector<PolygonMesh>& pieces, const std::string& path, const WriteOptions& options = {});

// True if readMesh understands the file name's extension (".ply", ".off.gz", ...).
bool isMeshFileName(const std::string& path);

}  // namespace isoz
