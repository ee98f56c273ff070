// One decoder, two machines: the same C++ decode loop compiled natively
// (isoz_bench_decode_loop, full build) and to WebAssembly (isoz_decode_loop.js,
// web/CMakeLists.txt, run by Node), so that benchmarks/wasm.sh compares like
// with like, in paired runs:
//
//   decode_loop FILE [RUNS] [BYTES]
//
// Decodes FILE (or its first BYTES bytes, a prefix) RUNS times (default 5) on
// one thread, as the browser does (web/src/isoz_wasm.cpp: isoz::decodeSurface,
// then the draw arrays of draw_surface.h), after one warm-up decode that is not
// counted. Prints one line:
//   decode_ms=MEDIAN draw_ms=MEDIAN vertices=V faces=F bytes=B runs=RUNS
// decode = decodeSurface (octree, geometry, Dual Contouring: what
// `isoz decode` reports as "decode + mesh"); draw = triangles, normals and
// float arrays for drawing. Exit 1 with `isoz: error: ...` on a bad stream.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include "draw_surface.h"
#include "isoz/decoder.h"

namespace {

std::vector<std::uint8_t> readFile(const char* path) {
  std::FILE* f = std::fopen(path, "rb");
  if (!f) throw std::runtime_error(std::string("cannot open ") + path);
  std::vector<std::uint8_t> bytes;
  std::uint8_t buf[1 << 16];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) bytes.insert(bytes.end(), buf, buf + n);
  std::fclose(f);
  return bytes;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double msSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argc > 4) {
    std::fprintf(stderr, "usage: decode_loop FILE [RUNS] [BYTES]\n");
    return 2;
  }
  try {
    const std::vector<std::uint8_t> bytes = readFile(argv[1]);
    const int runs = argc > 2 ? std::max(1, std::atoi(argv[2])) : 5;
    isoz::DecodeOptions options;
    options.threads = 1;
    std::size_t used = bytes.size();
    if (argc > 3 && std::strtoull(argv[3], nullptr, 10) < bytes.size()) {
      used = std::strtoull(argv[3], nullptr, 10);
      options.maxBytes = used;
      options.allowPrefix = true;
    }
    std::vector<double> decodeMs, drawMs;
    isoz_web::Surface surface;
    for (int r = -1; r < runs; ++r) {  // r = -1: warm-up
      auto t = std::chrono::steady_clock::now();
      const isoz::DecodedSurface s = isoz::decodeSurface(bytes.data(), bytes.size(), options);
      const double decode = msSince(t);
      t = std::chrono::steady_clock::now();
      surface.set(s, used);
      const double draw = msSince(t);
      if (r >= 0) decodeMs.push_back(decode), drawMs.push_back(draw);
    }
    std::printf("decode_ms=%.2f draw_ms=%.2f vertices=%.0f faces=%.0f bytes=%zu runs=%d\n", median(decodeMs),
                median(drawMs), surface.info[isoz_web::kInfoVertices], surface.info[isoz_web::kInfoFaces], used, runs);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "isoz: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
