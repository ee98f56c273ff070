// Triangle-mesh input scan-converted by OpenVDB (tools/MeshToVolume.h, kept
// in this one translation unit). Writing a decoded surface as a level set is
// src/isoz/levelset/.
#include <algorithm>
#include <cmath>
#include <limits>

#include <openvdb/tools/MeshToVolume.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "isoz/input/mesh_input.h"

namespace isoz {
namespace input {

openvdb::math::Transform::Ptr meshTransform(const TriangleSoup& soup, int resolution) {
  openvdb::initialize();
  // Bounding box of the vertices the triangles use (files may carry unreferenced ones).
  openvdb::Vec3d lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  for (const openvdb::Vec3I& t : soup.triangles)
    for (int k = 0; k < 3; ++k) {
      if (t[k] >= soup.points.size()) throw InputError("a mesh face refers to a vertex that does not exist");
      const openvdb::Vec3s& p = soup.points[t[k]];
      for (int a = 0; a < 3; ++a) {
        if (!std::isfinite(p[a])) throw InputError("the mesh has a vertex with a non-finite coordinate");
        lo[a] = std::min(lo[a], double(p[a]));
        hi[a] = std::max(hi[a], double(p[a]));
      }
    }
  return boxTransform(lo, hi, resolution, "mesh");
}

openvdb::math::Transform::Ptr boxTransform(const openvdb::Vec3d& lo, const openvdb::Vec3d& hi, int resolution,
                                           const std::string& what) {
  openvdb::initialize();
  const double longest = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  if (!(longest > 0)) throw InputError("the " + what + " is degenerate: its bounding box has no extent");
  if (!std::isfinite(longest)) throw InputError("the " + what + " spans more than a float can hold");
  const double voxel = longest / (resolution - 2);
  // Index = (world - lo) / voxel + 0.5: the box's corner falls between
  // lattice points, so no vertex sits exactly on one.
  auto xform = openvdb::math::Transform::createLinearTransform(voxel);
  xform->postTranslate(lo - openvdb::Vec3d(0.5 * voxel));
  return xform;
}

openvdb::FloatGrid::Ptr soupToLevelSet(const TriangleSoup& soup, int resolution) {
  const openvdb::math::Transform::Ptr xform = meshTransform(soup, resolution);
  auto grid = openvdb::tools::meshToLevelSet<openvdb::FloatGrid>(*xform, soup.points, soup.triangles, 3.0f);
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  return grid;
}

openvdb::FloatGrid::Ptr soupToUnsignedBand(const TriangleSoup& soup, const openvdb::math::Transform& xform,
                                           float halfWidth) {
  // Index-space points, as meshToVolume takes them.
  std::vector<openvdb::Vec3s> points(soup.points.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 65536),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i)
                        points[i] = openvdb::Vec3s(xform.worldToIndex(soup.points[i]));
                    });
  openvdb::util::NullInterrupter interrupter;
  openvdb::tools::QuadAndTriangleDataAdapter<openvdb::Vec3s, openvdb::Vec3I> mesh(points, soup.triangles);
  return openvdb::tools::meshToVolume<openvdb::FloatGrid>(interrupter, mesh, xform, halfWidth, halfWidth,
                                                          openvdb::tools::UNSIGNED_DISTANCE_FIELD);
}

}  // namespace input
}  // namespace isoz
