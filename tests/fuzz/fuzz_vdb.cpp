// libFuzzer target: .vdb files through the encoder's grid selection (the
// first float grid, or the one byte 0 names when odd). OpenVDB parses the
// file; isoz must turn whatever it returns, or throws, into an InputError.
#include "fuzz_input_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const bool named = data[0] & 1;
  const std::string path = isoz::fuzz::tempFile("grid.vdb", data + 1, size - 1);
  try {
    isoz::InputOptions o;
    if (named) o.gridName = "ls_sphere";
    isoz::fuzz::encodeInput(isoz::loadInput(path, o));
  } catch (const isoz::InputError&) {
  }
  return 0;
}
