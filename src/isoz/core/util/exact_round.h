// std::nearbyint of a bounded double, without its library call.
//
// On x86-64's baseline (no SSE4.1 rounding instruction) std::nearbyint is a
// call into libm, and a call clobbers every vector register: a loop that
// rounds (ReferencePlanes' offsets, 18 roundings a vertex) spilled and
// reloaded its doubles around each one. Adding 1.5 * 2^52 moves d to where
// consecutive doubles are whole numbers, so the sum is d rounded to an
// integer, ties to even, in the default rounding mode, which is the mode
// nearbyint rounds in; subtracting it again is exact. Both are single
// IEEE-754 operations that no compiler reassociates without -ffast-math, so
// the encoder and the decoder get the same integers on every platform.
#pragma once

#include <cfloat>
#include <cmath>
#include <cstdint>

namespace isoz {

// Largest |d| roundToInteger takes: below it the sum stays in [2^52, 2^53).
inline constexpr double kRoundToIntegerLimit = 2251799813685248.0;  // 2^51

// std::int64_t(std::nearbyint(d)) for |d| <= kRoundToIntegerLimit (the
// caller bounds d; NaN and larger values give unspecified integers).
inline std::int64_t roundToInteger(double d) {
#if defined(FLT_EVAL_METHOD) && FLT_EVAL_METHOD == 0
  constexpr double kShift = 6755399441055744.0;  // 1.5 * 2^52
  const double shifted = d + kShift;
  return std::int64_t(shifted - kShift);
#else
  // Doubles evaluated in a wider format (x87): the sum would not round to
  // an integer there, so the library call.
  return std::int64_t(std::nearbyint(d));
#endif
}

}  // namespace isoz
