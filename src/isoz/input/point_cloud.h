// A point cloud (a PLY or OBJ with vertices and no faces) to a level set:
// with per-vertex normals, signed by the point winding number
// (point_winding.h) in a band around the points; without, a clear error.
#pragma once

#include <string>

#include "isoz/input.h"
#include "isoz/input/mesh_input.h"

namespace isoz::input {

// `cloud`: readMeshFile's result with no faces. Throws InputError without
// normals (one per vertex) or with too few points.
InputGrid loadPointCloud(const TriangleSoup& cloud, const std::string& path, const InputOptions& options);

}  // namespace isoz::input
