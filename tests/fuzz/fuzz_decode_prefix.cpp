// libFuzzer target: the prefix decoder at a cut the input chooses (its first
// four bytes, as a fraction of the rest), and for one input in eight (the cut's
// low bits) the salvaging decoder on the whole, which may decode a dozen
// prefixes. Every input ends in a FormatError or in a watertight mesh.
#include <cstring>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 4) return 0;
  std::uint32_t cut;
  std::memcpy(&cut, data, 4);
  data += 4, size -= 4;
  isoz::DecodeOptions o = isoz::fuzz::fuzzOptions();
  o.allowPrefix = true;
  o.maxBytes = std::size_t(double(cut) / 4294967295.0 * double(size));
  try {
    isoz::fuzz::checkSurface(isoz::decodeSurface(data, size, o), "prefix decode");
  } catch (const isoz::FormatError&) {
  }
  if ((cut & 7) != 0) return 0;
  try {
    isoz::SalvagedSurface s = isoz::salvageSurface(data, size, isoz::fuzz::fuzzOptions());
    isoz::fuzz::checkSurface(s.surface, "salvage");
  } catch (const isoz::FormatError&) {
  }
  return 0;
}
