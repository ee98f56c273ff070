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

#include <cstdint>

#include "isoz/core/octree/sign_octree.h"
#include "isoz/core/sequence/motion_field.h"

namespace isoz {

class SignReference {
 public:
  // `frame` must be complete and outlive the reference; so must `motion`
  // (the displacement of each block of the frame being coded), when given.
  explicit SignReference(const SignOctree& frame, const MotionField* motion = nullptr)
      : frame_(&frame), domain_(frame.domain()), motion_(motion) {}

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
    return frame_->pointSign(std::uint32_t(x), std::uint32_t(y), std::uint32_t(z)) == 1 ? 1 : 0;
  }

  // sign() at the 27 points (x + a h, y + b h, z + c h), a, b, c in 0..2,
  // into out[a + 3 b + 9 c]. One descent of the frame's octree finds its
  // deepest cell that holds all of them: a leaf answers them all (most do:
  // the frame's surface passes through few of the cells the coder refines),
  // else each point descends on from there, not from the root.
  // `points`: which of the 27 to answer (bit i: point i; the others are left
  // as they are).
  void grid27(std::int64_t x, std::int64_t y, std::int64_t z, std::int64_t h, std::uint8_t out[27],
              std::uint32_t points = (1u << 27) - 1) const {
    std::int64_t p[3] = {x, y, z};
    if (motion_ && motion_->blocksPerAxis > 0) {
      const std::size_t b = motion_->block(x, y, z);
      if (motion_->block(x + 2 * h, y + 2 * h, z + 2 * h) != b) return pointByPoint(x, y, z, h, out, points);
      for (int a = 0; a < 3; ++a) p[a] += motion_->vectors[b][a];
    }
    for (int a = 0; a < 3; ++a) p[a] -= domain_.origin[a];
    const int L = domain_.levels;
    const std::int64_t n = std::int64_t(1) << L;
    for (std::int64_t c : p)
      if (c <= 0 || c + 2 * h >= n) return pointByPoint(x, y, z, h, out, points);  // the boundary: sign() decides
    // The deepest cell holding the box [p, p + 2h]^3.
    int level = 0;
    Key key = packKey(0, 0, 0);
    for (int l = 1; l <= L; ++l) {
      const int shift = L - l;
      std::uint32_t k[3];
      bool inside = true;
      for (int a = 0; a < 3 && inside; ++a) {
        k[a] = std::uint32_t(p[a] >> shift);
        inside = p[a] + 2 * h <= (std::int64_t(k[a]) + 1) << shift;
      }
      if (!inside) break;
      const Key child = packKey(k[0], k[1], k[2]);
      const OctreeCell* cell = frame_->find(l, child);
      if (!cell) break;  // inside a coarser leaf: the cell above says
      level = l, key = child;
      if (cell->state == CellState::Leaf) break;
    }
    descend(level, key, p, h, out, points);
  }

  const SignOctree& frame() const { return *frame_; }

 private:
  void pointByPoint(std::int64_t x, std::int64_t y, std::int64_t z, std::int64_t h, std::uint8_t out[27],
                    std::uint32_t points) const {
    for (std::uint32_t m = points; m; m &= m - 1) {
      const int i = __builtin_ctz(m);
      out[i] = std::uint8_t(sign(x + (i % 3) * h, y + (i / 3 % 3) * h, z + (i / 9) * h));
    }
  }

  // The signs of the 27 lattice points p + (a, b, c) h of the frame, which
  // the level-l cell `key` holds: down through the cells that hold them, a
  // point leaving at a leaf or at a cell it is a corner of. A complete octree
  // has every child of a refined cell.
  void descend(int level, Key key, const std::int64_t p[3], std::int64_t h, std::uint8_t out[27],
               std::uint32_t points) const {
    struct Entry {
      int level;
      Key key;
      std::uint32_t points;  // bit i: point i is still to answer, in this cell
    };
    Entry stack[8 * 21];
    int top = 0;
    stack[top++] = Entry{level, key, points};
    const int L = domain_.levels;
    while (top > 0) {
      const Entry e = stack[--top];
      const OctreeCell* cell = frame_->find(e.level, e.key);
      const int shift = L - e.level;
      const std::int64_t size = std::int64_t(1) << shift, half = size >> 1;
      const std::int64_t o[3] = {std::int64_t(keyX(e.key)) << shift, std::int64_t(keyY(e.key)) << shift,
                                 std::int64_t(keyZ(e.key)) << shift};
      std::uint32_t children[8] = {};
      for (std::uint32_t m = e.points; m; m &= m - 1) {
        const int i = __builtin_ctz(m);
        const std::int64_t r[3] = {p[0] + (i % 3) * h - o[0], p[1] + (i / 3 % 3) * h - o[1], p[2] + (i / 9) * h - o[2]};
        if (!cell) {
          out[i] = 0;  // not a complete octree (cannot happen for a decoded frame)
        } else if ((r[0] == 0 || r[0] == size) && (r[1] == 0 || r[1] == size) && (r[2] == 0 || r[2] == size)) {
          out[i] = std::uint8_t((cell->corners >> ((r[0] ? 1 : 0) | (r[1] ? 2 : 0) | (r[2] ? 4 : 0))) & 1);
        } else if (cell->state != CellState::Refined) {
          out[i] = std::uint8_t(cell->corners & 1);
        } else {
          children[(r[0] >= half) | ((r[1] >= half) << 1) | ((r[2] >= half) << 2)] |= 1u << i;
        }
      }
      for (int c = 0; c < 8; ++c)
        if (children[c])
          stack[top++] = Entry{e.level + 1,
                               packKey(std::uint32_t(keyX(e.key) * 2 + (c & 1)), std::uint32_t(keyY(e.key) * 2 + ((c >> 1) & 1)),
                                       std::uint32_t(keyZ(e.key) * 2 + (c >> 2))),
                               children[c]};
    }
  }

  const SignOctree* frame_;
  Domain domain_;
  const MotionField* motion_;
};

}  // namespace isoz
