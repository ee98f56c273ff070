// libFuzzer target fuzz_decode: what it checks is in fuzz_decode_check.h.
#include "fuzz_decode_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return isoz::fuzz::decodeTarget(data, size);
}
