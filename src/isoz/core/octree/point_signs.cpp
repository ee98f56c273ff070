#include "isoz/core/octree/point_signs.h"

namespace isoz {

namespace {

// out.fill(origin, size) for the half-open extent of every non-refined inside
// cell, moved by `offset`: only the inside points are written, each by the
// one non-refined cell whose half-open extent holds it.
template <class Points>
void fillInside(const SignOctree& octree, const std::array<std::uint32_t, 3>& offset, Points& out) {
  const int L = octree.depth();
  for (int l = 0; l <= L; ++l) {
    const int shift = L - l;
    for (const OctreeCell& cell : octree.level(l).cells()) {
      if (cell.state == CellState::Refined || !(cell.corners & 1)) continue;
      const std::uint32_t o[3] = {offset[0] + (keyX(cell.key) << shift), offset[1] + (keyY(cell.key) << shift),
                                  offset[2] + (keyZ(cell.key) << shift)};
      out.fill(o, std::uint32_t(1) << shift);
    }
  }
}

}  // namespace

SparseBitGrid insidePoints(const SignOctree& octree) {
  SparseBitGrid out(octree.depth());
  addInsidePoints(octree, {0, 0, 0}, out);
  return out;
}

LatticeBits insideLattice(const SignOctree& octree, LatticeBits::Layout layout) {
  LatticeBits out(octree.depth(), layout, octree.cellCount());
  fillInside(octree, {0, 0, 0}, out);
  return out;
}

void addInsidePoints(const SignOctree& octree, const std::array<std::uint32_t, 3>& offset, SparseBitGrid& out) {
  fillInside(octree, offset, out);
}

}  // namespace isoz
