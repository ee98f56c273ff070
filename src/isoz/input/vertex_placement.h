// Where the encoder puts each surface vertex, from the input grid's samples.
//
//   Barycenter: the mean of the sheet's edge crossings (linear interpolation
//               of the samples along each sign-changing edge) — for scalar
//               volumes, as the paper does.
//   Qef:        Dual Contouring's point: it minimises the squared distances to
//               the tangent planes at the crossings (normals from the grid's
//               gradient), regularised toward the mass point and kept in its
//               cell, so sharp edges and corners survive — for level sets and
//               other data whose gradient is trustworthy (Hermite data).
#pragma once

#include <string>
#include <vector>

#include "isoz/core/codec/geometry_traversal.h"
#include "isoz/core/util/vec3.h"
#include "isoz/input.h"

namespace isoz {

enum class Placement { Barycenter, Qef };

// The default for an input: Qef for level sets and scan-converted meshes, Barycenter otherwise.
Placement defaultPlacement(const InputGrid& input);
Placement parsePlacement(const std::string& name);  // "barycenter" | "qef"; throws InputError
const char* placementName(Placement placement);

// Positions (lattice coordinates of the octree's domain) of `vertices`, in order.
std::vector<Vec3> placeVertices(const InputGrid& input, const SignOctree& octree,
                                const std::vector<SurfaceVertex>& vertices, Placement placement);

}  // namespace isoz
