// A set of lattice points of a 2^L cube for look-up, in the layout its size
// affords: dense bits (DenseBitVolume, one word read a question) up to
// DenseBitVolume::kMaxLevels, a SparseBitGrid (memory that follows the set's
// boundary) above. The two answer every question alike; the inter frame
// references (core/reference) ask through this.
#pragma once

#include <cstdint>
#include <utility>

#include "isoz/core/util/dense_bit_volume.h"
#include "isoz/core/util/sparse_bit_grid.h"

namespace isoz {

class LatticeBits {
 public:
  enum class Layout { Auto, Sparse };  // Sparse: whatever the size (tests compare the two)

  LatticeBits() = default;
  // An empty set of the points with coordinates in [0, 2^levels).
  explicit LatticeBits(int levels, Layout layout = Layout::Auto)
      : useDense_(layout == Layout::Auto && levels <= DenseBitVolume::kMaxLevels) {
    if (useDense_)
      denseBits_ = DenseBitVolume(levels);
    else
      sparseBits_ = SparseBitGrid(levels);
  }
  // The points of `grid`, of a 2^levels cube.
  LatticeBits(SparseBitGrid&& grid, int levels, Layout layout = Layout::Auto)
      : useDense_(layout == Layout::Auto && levels <= DenseBitVolume::kMaxLevels) {
    if (!useDense_) {
      sparseBits_ = std::move(grid);
      return;
    }
    denseBits_ = DenseBitVolume(levels);
    const std::uint32_t n = denseBits_.side();
    grid.forEachPart(
        [&](const std::uint32_t o[3], std::uint32_t size) {
          if (o[0] >= n || o[1] >= n || o[2] >= n) return;
          const std::uint32_t end[3] = {std::min(n, o[0] + size), std::min(n, o[1] + size), std::min(n, o[2] + size)};
          for (std::uint32_t z = o[2]; z < end[2]; ++z)
            for (std::uint32_t y = o[1]; y < end[1]; ++y) denseBits_.setRun(o[0], end[0], y, z);
        },
        [&](const std::uint32_t o[3], const std::uint64_t* words) {
          if (o[0] >= n || o[1] >= n || o[2] >= n) return;
          // A leaf reaches past the cube only where the cube is smaller than 8.
          const std::uint64_t keep = n < 8 ? (std::uint64_t(1) << n) - 1 : 0xff;
          for (std::uint32_t z = 0; z < 8 && o[2] + z < n; ++z)
            for (std::uint32_t y = 0; y < 8 && o[1] + y < n; ++y) {
              const std::uint64_t bits = (words[z] >> (8 * y)) & keep;
              if (bits) denseBits_.setByte(o[0], o[1] + y, o[2] + z, bits);
            }
        });
  }

  bool dense() const { return useDense_; }

  void set(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
    if (useDense_)
      denseBits_.set(x, y, z);
    else
      sparseBits_.set(x, y, z);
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
