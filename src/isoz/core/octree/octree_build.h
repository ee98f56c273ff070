// Builds the complete sign octree from the surface cells and a sign oracle.
//
// The input side (OpenVDB) finds the inhomogeneous unit cells and answers
// corner-sign queries; this file only knows the octree's shape, so it stays
// free of OpenVDB. A cell is refined exactly when it contains a surface cell,
// because all points of a cell share one sign iff none of its unit cells is
// inhomogeneous.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "isoz/core/octree/bricks.h"
#include "isoz/core/octree/sign_octree.h"

namespace isoz {

// Answers the corner signs of many cells of one level at once, so an
// implementation can spread the work over threads.
class CornerSignSource {
 public:
  virtual ~CornerSignSource() = default;
  // out[i] = corner signs (bit c = corner c, 1 = inside) of cell cells[i] at `level`.
  // buildSignOctreeBricks calls it from several threads at once.
  virtual void cornerSigns(const Domain& domain, int level, const Key* cells, std::size_t count,
                           std::uint8_t* out) const = 0;
};

// `surfaceCells`: keys (finest level) of every unit cell whose corners disagree.
// Throws std::invalid_argument if the source contradicts them.
SignOctree buildSignOctree(const Domain& domain, std::vector<Key> surfaceCells, const CornerSignSource& source);

// Where the bricks are cut (EncodeOptions::brickLevel and brickSurfaceCells).
struct BrickChoice {
  int level = -1;                // >= 0: this level (at most L - 1); -1: chooseBrickLevel's rule
  std::size_t surfaceCells = 0;  // the rule's target
  int threads = 0;               // bricks built at once (0: all cores)
};

// The same octree made as its top and bricks, never whole: what
// splitIntoBricks(buildSignOctree(...), B) gives, with B as encodeStream
// would choose it (`choice`) and an empty unitCellBrick (the bricks' unit
// cells are the whole level's in brick order). Bricks are built in parallel,
// so `source` must answer from several threads at once. The encoder's form
// at scale: the whole octree and its bricks are never held together.
BrickSplit buildSignOctreeBricks(const Domain& domain, std::vector<Key> surfaceCells, const CornerSignSource& source,
                                 const BrickChoice& choice);

}  // namespace isoz
