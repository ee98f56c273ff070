// OpenVDB's meshToLevelSet of a whole decoded mesh on the stream's lattice:
// what decode -o x.vdb wrote before the band was local (band_grid.h), kept
// here as the reference the local band is compared with.
#pragma once

#include <openvdb/tools/MeshToVolume.h>

#include "isoz/core/format/stream_format.h"
#include "isoz/core/mesh/polygon_mesh.h"
#include "isoz/levelset/vdb_transform.h"

namespace isoz::test {

inline openvdb::FloatGrid::Ptr openvdbLevelSet(const PolygonMesh& mesh, const StreamHeader& header,
                                               float halfWidth = 3) {
  const PolygonMesh tri = triangulated(mesh);
  const openvdb::math::Transform::Ptr xform = levelset::vdbTransform(header.transform);
  std::vector<openvdb::Vec3s> points;
  for (const Vec3& p : tri.positions) points.emplace_back(float(p[0]), float(p[1]), float(p[2]));
  std::vector<openvdb::Vec3I> triangles;
  for (std::size_t f = 0; f < tri.faceCount(); ++f) {
    const std::uint32_t* v = tri.face(f);
    triangles.emplace_back(v[0], v[1], v[2]);
  }
  return openvdb::tools::meshToLevelSet<openvdb::FloatGrid>(*xform, points, triangles, halfWidth);
}

}  // namespace isoz::test
