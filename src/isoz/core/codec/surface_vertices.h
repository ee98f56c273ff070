// The surface vertices of an octree's finest level, in geometry coding order.
#pragma once

#include <cstddef>
#include <vector>

#include "isoz/core/octree/sign_octree.h"
#include "isoz/core/octree/surface_vertex.h"
#include "isoz/core/util/flat_map.h"

namespace isoz {

// One vertex per sheet of each unit cell whose corners disagree, in the order
// of the finest level's cells, then by sheet (cell_sheets.h).
std::vector<SurfaceVertex> surfaceVertices(const SignOctree& octree);
// surfaceVertices(octree).size(), without making them.
std::size_t surfaceVertexCount(const SignOctree& octree);

// First vertex of each unit cell in that order (cell position in the finest
// level -> index into surfaceVertices), for cells that have vertices.
FlatMap<std::uint32_t> firstVertexOfCell(const SignOctree& octree, const std::vector<SurfaceVertex>& vertices);

}  // namespace isoz
