#include "isoz/core/octree/octree_build.h"

#include "isoz/core/util/parallel_for.h"
#include "isoz/core/util/radix_sort.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace isoz {
namespace {

// refined[l]: the Morton codes of the level-l cells that contain a surface
// cell, sorted. A parent's code is its child's shifted right by 3, so each
// level up is one pass that keeps the order; and the cells of a level are
// made in Morton order too (breadth first, children in order), so the two
// are walked side by side, not searched.
std::vector<std::vector<std::uint64_t>> refinedCodes(const Domain& domain, std::vector<Key> surfaceCells) {
  const int L = domain.levels;
  if (L < 1 || L > kMaxLevels) throw std::invalid_argument("octree depth out of range: " + std::to_string(L));
  std::vector<std::vector<std::uint64_t>> refined(std::size_t(L) + 1);
  std::vector<std::uint64_t>& unit = refined[std::size_t(L)];
  unit.resize(surfaceCells.size());
  const std::uint32_t n = std::uint32_t(1) << L;
  for (std::size_t i = 0; i < surfaceCells.size(); ++i) {
    const Key k = surfaceCells[i];
    if (keyX(k) >= n || keyY(k) >= n || keyZ(k) >= n)
      throw std::invalid_argument("surface cells lie outside the octree domain");
    unit[i] = mortonCode(k);
  }
  std::vector<Key>().swap(surfaceCells);
  if (!std::is_sorted(unit.begin(), unit.end())) radixSort(unit, 3 * L);  // sorted already from buildOctreeAndPlace
  unit.erase(std::unique(unit.begin(), unit.end()), unit.end());
  for (int l = L - 1; l >= 0; --l) {
    std::vector<std::uint64_t>& up = refined[std::size_t(l)];
    for (std::uint64_t m : refined[std::size_t(l) + 1])
      if (up.empty() || up.back() != (m >> 3)) up.push_back(m >> 3);
  }
  return refined;
}

// Makes level l of a subtree into `out`: the children of `parents` (its
// refined level l - 1 cells, whole-domain keys, in order), or the root when l
// is 0. `codes` (count of them) are the Morton codes of the subtree's level-l
// cells that contain surface. Keys are stored relative to the subtree's
// corner `base` at level l (0 for the whole domain); the refined cells'
// whole-domain keys go to `refinedOut` (for the next level, or the bricks).
void makeLevel(const Domain& domain, int l, const std::vector<Key>& parents, const std::uint64_t* codes,
               std::size_t count, const CornerSignSource& source, Key base, OctreeLevel& out,
               std::vector<Key>& refinedOut) {
  const int L = domain.levels;
  // Children in chunks of parents: a level's keys and signs at once would
  // cost more than the level itself (8 + 1 bytes a cell beside its 16).
  constexpr std::size_t kChunkParents = std::size_t(1) << 15;
  std::vector<Key> keys;
  std::vector<std::uint8_t> corners;
  out.reserve(l == 0 ? 1 : parents.size() * 8);
  std::size_t seen = 0;  // also the cursor in codes
  const std::size_t chunks = l == 0 ? 1 : (parents.size() + kChunkParents - 1) / kChunkParents;
  for (std::size_t c = 0; c < chunks; ++c) {
    keys.clear();
    if (l == 0) {
      keys.push_back(packKey(0, 0, 0));
    } else {
      const std::size_t end = std::min(parents.size(), (c + 1) * kChunkParents);
      for (std::size_t p = c * kChunkParents; p < end; ++p)
        for (int k = 0; k < 8; ++k) keys.push_back(childKey(parents[p], k));
    }
    corners.resize(keys.size());
    source.cornerSigns(domain, l, keys.data(), keys.size(), corners.data());
    for (std::size_t i = 0; i < keys.size(); ++i) {
      const Key key = keys[i];
      OctreeCell cell{packKey(keyX(key) - keyX(base), keyY(key) - keyY(base), keyZ(key) - keyZ(base)), corners[i],
                      CellState::Leaf};
      const bool containsSurface = seen < count && codes[seen] == mortonCode(key);
      if (l == L) {
        if (containsSurface != !cell.homogeneous())
          throw std::invalid_argument("corner signs disagree with the surface cells at unit cell " +
                                      std::to_string(out.size()));
        seen += containsSurface;
      } else if (containsSurface) {
        cell.state = CellState::Refined;
        refinedOut.push_back(key);
        ++seen;
      } else if (!cell.homogeneous()) {
        throw std::invalid_argument("a cell with mixed corner signs holds no surface cell");
      }
      out.add(cell);
    }
  }
  if (seen != count) throw std::invalid_argument("surface cells lie outside the octree domain");
}

// Levels 0..last of the whole domain into `tree`; returns the refined cells
// of level `last` (whole-domain keys).
std::vector<Key> makeTopLevels(const Domain& domain, const std::vector<std::vector<std::uint64_t>>& refined, int last,
                               const CornerSignSource& source, SignOctree& tree) {
  std::vector<Key> parents;
  for (int l = 0; l <= last; ++l) {
    std::vector<Key> next;
    next.reserve(refined[std::size_t(l)].size());
    makeLevel(domain, l, parents, refined[std::size_t(l)].data(), refined[std::size_t(l)].size(), source, 0,
              tree.level(l), next);
    parents = std::move(next);
  }
  return parents;
}

}  // namespace

