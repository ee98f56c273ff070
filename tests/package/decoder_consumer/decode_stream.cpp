// decode_stream FILE.isoz [BYTES]: the mesh of the stream (or of its first BYTES bytes).
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <vector>

#include "isoz/decoder.h"
#include "isoz/stream_decoder.h"

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  std::ifstream f(argv[1], std::ios::binary);
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  isoz::DecodeOptions options;
  if (argc > 2) options.maxBytes = std::strtoull(argv[2], nullptr, 10);
  const isoz::DecodedSurface s = isoz::decodeSurface(bytes.data(), bytes.size(), options);
  // The progressive decoder, fed in two halves, ends at the same surface.
  isoz::StreamDecoder progressive;
  progressive.append(bytes.data(), bytes.size() / 2);
  progressive.append(bytes.data() + bytes.size() / 2, bytes.size() - bytes.size() / 2);
  const bool same = argc > 2 || progressive.current().mesh.positions == s.mesh.positions;
  std::printf("vertices %zu faces %zu complete %d same %d\n", s.mesh.vertexCount(), s.mesh.faceCount(),
              int(s.decoded.complete), int(same));
  return same ? 0 : 1;
}
