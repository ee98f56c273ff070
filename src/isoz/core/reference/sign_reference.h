// The previous frame of a sequence, as an inter frame's contexts see it.
//
// An inter frame (docs/FORMAT.md, "Sequences") codes its octree bits in
// contexts that also hold the previous decoded frame's sign at the same
// index-space point. Frames need not share a domain (a moving shape's box
// moves): only the index space, i.e. the transform, is common, and a point
// outside the previous frame's domain is outside, as it is in that frame.
// The octree is lossless, so the encoder's reference (the previous input
// octree) is exactly the decoder's (the previous decoded one).
#pragma once

#include <array>
#include <cstdint>

#include "isoz/core/octree/point_signs.h"
#include "isoz/core/octree/sign_octree.h"
#include "isoz/core/reference/motion_field.h"
#include "isoz/core/util/lattice_bits.h"

namespace isoz {

class SignReference {
 public:
  // Holds the signs of `frame`, which must be complete; `motion` (the
  // displacement of each block of the frame being coded), when given, must
  // outlive the reference.
  // `layout`: LatticeBits' (Auto: dense bits up to 512^3 where the frame has cells enough).
  explicit SignReference(const SignOctree& frame, const MotionField* motion = nullptr,
                         LatticeBits::Layout layout = LatticeBits::Layout::Auto)
      : signs_(insideLattice(frame, layout)), domain_(frame.domain()), motion_(motion) {}

  // The motion to apply from now on (null: none); the encoder estimates it
  // against this same reference first.
  void setMotion(const MotionField* motion) { motion_ = motion; }
  const MotionField* motion() const { return motion_; }

  // 1 inside, 0 outside: the frame's sign at index-space point (x, y, z)
  // moved by the point's block displacement.
  int sign(std::int64_t x, std::int64_t y, std::int64_t z) const {
    const std::int64_t n = std::int64_t(1) << domain_.levels;
    if (motion_) {
      const std::array<int, 3> v = motion_->at(x, y, z);
      x += v[0], y += v[1], z += v[2];
    }
    x -= domain_.origin[0], y -= domain_.origin[1], z -= domain_.origin[2];
    // The domain boundary is outside in every stream.
    if (x <= 0 || y <= 0 || z <= 0 || x >= n || y >= n || z >= n) return 0;
    return signs_.test(std::uint32_t(x), std::uint32_t(y), std::uint32_t(z)) ? 1 : 0;
  }

  // sign() at the 27 points (x + a h, y + b h, z + c h), a, b, c in 0..2,
  // as bit a + 3 b + 9 c of the result, for the points in `points` (bit i:
  // point i; the others are 0). One block's displacement moves them all
  // unless they straddle blocks. A mask, so that the sign contexts count
  // agreeing corners with popcounts (octree_contexts.h).
  std::uint32_t inside27(std::int64_t x, std::int64_t y, std::int64_t z, std::int64_t h,
                         std::uint32_t points = (1u << 27) - 1) const {
    std::int64_t p[3] = {x, y, z};
    if (motion_ && motion_->blocksPerAxis > 0) {
      const std::size_t b = motion_->block(x, y, z);
      if (motion_->block(x + 2 * h, y + 2 * h, z + 2 * h) != b) return pointByPoint(x, y, z, h, points);
      for (int a = 0; a < 3; ++a) p[a] += motion_->vectors[b][a];
    }
    for (int a = 0; a < 3; ++a) p[a] -= domain_.origin[a];
    const std::int64_t n = std::int64_t(1) << domain_.levels;
    for (std::int64_t c : p)
      if (c <= 0 || c + 2 * h >= n) return pointByPoint(x, y, z, h, points);  // the boundary: sign() decides
    const std::uint32_t q[3] = {std::uint32_t(p[0]), std::uint32_t(p[1]), std::uint32_t(p[2])};
    return signs_.grid27(q, std::uint32_t(h), points);
  }

  // inside27 as bytes: out[i] for each point i in `points` (the others are
  // left as they are).
  void grid27(std::int64_t x, std::int64_t y, std::int64_t z, std::int64_t h, std::uint8_t out[27],
              std::uint32_t points = (1u << 27) - 1) const {
    const std::uint32_t in = inside27(x, y, z, h, points);
    for (std::uint32_t m = points; m; m &= m - 1) {
      const int i = __builtin_ctz(m);
      out[i] = std::uint8_t((in >> i) & 1);
    }
  }

