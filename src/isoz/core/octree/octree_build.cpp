#include "isoz/core/octree/octree_build.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace isoz {

SignOctree buildSignOctree(const Domain& domain, std::vector<Key> surfaceCells, const CornerSignSource& source) {
  const int L = domain.levels;
  if (L < 1 || L > kMaxLevels) throw std::invalid_argument("octree depth out of range: " + std::to_string(L));

  // refined[l]: sorted keys of the level-l cells that contain a surface cell.
  std::vector<std::vector<Key>> refined(L + 1);
  std::sort(surfaceCells.begin(), surfaceCells.end());
  surfaceCells.erase(std::unique(surfaceCells.begin(), surfaceCells.end()), surfaceCells.end());
  refined[L] = std::move(surfaceCells);
  for (int l = L - 1; l >= 0; --l) {
    std::vector<Key>& up = refined[l];
    up.reserve(refined[l + 1].size() / 2 + 1);
    for (Key k : refined[l + 1]) up.push_back(parentKey(k));
    std::sort(up.begin(), up.end());
    up.erase(std::unique(up.begin(), up.end()), up.end());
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
    std::size_t surfaceSeen = 0;
    for (std::size_t i = 0; i < keys.size(); ++i) {
      OctreeCell cell{keys[i], corners[i], CellState::Leaf};
      bool containsSurface = std::binary_search(refined[l].begin(), refined[l].end(), keys[i]);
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
