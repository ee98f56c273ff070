#include "isoz/core/codec/geometry_traversal.h"

namespace isoz {
namespace {

// The key one step down axis a from k, if there is one.
bool stepDown(Key k, int a, Key& out) {
  std::uint32_t c[3] = {keyX(k), keyY(k), keyZ(k)};
  if (c[a] == 0) return false;
  --c[a];
  out = packKey(c[0], c[1], c[2]);
  return true;
}

// For every cell of level depth - 1, the cell one step down each axis (3
// entries a cell, kNoNeighbour where that cell is not in the octree), and the
// first child of each refined one, top down: a child whose bit of axis a is 1
// has its neighbour among its siblings; otherwise it is the matching child of
// the parent's neighbour, if that one was refined. Needs each level to be the
// 8 children of the refined cells above in order (the octrees the codecs
// make); returns false otherwise. The finest level gets no table of its own:
// at 3 entries a finest cell it was the largest array of a decode (a third
// more memory than the vertices' positions), and only cells with vertices
// need theirs.
bool parentFaceNeighbours(const SignOctree& octree, std::vector<std::uint32_t>& near,
                          std::vector<std::uint32_t>& firstChild) {
  near.assign(3 * octree.level(0).size(), kNoNeighbour);
  std::vector<std::uint32_t> next;
  if (octree.level(0).size() != 1 || octree.depth() < 1) return false;  // several roots: not one Morton order
  for (int l = 0;; ++l) {
    const OctreeLevel& level = octree.level(l);
    const OctreeLevel& below = octree.level(l + 1);
    firstChild.assign(level.size(), kNoNeighbour);
    std::uint32_t children = 0;
    for (std::size_t i = 0; i < level.size(); ++i)
      if (level[i].state == CellState::Refined) firstChild[i] = children, children += 8;
    if (below.size() != children || children > kNoNeighbour - 8) return false;
    for (std::size_t i = 0; i < level.size(); ++i) {
      const std::uint32_t first = firstChild[i];
      if (first == kNoNeighbour) continue;
      for (int ch = 0; ch < 8; ++ch)
        if (below[first + std::uint32_t(ch)].key != childKey(level[i].key, ch)) return false;
    }
    if (l + 1 == octree.depth()) return true;
    next.assign(3 * std::size_t(children), kNoNeighbour);
    for (std::size_t i = 0; i < level.size(); ++i) {
      const std::uint32_t first = firstChild[i];
      if (first == kNoNeighbour) continue;
      for (int ch = 0; ch < 8; ++ch) {
        const std::uint32_t c = first + std::uint32_t(ch);
        for (int a = 0; a < 3; ++a) {
          const int bit = 1 << a;
          std::uint32_t& n = next[3 * std::size_t(c) + std::size_t(a)];
          if (ch & bit) {
            n = first + std::uint32_t(ch & ~bit);
          } else {
            const std::uint32_t q = near[3 * i + std::size_t(a)];
            if (q != kNoNeighbour && firstChild[q] != kNoNeighbour) n = firstChild[q] + std::uint32_t(ch | bit);
          }
        }
      }
    }
    near.swap(next);
  }
}

}  // namespace

std::vector<std::uint32_t> earlierFaceNeighbours(const SignOctree& octree, const std::vector<SurfaceVertex>& vertices) {
  const OctreeLevel& finest = octree.level(octree.depth());
  const std::size_t n = vertices.size();
  std::vector<std::uint32_t> out(n * 3, kNoNeighbour);
  // The octrees the codecs make: neighbours from the octree's structure
  // (a search back through the vertices' Morton codes was 5% of a decode),
  // and the first vertex of each finest cell. Such an octree's levels are in
  // Morton order, so a cell one step down an axis, and its vertices, come
  // before the cell's own.
  std::vector<std::uint32_t> parentNear, firstChild;
  if (parentFaceNeighbours(octree, parentNear, firstChild)) {
    // The parent of finest cell c is the (c / 8)-th refined cell above.
    std::vector<std::uint32_t> refined;
    refined.reserve(finest.size() / 8);
    for (std::size_t i = 0; i < firstChild.size(); ++i)
      if (firstChild[i] != kNoNeighbour) refined.push_back(std::uint32_t(i));
    std::vector<std::uint32_t> firstVertex(finest.size(), kNoNeighbour);
    for (std::size_t i = n; i-- > 0;) firstVertex[vertices[i].cell] = std::uint32_t(i);
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t cell = vertices[i].cell;
      const std::uint32_t ch = cell & 7, first = cell - ch, parent = refined[cell >> 3];
      for (std::size_t a = 0; a < 3; ++a) {
        const std::uint32_t bit = 1u << a;
        std::uint32_t c = kNoNeighbour;
        if (ch & bit) {
          c = first + (ch & ~bit);
        } else {
          const std::uint32_t q = parentNear[3 * std::size_t(parent) + a];
          if (q != kNoNeighbour && firstChild[q] != kNoNeighbour) c = firstChild[q] + (ch | bit);
        }
        const std::uint32_t j = c == kNoNeighbour ? kNoNeighbour : firstVertex[c];
        if (j < i) out[i * 3 + a] = j;
      }
    }
    return out;
  }
  // Any other octree (one made by hand): the same answer by a table.
  FlatMap<std::uint32_t> firstOfCell;
  firstOfCell.reserve(n);
  for (std::size_t i = 0; i < n; ++i) firstOfCell.insert(finest[vertices[i].cell].key, std::uint32_t(i));
  for (std::size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) {
      Key m;
      if (!stepDown(finest[vertices[i].cell].key, a, m)) continue;
      const std::uint32_t* j = firstOfCell.find(m);
      if (j && *j < i) out[i * 3 + std::size_t(a)] = *j;
    }
  return out;
}

}  // namespace isoz
