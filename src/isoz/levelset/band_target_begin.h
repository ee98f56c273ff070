// Opens the region of narrow_band.cpp that is compiled per target (no
// include guard: narrow_band.cpp includes it once, after all its headers,
// and band_target_end.h closes it). Built with ISOZ_BAND_TARGET_X86_64_V3,
// every function defined in the region gets the x86-64-v3 instruction set
// (AVX2, FMA, BMI1/2, LZCNT, MOVBE, F16C) and the entry point its own name.
//
// A function attribute and not -march for the file: the headers' inline
// functions and the templates instantiated from them (std::vector, std::sort,
// TBB) are defined before the region, so they stay baseline code. Built with
// -march, their out-of-line copies would be AVX code that the linker may
// keep for the whole program (one copy of each), which an older CPU cannot
// run. Baseline callees are still inlined into the region's functions
// (their instruction set is a subset), and then compiled for v3 there.
//
// The band must not depend on the CPU: the file is compiled with
// -ffp-contract=off (src/isoz/levelset/CMakeLists.txt), so that no a * b + c
// becomes an FMA, which rounds once where the baseline rounds twice.
#if defined(ISOZ_BAND_TARGET_X86_64_V3)
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx,avx2,fma,bmi,bmi2,lzcnt,movbe,f16c,popcnt,sse4.2"))), \
                             apply_to = function)
#elif defined(__GNUC__)
// The instruction sets only, not arch=: GCC does not inline a callee built
// for another arch (std::min, the vectors' operator[] would stay calls).
#pragma GCC push_options
#pragma GCC target("avx,avx2,fma,bmi,bmi2,lzcnt,movbe,f16c,popcnt,sse4.2")
#else
#error "ISOZ_BAND_TARGET_X86_64_V3 needs clang or GCC"
#endif
#define ISOZ_BAND_ENTRY narrowBandDistancesX86_64_v3
#else
#define ISOZ_BAND_ENTRY narrowBandDistancesBaseline
#endif
