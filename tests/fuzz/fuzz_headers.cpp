// libFuzzer target fuzz_headers: what it checks is in fuzz_headers_check.h.
#include "fuzz_headers_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return isoz::fuzz::headersTarget(data, size);
}
