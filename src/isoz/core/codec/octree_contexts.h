// Context selection for the octree bits (Section 3.2 of Lee et al. 2003).
#pragma once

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
    for (int j = 0; j < 8; ++j) {
      if (j == k) continue;
      const int i = ChildGrid::of(ch, j);
      ctx = (ctx << 1) | (g.known[i] & g.sign[i]);
    }
    return (ctx << 8) | parentCorners;
  }
  // Isoz: the same neighbours, but ternary (unknown / outside / inside), so an
  // unknown corner is not confused with an outside one.
  std::size_t t = 0;
  for (int j = 0; j < 8; ++j) {
    if (j == k) continue;
    const int i = ChildGrid::of(ch, j);
    t = t * 3 + (g.known[i] ? 1u + g.sign[i] : 0u);
  }
  return t * 256 + parentCorners;
}

// Inter frames: the intra context, split by the reference frame's sign at
// the point (`ref`: its signs at the 27 points of the cell's child grid) and
// by whether the reference is locally right: every known corner of the child
// agrees with it (and one at least is known). Measured against the other two
// designs tried (benchmarks/README.md, "Sequences"): a small context of the
// reference alone (its sign, how many known corners agree and disagree) wins
// where the reference is exactly right (a translated shape with its motion
// sent) and loses badly elsewhere (+40% on a sphere moving half a voxel a
// frame); the intra context split by the reference's sign and whether its
// surface is next to the point is 2-4% behind this one.
constexpr std::size_t kInterSignStates = 4;
inline std::size_t interSignContext(std::size_t intraContext, const ChildGrid& g, int ch, int k,
                                    const std::uint8_t ref[27]) {
  int agree = 0, disagree = 0;
  for (int j = 0; j < 8; ++j) {
    if (j == k) continue;
    const int i = ChildGrid::of(ch, j);
    if (g.known[i]) (g.sign[i] == ref[i] ? agree : disagree)++;
  }
  const bool locallyRight = disagree == 0 && agree > 0;
  return intraContext * kInterSignStates + std::size_t(ref[ChildGrid::of(ch, k)]) + 2 * std::size_t(locallyRight);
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
