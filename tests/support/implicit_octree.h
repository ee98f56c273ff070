// Test support: a sign octree built by brute force from an implicit shape.
//
// Independent of the OpenVDB builder on purpose: it visits every unit cell of
// a small domain, so it can serve as the reference the sparse builder is
// checked against.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "isoz/core/octree/octree_build.h"

namespace isoz::test {

// inside(x, y, z) on lattice coordinates in [0, 2^levels]. Points on the
// domain boundary are forced outside, as the codec requires.
using InsideFn = std::function<bool(int, int, int)>;

class ImplicitSignSource : public CornerSignSource {
 public:
  ImplicitSignSource(int levels, InsideFn inside) : n_(1 << levels), inside_(std::move(inside)) {}
  bool sign(int x, int y, int z) const {
    if (x <= 0 || y <= 0 || z <= 0 || x >= n_ || y >= n_ || z >= n_) return false;
    return inside_(x, y, z);
  }
  void cornerSigns(const Domain& d, int level, const Key* cells, std::size_t count, std::uint8_t* out) const override {
    const int s = 1 << (d.levels - level);
    for (std::size_t i = 0; i < count; ++i) {
      std::uint8_t m = 0;
      for (int c = 0; c < 8; ++c)
        m |= std::uint8_t(sign((int(keyX(cells[i])) + cornerDx(c)) * s, (int(keyY(cells[i])) + cornerDy(c)) * s,
                               (int(keyZ(cells[i])) + cornerDz(c)) * s))
             << c;
      out[i] = m;
    }
  }
  std::vector<Key> surfaceCells() const {
    std::vector<Key> keys;
    for (int z = 0; z < n_; ++z)
      for (int y = 0; y < n_; ++y)
        for (int x = 0; x < n_; ++x) {
          int count = 0;
          for (int c = 0; c < 8; ++c) count += sign(x + cornerDx(c), y + cornerDy(c), z + cornerDz(c));
          if (count != 0 && count != 8) keys.push_back(packKey(x, y, z));
        }
    return keys;
  }

 private:
  int n_;
  InsideFn inside_;
};

inline SignOctree implicitOctree(int levels, InsideFn inside) {
  Domain d;
  d.levels = levels;
  ImplicitSignSource src(levels, std::move(inside));
  return buildSignOctree(d, src.surfaceCells(), src);
}

}  // namespace isoz::test
