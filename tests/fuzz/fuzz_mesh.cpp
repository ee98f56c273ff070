// libFuzzer target: mesh files through the encoder's mesh path. Byte 0 picks
// the format (PLY, OBJ, OFF, STL); the rest is the file. The file is read,
// scan-converted at resolution 16 and encoded.
#include "fuzz_input_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* ext[] = {".ply", ".obj", ".off", ".stl"};
  const std::string path = isoz::fuzz::tempFile(std::string("mesh") + ext[data[0] & 3], data + 1, size - 1);
  try {
    isoz::InputOptions o;
    o.resolution = 16;
    isoz::fuzz::encodeInput(isoz::loadInput(path, o));
  } catch (const isoz::InputError&) {
  } catch (const isoz::MeshIOError&) {
  }
  return 0;
}
