// isoz public API: topology statistics of a polygon mesh (standard C++ only).
//
//   isoz::PolygonMesh mesh = isoz::readMesh("horse.ply.gz");   // mesh_io.h
//   isoz::MeshTopology t = isoz::computeTopology(mesh);
//   if (!t.watertight) ...;  // t.genus is set only for closed, orientable 2-manifolds
//
// Everything is counted from the raw face list, not from a half-edge structure,
// so meshes that OpenMesh cannot hold (an edge shared by four faces, a bowtie
// vertex) are still counted exactly.
//
// Definitions (faces are the polygons of the mesh; a face "uses" the edge
// between each pair of consecutive vertices):
//  * vertices: positions referenced by at least one face; unreferencedVertices
//    the others. vertices + unreferencedVertices == mesh.vertexCount().
//  * edges: distinct undirected vertex pairs used by a face.
//  * boundary edge: used once; non-manifold edge: used more than twice.
//  * non-manifold vertex: its link (one link edge prev--next per incident face
//    corner) is not a single cycle or a single path, i.e. its incident faces do
//    not form one fan. A vertex on a non-manifold edge is always one.
//  * components: classes of faces connected across shared EDGES (not shared
//    vertices): two cubes touching at one corner are two components. For a
//    manifold mesh both definitions agree. Unreferenced vertices are no
//    component.
//  * degenerate face: fewer than 3 vertices or a vertex repeated. Such faces are
//    counted in `faces` and `degenerateFaces` and make the mesh non-manifold,
//    but are left out of every other count (edges, links, components, Euler).
//  * oriented: every directed half-edge (a -> b) is used at most once, i.e.
//    neighbouring faces agree in orientation and no edge has two faces on the
//    same side.
//  * orientable: faces could be re-oriented so that every edge with exactly two
//    faces is traversed once in each direction (edges with 1 or > 2 faces are
//    ignored). A Moebius strip is not orientable; a cube with one face flipped
//    is orientable but not oriented.
//  * genus: sum over the components of (2 - chi_i) / 2, which equals
//    (2 * components - eulerCharacteristic) / 2. Set only when the mesh is
//    watertight and orientable (then every chi_i is even); absent otherwise,
//    e.g. for any mesh with a boundary.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>

#include "isoz/core/mesh/polygon_mesh.h"

namespace isoz {

struct BoundingBox {
  Vec3 min{0, 0, 0};
  Vec3 max{0, 0, 0};
  double diagonal = 0;  // |max - min|
  bool empty = true;    // no referenced vertex: min, max and diagonal are 0
};

struct MeshTopology {
  std::size_t vertices = 0;              // referenced by a face
  std::size_t unreferencedVertices = 0;  // referenced by no face
  std::size_t edges = 0;                 // distinct undirected edges
  std::size_t faces = 0;                 // all faces, degenerate ones included
  std::size_t triangles = 0;             // faces with 3 vertices
  std::size_t quads = 0;                 // faces with 4 vertices
  std::size_t degenerateFaces = 0;       // < 3 vertices, or a vertex repeated
  std::size_t components = 0;            // edge-connected face components
  long eulerCharacteristic = 0;          // V - edges + (faces - degenerateFaces), V: vertices of
                                         // non-degenerate faces (== vertices without degenerate faces)
  std::optional<long> genus;             // closed orientable 2-manifolds only
  std::size_t boundaryEdges = 0;         // used by 1 face
  std::size_t nonmanifoldEdges = 0;      // used by more than 2 faces
  std::size_t nonmanifoldVertices = 0;   // link is not one cycle or one path
  bool manifold = true;                  // no non-manifold edge or vertex, no degenerate face
  bool watertight = false;               // manifold, no boundary edge, at least one face
  bool oriented = true;                  // every directed half-edge at most once
  bool orientable = true;                // a consistent orientation exists
  BoundingBox bbox;                      // of the referenced vertices
};

// Throws std::invalid_argument if a face refers to a vertex that does not exist.
MeshTopology computeTopology(const PolygonMesh& mesh);

// Signed volume enclosed by the faces (divergence theorem over the faces split
// as isoz::triangulated() splits them): positive for a closed mesh with outward
// counter-clockwise faces. Computed relative to the bounding-box centre, which
// changes nothing for a closed mesh and keeps the sum accurate far from the
// origin; for an open mesh the value depends on that choice.
double signedVolume(const PolygonMesh& mesh);

}  // namespace isoz
