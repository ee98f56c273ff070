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

// Inter frames: each sign is coded with a mix (entropy/logistic_mixer.h) of
// the intra model (the context above) and a reference model whose context is
// the reference frame's sign at the point (`ref`: its signs at the 27 points
// of the cell's child grid), how many known corners of the child agree and
// disagree with the reference there, and the level (0..3 from the bottom);
// the mixer's weight set is that level, the reference's sign and whether it
// is locally right (every known corner agrees, one at least is known).
// Measured (benchmarks/README.md, "Sequences"): the intra context split 4
// ways by the reference (format 2.1) kept the intra statistics diluted and
// gave 0.96-0.97 of intra on Enright and the rigid motion; mixing gives
// 0.82-0.83, and 0.49 on the morph.
constexpr std::size_t kReferenceSignContexts = 2 * 8 * 8 * 4;
constexpr std::size_t kReferenceSignMixerSets = 4 * 4;
struct ReferenceSignContext {
  std::size_t context, mixerSet;
};
inline ReferenceSignContext referenceSignContext(const ChildGrid& g, int ch, int k, const std::uint8_t ref[27],
                                                 int fromBottom) {
  int agree = 0, disagree = 0;
  for (int j = 0; j < 8; ++j) {
    if (j == k) continue;
    const int i = ChildGrid::of(ch, j);
    if (g.known[i]) (g.sign[i] == ref[i] ? agree : disagree)++;
  }
  const int r = ref[ChildGrid::of(ch, k)];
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
