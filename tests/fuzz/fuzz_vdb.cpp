// libFuzzer target fuzz_vdb: what it checks is in fuzz_vdb_check.h.
#include "fuzz_vdb_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return isoz::fuzz::vdbTarget(data, size);
}
