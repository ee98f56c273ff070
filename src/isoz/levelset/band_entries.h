// The narrow band's builder as compiled per target (narrow_band.cpp, once per
// target; band_dispatch.cpp picks one). Same arguments as narrowBandDistances.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "isoz/levelset/narrow_band.h"

namespace isoz::levelset {

std::optional<NarrowBand> narrowBandDistancesBaseline(const std::vector<std::array<float, 3>>& points,
                                                      const std::vector<std::array<std::uint32_t, 3>>& triangles,
                                                      float halfWidth, float maxTriangleExtent, bool sides);
#if defined(ISOZ_BAND_HAS_X86_64_V3)
std::optional<NarrowBand> narrowBandDistancesX86_64_v3(const std::vector<std::array<float, 3>>& points,
                                                       const std::vector<std::array<std::uint32_t, 3>>& triangles,
                                                       float halfWidth, float maxTriangleExtent, bool sides);
#endif

}  // namespace isoz::levelset
