// libFuzzer target: the sequence decoder (container, block motion, inter
// frames), strict and, for inputs whose first byte is odd, as a prefix. Every
// frame decodes to a closed manifold (a cut last frame to a watertight mesh),
// or the input ends in one FormatError.
// The check itself, shared by the libFuzzer target (fuzz_sequence.cpp) and the
// corpus replay test (replay_corpus_test.cpp).
#pragma once

#include "fuzz_support.h"
#include "isoz/sequence.h"

namespace isoz::fuzz {

inline int sequenceTarget(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  isoz::DecodeOptions o = fuzzOptions();
  // A frame of at most 1,024 vertices, twice the largest seed's (480): the
  // seeds are made small because an execution costs the surfaces it decodes
  // (docs/notes/2026-12-24-sequence-fuzz-speed.md), and a mutant that grows
  // a frame a few times over still meets the decoder's vertex limit (both
  // its per-level and its final count), which 8,192 left out of reach.
  o.maxVertices = 1024;
  o.allowPrefix = data[0] & 1;
  data += 1, size -= 1;
  try {
    isoz::SequenceDecoder dec(data, size, o);
    for (std::size_t k = 0; k < dec.frameCount() && k < 16; ++k) checkSurface(dec.frame(k), "sequence frame");
  } catch (const isoz::FormatError&) {}
  return 0;
}

}  // namespace isoz::fuzz
