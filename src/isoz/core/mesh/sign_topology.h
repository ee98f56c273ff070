// The topology of the surface, counted from the sign field alone.
//
// An independent check of the Dual Contouring mesh (and a cheap statistic for
// benchmarks): with the convention of cell_sheets.h (inside points
// 6-connected, outside 18-connected, no tunnels in a cell), the surface is
// the boundary of the inside region, so
//
//   chi(surface) = 2 chi(inside),
//   chi(inside)  = chi(cubical complex of the inside points)
//                  + sum over surface cells of (loops - inside corner groups),
//
// where the cubical complex holds the inside points, the unit edges, unit
// squares and unit cubes whose corners are all inside, a cell's inside corner
// groups are joined by its edges, and its loops are its adjacent pairs of
// (inside group, outside group), outside corners being joined by cell edges
// and across ambiguous faces. None of this uses the sheet table, so the
// tests can compare the two.
//
// All functions assume a complete octree whose domain-boundary points are
// outside (what the input side produces).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "isoz/core/octree/sign_octree.h"

namespace isoz {

// Per unit cell, from its corner signs (bit c = corner c, 1 = inside).
int cellInsideGroups(std::uint8_t corners);   // inside corners joined by cell edges
int cellOutsideGroups(std::uint8_t corners);  // outside corners joined by edges and across ambiguous faces
int cellLoopCount(std::uint8_t corners);      // adjacent (inside group, outside group) pairs

// chi(inside), summed over the surface cells only: a cell contributes
// n0/8 - n1/4 + n2/2 - n3 (+ loops - groups if it holds surface), where n_k
// counts its inside k-dimensional faces; homogeneous cells contribute 0, so
// the sum is sparse.
std::int64_t insideEulerCharacteristic(const SignOctree& octree);
// chi(surface) = 2 chi(inside): what V - E + F of the final mesh must be.
inline std::int64_t surfaceEulerCharacteristic(const SignOctree& octree) {
  return 2 * insideEulerCharacteristic(octree);
}

// Every lattice point's sign, densely: (2^L + 1)^3 bytes. For tests on small
// domains and for component counts in benchmarks.
struct SignGrid {
  std::uint32_t n = 0;             // points per axis
  std::vector<std::uint8_t> sign;  // x fastest, 1 = inside
  std::uint8_t at(std::uint32_t x, std::uint32_t y, std::uint32_t z) const {
    return sign[(std::size_t(z) * n + y) * n + x];
  }
};
SignGrid denseSigns(const SignOctree& octree);

// chi(inside) by brute force: counts the points, edges, squares and cubes of
// the complex and visits every cell of the inside bounding box.
std::int64_t insideEulerCharacteristicBruteForce(const SignGrid& grid);

struct SignComponents {
  std::size_t inside = 0;   // 6-connected components of inside points
  std::size_t outside = 0;  // 18-connected components of outside points
  // Connected surfaces: each separates one inside component from one
  // adjacent outside component, and these adjacencies form a tree, so
  // surfaces = inside + outside - 1.
  std::size_t surfaces = 0;
};
SignComponents signComponents(const SignGrid& grid);

// Sum over the surface's components of their genus: (2 surfaces - chi) / 2.
inline std::int64_t totalGenus(std::size_t surfaces, std::int64_t surfaceEuler) {
  return (2 * std::int64_t(surfaces) - surfaceEuler) / 2;
}

}  // namespace isoz
