// `isoz-decode info`: what a stream or a sequence holds, as text or JSON.
// The JSON has the keys of the full build's `isoz info --json` (README.md,
// "Decoder-only build"), plus what a prefix decode adds: faces, bytes,
// complete, levels_complete, normals_decoded, and optionally a checksum of
// the positions that tests compare across decoders (the WebAssembly one too).
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "isoz/decoder.h"

namespace isoz::decode_cli {

struct InfoRequest {
  std::string file;
  bool json = false;
  std::size_t maxBytes = std::size_t(-1);  // a prefix: the first maxBytes bytes (streams only)
  bool checksums = false;                  // add checksum_positions
  int threads = 0;
};

// FNV-1a (32 bits, hex) of the mesh's positions as float32 x y z, little
// endian: what web/isoz.mjs's checksum() computes over its Float32Array.
std::string positionsChecksum(const PolygonMesh& mesh);

int printStreamInfo(std::ostream& out, const InfoRequest& r, const std::vector<std::uint8_t>& bytes);
int printSequenceInfo(std::ostream& out, const InfoRequest& r, const std::vector<std::uint8_t>& bytes);
// info --headers: an .isoz or .isozs file's framing, headers and chunk tables,
// decoded not at all, a cut file as far as it goes; the fields of `isoz info
// --headers` (report/headers_fields.h, the same code).
int printHeaders(std::ostream& out, const InfoRequest& r, const std::vector<std::uint8_t>& bytes);

}  // namespace isoz::decode_cli
