// A set of lattice points of a 2^L cube as plain bits, one per point.
//
// An inter frame asks the previous frame's signs at every point it codes and
// which unit cells held its vertices at every vertex; through SparseBitGrid
// each answer is a descent of two or three nodes, and those look-ups made an
// inter frame's decode 1.4x an intra frame's
// (docs/notes/2026-12-24-inter-decode-speed.md). A dense cube answers with
// one word read, and costs 2^(3L) bits: 2 MiB at 256^3, 16 MiB at 512^3
// (kMaxLevels); LatticeBits (lattice_bits.h) chooses it up to there.
//
// The same questions as SparseBitGrid's, with the same answers: test(),
// grid27() and rank() (numbering the points in x-fastest order, a different
// numbering from SparseBitGrid's but as dense).
#pragma once

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace isoz {

class DenseBitVolume {
 public:
  static constexpr int kMaxLevels = 9;

  DenseBitVolume() = default;
  // An empty set of the points with coordinates in [0, 2^levels), levels in
  // 1..kMaxLevels.
  explicit DenseBitVolume(int levels) {
    if (levels < 1 || levels > kMaxLevels) throw std::invalid_argument("DenseBitVolume: levels out of range");
    n_ = std::uint32_t(1) << levels;
    rowWords_ = n_ < 64 ? 1 : n_ / 64;
    words_.assign(std::size_t(rowWords_) * n_ * n_, 0);
  }

  std::uint32_t side() const { return n_; }

  void set(std::uint32_t x, std::uint32_t y, std::uint32_t z) { row(y, z)[x >> 6] |= std::uint64_t(1) << (x & 63); }
  // Adds the points x0 <= x < x1 of row (y, z); x1 <= side().
  void setRun(std::uint32_t x0, std::uint32_t x1, std::uint32_t y, std::uint32_t z) {
    std::uint64_t* r = row(y, z);
    while (x0 < x1) {
      const std::uint32_t s = x0 & 63, n = std::min<std::uint32_t>(64 - s, x1 - x0);
      r[x0 >> 6] |= (n == 64 ? ~std::uint64_t(0) : ((std::uint64_t(1) << n) - 1)) << s;
      x0 += n;
    }
  }
  // ORs the 8 bits `bits` (bit i: point x + i) into row (y, z); x a multiple
  // of 8 (the bits of a SparseBitGrid leaf's row).
  void setByte(std::uint32_t x, std::uint32_t y, std::uint32_t z, std::uint64_t bits) {
    row(y, z)[x >> 6] |= bits << (x & 63);
  }

  // Coordinates in [0, side()).
  bool test(std::uint32_t x, std::uint32_t y, std::uint32_t z) const { return (row(y, z)[x >> 6] >> (x & 63)) & 1; }

  // SparseBitGrid::grid27: test() at p + (a, b, c) h, a, b, c in 0..2, as
  // bit a + 3 b + 9 c, for the points in `points`; the box [p, p + 2h]^3 lies
  // in [0, side()).
  std::uint32_t grid27(const std::uint32_t p[3], std::uint32_t h, std::uint32_t points = (1u << 27) - 1) const {
    std::uint32_t out = 0;
    if (h == 1) {
      // Rows of 3 consecutive bits, from one word or two.
      const std::uint32_t s = p[0] & 63, w = p[0] >> 6;
      if (s <= 61) {
        // One word a row (all but 2 of 64 columns), the 9 rows at fixed
        // strides from the first: a load, a shift and a mask a row, where
        // the general rows' addresses took a multiplication each.
        const std::uint64_t* r = row(p[1], p[2]) + w;
        const std::size_t y1 = rowWords_, z1 = std::size_t(n_) * rowWords_;
        auto bits3 = [&](std::size_t at) { return std::uint32_t((r[at] >> s) & 7); };
        out = bits3(0) | bits3(y1) << 3 | bits3(2 * y1) << 6 | bits3(z1) << 9 | bits3(z1 + y1) << 12 |
              bits3(z1 + 2 * y1) << 15 | bits3(2 * z1) << 18 | bits3(2 * z1 + y1) << 21 | bits3(2 * z1 + 2 * y1) << 24;
        return out & points;
      }
      for (std::uint32_t c = 0; c < 3; ++c)
        for (std::uint32_t b = 0; b < 3; ++b) {
          const std::uint64_t* r = row(p[1] + b, p[2] + c);
          std::uint64_t bits = r[w] >> s;
          if (s > 61) bits |= r[w + 1] << (64 - s);
          out |= std::uint32_t(bits & 7) << (3 * b + 9 * c);
        }
      return out & points;
    }
    // Coarser levels: row by row (a row's address once, not a point's), each
    // of the 3 columns' word and shift worked out once.
    std::uint32_t word[3], shift[3];
    for (std::uint32_t a = 0; a < 3; ++a) word[a] = (p[0] + a * h) >> 6, shift[a] = (p[0] + a * h) & 63;
    for (std::uint32_t c = 0; c < 3; ++c)
      for (std::uint32_t b = 0; b < 3; ++b) {
        const std::uint32_t at = 3 * b + 9 * c, asked = (points >> at) & 7;
        if (!asked) continue;
        const std::uint64_t* r = row(p[1] + b * h, p[2] + c * h);
        const std::uint32_t bits = std::uint32_t((r[word[0]] >> shift[0]) & 1) |
                                   std::uint32_t((r[word[1]] >> shift[1]) & 1) << 1 |
                                   std::uint32_t((r[word[2]] >> shift[2]) & 1) << 2;
        out |= (bits & asked) << at;
      }
    return out;
  }

  // Numbers the points (x fastest, then y, then z); after the last set().
  // Most words of a surface's cells are empty, and x86-64's baseline has no
  // popcount instruction (a dozen instructions a word): so an empty word is
  // skipped (6 M instructions of Enright 240's 16-frame inter decode).
  void finishRanks() {
    wordRank_.resize(words_.size());
    std::uint32_t total = 0;
    for (std::size_t i = 0; i < words_.size(); ++i) {
      wordRank_[i] = total;
      if (words_[i] != 0) total += std::uint32_t(__builtin_popcountll(words_[i]));
    }
  }
  // The number of (x, y, z), or -1 when it is not in the set; after
  // finishRanks().
  std::int64_t rank(std::uint32_t x, std::uint32_t y, std::uint32_t z) const {
    const std::size_t w = index(y, z) + (x >> 6);
    const std::uint64_t word = words_[w];
    if (!((word >> (x & 63)) & 1)) return -1;
    return std::int64_t(wordRank_[w]) + __builtin_popcountll(word & ((std::uint64_t(1) << (x & 63)) - 1));
  }

 private:
  std::size_t index(std::uint32_t y, std::uint32_t z) const { return (std::size_t(z) * n_ + y) * rowWords_; }
  std::uint64_t* row(std::uint32_t y, std::uint32_t z) { return &words_[index(y, z)]; }
  const std::uint64_t* row(std::uint32_t y, std::uint32_t z) const { return &words_[index(y, z)]; }

  std::uint32_t n_ = 0;
  std::uint32_t rowWords_ = 0;
  std::vector<std::uint64_t> words_;     // row (y, z) at (z n + y) rowWords_, x fastest
  std::vector<std::uint32_t> wordRank_;  // finishRanks(): points in the words before each
};

}  // namespace isoz
