#include "isoz/core/util/sparse_bit_grid.h"

#include <algorithm>
#include <stdexcept>

namespace isoz {
namespace {

// Point i of grid27's 27: p + (i % 3, i / 3 % 3, i / 9) h.
struct GridPoint {
  std::uint32_t x, y, z;
  GridPoint(const std::uint32_t p[3], std::uint32_t h, int i)
      : x(p[0] + std::uint32_t(i % 3) * h),
        y(p[1] + std::uint32_t(i / 3 % 3) * h),
        z(p[2] + std::uint32_t(i / 9) * h) {}
};

std::uint64_t leafKeyOf(const GridPoint& q) {
  return std::uint64_t(q.x >> 3) | (std::uint64_t(q.y >> 3) << 21) | (std::uint64_t(q.z >> 3) << 42);
}

// Masks as an array, for one set or two.
template <int P>
std::array<std::uint32_t, P> asArray(const typename SparseBitPlanes<P>::Masks& m) {
  if constexpr (P == 1)
    return {m};
  else
    return m;
}
template <int P>
typename SparseBitPlanes<P>::Masks fromArray(const std::array<std::uint32_t, P>& a) {
  if constexpr (P == 1)
    return a[0];
  else
    return a;
}

}  // namespace

template <int P>
SparseBitPlanes<P>::SparseBitPlanes(int levels) {
  if (levels < 1 || levels > 21) throw std::invalid_argument("SparseBitGrid: levels out of range");
  // Enough node levels that the root's 8^3 children cover the 2^levels
  // lattice above the 8^3-point leaves.
  nodeLevels_ = std::max(1, (levels - 3 + 2) / 3);
  side_ = std::int64_t(1) << levels;
  nodes_.assign(512, 0);
}

template <int P>
std::uint32_t SparseBitPlanes<P>::childOf(std::size_t slot, int d) {
  const std::uint32_t u = nodes_[slot];
  if (u >= kFirstChild) return u;
  if (d + 1 < nodeLevels_) {
    const std::uint32_t code = kFirstChild + std::uint32_t(nodes_.size() / 512);
    nodes_.resize(nodes_.size() + 512, u);
    nodes_[slot] = code;
  } else {
    const std::uint32_t code = kFirstChild + std::uint32_t(leaves_.size() / kLeafWords);
    leaves_.resize(leaves_.size() + kLeafWords, 0);
    std::uint64_t* leaf = &leaves_[leaves_.size() - kLeafWords];
    for (int k = 0; k < P; ++k)
      if ((u >> k) & 1) std::fill(leaf + 8 * k, leaf + 8 * k + 8, ~std::uint64_t(0));
    nodes_[slot] = code;
  }
  return nodes_[slot];
}

template <int P>
void SparseBitPlanes<P>::fillAll(std::uint32_t code, int d, std::uint32_t planes) {
  if (d == nodeLevels_) {
    std::uint64_t* leaf = &leaves_[std::size_t(code - kFirstChild) * kLeafWords];
    for (int k = 0; k < P; ++k)
      if ((planes >> k) & 1) std::fill(leaf + 8 * k, leaf + 8 * k + 8, ~std::uint64_t(0));
    return;
  }
  const std::size_t base = std::size_t(code - kFirstChild) * 512;
  for (std::size_t i = 0; i < 512; ++i) {
    const std::uint32_t c = nodes_[base + i];
    if (c < kFirstChild)
      nodes_[base + i] = c | planes;
    else
      fillAll(c, d + 1, planes);
  }
}

template <int P>
void SparseBitPlanes<P>::fill(const std::uint32_t o[3], std::uint32_t size, std::uint32_t planes) {
  planes &= kAllPlanes;
  if (!planes) return;
  std::uint32_t code = kFirstChild;
  for (int d = 0; d < nodeLevels_; ++d) {
    const int s = shift(d);
    const std::size_t base = std::size_t(code - kFirstChild) * 512;
    if (size >= (std::uint32_t(1) << s)) {
      // Whole children: one code each (the cube lies in this node, so at
      // most 8 a side); a child all in every set becomes uniform whatever it
      // held.
      const std::uint32_t n = size >> s;
      for (std::uint32_t c = 0; c < n; ++c)
        for (std::uint32_t b = 0; b < n; ++b)
          for (std::uint32_t a = 0; a < n; ++a) {
            std::uint32_t& slot = nodes_[base + childIndex(o[0] + (a << s), o[1] + (b << s), o[2] + (c << s), s)];
            if (slot < kFirstChild)
              slot |= planes;
            else if (planes == kAllPlanes)
              slot = kAllPlanes;
            else
              fillAll(slot, d + 1, planes);
          }
      return;
    }
    const std::size_t slot = base + childIndex(o[0], o[1], o[2], s);
    if (nodes_[slot] < kFirstChild && (nodes_[slot] & planes) == planes) return;  // already all in
    code = childOf(slot, d);
  }
  std::uint64_t* leaf = &leaves_[std::size_t(code - kFirstChild) * kLeafWords];
  for (std::uint32_t z = o[2]; z < o[2] + size; ++z)
    for (std::uint32_t y = o[1]; y < o[1] + size; ++y)
      for (std::uint32_t x = o[0]; x < o[0] + size; ++x) {
        const std::uint32_t b = childIndex(x, y, z, 0);
        for (int k = 0; k < P; ++k)
          if ((planes >> k) & 1) leaf[8 * k + (b >> 6)] |= std::uint64_t(1) << (b & 63);
      }
}

template <int P>
std::uint64_t* SparseBitPlanes<P>::leafToSet(std::uint32_t x, std::uint32_t y, std::uint32_t z, std::uint32_t planes) {
  std::uint32_t code = kFirstChild;
  for (int d = 0; d < nodeLevels_; ++d) {
    const std::size_t slot = std::size_t(code - kFirstChild) * 512 + childIndex(x, y, z, shift(d));
    if (nodes_[slot] < kFirstChild && (nodes_[slot] & planes) == planes) return nullptr;
    code = childOf(slot, d);
  }
  return &leaves_[std::size_t(code - kFirstChild) * kLeafWords];
}

template <int P>
void SparseBitPlanes<P>::set27(const std::uint32_t p[3], std::uint32_t h, const Masks& points) {
  const std::array<std::uint32_t, P> m = asArray<P>(points);
  std::uint32_t any = 0;
  for (std::uint32_t v : m) any |= v;
  std::uint64_t leafKey = ~std::uint64_t(0);
  std::uint64_t* leaf = nullptr;
  for (std::uint32_t rest = any; rest; rest &= rest - 1) {
    const int i = __builtin_ctz(rest);
    const GridPoint q(p, h, i);
    std::uint32_t planes = 0;
    for (int k = 0; k < P; ++k) planes |= ((m[std::size_t(k)] >> i) & 1) << k;
    const std::uint64_t key = leafKeyOf(q);
    // (A pointer into leaves_ stays valid until the next leaf is made.) A
    // leaf found for one point's sets is the leaf of every point in its
    // region; null only where those sets were all in already.
    if (key != leafKey || !leaf) leafKey = key, leaf = leafToSet(q.x, q.y, q.z, planes);
    if (!leaf) continue;
    const std::uint32_t b = childIndex(q.x, q.y, q.z, 0);
    for (int k = 0; k < P; ++k)
      if ((planes >> k) & 1) leaf[8 * k + (b >> 6)] |= std::uint64_t(1) << (b & 63);
  }
}

template <int P>
typename SparseBitPlanes<P>::Masks SparseBitPlanes<P>::grid27(const std::uint32_t p[3], std::uint32_t h,
                                                              std::uint32_t points) const {
  const std::uint32_t q[3] = {p[0] + 2 * h, p[1] + 2 * h, p[2] + 2 * h};
  std::uint32_t code = kFirstChild;
  std::array<std::uint32_t, P> out{};
  const auto uniform = [&](std::uint32_t u) {
    for (int k = 0; k < P; ++k) out[std::size_t(k)] = ((u >> k) & 1) ? points : 0;
    return fromArray<P>(out);
  };
  for (int d = 0; d < nodeLevels_; ++d) {
    const int s = shift(d);
    if ((p[0] >> s) != (q[0] >> s) || (p[1] >> s) != (q[1] >> s) || (p[2] >> s) != (q[2] >> s)) {
      if (h == 1) return rows27(code, d, p, points);
      // The box spans this node's children: each point on from here, with
      // its leaf remembered (the points meet at most 8, in runs).
      std::uint64_t leafKey = ~std::uint64_t(0);
      std::uint32_t leaf = 0;
      for (std::uint32_t m = points; m; m &= m - 1) {
        const int i = __builtin_ctz(m);
        const GridPoint g(p, h, i);
        const std::uint64_t key = leafKeyOf(g);
        if (key != leafKey) leafKey = key, leaf = leafFrom(code, d, g.x, g.y, g.z);
        const std::uint32_t in = leaf < kFirstChild ? leaf : leafBits(leaf, childIndex(g.x, g.y, g.z, 0));
        for (int k = 0; k < P; ++k) out[std::size_t(k)] |= ((in >> k) & 1) << i;
      }
      return fromArray<P>(out);
    }
    code = nodes_[std::size_t(code - kFirstChild) * 512 + childIndex(p[0], p[1], p[2], s)];
    if (code < kFirstChild) return uniform(code);
  }
  // One leaf holds the whole box.
  const std::uint64_t* leaf = &leaves_[std::size_t(code - kFirstChild) * kLeafWords];
  if (h == 1) {
    // Rows of 3 consecutive x bits.
    const std::uint32_t x = p[0] & 7, y = p[1] & 7, z = p[2] & 7;
    for (int k = 0; k < P; ++k) {
      const std::uint64_t* plane = leaf + 8 * k;
      std::uint32_t o = 0;
      for (std::uint32_t c = 0; c < 3; ++c)
        for (std::uint32_t b = 0; b < 3; ++b)
          o |= std::uint32_t((plane[z + c] >> (8 * (y + b) + x)) & 7) << (3 * b + 9 * c);
      out[std::size_t(k)] = o & points;
    }
    return fromArray<P>(out);
  }
  for (std::uint32_t m = points; m; m &= m - 1) {
    const int i = __builtin_ctz(m);
    const GridPoint g(p, h, i);
    const std::uint32_t in = leafBits(code, childIndex(g.x, g.y, g.z, 0));
    for (int k = 0; k < P; ++k) out[std::size_t(k)] |= ((in >> k) & 1) << i;
  }
  return fromArray<P>(out);
}

template <int P>
typename SparseBitPlanes<P>::Masks SparseBitPlanes<P>::rows27(std::uint32_t code, int d, const std::uint32_t p[3],
                                                              std::uint32_t points) const {
  // The 9 rows of 3 points along x, each read from its leaf (or two, where
  // the row crosses a leaf's x face) with a shift: the box meets at most 8
  // leaves, each found once.
  std::uint64_t keys[8];
  std::uint32_t codes[8];
  int found = 0;
  const auto leafAt = [&](std::uint32_t x, std::uint32_t y, std::uint32_t z) {
    const std::uint64_t key = std::uint64_t(x >> 3) | (std::uint64_t(y >> 3) << 21) | (std::uint64_t(z >> 3) << 42);
    for (int i = 0; i < found; ++i)
      if (keys[i] == key) return codes[i];
    const std::uint32_t c = leafFrom(code, d, x, y, z);
    keys[found] = key, codes[found] = c, ++found;
    return c;
  };
  std::array<std::uint32_t, P> out{};
  for (std::uint32_t c = 0; c < 3; ++c)
    for (std::uint32_t b = 0; b < 3; ++b) {
      const std::uint32_t y = p[1] + b, z = p[2] + c;
      const int row = int(3 * b + 9 * c);
      for (std::uint32_t i = 0; i < 3;) {
        const std::uint32_t x = p[0] + i;
        const std::uint32_t n = std::min<std::uint32_t>(3 - i, 8 - (x & 7));  // points of the row in this leaf
        const std::uint32_t mask = (1u << n) - 1;
        const std::uint32_t leaf = leafAt(x, y, z);
        for (int k = 0; k < P; ++k) {
          std::uint32_t bits;
          if (leaf < kFirstChild) {
            bits = ((leaf >> k) & 1) ? mask : 0;
          } else {
            const std::uint64_t word =
                leaves_[std::size_t(leaf - kFirstChild) * kLeafWords + 8 * std::size_t(k) + (z & 7)];
            bits = std::uint32_t(word >> (8 * (y & 7) + (x & 7))) & mask;
          }
          out[std::size_t(k)] |= bits << (row + int(i));
        }
        i += n;
      }
    }
  for (int k = 0; k < P; ++k) out[std::size_t(k)] &= points;
  return fromArray<P>(out);
}

template <int P>
void SparseBitPlanes<P>::finishRanks() {
  if (P != 1) throw std::logic_error("SparseBitPlanes: ranks of a one-set grid only");
  const std::size_t n = leaves_.size() / kLeafWords;
  leafRank_.resize(n);
  std::uint32_t total = 0;
  for (std::size_t i = 0; i < n; ++i) {
    leafRank_[i] = total;
    for (int w = 0; w < 8; ++w) total += std::uint32_t(__builtin_popcountll(leaves_[i * 8 + std::size_t(w)]));
  }
}

template <int P>
std::uint32_t SparseBitPlanes<P>::leafFrom(std::uint32_t code, int d, std::uint32_t x, std::uint32_t y,
                                           std::uint32_t z) const {
  for (; d < nodeLevels_; ++d) {
    code = nodes_[std::size_t(code - kFirstChild) * 512 + childIndex(x, y, z, shift(d))];
    if (code < kFirstChild) return code;
  }
  return code;
}

template <int P>
std::int64_t SparseBitPlanes<P>::rank(std::uint32_t x, std::uint32_t y, std::uint32_t z) const {
  if (P != 1) throw std::logic_error("SparseBitPlanes: ranks of a one-set grid only");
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

template <int P>
void SparseBitPlanes<P>::leafWords(std::int64_t x, std::int64_t y, std::int64_t z, std::uint64_t words[8]) const {
  if (x < 0 || y < 0 || z < 0 || x >= side_ || y >= side_ || z >= side_) {
    std::fill(words, words + 8, 0);
    return;
  }
  const std::uint32_t code = leafFrom(kFirstChild, 0, std::uint32_t(x), std::uint32_t(y), std::uint32_t(z));
  if (code < kFirstChild) {
    std::fill(words, words + 8, (code & 1) ? ~std::uint64_t(0) : 0);
    return;
  }
  const std::uint64_t* leaf = &leaves_[std::size_t(code - kFirstChild) * kLeafWords];
  std::copy(leaf, leaf + 8, words);
}

template <int P>
void SparseBitPlanes<P>::testBlock8(std::int64_t x, std::int64_t y, std::int64_t z, std::uint64_t bits[8]) const {
  // The leaves the box meets: corners x0 (and x0 + 8 unless aligned), per axis.
  const std::int64_t x0 = x & ~std::int64_t(7), y0 = y & ~std::int64_t(7), z0 = z & ~std::int64_t(7);
  const int sx = int(x - x0), sy = int(y - y0), sz = int(z - z0);
  if (!(sx | sy | sz)) {
    leafWords(x, y, z, bits);
    return;
  }
  std::uint64_t words[2][2][2][8];  // [k][j][i]: the leaf at (x0 + 8 i, y0 + 8 j, z0 + 8 k)
  for (int k = 0; k < (sz ? 2 : 1); ++k)
    for (int j = 0; j < (sy ? 2 : 1); ++j)
      for (int i = 0; i < (sx ? 2 : 1); ++i) leafWords(x0 + 8 * i, y0 + 8 * j, z0 + 8 * k, words[k][j][i]);
  for (int c = 0; c < 8; ++c) {
    const int k = (sz + c) >> 3, wz = (sz + c) & 7;
    std::uint64_t plane = 0;
    for (int b = 0; b < 8; ++b) {
      const int j = (sy + b) >> 3, wy = (sy + b) & 7;
      // The row's 8 - sx points in the low leaf along x, then sx in the high one.
      std::uint64_t row = (words[k][j][0][wz] >> (8 * wy)) & 0xFF;
      row >>= sx;
      if (sx) row |= ((words[k][j][1][wz] >> (8 * wy)) << (8 - sx)) & 0xFF;
      plane |= row << (8 * b);
    }
    bits[c] = plane;
  }
}

template class SparseBitPlanes<1>;
template class SparseBitPlanes<2>;

}  // namespace isoz
