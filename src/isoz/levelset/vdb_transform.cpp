#include "isoz/levelset/vdb_transform.h"

#include <cmath>
#include <stdexcept>

namespace isoz::levelset {

// OpenVDB multiplies row vectors: world = (i, j, k, 1) * M, so row r of the
// stream's matrix is M's column r (rows 0..2) and its translation row 3
// (input/grid_transform.cpp reads it back the same way).
openvdb::math::Transform::Ptr vdbTransform(const GridTransform& t) {
  openvdb::math::Mat4d m = openvdb::math::Mat4d::identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m(c, r) = t.affine[r * 4 + c];
    m(3, r) = t.affine[r * 4 + 3];
  }
  const double det = m.getMat3().det();
  if (!std::isfinite(det) || std::fabs(det) < 1e-300) throw std::invalid_argument("the grid transform is singular");
  return openvdb::math::Transform::createLinearTransform(m);
}

}  // namespace isoz::levelset
