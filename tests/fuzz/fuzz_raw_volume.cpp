// libFuzzer target fuzz_raw_volume: what it checks is in fuzz_raw_volume_check.h.
#include "fuzz_raw_volume_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return isoz::fuzz::rawVolumeTarget(data, size);
}
