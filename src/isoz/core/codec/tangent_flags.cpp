#include "isoz/core/codec/tangent_flags.h"

#include <cmath>

namespace isoz {

bool tangentFlagNeeded(const Vec3& atReference, const Vec3& input, const Vec3& normal, double bound) {
  const Vec3 e{atReference[0] - input[0], atReference[1] - input[1], atReference[2] - input[2]};
  const bool none = normal[0] == 0 && normal[1] == 0 && normal[2] == 0;
  const double along = none ? std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2])
                            : std::fabs(e[0] * normal[0] + e[1] * normal[1] + e[2] * normal[2]);
  return along > bound;
}

}  // namespace isoz
