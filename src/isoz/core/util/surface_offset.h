// How far a placed vertex is from its input position, split by the input
// surface's unit normal there: across the surface (what the frame cost
// weighs, core/sequence/frame_cost.h) and along it (what the tangent flags'
// slide rule bounds, core/codec/tangent_flags.h). One definition, so that
// the encoder's flag rule and the cost that judges its candidates agree.
#pragma once

#include <cmath>

#include "isoz/core/util/vec3.h"

namespace isoz {

// A unit normal, or {0, 0, 0} where the input surface gives none.
inline bool noNormal(const Vec3& normal) { return normal[0] == 0 && normal[1] == 0 && normal[2] == 0; }

// |(placed - input) . normal|; without a normal, the whole distance.
inline double distanceAlongNormal(const Vec3& placed, const Vec3& input, const Vec3& normal) {
  const Vec3 e{placed[0] - input[0], placed[1] - input[1], placed[2] - input[2]};
  if (noNormal(normal)) return std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
  return std::fabs(e[0] * normal[0] + e[1] * normal[1] + e[2] * normal[2]);
}

// The length of (placed - input) in the plane normal to `normal`: how far
// the vertex slid along the surface. Without a normal, 0 (the whole
// distance is counted across it).
inline double distanceAlongPlane(const Vec3& placed, const Vec3& input, const Vec3& normal) {
  if (noNormal(normal)) return 0;
  const Vec3 e{placed[0] - input[0], placed[1] - input[1], placed[2] - input[2]};
  const double d = e[0] * normal[0] + e[1] * normal[1] + e[2] * normal[2];
  const Vec3 t{e[0] - d * normal[0], e[1] - d * normal[1], e[2] - d * normal[2]};
  return std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
}

}  // namespace isoz
