// encode_vdb IN.vdb OUT.isoz: what `isoz encode IN.vdb -o OUT.isoz` writes,
// through the library's entry point (encode.h), and the stream's fields as
// `isoz info --json` names them (isoz_report).
#include <cstdio>
#include <fstream>

#include "isoz/encode.h"
#include "isoz/report/stream_report.h"

int main(int argc, char** argv) {
  if (argc != 3) return 2;
  try {
    isoz::InputGrid grid = isoz::loadInput(argv[1]);
    const isoz::EncodedInput out = isoz::encodeInput(grid, {});
    std::ofstream(argv[2], std::ios::binary)
        .write(reinterpret_cast<const char*>(out.bytes.data()), std::streamsize(out.bytes.size()));
    const nlohmann::json fields = isoz::report::toJson({out.header, out.stats, out.meshVertices});
    std::printf("%zu bytes, %s bits/vertex\n", out.bytes.size(), fields["bits_per_vertex"]["total"].dump().c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "encode_vdb: %s\n", e.what());
    return 1;
  }
  return 0;
}
