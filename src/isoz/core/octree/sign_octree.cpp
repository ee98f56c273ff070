#include "isoz/core/octree/sign_octree.h"

#include <mutex>

namespace isoz {

const FlatMap<std::uint32_t>& OctreeLevel::buildIndex() const {
  // One lock for all levels: an index is built once per level at most.
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  if (const FlatMap<std::uint32_t>* index = index_.load(std::memory_order_acquire)) return *index;
  auto* index = new FlatMap<std::uint32_t>();
  index->reserve(cells_.size());
  for (std::size_t i = 0; i < cells_.size(); ++i) index->insert(cells_[i].key, std::uint32_t(i));
  index_.store(index, std::memory_order_release);
  return *index;
}

int SignOctree::pointSign(std::uint32_t x, std::uint32_t y, std::uint32_t z) const {
  const int L = depth();
  // From the finest level up, the first existing cell that contains the point
  // (rounding down, clamped at the far faces) tells its sign: as a corner, or
  // as a leaf whose points all share one sign.
  for (int l = L; l >= 0; --l) {
    const int shift = L - l;
    const std::uint32_t last = (std::uint32_t(1) << l) - 1;
    std::uint32_t cx = std::min(x >> shift, last), cy = std::min(y >> shift, last), cz = std::min(z >> shift, last);
    const OctreeCell* cell = find(l, packKey(cx, cy, cz));
    if (!cell) continue;
    const std::uint32_t rx = x - (cx << shift), ry = y - (cy << shift), rz = z - (cz << shift);
    const std::uint32_t size = std::uint32_t(1) << shift;
    if ((rx == 0 || rx == size) && (ry == 0 || ry == size) && (rz == 0 || rz == size)) {
      int c = (rx ? 1 : 0) | (ry ? 2 : 0) | (rz ? 4 : 0);
      return (cell->corners >> c) & 1;
    }
    if (cell->state == CellState::Leaf) return cell->corners & 1;
    return -1;
  }
  return -1;
}

std::size_t SignOctree::surfaceCellCount() const {
  if (levels_.empty()) return 0;
  std::size_t n = 0;
  for (const OctreeCell& c : levels_.back().cells()) n += c.homogeneous() ? 0 : 1;
  return n;
}

std::size_t SignOctree::cellCount() const {
  std::size_t n = 0;
  for (const OctreeLevel& l : levels_) n += l.size();
  return n;
}

bool SignOctree::complete() const {
  if (levels_.empty() || levels_[0].size() != 1) return false;
  for (std::size_t l = 0; l < levels_.size(); ++l) {
    std::size_t refined = 0;
    for (const OctreeCell& c : levels_[l].cells()) {
      if (c.state == CellState::Pending) return false;
      refined += c.state == CellState::Refined;
    }
    // A refined cell without its children (a brick a --bbox decode left
    // out, a level a prefix did not reach) is a coarse cell whose inner
    // points have no sign: no Pending cell says so.
    const std::size_t children = l + 1 < levels_.size() ? levels_[l + 1].size() : 0;
    if (8 * refined != children) return false;
  }
  return true;
}

}  // namespace isoz
