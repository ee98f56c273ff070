// Which machine code computes the narrow band (narrow_band.cpp). The band's
// builder is compiled once for baseline x86-64 and, on x86-64 builds, once
// more for x86-64-v3 (AVX2, BMI2; see band_target_begin.h); the widest one
// this CPU runs is picked once, at the first band. Both give the same band
// bit for bit (no FMA contraction in that file), so a .vdb does not depend
// on the CPU that wrote it. ISOZ_BAND_CODE=baseline in the environment forces
// the baseline code (an A/B of whole processes; the tests compare the two in
// one process through narrowBandDistancesWith).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "isoz/levelset/narrow_band.h"

namespace isoz::levelset {

enum class BandCode { baseline, x86_64_v3 };

// "baseline", "x86-64-v3".
const char* bandCodeName(BandCode code);
// Whether this build has the code and this CPU (and its OS) runs it.
bool bandCodeRuns(BandCode code);
// The code narrowBandDistances uses: the widest that runs, or baseline when
// ISOZ_BAND_CODE=baseline. Chosen once per process.
BandCode bandCodeInUse();
// narrowBandDistances with the given code; throws std::invalid_argument if
// it does not run here.
std::optional<NarrowBand> narrowBandDistancesWith(BandCode code, const std::vector<std::array<float, 3>>& points,
                                                  const std::vector<std::array<std::uint32_t, 3>>& triangles,
                                                  float halfWidth, float maxTriangleExtent = 6.0f, bool sides = false);

}  // namespace isoz::levelset
