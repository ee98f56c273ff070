// Splits non-manifold vertices, so any watertight mesh becomes a 2-manifold.
//
// Before the last octree level, a coarse leaf cell has one vertex even where
// several pieces of surface pass through it: the mesh is watertight (every
// edge has two faces) but its faces around such a vertex form several fans,
// which a half-edge structure such as OpenMesh cannot hold. Giving each fan
// its own copy of the vertex (same position) keeps every edge and the shape,
// and makes the mesh manifold.
#pragma once

#include <cstddef>
#include <vector>

#include "isoz/core/mesh/polygon_mesh.h"

namespace isoz {

// Returns the number of vertex copies added; copyOf, when given, receives for
// each added vertex the index of the vertex it copies (in order of addition).
// Meshes with an edge used by more than two faces are split as far as the
// fans through two-face edges allow.
std::size_t splitNonManifoldVertices(PolygonMesh& mesh, std::vector<std::uint32_t>* copyOf = nullptr);

}  // namespace isoz
