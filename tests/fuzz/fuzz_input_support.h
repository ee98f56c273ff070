// Shared by the input-parser fuzz targets: the parsers read files, so each
// input is written to a file in a per-process temporary folder first.
#pragma once

#include <unistd.h>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "isoz/codec.h"
#include "isoz/input.h"
#include "isoz/mesh_io.h"

namespace isoz::fuzz {

inline std::string tempFile(const std::string& name, const std::uint8_t* data, std::size_t size) {
  static const std::string dir = [] {
    char pattern[] = "/tmp/isoz-fuzz-XXXXXX";
    const char* d = mkdtemp(pattern);
    if (!d) std::abort();
    return std::string(d);
  }();
  const std::string path = dir + "/" + name;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size) std::fwrite(data, 1, size, f);
  std::fclose(f);
  return path;
}

// What the CLI's encode does with a loaded input, at a small size: build the
// octree and encode it. Input errors are InputError; the octree of a valid
// input must encode.
inline void encodeInput(const InputGrid& input) {
  BuiltOctree built = buildOctree(input);
  if (built.octree.depth() > 7) return;  // keep executions fast
  EncodeOptions o;
  o.threads = 1;
  encodeStream(built.octree, built.header, o);
}

}  // namespace isoz::fuzz
