// A set of lattice points of a 2^L cube for look-up, in the layout its size
// affords: dense bits (DenseBitVolume, one word read a question) up to
// DenseBitVolume::kMaxLevels, a SparseBitGrid (memory that follows the set's
// boundary) above. The two answer every question alike; the inter frame
// references (core/reference) ask through this.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "isoz/core/util/dense_bit_volume.h"
#include "isoz/core/util/sparse_bit_grid.h"

namespace isoz {

class LatticeBits {
 public:
  enum class Layout { Auto, Sparse };  // Sparse: whatever the size (tests compare the two)

  LatticeBits() = default;
  // An empty set of the points with coordinates in [0, 2^levels). Auto:
  // dense bits when the cube is at most 2^kMaxLevels a side and `cells`, the
  // cells the caller will set the points of (an octree's, a frame's
  // vertices), are at least 1/1024 of the cube's points: clearing the bits
  // then costs at most 128 bytes a cell, so a small frame (or a hostile
  // stream's) in a large domain costs what its cells cost.
  explicit LatticeBits(int levels, Layout layout = Layout::Auto, std::size_t cells = SIZE_MAX)
      : useDense_(layout == Layout::Auto && levels <= DenseBitVolume::kMaxLevels &&
                  cells >= (std::size_t(1) << (3 * levels)) / 1024) {
    if (useDense_)
      denseBits_ = DenseBitVolume(levels);
    else
      sparseBits_ = SparseBitGrid(levels);
  }
  bool dense() const { return useDense_; }

  void set(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
    if (useDense_)
      denseBits_.set(x, y, z);
    else
      sparseBits_.set(x, y, z);
  }
  // Adds the aligned cube [o, o + size)^3 (size a power of two), clipped
  // to the lattice.
  void fill(const std::uint32_t o[3], std::uint32_t size) {
    if (!useDense_) return sparseBits_.fill(o, size);
    const std::uint32_t n = denseBits_.side();
    if (o[0] >= n || o[1] >= n || o[2] >= n) return;
    if (size == 1) return denseBits_.set(o[0], o[1], o[2]);  // most cells are the finest level's (insideLattice)
    const std::uint32_t end[3] = {std::min(n, o[0] + size), std::min(n, o[1] + size), std::min(n, o[2] + size)};
    for (std::uint32_t z = o[2]; z < end[2]; ++z)
      for (std::uint32_t y = o[1]; y < end[1]; ++y) denseBits_.setRun(o[0], end[0], y, z);
  }
  bool test(std::uint32_t x, std::uint32_t y, std::uint32_t z) const {
    return useDense_ ? denseBits_.test(x, y, z) : sparseBits_.test(x, y, z);
  }
  std::uint32_t grid27(const std::uint32_t p[3], std::uint32_t h, std::uint32_t points = (1u << 27) - 1) const {
    return useDense_ ? denseBits_.grid27(p, h, points) : sparseBits_.grid27(p, h, points);
  }
  // rank(): a numbering of the points 0..count-1 (each layout its own
  // order), after finishRanks(); -1 for a point not in the set.
  void finishRanks() {
    if (useDense_)
      denseBits_.finishRanks();
    else
      sparseBits_.finishRanks();
  }
  std::int64_t rank(std::uint32_t x, std::uint32_t y, std::uint32_t z) const {
    return useDense_ ? denseBits_.rank(x, y, z) : sparseBits_.rank(x, y, z);
  }

 private:
  bool useDense_ = false;
  DenseBitVolume denseBits_;
  SparseBitGrid sparseBits_;
};

}  // namespace isoz
