#include "isoz/core/codec/surface_vertices.h"

#include "isoz/core/codec/geometry_traversal.h"  // kMaxSheetsPerCell
#include "isoz/core/octree/cell_sheets.h"

namespace isoz {

static_assert(kMaxSheetsPerCell == kMaxCellSheets, "geometry contexts assume the sheet table's maximum");

std::vector<SurfaceVertex> surfaceVertices(const SignOctree& octree) {
  std::vector<SurfaceVertex> out;
  const OctreeLevel& finest = octree.level(octree.depth());
  out.reserve(finest.size() / 2);
  for (std::size_t i = 0; i < finest.size(); ++i) {
    const std::uint8_t corners = finest[i].corners;
    const CellSheets& sheets = cellSheets(corners);
    for (int s = 0; s < sheets.count; ++s)
      out.push_back(SurfaceVertex{std::uint32_t(i), corners, std::uint8_t(s), sheets.edges[s]});
  }
  return out;
}

std::size_t surfaceVertexCount(const SignOctree& octree) {
  std::size_t n = 0;
  for (const OctreeCell& c : octree.level(octree.depth()).cells()) n += std::size_t(cellSheets(c.corners).count);
  return n;
}

FlatMap<std::uint32_t> firstVertexOfCell(const SignOctree&, const std::vector<SurfaceVertex>& vertices) {
  FlatMap<std::uint32_t> first;
  first.reserve(vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) first.insert(vertices[i].cell, std::uint32_t(i));
  return first;
}

}  // namespace isoz
