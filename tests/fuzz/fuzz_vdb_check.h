// libFuzzer target: .vdb files through the encoder's grid selection (the
// first float grid, or the one byte 0 names when odd). OpenVDB parses the
// file; isoz must turn whatever it returns, or throws, into an InputError.
// The check itself, shared by the libFuzzer target (fuzz_vdb.cpp) and the
// corpus replay test (replay_corpus_test.cpp).
#pragma once

#include "fuzz_input_support.h"

namespace isoz::fuzz {

inline int vdbTarget(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const bool named = data[0] & 1;
  const std::string path = tempFile("grid.vdb", data + 1, size - 1);
  try {
    isoz::InputOptions o;
    if (named) o.gridName = "ls_sphere";
    encodeInput(isoz::loadInput(path, o));
  } catch (const isoz::InputError&) {}
  return 0;
}

}  // namespace isoz::fuzz
