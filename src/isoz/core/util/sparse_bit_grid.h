// A sparse set of lattice points of a 2^L cube, for direct look-up.
//
// The layout OpenVDB uses for its trees, as bits: 8^3-bit leaves under
// internal nodes of 8^3 child codes, so a look-up is a few array reads and
// memory follows the set's boundary, not the volume (a child wholly in or
// wholly out of the set is one code, not a node). The sequence coder asks the
// previous frame's signs, and which cells held its vertices, at every cell it
// codes; an octree descent with a hash look-up per level dominated its decode
// (docs/notes/2026-12-24-figures-from-comments.md).
//
// SparseBitPlanes<P> holds P sets over one tree (P bits a point, as OpenVDB's
// value and active masks share a leaf): the octree traversal asks two sets at
// the same points (sent inside / sent outside; under a leaf / under an inside
// leaf), and one descent for both was cheaper than two. SparseBitGrid is the
// one-set grid.
//
// rank() numbers the set's points (leaf by leaf, in the order the leaves were
// made, x fastest within a leaf), so a caller can keep one value per point in
// a plain array; it needs finishRanks() after the last set() and is defined
// only for one-set grids built point by point (no fill()).
#pragma once

#include <array>
#include <cstdint>
#include <type_traits>
#include <vector>

namespace isoz {

template <int P>
class SparseBitPlanes {
  static_assert(P == 1 || P == 2, "one or two sets");

 public:
  // One mask a set for grid27 and set27 (a plain mask for one set).
  using Masks = std::conditional_t<P == 1, std::uint32_t, std::array<std::uint32_t, P>>;
  static constexpr std::uint32_t kAllPlanes = (1u << P) - 1;

  SparseBitPlanes() : SparseBitPlanes(1) {}
  // Points with coordinates in [0, 2^levels), levels in 1..21.
  explicit SparseBitPlanes(int levels);

  // Adds one point to the sets of `planes` (bit k: set k); adds the aligned
  // cube [o, o + size)^3 (size a power of two).
  void set(std::uint32_t x, std::uint32_t y, std::uint32_t z, std::uint32_t planes = 1) {
    const std::uint32_t o[3] = {x, y, z};
    fill(o, 1, planes);
  }
  void fill(const std::uint32_t o[3], std::uint32_t size, std::uint32_t planes = 1);
  // set() at the points of grid27's 27 (same numbering) whose bit is set in
  // `points` (for set k: points[k]), with one descent per leaf they meet.
  void set27(const std::uint32_t p[3], std::uint32_t h, const Masks& points);

  // Which sets hold (x, y, z) (bit k: set k)? Coordinates in [0, 2^levels).
  std::uint32_t sets(std::uint32_t x, std::uint32_t y, std::uint32_t z) const {
    std::uint32_t code = kFirstChild;
    for (int d = 0; d < nodeLevels_; ++d) {
      code = nodes_[std::size_t(code - kFirstChild) * 512 + childIndex(x, y, z, shift(d))];
      if (code < kFirstChild) return code;
    }
    return leafBits(code, childIndex(x, y, z, 0));
  }
  // Is (x, y, z) in the (first) set?
  bool test(std::uint32_t x, std::uint32_t y, std::uint32_t z) const { return sets(x, y, z) & 1; }
  // test() at the 8^3 points (x + a, y + b, z + c), a, b, c in 0..7, as
  // bits[c] bit 8 b + a (the layout of the grid's own leaves), for any
  // corner: points outside [0, 2^levels) are not in the set. One descent
  // and 8 word reads when the corner is a multiple of 8, else one descent
  // for each of the (up to 8) leaves the box meets and shifted rows: what
  // signs a whole 8^3 block of a level set at once (band_grid.cpp).
  void testBlock8(std::int64_t x, std::int64_t y, std::int64_t z, std::uint64_t bits[8]) const;

  // test() at the 27 points p + (a, b, c) h, a, b, c in 0..2, as bit
  // a + 3 b + 9 c of the result (of set k: result[k]), for the points whose
  // bit is set in `points` (the others are 0). The box [p, p + 2h]^3 must lie
  // in [0, 2^levels). The descent is shared while the box stays in one child,
  // and most boxes end in a uniform child or a single leaf.
  Masks grid27(const std::uint32_t p[3], std::uint32_t h, std::uint32_t points = (1u << 27) - 1) const;

  // Numbers the points (see above; one set only).
  void finishRanks();
  // The number of (x, y, z), or -1 when it is not in the set.
  std::int64_t rank(std::uint32_t x, std::uint32_t y, std::uint32_t z) const;

 private:
  // Codes: below kFirstChild a uniform child (bit k: all of it in set k,
  // else none of it); kFirstChild + i the i-th node (or leaf, below the last
  // node level).
  static constexpr std::uint32_t kFirstChild = 1u << P;
  static constexpr std::size_t kLeafWords = 8 * P;  // set k: words 8k..8k+7 (512 bits, x fastest, word = z)

  // Bit shift of the child units of a node at node level d.
  int shift(int d) const { return 3 * (nodeLevels_ - d); }
  static std::uint32_t childIndex(std::uint32_t x, std::uint32_t y, std::uint32_t z, int s) {
    return ((x >> s) & 7) | (((y >> s) & 7) << 3) | (((z >> s) & 7) << 6);
  }
  std::uint32_t leafBits(std::uint32_t code, std::uint32_t b) const {
    const std::uint64_t* leaf = &leaves_[std::size_t(code - kFirstChild) * kLeafWords + (b >> 6)];
    std::uint32_t out = 0;
    for (int k = 0; k < P; ++k) out |= std::uint32_t((leaf[8 * k] >> (b & 63)) & 1) << k;
    return out;
  }
  // The code in `slot` of a node at node level d, made a node (or leaf) if
  // it was uniform: the new child starts as that uniform code said.
  std::uint32_t childOf(std::size_t slot, int d);
  // Sets every point under the node or leaf `code` (at node level d) in the
  // sets of `planes`.
  void fillAll(std::uint32_t code, int d, std::uint32_t planes);
  // The leaf of (x, y, z), made if missing, or null when its region is all
  // in the sets of `planes` already.
  std::uint64_t* leafToSet(std::uint32_t x, std::uint32_t y, std::uint32_t z, std::uint32_t planes);
  // grid27 with h = 1 from the node `code` at node level d, whose children
  // the box spans: row by row.
  Masks rows27(std::uint32_t code, int d, const std::uint32_t p[3], std::uint32_t points) const;
  // The leaf code holding (x, y, z), or a uniform code, from the node with
  // this code at node level d on.
  std::uint32_t leafFrom(std::uint32_t code, int d, std::uint32_t x, std::uint32_t y, std::uint32_t z) const;

  // The words of the first set's 8^3 leaf at this (multiple of 8) corner,
  // all ones or zeros where the region is uniform or outside the grid.
  void leafWords(std::int64_t x, std::int64_t y, std::int64_t z, std::uint64_t words[8]) const;

  std::int64_t side_ = 2;                // 2^levels: coordinates in [0, side_)
  int nodeLevels_ = 0;                   // internal node levels above the leaves; the root covers 2^(3 nodeLevels_ + 3)
  std::vector<std::uint32_t> nodes_;     // 512 child codes per node, node 0 the root
  std::vector<std::uint64_t> leaves_;    // kLeafWords words per 8^3-point leaf
  std::vector<std::uint32_t> leafRank_;  // finishRanks(): points in the leaves before each
};

using SparseBitGrid = SparseBitPlanes<1>;

extern template class SparseBitPlanes<1>;
extern template class SparseBitPlanes<2>;

}  // namespace isoz
