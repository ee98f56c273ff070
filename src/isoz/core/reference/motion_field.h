// Block motion for inter frames: where, in the previous frame, to look.
//
// A deforming surface moves many voxels between frames (the Enright test at
// 256^3 with 60 frames a period: up to 16 voxels), so the previous frame's sign
// at the same point says little near the surface. As in video coding, the
// encoder finds for each block of the frame (2^blockLog2 index units a side)
// the displacement that best aligns the previous frame's surface with this
// one's, and sends it; the contexts then see the previous frame's sign at the
// point plus its block's displacement.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "isoz/core/octree/sign_octree.h"

namespace isoz {

class SignReference;

struct MotionField {
  static constexpr int kMaxDisplacement = 63;  // index units, per axis

  int blockLog2 = 0;
  std::array<std::int32_t, 3> origin{0, 0, 0};      // index coordinate where block (0, 0, 0) starts
  int blocksPerAxis = 0;                            // 0: no motion (every displacement zero)
  std::vector<std::array<std::int8_t, 3>> vectors;  // x fastest

  // The blocks that cover a frame's domain (every displacement zero).
  static MotionField forDomain(const Domain& domain, int blockLog2);

  // The block of index point (x, y, z) (points beyond the blocks use the
  // nearest one); only when blocksPerAxis > 0.
  std::size_t block(std::int64_t x, std::int64_t y, std::int64_t z) const {
    const std::int64_t p[3] = {x - origin[0], y - origin[1], z - origin[2]};
    std::size_t i = 0;
    for (int a = 2; a >= 0; --a) {
      std::int64_t b = p[a] >> blockLog2;
      b = b < 0 ? 0 : (b >= blocksPerAxis ? blocksPerAxis - 1 : b);
      i = i * std::size_t(blocksPerAxis) + std::size_t(b);
    }
    return i;
  }
  std::array<int, 3> at(std::int64_t x, std::int64_t y, std::int64_t z) const {
    if (blocksPerAxis == 0) return {0, 0, 0};
    const auto& v = vectors[block(x, y, z)];
    return {v[0], v[1], v[2]};
  }
  bool operator==(const MotionField& o) const {
    return blockLog2 == o.blockLog2 && origin == o.origin && blocksPerAxis == o.blocksPerAxis && vectors == o.vectors;
  }
};

// The block size an encoder uses for a depth-L frame: about 16 index units,
// and never more than 33 blocks a side (bounded work for any frame).
int motionBlockLog2(int levels);

// Encoder: the displacement of every block of `current` that holds surface
// cells, by a search (coarse blocks first, then their children) that
// minimises the sign mismatches between current and displaced reference at
// corners of the block's surface cells. Blocks without surface take their
// neighbours' prediction (free to code). `reference` must have no motion.
MotionField estimateMotion(const SignOctree& current, const SignReference& reference, int blockLog2, int threads = 0);

// The field as bytes (u8 blockLog2, then range-coded displacements), and back
// (a frame without motion sends no bytes at all: the container's motion
// length is 0)
// for a frame of this domain. decodeMotion throws FormatError for bytes no
// encoder writes (a block size out of range, a displacement beyond
// kMaxDisplacement, bytes that end early).
std::vector<std::uint8_t> encodeMotion(const MotionField& field);
MotionField decodeMotion(const std::uint8_t* data, std::size_t size, const Domain& domain);

}  // namespace isoz
