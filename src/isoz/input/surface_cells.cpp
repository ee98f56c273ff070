// Surface cells by 8^3 blocks of cell min corners.
//
// The cells whose min corners lie in one aligned 8^3 block have their corners
// in the 9^3 points block..block+8, which lie in at most 8 mask nodes. A block
// can only hold a surface cell if those points touch an inside point, so the
// candidate blocks are the mask's leaves and their -x/-y/-z neighbours, plus
// the blocks along the faces of inside tiles (a tile's interior cells are all
// inside). Each candidate is tested with bit operations on 9-bit rows along z
// (a mask leaf stores z fastest, one byte per (x, y) row), so no voxel of the
// volume away from the surface is ever visited.
#include "isoz/input/surface_cells.h"

#include "isoz/core/util/radix_sort.h"

#include <algorithm>
#include <cstdint>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

namespace isoz::input {
namespace {

using openvdb::Coord;
using openvdb::MaskTree;
using Accessor = openvdb::tree::ValueAccessor<const MaskTree, /*IsSafe=*/false>;

// Block origins (multiples of 8) packed relative to a base block.
struct BlockPacker {
  Coord base;
  std::uint64_t pack(const Coord& o) const {
    return std::uint64_t((o.x() - base.x()) >> 3) | (std::uint64_t((o.y() - base.y()) >> 3) << 21) |
           (std::uint64_t((o.z() - base.z()) >> 3) << 42);
  }
  Coord unpack(std::uint64_t k) const {
    const std::int32_t m = (1 << 21) - 1;
    return Coord(base.x() + (std::int32_t(k & m) << 3), base.y() + (std::int32_t((k >> 21) & m) << 3),
                 base.z() + (std::int32_t((k >> 42) & m) << 3));
  }
};

std::vector<std::uint64_t> candidateBlocks(const MaskTree& inside, const BlockPacker& packer) {
  std::vector<std::uint64_t> blocks;
  blocks.reserve(inside.leafCount() * 8);
  for (auto leaf = inside.cbeginLeaf(); leaf; ++leaf) {
    const Coord o = leaf->origin();
    for (int d = 0; d < 8; ++d)
      blocks.push_back(packer.pack(o - Coord((d & 1) * 8, (d >> 1 & 1) * 8, (d >> 2 & 1) * 8)));
  }
  auto tile = inside.cbeginValueOn();
  tile.setMaxDepth(MaskTree::ValueOnCIter::LEAF_DEPTH - 1);
  for (; tile; ++tile) {
    if (!tile.isTileValue()) continue;
    const openvdb::CoordBBox box = tile.getBoundingBox();
    const Coord lo = box.min() - Coord(8), hi = box.max() - Coord(7);  // block origins lo..hi (both ends included)
    for (int z = lo.z(); z <= hi.z(); z += 8)
      for (int y = lo.y(); y <= hi.y(); y += 8) {
        const bool face = z == lo.z() || z == hi.z() || y == lo.y() || y == hi.y();
        const int step = face ? 8 : std::max(8, hi.x() - lo.x());
        for (int x = lo.x(); x <= hi.x(); x += step) blocks.push_back(packer.pack(Coord(x, y, z)));
      }
  }
  // Radix passes (the high digits of each 21-bit field are mostly equal, and
  // a pass of equal digits is skipped): a comparison sort of the 8 copies a
  // leaf gives was 3% of a 2048^3 level set's one-core encode.
  radixSort(blocks, 63);
  blocks.erase(std::unique(blocks.begin(), blocks.end()), blocks.end());
  return blocks;
}

// Appends the surface cells whose min corner is in the block at `o`.
void scanBlock(Accessor& acc, const Coord& o, const Coord& origin, std::vector<Key>& out) {
  // words[b][x]: bits (y << 3 | z) of node b = (dx | dy << 1 | dz << 2) at o + 8 d.
  std::uint64_t words[8][8];
  for (int b = 0; b < 8; ++b) {
    const Coord p = o + Coord((b & 1) * 8, (b >> 1 & 1) * 8, (b >> 2 & 1) * 8);
    if (const auto* leaf = acc.probeConstLeaf(p)) {
      for (int x = 0; x < 8; ++x) words[b][x] = leaf->getValueMask().getWord<openvdb::Index64>(x);
    } else {
      const std::uint64_t fill = acc.isValueOn(p) ? ~std::uint64_t(0) : 0;  // tile or background
      for (int x = 0; x < 8; ++x) words[b][x] = fill;
    }
  }
  // rows[x][y]: signs of the points (o.x + x, o.y + y, o.z + 0..8), bit z.
  std::uint16_t rows[9][9];
  std::uint16_t all = 0x1FF, any = 0;
  for (int x = 0; x < 9; ++x)
    for (int y = 0; y < 9; ++y) {
      const int lo = (x >> 3) | ((y >> 3) << 1), shift = (y & 7) * 8;
      const std::uint64_t wl = words[lo][x & 7], wh = words[lo | 4][x & 7];
      const std::uint16_t r = std::uint16_t(((wl >> shift) & 0xFF) | (((wh >> shift) & 1) << 8));
      rows[x][y] = r;
      all &= r;
      any |= r;
    }
  if (all == 0x1FF || any == 0) return;
  const std::uint32_t bx = std::uint32_t(o.x() - origin.x()), by = std::uint32_t(o.y() - origin.y()),
                      bz = std::uint32_t(o.z() - origin.z());
  for (int x = 0; x < 8; ++x)
    for (int y = 0; y < 8; ++y) {
      const unsigned a = rows[x][y] & rows[x][y + 1] & rows[x + 1][y] & rows[x + 1][y + 1];
      const unsigned r = rows[x][y] | rows[x][y + 1] | rows[x + 1][y] | rows[x + 1][y + 1];
      // A cell (x, y, z) is mixed when some of its corners (z and z + 1) are inside but not all.
      unsigned mixed = (r | (r >> 1)) & ~(a & (a >> 1)) & 0xFF;
      while (mixed) {
        const int z = __builtin_ctz(mixed);
        mixed &= mixed - 1;
        out.push_back(packKey(bx + x, by + y, bz + z));
      }
    }
}

}  // namespace

std::vector<Key> findSurfaceCells(const MaskTree& inside, const Coord& origin) {
  const BlockPacker packer{Coord(origin.x() & ~7, origin.y() & ~7, origin.z() & ~7) - Coord(8)};
  const std::vector<std::uint64_t> blocks = candidateBlocks(inside, packer);

  tbb::enumerable_thread_specific<std::vector<Key>> found;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks.size(), 256),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      Accessor acc(inside);
                      std::vector<Key>& out = found.local();
                      for (std::size_t i = r.begin(); i != r.end(); ++i)
                        scanBlock(acc, packer.unpack(blocks[i]), origin, out);
                    });
  std::size_t n = 0;
  for (const auto& v : found) n += v.size();
  std::vector<Key> keys;
  keys.reserve(n);
  for (const auto& v : found) keys.insert(keys.end(), v.begin(), v.end());
  return keys;
}

}  // namespace isoz::input
