// libFuzzer target: mesh files through the encoder's mesh path. Byte 0 picks
// the format (mod 5: PLY, OBJ, OFF, STL, or a gzipped OFF); the rest is the file. The file is read,
// scan-converted at resolution 16 and encoded.
// The check itself, shared by the libFuzzer target (fuzz_mesh.cpp) and the
// corpus replay test (replay_corpus_test.cpp).
#pragma once

#include "fuzz_input_support.h"

namespace isoz::fuzz {

inline int meshTarget(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* ext[] = {".ply", ".obj", ".off", ".stl", ".off.gz"};
  const std::string path = tempFile(std::string("mesh") + ext[data[0] % 5], data + 1, size - 1);
  try {
    isoz::InputOptions o;
    o.resolution = 16;
    encodeInput(isoz::loadInput(path, o));
  } catch (const isoz::InputError&) {
  } catch (const isoz::MeshIOError&) {}
  return 0;
}

}  // namespace isoz::fuzz
