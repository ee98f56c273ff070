// Where a sign octree sits in the input grid's index space: what the stream
// header records of it (core/format/stream_format.h) without the octree.
#pragma once

#include <array>
#include <cstdint>

#include "isoz/core/octree/cell_key.h"  // kMaxLevels, the deepest domain

namespace isoz {

struct Domain {
  std::array<std::int32_t, 3> origin{0, 0, 0};  // index coordinate of lattice point (0,0,0)
  int levels = 0;                               // L: N = 2^L + 1 points per axis (1 <= L <= kMaxLevels)

  std::uint32_t cellsPerAxis(int level) const { return std::uint32_t(1) << level; }
  std::uint32_t pointsPerAxis() const { return (std::uint32_t(1) << levels) + 1; }
  bool operator==(const Domain& o) const { return origin == o.origin && levels == o.levels; }
  bool operator!=(const Domain& o) const { return !(*this == o); }
};

}  // namespace isoz
