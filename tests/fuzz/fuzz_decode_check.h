// libFuzzer target: the strict decoder (decodeSurface of a whole stream), and
// the same stream brick by brick (decodeSurfaceByBricks, what isoz decode
// runs). Every input ends in a FormatError or in a closed manifold mesh, and
// both decoders accept exactly the same streams, with the same mesh.
// The check itself, shared by the libFuzzer target (fuzz_decode.cpp) and the
// corpus replay test (replay_corpus_test.cpp).
#pragma once

#include <cstring>
#include <optional>

#include "dc/mesh_checks.h"
#include "fuzz_support.h"

namespace isoz::fuzz {

inline int decodeTarget(const std::uint8_t* data, std::size_t size) {
  std::optional<isoz::DecodedSurface> whole;
  try {
    whole = isoz::decodeSurface(data, size, fuzzOptions());
    checkSurface(*whole, "strict decode");
  } catch (const isoz::FormatError&) {}
  try {
    const isoz::DecodedSurface bricks = isoz::decodeSurfaceByBricks(data, size, fuzzOptions());
    if (!whole) fail("decode by bricks accepts a stream the strict decoder refuses");
    // Bit for bit (a position may be a NaN that == would call different).
    const std::vector<isoz::Vec3>& p = bricks.mesh.positions;
    const std::vector<isoz::Vec3>& q = whole->mesh.positions;
    if (p.size() != q.size() || (!p.empty() && std::memcmp(p.data(), q.data(), p.size() * sizeof(isoz::Vec3)) != 0) ||
        isoz::test::canonicalFaces(bricks.mesh) != isoz::test::canonicalFaces(whole->mesh))
      fail("decode by bricks gives another mesh than the strict decoder");
  } catch (const isoz::FormatError& e) {
    if (whole) fail((std::string("decode by bricks refuses a stream the strict decoder accepts: ") + e.what()).c_str());
  }
  return 0;
}

}  // namespace isoz::fuzz
