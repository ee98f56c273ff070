#include "isoz/input/grid_transform.h"

#include <cmath>

#include "isoz/input.h"

namespace isoz::input {

// OpenVDB multiplies row vectors: world = (i, j, k, 1) * M, so M's column r
// (rows 0..2) and its translation row 3 give row r of the stream's matrix
// (levelset/vdb_transform.cpp writes it back the same way).
GridTransform gridTransform(const openvdb::GridBase& grid) {
  const openvdb::math::Transform& xf = grid.transform();
  if (!xf.isLinear())
    throw InputError("the grid transform (" + xf.mapType() +
                     ") is not affine; resample the grid to a linear transform");
  const openvdb::math::Mat4d m = xf.baseMap()->getAffineMap()->getMat4();
  GridTransform t;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) t.affine[r * 4 + c] = m(c, r);
    t.affine[r * 4 + 3] = m(3, r);
  }
  for (double v : t.affine)
    if (!std::isfinite(v)) throw InputError("the grid transform has a non-finite entry");
  return t;
}

}  // namespace isoz::input
