// A sparse set of lattice points of a 2^L cube, for direct look-up.
//
// The layout OpenVDB uses for its trees, as bits: 8^3-bit leaves under
// internal nodes of 8^3 child codes, so a look-up is a few array reads and
// memory follows the set's boundary, not the volume (a child wholly in or
// wholly out of the set is one code, not a node). The sequence coder asks the
// previous frame's signs, and which cells held its vertices, at every cell it
// codes; an octree descent with a hash look-up per level was a quarter of its
// decode time.
//
// rank() numbers the set's points (leaf by leaf, in the order the leaves were
// made, x fastest within a leaf), so a caller can keep one value per point in
// a plain array; it needs finishRanks() after the last set() and is defined
// only for sets built point by point (no fill()).
#pragma once

#include <cstdint>
#include <vector>

namespace isoz {

class SparseBitGrid {
 public:
  SparseBitGrid() : SparseBitGrid(1) {}
  // Points with coordinates in [0, 2^levels), levels in 1..21.
  explicit SparseBitGrid(int levels);

  // Adds one point; adds the aligned cube [o, o + size)^3 (size a power of two).
  void set(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
    const std::uint32_t o[3] = {x, y, z};
    fill(o, 1);
  }
  void fill(const std::uint32_t o[3], std::uint32_t size);
  // set() at the points of grid27's 27 (same numbering) whose bit is set in
  // `points`, with one descent per leaf they meet.
  void set27(const std::uint32_t p[3], std::uint32_t h, std::uint32_t points);

  // Is (x, y, z) in the set? Coordinates in [0, 2^levels).
  bool test(std::uint32_t x, std::uint32_t y, std::uint32_t z) const { return testFrom(kFirstChild, 0, x, y, z); }

  // test() at the 27 points p + (a, b, c) h, a, b, c in 0..2, as bit
  // a + 3 b + 9 c of the result, for the points whose bit is set in `points`
  // (the others are 0). The box [p, p + 2h]^3 must lie in [0, 2^levels). The
  // descent is shared while the box stays in one child, and most boxes end in
  // a uniform child or a single leaf.
  std::uint32_t grid27(const std::uint32_t p[3], std::uint32_t h, std::uint32_t points = (1u << 27) - 1) const;

  // Numbers the points (see above).
  void finishRanks();
  // The number of (x, y, z), or -1 when it is not in the set.
  std::int64_t rank(std::uint32_t x, std::uint32_t y, std::uint32_t z) const;

 private:
  // Codes: 0 none of the child, 1 all of it, kFirstChild + i the i-th node
  // (or leaf, below the last node level).
  static constexpr std::uint32_t kFirstChild = 2;

  // Bit shift of the child units of a node at node level d.
  int shift(int d) const { return 3 * (nodeLevels_ - d); }
  static std::uint32_t childIndex(std::uint32_t x, std::uint32_t y, std::uint32_t z, int s) {
    return ((x >> s) & 7) | (((y >> s) & 7) << 3) | (((z >> s) & 7) << 6);
  }
  bool leafBit(std::uint32_t code, std::uint32_t x, std::uint32_t y, std::uint32_t z) const {
    const std::uint32_t b = childIndex(x, y, z, 0);
    return (leaves_[std::size_t(code - kFirstChild) * 8 + (b >> 6)] >> (b & 63)) & 1;
  }
  // test() from the node with this code at node level d on.
  bool testFrom(std::uint32_t code, int d, std::uint32_t x, std::uint32_t y, std::uint32_t z) const {
    for (; d < nodeLevels_; ++d) {
      code = nodes_[std::size_t(code - kFirstChild) * 512 + childIndex(x, y, z, shift(d))];
      if (code < kFirstChild) return code != 0;
    }
    return leafBit(code, x, y, z);
  }
  // The code in `slot` of a node at node level d: the child node or leaf,
  // made (empty) if the slot held 0. Not for a slot that holds 1.
  std::uint32_t childOf(std::size_t slot, int d);
  // The leaf of (x, y, z), made if missing, or null when its region is all
  // in the set already.
  std::uint64_t* leafToSet(std::uint32_t x, std::uint32_t y, std::uint32_t z);
  // The leaf code holding (x, y, z), or 0/1 for a uniform child, from the
  // node with this code at node level d on.
  std::uint32_t leafFrom(std::uint32_t code, int d, std::uint32_t x, std::uint32_t y, std::uint32_t z) const;

  int nodeLevels_ = 0;                  // internal node levels above the leaves; the root covers 2^(3 nodeLevels_ + 3)
  std::vector<std::uint32_t> nodes_;    // 512 child codes per node, node 0 the root
  std::vector<std::uint64_t> leaves_;   // 8 words (512 bits, x fastest, word = z) per 8^3-point leaf
  std::vector<std::uint32_t> leafRank_; // finishRanks(): points in the leaves before each
};

}  // namespace isoz
