// Unsigned distances from the lattice points near a fine triangle mesh to
// it, in 8^3-point blocks: the narrow band of a level set (decode -o x.vdb).
//
// OpenVDB's meshToLevelSet took 26 s on two threads (48 s of CPU) for the
// dragon decoded at 1024^3, nearly all in its voxelisation and band
// expansion, which flood from every triangle through tree accessors. Here
// every point's distance is found where its nearest point on the surface
// is: inside a triangle, inside an edge or at a vertex. The points nearest
// to a feature lie in its region (Mauch's characteristics, 2000): a
// triangle's prism (the points whose projection falls inside it), an edge's
// wedge (beyond each of the edge's triangles, between their normals) or a
// vertex's cone (opposite every edge from it). Each region, cut at the half
// width, is scanned column by column (region_scan.h) and each of its
// points takes the feature's distance if nearer than what it has. The least
// over all regions is the exact distance (to float rounding) at every point
// closer than halfWidth, and +inf elsewhere. On a smooth surface the wedges
// and cones are thin, so a band point is visited about 1.4 times (the
// dragon at 1024: 15.7 M visits for 10.8 M band points).
// Triangles are bucketed by the block of their box centre; a triangle scans
// its prism and the edges and vertices it is the lowest-numbered triangle
// of, all within halfWidth of it, so it writes only its block and that
// block's neighbours. The blocks are taken by super-blocks of 4^3 blocks, in
// 8 phases by the super-blocks' coordinate parities, the super-blocks of a
// phase in parallel and each one's blocks in order (memory order); every
// value is a minimum, so the result does not depend on the thread count.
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
  // With sides asked for, as distance: 1 where the point is behind its
  // nearest feature (dot(p - q, pseudo-normal) < 0, q its nearest point),
  // else 0. The pseudo-normal is a triangle's normal, the sum of an edge's
  // triangles' normals, or a vertex's angle-weighted sum (Baerentzen and
  // Aanaes, "Signed distance computation using the angle weighted
  // pseudonormal", 2005): on a closed 2-manifold whose triangles turn
  // counter-clockwise seen from outside, 1 is exactly inside. Empty otherwise.
  NoInitVector<std::uint8_t> behind;
};

// Points and triangles in index space (voxel units). Returns nothing when a
// triangle's bounding box is wider than maxTriangleExtent voxels on some
// axis (a prefix's coarse cells), or lies beyond 2^22 voxels: the caller
// uses OpenVDB's method there. Throws std::invalid_argument for a vertex
// index out of range, a non-finite coordinate, or halfWidth +
// maxTriangleExtent / 2 above 8 (a triangle is bucketed in the block of its
// box centre and must reach no farther than the next block). With
// `sides`, NarrowBand::behind too.
std::optional<NarrowBand> narrowBandDistances(const std::vector<std::array<float, 3>>& points,
                                              const std::vector<std::array<std::uint32_t, 3>>& triangles,
                                              float halfWidth, float maxTriangleExtent = 6.0f, bool sides = false);

}  // namespace isoz::levelset
