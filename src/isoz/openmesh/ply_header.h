// A PLY header checked before OpenMesh reads the file.
//
// OpenMesh's PLY reader trusts the header: a malformed element line (found by
// fuzzing: "element ver\xff\xff...") sends it into a loop that never ends.
// isoz reads untrusted files, so every PLY file passes this small grammar
// check first: "ply", a format line, then comment / obj_info / element /
// property lines up to "end_header", within the first 64 kB, with known
// property types and element counts that the file's size can hold.
#pragma once

#include <string>

namespace isoz {

// Throws MeshIOError (mesh_io.h) naming the line that is wrong. `shownName`
// names the file in the message.
void checkPlyHeader(const std::string& path, const std::string& shownName);

}  // namespace isoz