 private:
  // inside27 for boxes that straddle motion blocks or the domain's edge (a
  // third of the finest cells' boxes at 16-voxel blocks). Along each axis
  // the box's three points fall in one or two blocks (three where h is a
  // block or more): so the points split into at most 27 (mostly 2 or 4)
  // groups that one block vector moves, and each group inside the domain is
  // one grid27 of the bits, restricted to its points; a group at the
  // domain's edge goes point by point.
  std::uint32_t pointByPoint(std::int64_t x, std::int64_t y, std::int64_t z, std::int64_t h,
                             std::uint32_t points) const {
    const std::int64_t p[3] = {x, y, z};
    if (!motion_ || motion_->blocksPerAxis <= 0) return onePointAtATime(p, h, points, {0, 0, 0});
    // The 27 points by their coordinate index k along each axis (point i =
    // k0 + 3 k1 + 9 k2): bit masks of the points with k_a = k.
    static constexpr std::uint32_t kAlong[3][3] = {{0x1249249u, 0x2492492u, 0x4924924u},
                                                   {0x01c0e07u, 0x0e07038u, 0x70381c0u},
                                                   {0x00001ffu, 0x003fe00u, 0x7fc0000u}};
    const std::size_t nb = std::size_t(motion_->blocksPerAxis);
    const std::size_t stride[3] = {1, nb, nb * nb};
    // Per axis: its groups of points in one block (k runs in order, so a
    // block's points are consecutive), each group's block offset and mask.
    int groups[3] = {0, 0, 0};
    std::size_t block[3][3] = {};
    std::uint32_t mask[3][3] = {};
    for (int a = 0; a < 3; ++a)
      for (int k = 0; k < 3; ++k) {
        std::int64_t b = (p[a] + k * h - motion_->origin[std::size_t(a)]) >> motion_->blockLog2;
        b = b < 0 ? 0 : (b >= std::int64_t(nb) ? std::int64_t(nb) - 1 : b);
        const std::size_t offset = std::size_t(b) * stride[a];
        if (groups[a] == 0 || block[a][groups[a] - 1] != offset) block[a][groups[a]++] = offset;
        mask[a][groups[a] - 1] |= kAlong[a][k];
      }
    const std::int64_t n = std::int64_t(1) << domain_.levels;
    std::uint32_t out = 0;
    for (int g2 = 0; g2 < groups[2]; ++g2)
      for (int g1 = 0; g1 < groups[1]; ++g1)
        for (int g0 = 0; g0 < groups[0]; ++g0) {
          const std::uint32_t asked = points & mask[0][g0] & mask[1][g1] & mask[2][g2];
          if (!asked) continue;
          const std::array<std::int8_t, 3>& v = motion_->vectors[block[0][g0] + block[1][g1] + block[2][g2]];
          std::int64_t q[3];
          bool within = true;
          for (int a = 0; a < 3; ++a) {
            q[a] = p[a] + std::int64_t(v[std::size_t(a)]) - domain_.origin[a];
            within = within && q[a] > 0 && q[a] + 2 * h < n;
          }
          if (!within) {
            out |= onePointAtATime(p, h, asked, v);
            continue;
          }
          const std::uint32_t c[3] = {std::uint32_t(q[0]), std::uint32_t(q[1]), std::uint32_t(q[2])};
          out |= signs_.grid27(c, std::uint32_t(h), asked);
        }
    return out;
  }
  // sign() at each point asked of the box at p, all moved by v, as a mask.
  std::uint32_t onePointAtATime(const std::int64_t (&p)[3], std::int64_t h, std::uint32_t points,
                                const std::array<std::int8_t, 3>& v) const {
    const std::int64_t n = std::int64_t(1) << domain_.levels;
    std::uint32_t out = 0;
    for (std::uint32_t m = points; m; m &= m - 1) {
      const int i = __builtin_ctz(m);
      const int k[3] = {i % 3, i / 3 % 3, i / 9};
      std::int64_t q[3];
      for (int a = 0; a < 3; ++a) q[a] = p[a] + k[a] * h - domain_.origin[a] + std::int64_t(v[std::size_t(a)]);
      // The domain boundary is outside in every stream.
      const bool inside = q[0] > 0 && q[1] > 0 && q[2] > 0 && q[0] < n && q[1] < n && q[2] < n &&
                          signs_.test(std::uint32_t(q[0]), std::uint32_t(q[1]), std::uint32_t(q[2]));
      out |= std::uint32_t(inside) << i;
    }
    return out;
  }

  LatticeBits signs_;  // the frame's inside points
  Domain domain_;
  const MotionField* motion_;
};

}  // namespace isoz
