#include "isoz/core/codec/referenced_normal_rdo.h"

#include "isoz/core/codec/clamped_tangents.h"

namespace isoz {

bool referencedBinsUnclamped(const LocalFrame& frame, const GeometryParams& params, double tx, double ty, int bin) {
  for (int q : {bin - 1, bin, bin + 1}) {
    if (q < 0 || q >= params.binsNormal) continue;
    const Vec3 r{tx, ty, params.dequantize(2, q)};
    if (!(clampIntoCell(frame, r) == frame.toCell(r))) return false;
  }
  return true;
}

}  // namespace isoz
