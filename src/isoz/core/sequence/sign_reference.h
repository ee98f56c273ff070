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

  const SignOctree& frame() const { return *frame_; }

 private:
  const SignOctree* frame_;
  Domain domain_;
  const MotionField* motion_;
};

}  // namespace isoz
