// A decoded surface as arrays to draw (what web/isoz.mjs copies out of the
// WebAssembly heap): float32 world positions, uint32 triangles (quads along
// their shorter diagonal, larger polygons as fans), float32 vertex normals
// (area-weighted from the triangles), and an info array of doubles (kInfo*).
// Its own file so that benchmarks/decode_loop.cpp times the same code natively.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "isoz/decoder.h"

namespace isoz_web {

// The info array's entries (web/isoz.mjs reads them by these indices).
enum Info {
  kInfoBytes,           // bytes decoded (of a stream; a sequence frame's stream length)
  kInfoLevelsComplete,  // octree level chunks fully decoded
  kInfoLevels,          // octree levels of the stream
  kInfoNormalsDecoded,  // vertices whose normal residual arrived
  kInfoComplete,        // 1 when every chunk decoded
  kInfoVertices,
  kInfoFaces,  // polygons of the decoder's mesh (before triangulation)
  kInfoTriangles,
  kInfoHeaderReceived,  // a stream decoder: 1 once the stream header is whole
  kInfoCount
};

struct Surface {
  std::vector<float> positions, normals;
  std::vector<std::uint32_t> indices;
  double info[kInfoCount] = {};

  // Fills the arrays and info from a decoded surface of `bytes` bytes.
  void set(const isoz::DecodedSurface& s, std::size_t bytes);
};

}  // namespace isoz_web
