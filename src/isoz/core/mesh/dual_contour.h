// Dual Contouring of a sign octree (Ju et al. 2002; Section 2 of Lee et al. 2003).
//
// Works on any octree the codec holds: the complete one, or one decoded only
// part-way (Pending cells, and Refined cells whose children are not there yet,
// act as leaves). One quad per minimal sign-changing edge, joining the
// vertices of the cells around it, so the mesh is watertight for every octree.
// In unit cells every surface sheet has its own vertex, which makes the final
// mesh a closed 2-manifold (see cell_sheets.h for the topology convention).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "isoz/core/mesh/polygon_mesh.h"
#include "isoz/core/octree/sign_octree.h"

namespace isoz {

// Where a mesh vertex comes from.
struct VertexOrigin {
  std::int32_t level = 0;   // octree level of its cell
  Key cell = 0;             // level-local cell key
  std::uint8_t sheet = 0;   // sheet index within a unit cell (0 for coarser cells)
  bool faceVertex = false;  // a vertex added on a cell face to split a doubled edge
  // A face vertex lies on the face shared by two cells whose vertices would
  // otherwise be joined by a dual edge of four (or more) polygons, one per
  // crossing of the surface through that face; its level / cell / sheet are
  // those of the smaller of the two cells' vertices (the lower one if equal).
};

struct DualContourMesh {
  PolygonMesh mesh;                   // positions in lattice coordinates [0, 2^L]
  std::vector<VertexOrigin> origins;  // one per vertex
};

// Vertices sit at the barycenter of the midpoints of the sign-changing edges
// they serve (the codec's prediction; geometry decoding moves them later).
//
// Vertex order (what a geometry coder can rely on): first the sheets of the
// unit cells, in the breadth-first order of level L and by sheet index; then
// the vertices of coarser leaves (partial octrees only), by level and
// breadth-first order; then the face vertices. Each polygon is oriented
// counter-clockwise seen from outside (inside = sign 1). The mesh is closed
// when every point on the domain boundary is outside (as the input side
// guarantees); sign changes on the domain boundary itself get no polygon.
DualContourMesh dualContour(const SignOctree& octree);

struct DualContourOptions {
  // Mesh complete octrees (L <= 11) with the slab sweep; false forces the
  // general path, which gives the same vertices and the same polygons.
  bool completeFastPath = true;
};

struct DualContourStats {
  bool fastPath = false;         // the complete-octree sweep was used
  std::size_t faceVertices = 0;  // doubled dual edges split (one vertex per crossing)
};

DualContourMesh dualContour(const SignOctree& octree, const DualContourOptions& options,
                            DualContourStats* stats = nullptr);

// The number of vertices dualContour(octree) has, without meshing it: for a
// complete octree the unit sheets plus the face vertices of its doubled dual
// edges, found from the few cells whose sheets cross a face twice (a small
// part of dualContour's time and memory); otherwise dualContour's own count.
std::size_t meshVertexCount(const SignOctree& octree);
// The same count for the complete octree of depth `levels` whose surface
// cells (unit cells with mixed corner signs, any order) and their corner
// signs these are: the encoder counts its vertices before it builds the
// octree. Throws std::invalid_argument when they cannot be a complete octree's.
std::size_t meshVertexCount(int levels, const std::vector<Key>& surfaceCells, const std::vector<std::uint8_t>& corners);

// ---------------------------------------------------------------------------
// Meshing a complete octree brick by brick (brick_surface.cpp), so that no
// whole-domain octree is ever held. The pieces below give, put together, the
// mesh dualContour gives for the joined octree.

// The minimal edge a polygon was made for.
struct EdgeRecord {
  Key start = 0;  // lattice point with the lower coordinate
  std::uint8_t axis = 0;
  std::uint8_t shift = 0;  // length 2^shift
  std::uint8_t startInside = 0;
};

// Polygons with the edge each was made for.
struct ContourPolygons {
  std::vector<std::uint32_t> faceStart{0};
  std::vector<std::uint32_t> faceVertices;
  std::vector<EdgeRecord> edges;  // one per polygon

  std::size_t size() const { return faceStart.size() - 1; }
  void add(const std::uint32_t* v, std::size_t n, const EdgeRecord& rec) {
    faceVertices.insert(faceVertices.end(), v, v + n);
    faceStart.push_back(std::uint32_t(faceVertices.size()));
    edges.push_back(rec);
  }
};

// One complete brick (an octree in its own coordinates) meshed on its own:
// the polygons of the minimal edges whose four cells lie in the brick. The
// edges on the brick's faces are left to the seams. Polygons that may use a
// doubled dual edge (two consecutive vertices that are candidates: sheets
// crossing some face twice) are set apart in `deferred`, because a doubled
// edge can have polygons on both sides of a seam and splitDoubledEdges needs
// them all. Vertices are the unit sheets in surfaceVertices order, without
// positions (the decoder has them).
struct BrickContour {
  std::vector<std::uint32_t> unitBase;  // per finest-level cell: its first vertex
  std::uint32_t vertexCount = 0;
  PolygonMesh faces;  // positions empty
  ContourPolygons deferred;
};
BrickContour contourBrick(const SignOctree& brick);

// Splits the doubled dual edges among `polygons`, which must hold every
// polygon that uses any dual edge between two candidates. Vertex v is the
// unit sheet `origins[v]` (level L of a depth-L octree), a candidate when
// `candidate[v]`; face vertices are appended to origins (and their
// positions, lattice coordinates, to `facePositions`) and inserted into the
// polygons, in dualContour's order. Returns the number added.
std::size_t splitDoubledEdges(int L, ContourPolygons& polygons, const std::vector<std::uint8_t>& candidate,
                              std::vector<VertexOrigin>& origins, std::vector<Vec3>& facePositions);

}  // namespace isoz
