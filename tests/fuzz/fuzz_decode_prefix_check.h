// libFuzzer target: the prefix decoder at a cut the input chooses (its first
// four bytes, as a fraction of the rest), and for one input in eight (the cut's
// low bits) the salvaging decoder on the whole, which may decode a dozen
// prefixes. Every input ends in a FormatError or in a watertight mesh.
// The check itself, shared by the libFuzzer target (fuzz_decode_prefix.cpp) and the
// corpus replay test (replay_corpus_test.cpp).
#pragma once

#include <cstring>

#include "fuzz_support.h"

namespace isoz::fuzz {

inline int decodePrefixTarget(const std::uint8_t* data, std::size_t size) {
  if (size < 4) return 0;
  std::uint32_t cut;
  std::memcpy(&cut, data, 4);
  data += 4, size -= 4;
  isoz::DecodeOptions o = fuzzOptions();
  o.allowPrefix = true;
  o.maxBytes = std::size_t(double(cut) / 4294967295.0 * double(size));
  try {
    checkSurface(isoz::decodeSurface(data, size, o), "prefix decode");
  } catch (const isoz::FormatError&) {}
  if ((cut & 7) != 0) return 0;
  try {
    isoz::SalvagedSurface s = isoz::salvageSurface(data, size, fuzzOptions());
    checkSurface(s.surface, "salvage");
  } catch (const isoz::FormatError&) {}
  return 0;
}

}  // namespace isoz::fuzz
