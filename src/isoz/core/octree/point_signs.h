// The inside lattice points of an octree, as a SparseBitGrid.
//
// SignOctree::pointSign descends the octree with a hash look-up per level;
// an inter frame asks the previous frame's sign at up to 27 points for every
// cell it codes, and that descent dominated a sequence's decode
// (docs/notes/2026-12-24-figures-from-comments.md).
//
// Each point's sign is that of the deepest non-refined cell holding it in its
// half-open extent [origin, origin + size)^3: a leaf's corners all agree
// except at the unit level, whose cells hold exactly their corner 0. Points
// that a refined cell's missing children would hold (an incomplete octree)
// are outside.
#pragma once

#include <array>
#include <cstdint>

#include "isoz/core/octree/sign_octree.h"
#include "isoz/core/util/lattice_bits.h"
#include "isoz/core/util/sparse_bit_grid.h"

namespace isoz {

SparseBitGrid insidePoints(const SignOctree& octree);
// The same points in LatticeBits' `layout` (dense bits written directly, not
// through a SparseBitGrid).
LatticeBits insideLattice(const SignOctree& octree, LatticeBits::Layout layout = LatticeBits::Layout::Auto);

// Adds the inside points of `octree` (a brick, say), moved by `offset`
// lattice points, to `out`, which must hold them (coordinates below 2^levels).
// Bricks' half-open extents do not overlap, so the top of an octree and
// its bricks together give insidePoints of the whole.
void addInsidePoints(const SignOctree& octree, const std::array<std::uint32_t, 3>& offset, SparseBitGrid& out);

}  // namespace isoz
