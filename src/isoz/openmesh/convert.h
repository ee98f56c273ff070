// isoz_openmesh: PolygonMesh <-> OpenMesh half-edge mesh.
//
//   isoz::OpenMeshConversion c = isoz::toOpenMesh(decoded);
//   if (c.rejectedFaces) throw ...;   // the mesh is not a 2-manifold OpenMesh can hold
//   isoz::PolygonMesh back = isoz::fromOpenMesh(c.mesh);
//
// OpenMesh's add_face refuses a face that would make an edge or a vertex
// non-manifold (it prints "PolyMeshT::add_face: complex edge" and returns an
// invalid handle); toOpenMesh counts those faces instead of losing them silently.
#pragma once

#include <cstddef>
#include <vector>

#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

#include "isoz/core/mesh/polygon_mesh.h"

namespace isoz {

using OpenMeshPoly = OpenMesh::PolyMesh_ArrayKernelT<>;

struct OpenMeshConversion {
  OpenMeshPoly mesh;                  // vertex i of the PolygonMesh is vertex handle i
  std::size_t rejectedFaces = 0;      // faces add_face refused
  std::vector<std::size_t> rejected;  // their indices in the PolygonMesh, ascending
};

// Every position becomes a vertex (unreferenced ones too; as float, OpenMesh's
// default point type), every face an OpenMesh face unless add_face refuses it
// (a face with fewer than 3 vertices or a repeated vertex is rejected too). Throws std::invalid_argument if a
// face refers to a vertex that does not exist.
OpenMeshConversion toOpenMesh(const PolygonMesh& mesh);

// Non-deleted vertices (renumbered densely, in handle order) and faces, with
// each face's vertices in OpenMesh's face-vertex order. For a mesh made by
// toOpenMesh that is the original order, so a manifold mesh comes back equal.
PolygonMesh fromOpenMesh(const OpenMeshPoly& mesh);

}  // namespace isoz
