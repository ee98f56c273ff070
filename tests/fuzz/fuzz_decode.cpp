// libFuzzer target: the strict decoder (decodeSurface of a whole stream).
// Every input ends in a FormatError or in a closed manifold mesh.
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    isoz::fuzz::checkSurface(isoz::decodeSurface(data, size, isoz::fuzz::fuzzOptions()), "strict decode");
  } catch (const isoz::FormatError&) {
  }
  return 0;
}
