#include "isoz/core/octree/bricks.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace isoz {
namespace {

// Key of a cell of level l (>= B) relative to its brick's corner, and back.
Key toLocal(Key k, Key brick, int shift) {
  return packKey(keyX(k) - (keyX(brick) << shift), keyY(k) - (keyY(brick) << shift), keyZ(k) - (keyZ(brick) << shift));
}
Key toGlobal(Key k, Key brick, int shift) {
  return packKey(keyX(k) + (keyX(brick) << shift), keyY(k) + (keyY(brick) << shift), keyZ(k) + (keyZ(brick) << shift));
}

}  // namespace

std::vector<Key> brickKeys(const SignOctree& top, int brickLevel) {
  std::vector<Key> keys;
  for (const OctreeCell& c : top.level(brickLevel).cells())
    if (c.state == CellState::Refined) keys.push_back(c.key);
  return keys;
}

Domain brickDomain(const Domain& whole, int brickLevel, Key key) {
  Domain d;
  d.levels = whole.levels - brickLevel;
  const std::int64_t size = std::int64_t(1) << d.levels;
  const std::uint32_t c[3] = {keyX(key), keyY(key), keyZ(key)};
  for (int a = 0; a < 3; ++a) d.origin[a] = std::int32_t(whole.origin[a] + std::int64_t(c[a]) * size);
  return d;
}

std::array<double, 3> brickOffset(const Domain& whole, const Domain& brick) {
  return {double(brick.origin[0] - whole.origin[0]), double(brick.origin[1] - whole.origin[1]),
          double(brick.origin[2] - whole.origin[2])};
}

int chooseBrickLevel(const std::vector<std::size_t>& refinedCells, std::size_t surfaceCells,
                     std::size_t targetSurfaceCells) {
  int best = 0;
  for (std::size_t l = 1; l < refinedCells.size(); ++l) {
    const std::size_t refined = refinedCells[l];
    if (refined < 2 || surfaceCells / refined < targetSurfaceCells) break;
    best = int(l);
  }
  return best;
}

int chooseBrickLevel(const SignOctree& octree, std::size_t targetSurfaceCells) {
  const int L = octree.depth();
  std::vector<std::size_t> refined(std::size_t(std::max(L, 0)), 0);
  for (int l = 1; l < L; ++l)
    for (const OctreeCell& c : octree.level(l).cells()) refined[std::size_t(l)] += c.state == CellState::Refined;
  return chooseBrickLevel(refined, octree.surfaceCellCount(), targetSurfaceCells);
}

namespace {

// `consumed`, when given, is `octree` itself: each level is released once it
// is split.
BrickSplit split(const SignOctree& octree, int B, SignOctree* consumed) {
  const int L = octree.depth();
  if (B < 0 || B >= L)
    throw std::invalid_argument("brick level " + std::to_string(B) + " outside 0.." + std::to_string(L - 1));
  BrickSplit s;
  s.brickLevel = B;
  s.top = SignOctree(octree.domain());
  for (int l = 0; l <= B; ++l) {
    s.top.level(l).reserve(octree.level(l).size());
    for (const OctreeCell& c : octree.level(l).cells()) s.top.level(l).add(c);
  }
  s.keys = brickKeys(s.top, B);
  s.bricks.reserve(s.keys.size());
  // brickOf[i]: the brick of cell i of the current level (levels >= B).
  std::vector<std::uint32_t> brickOf;
  {
    std::uint32_t b = 0;
    for (const OctreeCell& c : octree.level(B).cells()) {
      if (c.state != CellState::Refined) {
        brickOf.push_back(~std::uint32_t(0));
        continue;
      }
      s.bricks.emplace_back(brickDomain(octree.domain(), B, c.key));
      OctreeCell root = c;
      root.key = packKey(0, 0, 0);
      s.bricks.back().level(0).add(root);
      brickOf.push_back(b++);
    }
  }
  for (int l = B; l < L; ++l) {
    // Children come in the order of their refined parents, 8 each.
    const OctreeLevel& lev = octree.level(l);
    const OctreeLevel& next = octree.level(l + 1);
    // Each brick's level sized exactly first: grown by doubling, the bricks'
    // finest levels (most of the octree) would hold up to twice their cells.
    {
      std::vector<std::size_t> count(s.bricks.size(), 0);
      for (std::size_t i = 0; i < lev.size(); ++i)
        if (lev[i].state == CellState::Refined) count[brickOf[i]] += 8;
      for (std::size_t b = 0; b < s.bricks.size(); ++b) s.bricks[b].level(l + 1 - B).reserve(count[b]);
    }
    std::vector<std::uint32_t> nextBrick;
    nextBrick.reserve(next.size());
    std::size_t child = 0;
    for (std::size_t i = 0; i < lev.size(); ++i) {
      if (lev[i].state != CellState::Refined) continue;
      const std::uint32_t b = brickOf[i];
      SignOctree& brick = s.bricks[b];
      for (int c = 0; c < 8; ++c, ++child) {
        OctreeCell cell = next[child];
        cell.key = toLocal(cell.key, s.keys[b], l + 1 - B);
        brick.level(l + 1 - B).add(cell);
        nextBrick.push_back(b);
      }
    }
    brickOf = std::move(nextBrick);
    if (consumed) consumed->level(l).release();
  }
  s.unitCellBrick = std::move(brickOf);
  return s;
}

}  // namespace

