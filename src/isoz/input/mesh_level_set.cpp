// Everything that needs tools/MeshToVolume.h, kept in this one translation unit.
#include <cmath>
#include <limits>
#include <stdexcept>

#include <openvdb/tools/MeshToVolume.h>

#include "isoz/input/grid_transform.h"
#include "isoz/input/level_set_output.h"
#include "isoz/input/mesh_input.h"

namespace isoz {
namespace input {

openvdb::FloatGrid::Ptr soupToLevelSet(const TriangleSoup& soup, int resolution) {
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
  const double longest = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  if (!(longest > 0)) throw InputError("the mesh is degenerate: its bounding box has no extent");
  const double voxel = longest / (resolution - 2);
  // Index = (world - lo) / voxel + 0.5: the box's corner falls between
  // lattice points, so no vertex sits exactly on one.
  auto xform = openvdb::math::Transform::createLinearTransform(voxel);
  xform->postTranslate(lo - openvdb::Vec3d(0.5 * voxel));
  auto grid = openvdb::tools::meshToLevelSet<openvdb::FloatGrid>(*xform, soup.points, soup.triangles, 3.0f);
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  return grid;
}

}  // namespace input

openvdb::FloatGrid::Ptr levelSetGrid(const PolygonMesh& worldMesh, const StreamHeader& header) {
  openvdb::initialize();
  openvdb::math::Transform::Ptr xform = input::vdbTransform(header.transform);
  // Scan-converting under the stream's own index-to-world map puts the output
  // on the input's voxels: same voxel size, origin and orientation.
  const PolygonMesh tri = triangulated(worldMesh);
  std::vector<openvdb::Vec3s> points;
  points.reserve(tri.positions.size());
  for (const Vec3& p : tri.positions) points.emplace_back(float(p[0]), float(p[1]), float(p[2]));
  std::vector<openvdb::Vec3I> triangles;
  triangles.reserve(tri.faceCount());
  for (std::size_t f = 0; f < tri.faceCount(); ++f) {
    const std::uint32_t* v = tri.face(f);
    triangles.emplace_back(v[0], v[1], v[2]);
  }
  if (triangles.empty()) throw std::invalid_argument("cannot write a level set of a mesh without faces");
  auto grid = openvdb::tools::meshToLevelSet<openvdb::FloatGrid>(*xform, points, triangles, 3.0f);
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  grid->setName(header.gridName.empty() ? std::string("surface") : header.gridName);
  return grid;
}

void writeLevelSetVdb(const PolygonMesh& worldMesh, const StreamHeader& header, const std::string& path) {
  const openvdb::FloatGrid::Ptr grid = levelSetGrid(worldMesh, header);
  try {
    openvdb::io::File file(path);
    file.write(openvdb::GridCPtrVec{grid});
    file.close();
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot write " + path + ": " + e.what());
  }
}

}  // namespace isoz
