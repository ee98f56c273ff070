#include "isoz/core/codec/clamped_tangents.h"

#include <cmath>

namespace isoz {
namespace {

constexpr double kLow = kCellClampMargin, kHigh = 1 - kCellClampMargin;

bool insideShrunkCell(const Vec3& p) {
  for (int a = 0; a < 3; ++a)
    if (!(p[a] >= kLow && p[a] <= kHigh)) return false;
  return true;
}

}  // namespace

Vec3 clampIntoCell(const LocalFrame& frame, const Vec3& residual) {
  const Vec3 p = frame.toCell(residual);
  if (insideShrunkCell(p)) return p;
  Vec3 out = p;
  // The point of the tangent plane over the sheet's origin: where it lies in
  // the shrunk cell, the vertex slides towards it, as far as the cell's faces
  // allow (the largest s in [0, 1] that keeps base + s (p - base) inside),
  // and its normal coordinate stays the one its bin codes.
  const Vec3 base = frame.toCell({0, 0, residual[2]});
  if (insideShrunkCell(base)) {
    double s = 1;
    for (int a = 0; a < 3; ++a) {
      // p[a] outside and base[a] inside: p[a] - base[a] is not 0.
      if (p[a] > kHigh) s = std::fmin(s, (kHigh - base[a]) / (p[a] - base[a]));
      if (p[a] < kLow) s = std::fmin(s, (kLow - base[a]) / (p[a] - base[a]));
    }
    for (int a = 0; a < 3; ++a) out[a] = base[a] + s * (p[a] - base[a]);
  }
  // Each axis clamped: the rest of the rule where the base lies outside, and
  // a guard against the rounding of the slide (also sends NaN to the low side).
  for (int a = 0; a < 3; ++a) out[a] = !(out[a] >= kLow) ? kLow : (out[a] > kHigh ? kHigh : out[a]);
  return out;
}

int clampedNormalBin(const LocalFrame& frame, const GeometryParams& params, double tx, double ty, int bin,
                     const Vec3& input, const Vec3& normal) {
  const Vec3 r{tx, ty, params.dequantize(2, bin)};
  if (clampIntoCell(frame, r) == frame.toCell(r)) return bin;
  auto offPlane = [&](int q) {
    const Vec3 p = clampIntoCell(frame, {tx, ty, params.dequantize(2, q)});
    return std::fabs(normal[0] * (p[0] - input[0]) + normal[1] * (p[1] - input[1]) + normal[2] * (p[2] - input[2]));
  };
  // The bins in order of their distance from `bin` (a few dozen clamps,
  // for the few vertices the clamp moves): the first within half a bin of
  // the plane (as near as the vertex's own bin would put it), else the
  // nearest to the plane. The nearest to `bin` costs the fewest bits (its
  // context predicts `bin`); the slide along a tangent plane tilted against
  // the surface can move the vertex off it by more than a bin or two.
  const double half = 0.5 * (double(params.hi[2]) - double(params.lo[2])) / params.binsNormal;
  int best = bin;
  double bestOff = offPlane(bin);
  for (int d = 1; d < params.binsNormal && !(bestOff <= half); ++d)
    for (int q : {bin - d, bin + d}) {
      if (q < 0 || q >= params.binsNormal) continue;
      const double off = offPlane(q);
      if (off < bestOff) bestOff = off, best = q;
    }
  return best;
}

}  // namespace isoz
