#include "isoz/core/octree/point_signs.h"

namespace isoz {

SparseBitGrid insidePoints(const SignOctree& octree) {
  const int L = octree.depth();
  SparseBitGrid out(L);
  // Only the inside points are written, each by the one non-refined cell
  // whose half-open extent holds it.
  for (int l = 0; l <= L; ++l) {
    const int shift = L - l;
    for (const OctreeCell& cell : octree.level(l).cells()) {
      if (cell.state == CellState::Refined || !(cell.corners & 1)) continue;
      const std::uint32_t o[3] = {keyX(cell.key) << shift, keyY(cell.key) << shift, keyZ(cell.key) << shift};
      out.fill(o, std::uint32_t(1) << shift);
    }
  }
  return out;
}

}  // namespace isoz
