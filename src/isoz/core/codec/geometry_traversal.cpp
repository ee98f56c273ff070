#include "isoz/core/codec/geometry_traversal.h"

#include <algorithm>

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

}  // namespace

std::vector<std::uint32_t> earlierFaceNeighbours(const SignOctree& octree, const std::vector<SurfaceVertex>& vertices) {
  const OctreeLevel& finest = octree.level(octree.depth());
  const std::size_t n = vertices.size();
  std::vector<std::uint32_t> out(n * 3, kNoNeighbour);
  // Vertices come in the order of their cells, which is Morton order in the
  // octrees the codecs make; a neighbour one step down an axis has a smaller
  // code, so it is found by a search back from the vertex, among close
  // entries mostly: no table of all cells.
  std::vector<std::uint64_t> morton(n);
  bool sorted = true;
  for (std::size_t i = 0; i < n; ++i) {
    morton[i] = mortonCode(finest[vertices[i].cell].key);
    if (i > 0 && morton[i] < morton[i - 1]) sorted = false;
  }
  if (!sorted) {
    // Any other order (an octree made by hand): the same answer by a table.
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
  // The code one step down axis a is the code with a's interleaved bits
  // decremented (the other bits kept): no unpacking and spreading again.
  constexpr std::uint64_t kAxisBits = 0x1249249249249249ull;  // bits 0, 3, 6, ... 60
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint64_t code = morton[i];
    for (int a = 0; a < 3; ++a) {
      const std::uint64_t mask = kAxisBits << a;
      if ((code & mask) == 0) continue;  // on the domain's low face
      const std::uint64_t target = (((code & mask) - 1) & mask) | (code & ~mask);
      // Gallop down from i (morton[hi] >= target throughout), then bisect.
      std::size_t hi = i, lo = 0;
      for (std::size_t step = 1;; step *= 2) {
        if (step > hi) break;
        if (morton[hi - step] < target) {
          lo = hi - step + 1;
          break;
        }
        hi -= step;
      }
      const std::size_t j = std::size_t(std::lower_bound(morton.begin() + std::ptrdiff_t(lo),
                                                         morton.begin() + std::ptrdiff_t(hi), target) -
                                        morton.begin());
      if (j < i && morton[j] == target) out[i * 3 + std::size_t(a)] = std::uint32_t(j);
    }
  }
  return out;
}

}  // namespace isoz
