// Dual Contouring of a sign octree (Ju et al. 2002; Section 2 of Lee et al. 2003).
//
// Works on any octree the codec holds: the complete one, or one decoded only
// part-way (Pending cells, and Refined cells whose children are not there yet,
// act as leaves). One quad per minimal sign-changing edge, joining the
// vertices of the cells around it, so the mesh is watertight for every octree.
// In unit cells every surface sheet has its own vertex, which makes the final
// mesh a closed 2-manifold (see cell_sheets.h for the topology convention).
#pragma once

#include <cstdint>
#include <vector>

#include "isoz/core/mesh/polygon_mesh.h"
#include "isoz/core/octree/sign_octree.h"

namespace isoz {

// Where a mesh vertex comes from.
struct VertexOrigin {
  std::int32_t level = 0;     // octree level of its cell
  Key cell = 0;               // level-local cell key
  std::uint8_t sheet = 0;     // sheet index within a unit cell (0 for coarser cells)
  bool faceVertex = false;    // a vertex added on a cell face to split a doubled edge
};

struct DualContourMesh {
  PolygonMesh mesh;                   // positions in lattice coordinates [0, 2^L]
  std::vector<VertexOrigin> origins;  // one per vertex
};

// Vertices sit at the barycenter of the midpoints of the sign-changing edges
// they serve (the codec's prediction; geometry decoding moves them later).
DualContourMesh dualContour(const SignOctree& octree);

}  // namespace isoz
