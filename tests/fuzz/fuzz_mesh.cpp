// libFuzzer target fuzz_mesh: what it checks is in fuzz_mesh_check.h.
#include "fuzz_mesh_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return isoz::fuzz::meshTarget(data, size);
}
