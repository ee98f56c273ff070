#include "isoz/core/octree/octree_build.h"

#include "isoz/core/util/radix_sort.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace isoz {

SignOctree buildSignOctree(const Domain& domain, std::vector<Key> surfaceCells, const CornerSignSource& source) {
  const int L = domain.levels;
  if (L < 1 || L > kMaxLevels) throw std::invalid_argument("octree depth out of range: " + std::to_string(L));

  // refined[l]: the Morton codes of the level-l cells that contain a
  // surface cell, sorted. A parent's code is its child's shifted right by 3,
  // so each level up is one pass that keeps the order; and the cells of a
  // level are made in Morton order too (breadth first, children in order),
  // so the two are walked side by side, not searched.
  std::vector<std::vector<std::uint64_t>> refined(L + 1);
  {
    std::vector<std::uint64_t>& unit = refined[L];
    unit.resize(surfaceCells.size());
    const std::uint32_t n = std::uint32_t(1) << L;
    for (std::size_t i = 0; i < surfaceCells.size(); ++i) {
      const Key k = surfaceCells[i];
      if (keyX(k) >= n || keyY(k) >= n || keyZ(k) >= n)
        throw std::invalid_argument("surface cells lie outside the octree domain");
      unit[i] = mortonCode(k);
    }
    std::vector<Key>().swap(surfaceCells);
    radixSort(unit, 3 * L);
    unit.erase(std::unique(unit.begin(), unit.end()), unit.end());
  }
  for (int l = L - 1; l >= 0; --l) {
    std::vector<std::uint64_t>& up = refined[l];
    for (std::uint64_t m : refined[l + 1])
      if (up.empty() || up.back() != (m >> 3)) up.push_back(m >> 3);
  }

  SignOctree tree(domain);
  std::vector<Key> keys{packKey(0, 0, 0)};
  for (int l = 0; l <= L; ++l) {
    std::vector<std::uint8_t> corners(keys.size());
    source.cornerSigns(domain, l, keys.data(), keys.size(), corners.data());
    OctreeLevel& level = tree.level(l);
    level.reserve(keys.size());
    std::vector<Key> next;
    if (l < L) next.reserve(refined[l].size() * 8);
    std::size_t surfaceSeen = 0;  // also the cursor in refined[l]
    for (std::size_t i = 0; i < keys.size(); ++i) {
      OctreeCell cell{keys[i], corners[i], CellState::Leaf};
      const bool containsSurface = surfaceSeen < refined[l].size() && refined[l][surfaceSeen] == mortonCode(keys[i]);
      if (l == L) {
        if (containsSurface != !cell.homogeneous())
          throw std::invalid_argument("corner signs disagree with the surface cells at unit cell " + std::to_string(i));
        surfaceSeen += containsSurface;
      } else if (containsSurface) {
        cell.state = CellState::Refined;
        for (int c = 0; c < 8; ++c) next.push_back(childKey(keys[i], c));
        ++surfaceSeen;
      } else if (!cell.homogeneous()) {
        throw std::invalid_argument("a cell with mixed corner signs holds no surface cell");
      }
      level.add(cell);
    }
    if (surfaceSeen != refined[l].size())
      throw std::invalid_argument("surface cells lie outside the octree domain");
    keys = std::move(next);
  }
  return tree;
}

}  // namespace isoz