SignOctree buildSignOctree(const Domain& domain, std::vector<Key> surfaceCells, const CornerSignSource& source) {
  const std::vector<std::vector<std::uint64_t>> refined = refinedCodes(domain, std::move(surfaceCells));
  SignOctree tree(domain);
  makeTopLevels(domain, refined, domain.levels, source, tree);
  return tree;
}

BrickSplit buildSignOctreeBricks(const Domain& domain, std::vector<Key> surfaceCells, const CornerSignSource& source,
                                 const BrickChoice& choice) {
  std::vector<std::vector<std::uint64_t>> refined = refinedCodes(domain, std::move(surfaceCells));
  const int L = domain.levels;
  std::vector<std::size_t> refinedCount(std::size_t(L), 0);
  for (int l = 0; l < L; ++l) refinedCount[std::size_t(l)] = refined[std::size_t(l)].size();
  const int B = choice.level >= 0 ? std::min(choice.level, L - 1)
                                  : chooseBrickLevel(refinedCount, refined[std::size_t(L)].size(), choice.surfaceCells);

  BrickSplit s;
  s.brickLevel = B;
  s.top = SignOctree(domain);
  s.keys = makeTopLevels(domain, refined, B, source, s.top);  // the refined level-B cells, in order: brickKeys(top, B)
  const std::size_t nb = s.keys.size();
  s.bricks.resize(nb);
  // Each brick's levels: its cells' codes are one run of each level's (a
  // brick is a subtree, and a subtree's cells share a Morton prefix).
  const OctreeLevel& brickLevel = s.top.level(B);
  std::vector<std::size_t> cellOfBrick;  // brick b's cell in the top's level B
  for (std::size_t i = 0; i < brickLevel.size(); ++i)
    if (brickLevel[i].state == CellState::Refined) cellOfBrick.push_back(i);
  parallelFor(nb, choice.threads, [&](std::size_t b) {
    const Key kb = s.keys[b];
    SignOctree brick(brickDomain(domain, B, kb));
    OctreeCell root = brickLevel[cellOfBrick[b]];
    root.key = packKey(0, 0, 0);
    brick.level(0).add(root);
    std::vector<Key> up{kb};
    const std::uint64_t code = mortonCode(kb);
    for (int l = B + 1; l <= L; ++l) {
      const int j = l - B;
      const std::vector<std::uint64_t>& codes = refined[std::size_t(l)];
      const std::uint64_t lo = code << (3 * j), hi = (code + 1) << (3 * j);
      const auto first = std::lower_bound(codes.begin(), codes.end(), lo);
      const auto last = std::lower_bound(first, codes.end(), hi);
      const Key base = packKey(keyX(kb) << j, keyY(kb) << j, keyZ(kb) << j);
      std::vector<Key> next;
      next.reserve(std::size_t(last - first));
      makeLevel(domain, l, up, codes.data() + (first - codes.begin()), std::size_t(last - first), source, base,
                brick.level(j), next);
      up = std::move(next);
    }
    s.bricks[b] = std::move(brick);
  });
  return s;
}

}  // namespace isoz
