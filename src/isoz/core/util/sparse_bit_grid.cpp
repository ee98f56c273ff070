#include "isoz/core/util/sparse_bit_grid.h"

#include <algorithm>
#include <stdexcept>

namespace isoz {
namespace {

// Point i of grid27's 27: p + (i % 3, i / 3 % 3, i / 9) h.
struct GridPoint {
  std::uint32_t x, y, z;
  GridPoint(const std::uint32_t p[3], std::uint32_t h, int i)
      : x(p[0] + std::uint32_t(i % 3) * h), y(p[1] + std::uint32_t(i / 3 % 3) * h), z(p[2] + std::uint32_t(i / 9) * h) {}
};

}  // namespace

SparseBitGrid::SparseBitGrid(int levels) {
  if (levels < 1 || levels > 21) throw std::invalid_argument("SparseBitGrid: levels out of range");
  // Enough node levels that the root's 8^3 children cover the 2^levels
  // lattice above the 8^3-point leaves.
  nodeLevels_ = std::max(1, (levels - 3 + 2) / 3);
  nodes_.assign(512, 0);
}

std::uint32_t SparseBitGrid::childOf(std::size_t slot, int d) {
  if (nodes_[slot] == 0) {
    if (d + 1 < nodeLevels_) {
      nodes_[slot] = kFirstChild + std::uint32_t(nodes_.size() / 512);
      nodes_.resize(nodes_.size() + 512, 0);
    } else {
      nodes_[slot] = kFirstChild + std::uint32_t(leaves_.size() / 8);
      leaves_.resize(leaves_.size() + 8, 0);
    }
  }
  return nodes_[slot];
}

void SparseBitGrid::fill(const std::uint32_t o[3], std::uint32_t size) {
  std::uint32_t code = kFirstChild;
  for (int d = 0; d < nodeLevels_; ++d) {
    const int s = shift(d);
    const std::size_t base = std::size_t(code - kFirstChild) * 512;
    if (size >= (std::uint32_t(1) << s)) {
      // Whole children: one code each (the cube lies in this node, so at
      // most 8 a side).
      const std::uint32_t n = size >> s;
      for (std::uint32_t c = 0; c < n; ++c)
        for (std::uint32_t b = 0; b < n; ++b)
          for (std::uint32_t a = 0; a < n; ++a)
            nodes_[base + childIndex(o[0] + (a << s), o[1] + (b << s), o[2] + (c << s), s)] = 1;
      return;
    }
    const std::size_t slot = base + childIndex(o[0], o[1], o[2], s);
    if (nodes_[slot] == 1) return;  // already all in
    code = childOf(slot, d);
  }
  std::uint64_t* leaf = &leaves_[std::size_t(code - kFirstChild) * 8];
  for (std::uint32_t z = o[2]; z < o[2] + size; ++z)
    for (std::uint32_t y = o[1]; y < o[1] + size; ++y)
      for (std::uint32_t x = o[0]; x < o[0] + size; ++x) {
        const std::uint32_t b = childIndex(x, y, z, 0);
        leaf[b >> 6] |= std::uint64_t(1) << (b & 63);
      }
}

std::uint64_t* SparseBitGrid::leafToSet(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  std::uint32_t code = kFirstChild;
  for (int d = 0; d < nodeLevels_; ++d) {
    const std::size_t slot = std::size_t(code - kFirstChild) * 512 + childIndex(x, y, z, shift(d));
    if (nodes_[slot] == 1) return nullptr;
    code = childOf(slot, d);
  }
  return &leaves_[std::size_t(code - kFirstChild) * 8];
}

void SparseBitGrid::set27(const std::uint32_t p[3], std::uint32_t h, std::uint32_t points) {
  std::uint64_t leafKey = ~std::uint64_t(0);
  std::uint64_t* leaf = nullptr;
  for (std::uint32_t m = points; m; m &= m - 1) {
    const GridPoint q(p, h, __builtin_ctz(m));
    const std::uint64_t key = std::uint64_t(q.x >> 3) | (std::uint64_t(q.y >> 3) << 21) | (std::uint64_t(q.z >> 3) << 42);
    // (A pointer into leaves_ stays valid until the next leaf is made.)
    if (key != leafKey) leafKey = key, leaf = leafToSet(q.x, q.y, q.z);
    if (!leaf) continue;
    const std::uint32_t b = childIndex(q.x, q.y, q.z, 0);
    leaf[b >> 6] |= std::uint64_t(1) << (b & 63);
  }
}

std::uint32_t SparseBitGrid::grid27(const std::uint32_t p[3], std::uint32_t h, std::uint32_t points) const {
  const std::uint32_t q[3] = {p[0] + 2 * h, p[1] + 2 * h, p[2] + 2 * h};
  std::uint32_t code = kFirstChild;
  std::uint32_t out = 0;
  for (int d = 0; d < nodeLevels_; ++d) {
    const int s = shift(d);
    if ((p[0] >> s) != (q[0] >> s) || (p[1] >> s) != (q[1] >> s) || (p[2] >> s) != (q[2] >> s)) {
      // The box spans this node's children: each point on from here, with
      // its leaf remembered (the points meet at most 8, in runs).
      std::uint64_t leafKey = ~std::uint64_t(0);
      std::uint32_t leaf = 0;
      for (std::uint32_t m = points; m; m &= m - 1) {
        const int i = __builtin_ctz(m);
        const GridPoint q(p, h, i);
        const std::uint64_t key = std::uint64_t(q.x >> 3) | (std::uint64_t(q.y >> 3) << 21) | (std::uint64_t(q.z >> 3) << 42);
        if (key != leafKey) leafKey = key, leaf = leafFrom(code, d, q.x, q.y, q.z);
        if (leaf < kFirstChild ? leaf != 0 : leafBit(leaf, q.x, q.y, q.z)) out |= 1u << i;
      }
      return out;
    }
    code = nodes_[std::size_t(code - kFirstChild) * 512 + childIndex(p[0], p[1], p[2], s)];
    if (code < kFirstChild) return code ? points : 0;
  }
  // One leaf holds the whole box.
  const std::uint64_t* leaf = &leaves_[std::size_t(code - kFirstChild) * 8];
  if (h == 1) {
    // Rows of 3 consecutive x bits.
    const std::uint32_t x = p[0] & 7, y = p[1] & 7, z = p[2] & 7;
    for (std::uint32_t c = 0; c < 3; ++c)
      for (std::uint32_t b = 0; b < 3; ++b)
        out |= std::uint32_t((leaf[z + c] >> (8 * (y + b) + x)) & 7) << (3 * b + 9 * c);
    return out & points;
  }
  for (std::uint32_t m = points; m; m &= m - 1) {
    const int i = __builtin_ctz(m);
    const GridPoint q(p, h, i);
    if (leafBit(code, q.x, q.y, q.z)) out |= 1u << i;
  }
  return out;
}

void SparseBitGrid::finishRanks() {
  const std::size_t n = leaves_.size() / 8;
  leafRank_.resize(n);
  std::uint32_t total = 0;
  for (std::size_t i = 0; i < n; ++i) {
    leafRank_[i] = total;
    for (int w = 0; w < 8; ++w) total += std::uint32_t(__builtin_popcountll(leaves_[i * 8 + std::size_t(w)]));
  }
}

std::uint32_t SparseBitGrid::leafFrom(std::uint32_t code, int d, std::uint32_t x, std::uint32_t y, std::uint32_t z) const {
  for (; d < nodeLevels_; ++d) {
    code = nodes_[std::size_t(code - kFirstChild) * 512 + childIndex(x, y, z, shift(d))];
    if (code < kFirstChild) return code;
  }
  return code;
}

std::int64_t SparseBitGrid::rank(std::uint32_t x, std::uint32_t y, std::uint32_t z) const {
  if (leafRank_.size() * 8 != leaves_.size()) throw std::logic_error("SparseBitGrid::rank before finishRanks()");
  const std::uint32_t code = leafFrom(kFirstChild, 0, x, y, z);
  if (code < kFirstChild) return -1;
  const std::size_t leaf = code - kFirstChild;
  const std::uint32_t b = childIndex(x, y, z, 0);
  const std::uint64_t word = leaves_[leaf * 8 + (b >> 6)];
  if (!((word >> (b & 63)) & 1)) return -1;
  std::int64_t r = leafRank_[leaf];
  for (std::uint32_t w = 0; w < (b >> 6); ++w) r += __builtin_popcountll(leaves_[leaf * 8 + w]);
  return r + __builtin_popcountll(word & ((std::uint64_t(1) << (b & 63)) - 1));
}

}  // namespace isoz
