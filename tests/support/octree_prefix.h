// Test support: what a cut stream's octree must be against the whole one.
#pragma once

#include <catch2/catch.hpp>

#include "isoz/core/octree/sign_octree.h"

namespace isoz::test {

// Every cell a prefix decoded (`part`) is a cell of the full octree, with the
// same corners, and any state it settled (not Pending) is the full one's.
inline void requireCellsOfFull(const SignOctree& part, const SignOctree& full) {
  for (int l = 0; l <= full.depth(); ++l)
    for (const OctreeCell& c : part.level(l).cells()) {
      const OctreeCell* f = full.find(l, c.key);
      REQUIRE(f);
      REQUIRE(f->corners == c.corners);
      if (c.state != CellState::Pending) REQUIRE(f->state == c.state);
    }
}

}  // namespace isoz::test
