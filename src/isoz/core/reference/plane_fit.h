// The normal of the least-squares plane through a few points: the encoder's
// estimate of the true surface's normal at a vertex, from the vertex and its
// face neighbours' input positions (reference tangents, geometry_coding.cpp).
#pragma once

#include <cstddef>

#include "isoz/core/util/vec3.h"

namespace isoz {

// Unit normal of the plane through points[0..count) (count >= 3), or
// {0, 0, 0} when they are too few or collinear. Encoder only: the decoder
// never needs it, so its floating point need not match anyone's.
Vec3 fittedPlaneNormal(const Vec3* points, std::size_t count);

}  // namespace isoz
