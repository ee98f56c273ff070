#include "isoz/core/reference/vertex_reference.h"

#include <stdexcept>

namespace isoz {

VertexReference::VertexReference(const SignOctree& frame, const std::vector<SurfaceVertex>& vertices,
                                 const std::vector<Vec3>& positions, LatticeBits::Layout layout) {
  if (vertices.size() != positions.size())
    throw std::invalid_argument("VertexReference: as many positions as vertices are needed");
  if (vertices.size() > kIndexMask) throw std::invalid_argument("VertexReference: too many vertices");
  const Domain d = frame.domain();
  for (int a = 0; a < 3; ++a) origin_[std::size_t(a)] = d.origin[a];
  size_ = std::int64_t(1) << d.levels;
  positions_.resize(positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i)
    for (int a = 0; a < 3; ++a) positions_[i][a] = positions[i][a] + double(origin_[std::size_t(a)]);
  const OctreeLevel& finest = frame.level(frame.depth());
  occupied_ = LatticeBits(d.levels, layout, vertices.size());
  for (const SurfaceVertex& v : vertices) {
    const Key k = finest[v.cell].key;
    occupied_.set(keyX(k), keyY(k), keyZ(k));
  }
  occupied_.finishRanks();
  cells_.assign(vertices.size(), 0);  // at least as many as cells
  for (std::size_t i = 0; i < vertices.size();) {
    std::size_t j = i + 1;
    while (j < vertices.size() && vertices[j].cell == vertices[i].cell) ++j;
    const Key k = finest[vertices[i].cell].key;
    cells_[std::size_t(occupied_.rank(keyX(k), keyY(k), keyZ(k)))] =
        std::uint32_t(i) | (std::uint32_t(j - i) << kCountShift);
    i = j;
  }
}

}  // namespace isoz
