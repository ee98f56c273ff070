// Closes band_target_begin.h's region.
#if defined(ISOZ_BAND_TARGET_X86_64_V3)
#if defined(__clang__)
#pragma clang attribute pop
#elif defined(__GNUC__)
#pragma GCC pop_options
#endif
#endif
#undef ISOZ_BAND_ENTRY
