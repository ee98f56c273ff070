// Bricks (format 2): the octree below the brick level B, cut into the
// independent subtrees of the refined level-B cells.
//
// The encoder splits the complete octree into the top (levels 0..B of the
// whole domain) and one SignOctree per brick in the brick's own coordinates:
// local level 0 is the brick cell, local level L - B its unit cells, and its
// Domain origin is the brick cell's minimum corner, so a brick is an octree
// like any other. The decoder joins them back. Within a level, the cells of
// one brick keep their breadth-first order, which is why splitting is a
// stable filter and joining a merge driven by the parents' order: a join of
// a split gives the original octree back, cell for cell.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "isoz/core/octree/sign_octree.h"

namespace isoz {

// The refined level-B cells of `top` (the bricks), in breadth-first order.
std::vector<Key> brickKeys(const SignOctree& top, int brickLevel);

// The domain of the brick whose level-B cell is `key`.
Domain brickDomain(const Domain& whole, int brickLevel, Key key);

// Lattice offset of a brick's local coordinates in the whole octree's
// (brick origin minus the whole domain's origin).
std::array<double, 3> brickOffset(const Domain& whole, const Domain& brick);

// Brick level for a complete octree: the finest level whose refined cells
// hold at least `targetSurfaceCells` surface (unit) cells each on average, or
// 0 (one brick) when even two bricks would be smaller than that.
int chooseBrickLevel(const SignOctree& octree, std::size_t targetSurfaceCells);
// The same rule on counts: refinedCells[l] = refined cells of level l (l = 0..L-1).
int chooseBrickLevel(const std::vector<std::size_t>& refinedCells, std::size_t surfaceCells,
                     std::size_t targetSurfaceCells);

struct BrickSplit {
  int brickLevel = 0;              // B
  SignOctree top;                  // levels 0..B; finer levels empty
  std::vector<Key> keys;           // brickKeys(top, B)
  std::vector<SignOctree> bricks;  // one per key, local coordinates
  // Per finest-level cell of the whole octree: its brick. Empty when the
  // whole finest level is the bricks' finest levels one after another, in
  // brick order (an octree in Morton order: buildSignOctreeBricks).
  std::vector<std::uint32_t> unitCellBrick;
};

// Splits a complete octree (throws std::invalid_argument for B outside 0..L-1).
BrickSplit splitIntoBricks(const SignOctree& octree, int brickLevel);
// The same, consuming the octree: its levels are released as they are split
// (and one brick is the octree itself), so the split never holds two copies.
BrickSplit splitIntoBricks(SignOctree&& octree, int brickLevel);

// Joins the top and the bricks (complete or partly decoded) into the whole
// octree. A refined cell whose children a brick does not hold (yet) stays
// refined without children, which Dual Contouring meshes as a leaf. When
// `unitCellBrick` / `unitCellLocal` are given they receive, per finest-level
// cell of the result, its brick and its position in that brick's finest level.
// The bricks are consumed level by level as they are merged, so the join
// holds little more than the result.
SignOctree joinBricks(const SignOctree& top, int brickLevel, std::vector<SignOctree> bricks,
                      std::vector<std::uint32_t>* unitCellBrick = nullptr,
                      std::vector<std::uint32_t>* unitCellLocal = nullptr);

}  // namespace isoz
