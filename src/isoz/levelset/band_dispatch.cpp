// narrowBandDistances: the band's builder for the widest instruction set this
// CPU runs (band_code.h).
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

#include "isoz/levelset/band_code.h"
#include "isoz/levelset/band_entries.h"

#if defined(ISOZ_BAND_HAS_X86_64_V3)
#include <cpuid.h>
#endif

namespace isoz::levelset {
namespace {

// x86-64-v3 as band_target_begin.h builds for it, from CPUID (clang 14's
// __builtin_cpu_supports knows neither "x86-64-v3" nor movbe, f16c, lzcnt),
// and the OS's support of the AVX registers (XSAVE enabled, XCR0 saving SSE
// and AVX state).
bool cpuRunsX86_64_v3() {
#if defined(ISOZ_BAND_HAS_X86_64_V3)
  unsigned a = 0, b = 0, c = 0, d = 0;
  if (unsigned(__get_cpuid_max(0, nullptr)) < 7u) return false;
  __cpuid(1, a, b, c, d);
  const bool sse42 = c & (1u << 20), movbe = c & (1u << 22), popcnt = c & (1u << 23), osxsave = c & (1u << 27),
             avx = c & (1u << 28), f16c = c & (1u << 29), fma = c & (1u << 12);
  if (!(sse42 && movbe && popcnt && osxsave && avx && f16c && fma)) return false;
  unsigned xcr0lo = 0, xcr0hi = 0;
  __asm__ volatile("xgetbv" : "=a"(xcr0lo), "=d"(xcr0hi) : "c"(0));
  if ((xcr0lo & 6u) != 6u) return false;  // the OS saves the SSE and AVX registers
  __cpuid_count(7, 0, a, b, c, d);
  const bool bmi1 = b & (1u << 3), avx2 = b & (1u << 5), bmi2 = b & (1u << 8);
  if (!(bmi1 && avx2 && bmi2)) return false;
  if (unsigned(__get_cpuid_max(0x80000000u, nullptr)) < 0x80000001u) return false;
  __cpuid(0x80000001u, a, b, c, d);
  return c & (1u << 5);  // LZCNT (ABM)
#else
  return false;
#endif
}

BandCode chooseBandCode() {
  const char* forced = std::getenv("ISOZ_BAND_CODE");
  if (forced && std::strcmp(forced, "baseline") == 0) return BandCode::baseline;
  return bandCodeRuns(BandCode::x86_64_v3) ? BandCode::x86_64_v3 : BandCode::baseline;
}

}  // namespace

const char* bandCodeName(BandCode code) { return code == BandCode::x86_64_v3 ? "x86-64-v3" : "baseline"; }

bool bandCodeRuns(BandCode code) {
  static const bool v3 = cpuRunsX86_64_v3();
  return code == BandCode::baseline || (code == BandCode::x86_64_v3 && v3);
}

BandCode bandCodeInUse() {
  static const BandCode code = chooseBandCode();
  return code;
}

std::optional<NarrowBand> narrowBandDistancesWith(BandCode code, const std::vector<std::array<float, 3>>& points,
                                                  const std::vector<std::array<std::uint32_t, 3>>& triangles,
                                                  float halfWidth, float maxTriangleExtent, bool sides) {
  if (!bandCodeRuns(code))
    throw std::invalid_argument(std::string("the band's ") + bandCodeName(code) + " code does not run here");
#if defined(ISOZ_BAND_HAS_X86_64_V3)
  if (code == BandCode::x86_64_v3)
    return narrowBandDistancesX86_64_v3(points, triangles, halfWidth, maxTriangleExtent, sides);
#endif
  return narrowBandDistancesBaseline(points, triangles, halfWidth, maxTriangleExtent, sides);
}

std::optional<NarrowBand> narrowBandDistances(const std::vector<std::array<float, 3>>& points,
                                              const std::vector<std::array<std::uint32_t, 3>>& triangles,
                                              float halfWidth, float maxTriangleExtent, bool sides) {
  return narrowBandDistancesWith(bandCodeInUse(), points, triangles, halfWidth, maxTriangleExtent, sides);
}

}  // namespace isoz::levelset
