// A polygon mesh as plain arrays: what the decoder produces, standard C++ only.
//
// Faces are polygons (Dual Contouring makes quads, and a few pentagons or
// hexagons where a face vertex splits a doubled edge; in partly decoded
// octrees also triangles, where one coarser leaf fills two of the four cells
// around an edge); faceStart has one entry
// per face plus one, so face f is faceVertices[faceStart[f] .. faceStart[f+1]).
// Faces are oriented counter-clockwise seen from outside (outward normals).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <vector>

#include "isoz/core/util/vec3.h"

namespace isoz {

struct GridTransform;
struct StreamHeader;

struct PolygonMesh {
  std::vector<Vec3> positions;
  std::vector<std::uint32_t> faceStart{0};
  std::vector<std::uint32_t> faceVertices;

  std::size_t vertexCount() const { return positions.size(); }
  std::size_t faceCount() const { return faceStart.size() - 1; }
  std::size_t faceSize(std::size_t f) const { return faceStart[f + 1] - faceStart[f]; }
  const std::uint32_t* face(std::size_t f) const { return faceVertices.data() + faceStart[f]; }

  std::uint32_t addVertex(const Vec3& p) {
    positions.push_back(p);
    return std::uint32_t(positions.size() - 1);
  }
  void addFace(const std::uint32_t* v, std::size_t n) {
    faceVertices.insert(faceVertices.end(), v, v + n);
    faceStart.push_back(std::uint32_t(faceVertices.size()));
  }
  void addFace(std::initializer_list<std::uint32_t> v) { addFace(v.begin(), v.size()); }
  void clear() {
    positions.clear();
    faceStart.assign(1, 0);
    faceVertices.clear();
  }
};

// Meshes back to back: the vertices of each piece in order, and the faces,
// whose vertex ids already count across the pieces. Each piece is released
// as soon as it is copied.
PolygonMesh joinPieces(std::vector<PolygonMesh>&& pieces);

// Splits every polygon into triangles: quads along their shorter diagonal,
// larger polygons as a fan from the vertex that keeps the shortest diagonals;
// a diagonal that is already an edge of the mesh is avoided where the polygon
// allows, so a manifold mesh stays manifold.
PolygonMesh triangulated(const PolygonMesh& mesh);

// The summed squared length of the diagonals of the fan of face f from its
// s-th vertex (what triangulated() minimises; 0 for a triangle).
double fanDiagonalLength(const PolygonMesh& mesh, std::size_t f, std::size_t s);

// Newell's normal of face f, not normalised: twice the polygon's vector area,
// pointing out of a counter-clockwise face, exact for any planar polygon and
// robust for non-planar quads (a cross product of two edges sees only three
// of the vertices). Its length weighs a vertex normal by the faces' areas
// (core/sequence/frame_cost); the renderer normalises it. Zero for a
// degenerate face.
Vec3 newellNormal(const PolygonMesh& mesh, std::size_t f);

// Maps octree lattice coordinates to world space: index = domain origin +
// lattice, world = header transform applied to index.
void latticeToWorld(PolygonMesh& mesh, const StreamHeader& header);

}  // namespace isoz
