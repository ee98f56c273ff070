#include "isoz/core/codec/tangent_flags.h"

#include "isoz/core/util/surface_offset.h"

namespace isoz {

bool tangentFlagNeeded(const Vec3& atReference, const Vec3& input, const Vec3& normal, const TangentFlagRule& rule) {
  return distanceAlongNormal(atReference, input, normal) > rule.bound ||
         distanceAlongPlane(atReference, input, normal) > rule.slide;
}

}  // namespace isoz
