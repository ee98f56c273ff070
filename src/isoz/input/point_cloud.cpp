#include "isoz/input/point_cloud.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include "isoz/input/mesh_classify.h"
#include "isoz/input/mesh_coverage.h"
#include "isoz/input/path_util.h"
#include "isoz/input/point_winding.h"
#include "isoz/input/winding_sign.h"

namespace isoz::input {
namespace {

constexpr float kBandHalfWidth = 3.0f;  // voxels, as the meshes' band
constexpr int kNeighbours = 20;         // k of the k-nearest-neighbour areas
constexpr std::size_t kMinPoints = 4;
// Winding-number terms a band voxel may cost: a query near a dense cloud
// opens every leaf within twice its radius (a sphere of a million points at
// 256 takes about 150 a voxel), more than a mesh's 100.
constexpr std::size_t kTermsPerVoxel = 1000;

std::size_t bandVoxels(const openvdb::FloatGrid& band) {
  std::size_t n = 0;
  for (auto leaf = band.tree().cbeginLeaf(); leaf; ++leaf) n += leaf->onVoxelCount();
  return n;
}

// As meshTransform, over every point.
openvdb::math::Transform::Ptr cloudTransform(const TriangleSoup& cloud, int resolution) {
  openvdb::Vec3d lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  for (const openvdb::Vec3s& p : cloud.points)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], double(p[a])), hi[a] = std::max(hi[a], double(p[a]));
  return boxTransform(lo, hi, resolution, "point cloud");
}

// Distance (world units) to the nearest point at every voxel within
// kBandHalfWidth voxels of a point; background kBandHalfWidth voxels.
openvdb::FloatGrid::Ptr nearestPointBand(const std::vector<std::array<float, 3>>& indexPoints, double voxel) {
  const float background = float(kBandHalfWidth * voxel);
  openvdb::FloatGrid::Ptr band = openvdb::FloatGrid::create(background);
  openvdb::FloatGrid::Accessor acc = band->getAccessor();
  const int reach = int(std::ceil(kBandHalfWidth));
  for (const auto& p : indexPoints) {
    const openvdb::Coord c(int(std::lround(p[0])), int(std::lround(p[1])), int(std::lround(p[2])));
    for (int x = -reach; x <= reach; ++x)
      for (int y = -reach; y <= reach; ++y)
        for (int z = -reach; z <= reach; ++z) {
          const openvdb::Coord v = c + openvdb::Coord(x, y, z);
          const double dx = v.x() - double(p[0]), dy = v.y() - double(p[1]), dz = v.z() - double(p[2]);
          const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
          if (d >= kBandHalfWidth) continue;
          const float world = float(d * voxel);
          if (!acc.isValueOn(v) || world < acc.getValue(v)) acc.setValueOn(v, world);
        }
  }
  return band;
}

}  // namespace

InputGrid loadPointCloud(const TriangleSoup& cloud, const std::string& path, const InputOptions& options) {
  const std::string name = std::filesystem::path(path).filename().string();
  if (cloud.points.empty()) throw InputError("the mesh " + name + " has no vertices and no faces");
  if (cloud.normals.size() != cloud.points.size())
    throw InputError("the mesh " + name + " is a point cloud without normals (" + withThousands(cloud.points.size()) +
                     " vertices, no faces): isoz needs per-point normals (nx, ny, nz in a PLY; in an OBJ one 'vn' line "
                     "per 'v' line) to find its inside");
  if (cloud.points.size() < kMinPoints)
    throw InputError("the point cloud " + name + " has " + std::to_string(cloud.points.size()) +
                     " points: too few to bound a volume");
  const openvdb::math::Transform::Ptr xform = cloudTransform(cloud, options.resolution);
  const double voxel = xform->voxelSize()[0];
  std::vector<std::array<float, 3>> points(cloud.points.size()), normals(cloud.points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const openvdb::Vec3d q = xform->worldToIndex(openvdb::Vec3d(cloud.points[i]));
    points[i] = {float(q[0]), float(q[1]), float(q[2])};
    normals[i] = {cloud.normals[i][0], cloud.normals[i][1], cloud.normals[i][2]};
  }
  // Index space throughout: areas in voxels^2, queries at lattice points.
  const PointWinding winding(points, normals, pointAreas(points, kNeighbours));
  openvdb::FloatGrid::Ptr band = nearestPointBand(points, voxel);
  band->setTransform(xform->copy());
  WindingSignStats stats;
  InputGrid in;
  in.grid = signByPointWinding(*band, winding, &stats,
                               std::max<std::size_t>(std::size_t(1e8), kTermsPerVoxel * bandVoxels(*band)));
  const std::string cls = "mesh: point cloud (" + withThousands(cloud.points.size()) + " points with normals): ";
  if (!in.grid)
    throw InputError("the point cloud " + name + " is too costly to sign by winding number (more than " +
                     withThousands(stats.work) + " terms for " + withThousands(stats.bandVoxels) + " band voxels)");
  if (!stats.anyInside())
    throw InputError(
        "the point cloud " + name +
        " encloses no volume (no point has winding number >= 0.5): are its normals those of a closed surface?");
  in.grid->setGridClass(openvdb::GRID_LEVEL_SET);
  in.notes.push_back(cls + "signed by point winding number" +
                     (options.sign == MeshSign::Closed || options.sign == MeshSign::Shell
                          ? std::string(" (--sign is for meshes with faces: not used)")
                          : std::string()));
  std::ostringstream s;
  s << "point cloud " << name << ", " << cloud.points.size() << " points with normals, scan-converted at resolution "
    << options.resolution << " (voxel size " << voxel << ")";
  finishMeshInput(in, path, options, s.str());
  return in;
}

}  // namespace isoz::input
