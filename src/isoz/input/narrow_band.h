// Unsigned distances from the lattice points near a fine triangle mesh to
// it, in 8^3-point blocks: the narrow band of a level set (decode -o x.vdb).
//
// OpenVDB's meshToLevelSet took 26 s on two threads (48 s of CPU) for the
// dragon decoded at 1024^3, nearly all in its voxelisation and band
// expansion, which flood from every triangle through tree accessors. A full
// decode's triangles are small (a Dual Contouring quad spans the cells
// around one lattice edge), so this does the same two steps with plain
// arrays instead:
//  1. exact: every triangle's distance at the points of its bounding box
//     grown by one voxel (so every point closer than 1 to a triangle gets
//     the exact distance, and each point's nearest triangle so far);
//  2. expansion, as OpenVDB's ExpandNarrowband does it: halfWidth rounds in
//     which each point also tries the nearest triangles of its 26
//     neighbours. Every point closer than halfWidth is reached (the lattice
//     point nearest its closest surface point is in step 1, at most
//     halfWidth Chebyshev steps away); its distance is exact unless its
//     nearest triangle is no neighbour's nearest, which is rare and then
//     off by little.
// Triangles are bucketed by the block of their box centre, each block is
// filled by one thread from its own and its neighbours' buckets, and ties go
// to the lower triangle index, so the result does not depend on the thread
// count.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

namespace isoz::input {

struct NarrowBand {
  static constexpr int kBlockPoints = 512;                // 8^3, x fastest, then y, then z
  std::vector<std::array<std::int32_t, 3>> blockOrigins;  // index coordinates of each block's first point, multiples of 8
  std::vector<float> distance;  // kBlockPoints per block, in voxels; +inf at points no closer than halfWidth
};

// Points and triangles in index space (voxel units). Returns nothing when a
// triangle's bounding box is wider than maxTriangleExtent voxels on some
// axis (a prefix's coarse cells), or lies beyond 2^22 voxels: the caller
// uses OpenVDB's method there. Throws std::invalid_argument for a vertex
// index out of range, a non-finite coordinate, or halfWidth +
// maxTriangleExtent / 2 above 8 (a triangle is bucketed in the block of its
// box centre and must reach no farther than the next block).
std::optional<NarrowBand> narrowBandDistances(const std::vector<std::array<float, 3>>& points,
                                              const std::vector<std::array<std::uint32_t, 3>>& triangles,
                                              float halfWidth, float maxTriangleExtent = 6.0f);

}  // namespace isoz::input
