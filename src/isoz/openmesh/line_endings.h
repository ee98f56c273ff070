// Mesh files written with CR line endings (classic Mac OS, some CAD
// exporters). OpenMesh's readers split lines at LF only: a CR-only PLY, OBJ,
// OFF or ASCII STL reads as one long line (an OFF can then ask for gigabytes).
// CRLF needs nothing: every reader drops the CR before the LF. Shared by
// isoz_openmesh (readMesh) and isoz_input (the encoder's meshes).
#pragma once

#include <memory>
#include <string>

#include "isoz/openmesh/gzip_file.h"

namespace isoz {

// A temporary copy of `file` whose lone CRs (a CR not followed by LF) are LFs,
// or null when the file has none (most files: then nothing is copied). The
// copy keeps the extension `format` (".ply", ".obj", ".off", ".stl") so that
// OpenMesh picks the same reader. Binary data is never touched: a binary PLY
// has only its header rewritten (the byte that ends each header line is the
// one that ends its first line, "ply"), a binary STL (84 + 50 x N bytes) and a
// binary OFF are left as they are. `shownName` names the file in errors.
// Throws MeshIOError.
std::unique_ptr<TempFile> copyWithLfLineEndings(const std::string& file, const std::string& format,
                                                const std::string& shownName);

}  // namespace isoz
