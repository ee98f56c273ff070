// libFuzzer target: StreamDecoder fed in pieces the input chooses. The first
// byte seeds the piece sizes; current() is asked for after some pieces. Every
// surface it gives is watertight, until a FormatError ends the stream.
// The check itself, shared by the libFuzzer target (fuzz_stream_decoder.cpp) and the
// corpus replay test (replay_corpus_test.cpp).
#pragma once

#include "fuzz_support.h"
#include "isoz/stream_decoder.h"

namespace isoz::fuzz {

inline int streamDecoderTarget(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  std::uint32_t state = data[0] * 2654435761u + 1;
  ++data, --size;
  isoz::StreamDecoder dec(fuzzOptions());
  std::size_t at = 0;
  try {
    while (at < size) {
      state = state * 1664525u + 1013904223u;
      const std::size_t piece = std::min<std::size_t>(size - at, 1 + (state >> 8) % 4096);
      dec.append(data + at, piece);
      at += piece;
      if (((state >> 4) & 3) == 0 || at == size) {
        const isoz::DecodedSurface& s = dec.current();
        if (dec.headerReceived()) checkSurface(s, "stream decoder");
      }
    }
  } catch (const isoz::FormatError&) {}
  return 0;
}

}  // namespace isoz::fuzz
