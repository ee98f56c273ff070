// libFuzzer target fuzz_sequence: what it checks is in fuzz_sequence_check.h.
#include "fuzz_sequence_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return isoz::fuzz::sequenceTarget(data, size);
}
