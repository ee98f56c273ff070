// Context selection for the octree bits (Section 3.2 of Lee et al. 2003).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "isoz/core/format/stream_format.h"

namespace isoz {

// Signs of the 3x3x3 points of a refined cell's children, indexed a + 3b + 9c
// for (a, b, c) in {0,1,2}^3 (corners of the cell have a, b, c in {0, 2}).
struct ChildGrid {
  std::uint8_t sign[27] = {};
  std::uint8_t known[27] = {};
  static constexpr int index(int a, int b, int c) { return a + 3 * b + 9 * c; }
  // Grid index of corner k of child ch.
  static constexpr int of(int ch, int k) {
    return index((ch & 1) + (k & 1), ((ch >> 1) & 1) + ((k >> 1) & 1), ((ch >> 2) & 1) + ((k >> 2) & 1));
  }
};

// ChildGrid::of(ch, j) for the 7 corners j != k of child ch, in order of j,
// at [8 ch + k]: the points a sign's context reads (a table: these indices
// were the sign pass's hottest arithmetic).
inline constexpr std::array<std::array<std::uint8_t, 7>, 64> kOtherCorners = [] {
  std::array<std::array<std::uint8_t, 7>, 64> t{};
  for (int ch = 0; ch < 8; ++ch)
    for (int k = 0; k < 8; ++k)
      for (int j = 0, n = 0; j < 8; ++j)
        if (j != k) t[std::size_t(8 * ch + k)][std::size_t(n++)] = std::uint8_t(ChildGrid::of(ch, j));
  return t;
}();

// The cell's corners (bit c: corner c inside) as a mask of child grid points.
inline constexpr std::array<std::uint32_t, 256> kInsideCorners = [] {
  std::array<std::uint32_t, 256> t{};
  for (int m = 0; m < 256; ++m)
    for (int c = 0; c < 8; ++c)
      if (m >> c & 1) t[std::size_t(m)] |= 1u << ChildGrid::index((c & 1) * 2, (c >> 1 & 1) * 2, (c >> 2) * 2);
  return t;
}();

// The order in which a sign pass visits the points of a child grid: child
// by child, corner by corner, each point where it is first met (a point met
// again is known by then). A point's signs are coded in this order, with the
// context of its first (child, corner).
struct SignVisitOrder {
  struct Visit {
    std::uint8_t point, child, corner;
  };
  std::array<Visit, 27> visit{};
  // A mask of points (bit = grid index) as a mask of visits (bit = rank), 9
  // grid bits at a time: order(m) = byRank[0][m & 511] | byRank[1][(m >> 9) & 511] | byRank[2][m >> 18].
  std::array<std::array<std::uint32_t, 512>, 3> byRank{};
  std::uint32_t order(std::uint32_t points) const {
    return byRank[0][points & 511] | byRank[1][(points >> 9) & 511] | byRank[2][(points >> 18) & 511];
  }
  static const SignVisitOrder& get() {
    static const SignVisitOrder o = [] {
      SignVisitOrder t;
      std::array<int, 27> rank{};
      rank.fill(-1);
      int n = 0;
      for (int ch = 0; ch < 8; ++ch)
        for (int k = 0; k < 8; ++k) {
          const int gi = ChildGrid::of(ch, k);
          if (rank[std::size_t(gi)] >= 0) continue;
          rank[std::size_t(gi)] = n;
          t.visit[std::size_t(n++)] = {std::uint8_t(gi), std::uint8_t(ch), std::uint8_t(k)};
        }
      for (int c = 0; c < 3; ++c)
        for (std::uint32_t m = 0; m < 512; ++m)
          for (int b = 0; b < 9; ++b)
            if (m >> b & 1) t.byRank[std::size_t(c)][m] |= 1u << rank[std::size_t(9 * c + b)];
      return t;
    }();
    return o;
  }
};

inline std::size_t signContextCount(ContextScheme s) {
  return s == ContextScheme::Paper ? (std::size_t(1) << 15) : std::size_t(2187) * 256;
}
inline std::size_t leafContextCount(ContextScheme s) { return s == ContextScheme::Paper ? 2 : 32; }

// Context of the sign of corner k of child ch, given what is known so far.
inline std::size_t signContext(ContextScheme s, const ChildGrid& g, int ch, int k, std::uint8_t parentCorners) {
  if (s == ContextScheme::Paper) {
    // JBIG-style: the 7 other corners of the same child in order (unknown = 0),
    // then the 8 parent corners.
    std::size_t ctx = 0;
    for (std::uint8_t i : kOtherCorners[std::size_t(8 * ch + k)]) ctx = (ctx << 1) | (g.known[i] & g.sign[i]);
    return (ctx << 8) | parentCorners;
  }
  // Isoz: the same neighbours, but ternary (unknown / outside / inside), so an
  // unknown corner is not confused with an outside one.
  std::size_t t = 0;
  for (std::uint8_t i : kOtherCorners[std::size_t(8 * ch + k)])
    t = t * 3 + std::size_t(g.known[i] + (g.known[i] & g.sign[i]));
  return t * 256 + parentCorners;
}

// Inter frames: each sign is coded with a mix (entropy/logistic_mixer.h) of
// the intra model (the context above) and a reference model whose context is
// the reference frame's sign at the point (`ref`: its signs at the 27 points
// of the cell's child grid), how many known corners of the child agree and
// disagree with the reference there, and the level (0..3 from the bottom);
// the mixer's weight set is that level, the reference's sign and whether it
// is locally right (every known corner agrees, one at least is known).
// Mixed, not split: the intra context split 4 ways by the reference (an early
// trial) diluted the intra statistics and gained far less than mixing
// (docs/notes/2026-12-24-figures-from-comments.md).
constexpr std::size_t kReferenceSignContexts = 2 * 8 * 8 * 4;
constexpr std::size_t kReferenceSignMixerSets = 4 * 4;
struct ReferenceSignContext {
  std::size_t context, mixerSet;
};
// The 7 points of kOtherCorners[8 ch + k] as a mask (bit = grid index).
inline constexpr std::array<std::uint32_t, 64> kOtherCornerMasks = [] {
  std::array<std::uint32_t, 64> t{};
  for (std::size_t i = 0; i < 64; ++i)
    for (std::uint8_t p : kOtherCorners[i]) t[i] |= 1u << p;
  return t;
}();
// `known`, `inside`: the child grid's known points and, of those, the inside
// ones; `ref`: the reference's inside points (masks, bit = grid index). The
// counts are two popcounts (as bytes, the 7 corners' loop and their loads
// were a tenth of an inter frame's sign pass).
inline ReferenceSignContext referenceSignContext(std::uint32_t known, std::uint32_t inside, int ch, int k,
                                                 std::uint32_t ref, int fromBottom) {
  const std::uint32_t asked = known & kOtherCornerMasks[std::size_t(8 * ch + k)];
  const std::uint32_t differ = inside ^ ref;
  const int agree = __builtin_popcount(asked & ~differ), disagree = __builtin_popcount(asked & differ);
  const int r = int((ref >> ChildGrid::of(ch, k)) & 1);
  const int level = fromBottom < 3 ? fromBottom : 3;
  const bool locallyRight = disagree == 0 && agree > 0;
  return {std::size_t(r + 2 * agree + 16 * disagree + 128 * level), std::size_t(level * 4 + r + 2 * int(locallyRight))};
}

// Context of a leaf bit. `previous`: the previous leaf bit of this pass.
inline std::size_t leafContext(ContextScheme s, int previous, std::uint8_t corners, int level, int depth,
                               bool parentHomogeneous) {
  if (s == ContextScheme::Paper) return std::size_t(previous);
  const int fromBottom = depth - 1 - level;
  return std::size_t(previous) | (std::size_t(corners & 1) << 1) | (std::size_t(fromBottom < 3 ? fromBottom : 3) << 2) |
         (std::size_t(parentHomogeneous) << 4);
}

}  // namespace isoz
