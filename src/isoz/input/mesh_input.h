// Triangle meshes (.ply, .obj, .off, .stl, and .gz of those) scan-converted to a level set.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <openvdb/openvdb.h>

#include "isoz/input.h"

namespace isoz::input {

struct TriangleSoup {
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
  std::vector<openvdb::Vec3s> normals;  // per vertex, when the file has them (PLY nx ny nz; OBJ vn, one per v)
  std::size_t fileFaces = 0;            // faces the file lists
  std::size_t rejectedFaces = 0;        // faces OpenMesh refused (invalid or repeated vertex indices): lost
  std::size_t separatedFaces = 0;       // non-manifold faces OpenMesh kept on duplicated vertices: still scan-converted
};

// Reads with OpenMesh into a TriMesh (polygons are fan-triangulated); a .gz
// file is first inflated to a temporary file with the inner extension.
TriangleSoup readMeshFile(const std::string& path);

// Level set (half width 3 voxels) whose voxel size makes the longest side of
// the bounding box of the used vertices span resolution - 2 voxels, so at
// resolution 2^L the inside fits 2^L + 1 points with an outside margin.
openvdb::FloatGrid::Ptr soupToLevelSet(const TriangleSoup& soup, int resolution);

// The index-to-world map soupToLevelSet uses.
openvdb::math::Transform::Ptr meshTransform(const TriangleSoup& soup, int resolution);
// The same map for the box [lo, hi]: its longest side spans resolution - 2
// voxels, its corner falls between lattice points. InputError naming `what`
// ("mesh", "point cloud") for a box without extent or beyond a float's range.
openvdb::math::Transform::Ptr boxTransform(const openvdb::Vec3d& lo, const openvdb::Vec3d& hi, int resolution,
                                           const std::string& what);

// What a mesh or point cloud input becomes once `in.grid` is its level set:
// iso, inside (level-set defaults), source, name (the file's stem, also the
// grid's), and the description `what` followed by the iso and inside.
void finishMeshInput(InputGrid& in, const std::string& path, const InputOptions& options, const std::string& what);

// Unsigned distances (world units) within halfWidth voxels of the triangles:
// meshToVolume with UNSIGNED_DISTANCE_FIELD, no flood fill.
openvdb::FloatGrid::Ptr soupToUnsignedBand(const TriangleSoup& soup, const openvdb::math::Transform& xform,
                                           float halfWidth);

InputGrid loadMesh(const std::string& path, const InputOptions& options);

}  // namespace isoz::input
