// An exact signed distance function (world units) sampled into a level set
// of half width 3 voxels: every voxel of the box signed (no flood fill to
// trust), then, unless asked not to, pruned to tiles.
#pragma once

#include <cmath>

#include <openvdb/openvdb.h>
#include <openvdb/tools/Prune.h>

namespace isoz::test {

template <typename Sdf>
openvdb::FloatGrid::Ptr sampledLevelSet(const Sdf& sdf, double voxel, const openvdb::CoordBBox& box,
                                        bool prune = true) {
  const float w = float(3 * voxel);
  openvdb::FloatGrid::Ptr g = openvdb::FloatGrid::create(w);
  g->setTransform(openvdb::math::Transform::createLinearTransform(voxel));
  g->setGridClass(openvdb::GRID_LEVEL_SET);
  auto acc = g->getAccessor();
  for (auto it = box.begin(); it; ++it) {
    const float d = float(sdf(g->transform().indexToWorld(*it)));
    if (std::fabs(d) < w)
      acc.setValue(*it, d);
    else
      acc.setValueOff(*it, d < 0 ? -w : w);
  }
  if (prune) openvdb::tools::pruneLevelSet(g->tree());
  return g;
}

}  // namespace isoz::test
