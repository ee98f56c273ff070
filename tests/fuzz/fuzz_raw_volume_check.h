// libFuzzer target: raw volumes. Byte 0 picks the sample type, bytes 1..3 the
// dimensions (1..32), bytes 4..7 the iso value; the rest are the samples, in
// a file whose name carries the size and type (as users name them), so the
// name parser, the size checks and the slab reader all see the input. A
// second part fuzzes the file-name parser on its own.
// The check itself, shared by the libFuzzer target (fuzz_raw_volume.cpp) and the
// corpus replay test (replay_corpus_test.cpp).
#pragma once

#include <cstring>

#include "fuzz_input_support.h"
#include "isoz/input/raw_volume.h"

namespace isoz::fuzz {

inline int rawVolumeTarget(const std::uint8_t* data, std::size_t size) {
  if (size < 8) return 0;
  static const char* types[] = {"uint8", "int16le", "uint16", "float32", "u8", "f32", "int8", "double"};
  const std::string type = types[data[0] & 7];
  const int dims[3] = {1 + data[1] % 32, 1 + data[2] % 32, 1 + data[3] % 32};
  float iso;
  std::memcpy(&iso, data + 4, 4);
  const std::string name = "v_" + std::to_string(dims[0]) + "x" + std::to_string(dims[1]) + "x" +
                           std::to_string(dims[2]) + "_" + type + ".raw";
  // The name parser on arbitrary text (the input's bytes after the header).
  const std::string text(reinterpret_cast<const char*>(data + 8), std::min<std::size_t>(size - 8, 64));
  isoz::input::parseRawDims(text);
  isoz::input::parseRawType(text);
  const std::string path = tempFile(name, data + 8, size - 8);
  try {
    isoz::InputOptions o;
    o.iso = iso;
    encodeInput(isoz::loadInput(path, o));
  } catch (const isoz::InputError&) {}
  return 0;
}

}  // namespace isoz::fuzz