BrickSplit splitIntoBricks(const SignOctree& octree, int B) { return split(octree, B, nullptr); }

BrickSplit splitIntoBricks(SignOctree&& octree, int B) {
  const int L = octree.depth();
  if (B == 0 && L > 0 && octree.level(0).size() == 1 && octree.level(0)[0].state == CellState::Refined) {
    // One brick, the root: the octree itself, in its own coordinates already.
    BrickSplit s;
    s.top = SignOctree(octree.domain());
    s.top.level(0).add(octree.level(0)[0]);
    s.keys = {packKey(0, 0, 0)};
    s.unitCellBrick.assign(octree.level(L).size(), 0);
    s.bricks.push_back(std::move(octree));
    return s;
  }
  for (int l = 0; l <= L; ++l) octree.level(l).dropIndex();  // the split reads the levels in order only
  return split(octree, B, &octree);
}

SignOctree joinBricks(const SignOctree& top, int B, std::vector<SignOctree> bricks,
                      std::vector<std::uint32_t>* unitCellBrick, std::vector<std::uint32_t>* unitCellLocal) {
  const int L = top.depth();
  const std::vector<Key> keys = brickKeys(top, B);
  if (keys.size() != bricks.size())
    throw std::invalid_argument("joinBricks: " + std::to_string(bricks.size()) + " bricks for " +
                                std::to_string(keys.size()) + " refined brick-level cells");
  if (B == 0 && bricks.size() == 1) {
    // One brick, the root: its coordinates are the whole octree's.
    const std::size_t n = bricks[0].level(L).size();
    if (unitCellBrick) unitCellBrick->assign(n, 0);
    if (unitCellLocal) {
      unitCellLocal->resize(n);
      for (std::size_t i = 0; i < n; ++i) (*unitCellLocal)[i] = std::uint32_t(i);
    }
    return std::move(bricks[0]);
  }
  SignOctree out(top.domain());
  for (int l = 0; l <= B; ++l) {
    out.level(l).reserve(top.level(l).size());
    for (const OctreeCell& c : top.level(l).cells()) out.level(l).add(c);
  }
  // Per cell of the current level: its brick and its position in that brick's level.
  std::vector<std::uint32_t> brickOf, localOf;
  {
    std::uint32_t b = 0;
    for (const OctreeCell& c : top.level(B).cells()) {
      brickOf.push_back(c.state == CellState::Refined ? b++ : ~std::uint32_t(0));
      localOf.push_back(0);
    }
  }
  std::vector<std::size_t> cursor(bricks.size());
  for (int l = B; l < L; ++l) {
    const int local = l - B;
    const OctreeLevel& lev = out.level(l);
    OctreeLevel& next = out.level(l + 1);
    std::size_t total = 0;
    for (const SignOctree& b : bricks) total += b.level(local + 1).size();
    next.reserve(total);
    std::fill(cursor.begin(), cursor.end(), 0);
    std::vector<std::uint32_t> nextBrick, nextLocal;
    nextBrick.reserve(total);
    nextLocal.reserve(total);
    for (std::size_t i = 0; i < lev.size(); ++i) {
      if (lev[i].state != CellState::Refined || brickOf[i] == ~std::uint32_t(0)) continue;
      const std::uint32_t b = brickOf[i];
      const OctreeLevel& children = bricks[b].level(local + 1);
      const Key parent = bricks[b].level(local)[localOf[i]].key;
      // A refined cell whose children were not decoded (the stream ended) has none.
      if (cursor[b] + 8 > children.size() || children[cursor[b]].key != childKey(parent, 0)) continue;
      for (int c = 0; c < 8; ++c) {
        OctreeCell cell = children[cursor[b]];
        cell.key = toGlobal(cell.key, keys[b], local + 1);
        next.add(cell);
        nextBrick.push_back(b);
        nextLocal.push_back(std::uint32_t(cursor[b]));
        ++cursor[b];
      }
    }
    brickOf = std::move(nextBrick);
    localOf = std::move(nextLocal);
    for (SignOctree& b : bricks) b.level(local).release();
  }
  if (unitCellBrick) *unitCellBrick = std::move(brickOf);
  if (unitCellLocal) *unitCellLocal = std::move(localOf);
  return out;
}

}  // namespace isoz
