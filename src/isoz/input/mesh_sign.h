// A triangle mesh of any quality to a level set: classify it, then sign it
// by OpenVDB's flood fill (closed meshes: today's path and bytes), by the
// winding number (open, non-manifold, inconsistently oriented), or as a thin
// shell (sheets that enclose nothing).
#pragma once

#include <string>

#include <openvdb/openvdb.h>

#include "isoz/input.h"
#include "isoz/input/mesh_classify.h"
#include "isoz/input/mesh_input.h"
#include "isoz/input/winding_sign.h"

namespace isoz::input {

struct SignedMesh {
  openvdb::FloatGrid::Ptr grid;
  MeshClass meshClass;
  MeshSign used = MeshSign::Closed;  // never Auto
  WindingSignStats winding;          // when signed by winding number (or tried first)
  std::string note;                  // "mesh: open (3 holes, 4,270 boundary edges): signed by winding number"
};

SignedMesh signMesh(const TriangleSoup& soup, const InputOptions& options);

}  // namespace isoz::input
