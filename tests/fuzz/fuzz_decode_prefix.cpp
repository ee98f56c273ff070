// libFuzzer target fuzz_decode_prefix: what it checks is in fuzz_decode_prefix_check.h.
#include "fuzz_decode_prefix_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return isoz::fuzz::decodePrefixTarget(data, size);
}
