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
//  2. expansion, layer by layer: in pass r (r = 1 .. ceil(halfWidth)) each
//     point not yet settled with a neighbour settled in pass r - 1 (0: step
//     1) tries those neighbours' nearest triangles (nearest bound first;
//     earlier neighbours' were tried in an earlier pass), then walks:
//     while the closest point on its best triangle is on an edge or a
//     vertex, it tries the triangles around that feature (a neighbour's
//     nearest triangle holds the neighbour's foot, up to a voxel and a half
//     along the surface from the point's own). Every point closer than
//     halfWidth is reached (the lattice point nearest its closest surface
//     point is in step 1, at most halfWidth Chebyshev steps away); its
//     distance is exact unless the walk stops on another local minimum (2.5%
//     of the points on a sphere of radius 6 voxels, by 0.04 voxels at worst:
//     tests/input/level_set_band_test.cpp). Each point is worked on once.
// Triangles are bucketed by the block of their box centre. Step 1 takes the
// blocks in 27 phases by block coordinates mod 3, the blocks of a phase in
// parallel: a block's triangles write only it and its neighbours, which no
// other block of its phase touches. A pass of step 2 reads only points
// settled before it and writes only points that were not, so all blocks run
// at once. Both update the arrays in place and, with ties going to the lower
// triangle, the result does not depend on the thread count.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <type_traits>
#include <utility>
#include <vector>

namespace isoz::levelset {

// std::allocator, except that resize() leaves trivial values uninitialised:
// the band's arrays (hundreds of MB at 1024^3) are then first touched by
// the threads that fill them, not zeroed on one thread first.
template <typename T>
struct NoInitAllocator : std::allocator<T> {
  template <typename U>
  struct rebind {
    using other = NoInitAllocator<U>;
  };
  NoInitAllocator() = default;
  template <typename U>
  NoInitAllocator(const NoInitAllocator<U>&) noexcept {}
  template <typename U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

template <typename T>
using NoInitVector = std::vector<T, NoInitAllocator<T>>;

struct NarrowBand {
  static constexpr int kBlockPoints = 512;  // 8^3, x fastest, then y, then z
  std::vector<std::array<std::int32_t, 3>>
      blockOrigins;              // index coordinates of each block's first point, multiples of 8
  NoInitVector<float> distance;  // kBlockPoints per block, in voxels; +inf at points no closer than halfWidth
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

}  // namespace isoz::levelset
