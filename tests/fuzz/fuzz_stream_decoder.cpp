// libFuzzer target fuzz_stream_decoder: what it checks is in fuzz_stream_decoder_check.h.
#include "fuzz_stream_decoder_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return isoz::fuzz::streamDecoderTarget(data, size);
}
