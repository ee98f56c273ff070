// libFuzzer target: the strict decoder (decodeSurface of a whole stream), and
// the same stream brick by brick (decodeSurfaceByBricks, what isoz decode
// runs). Every input ends in a FormatError or in a closed manifold mesh, and
// both decoders accept exactly the same streams, with the same mesh.
#include <cstring>
#include <optional>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::optional<isoz::DecodedSurface> whole;
  try {
    whole = isoz::decodeSurface(data, size, isoz::fuzz::fuzzOptions());
    isoz::fuzz::checkSurface(*whole, "strict decode");
  } catch (const isoz::FormatError&) {
  }
  try {
    const isoz::DecodedSurface bricks = isoz::decodeSurfaceByBricks(data, size, isoz::fuzz::fuzzOptions());
    if (!whole) isoz::fuzz::fail("decode by bricks accepts a stream the strict decoder refuses");
    // Bit for bit (a position may be a NaN that == would call different).
    const std::vector<isoz::Vec3>& p = bricks.mesh.positions;
    const std::vector<isoz::Vec3>& q = whole->mesh.positions;
    if (p.size() != q.size() || (!p.empty() && std::memcmp(p.data(), q.data(), p.size() * sizeof(isoz::Vec3)) != 0) ||
        isoz::test::canonicalFaces(bricks.mesh) != isoz::test::canonicalFaces(whole->mesh))
      isoz::fuzz::fail("decode by bricks gives another mesh than the strict decoder");
  } catch (const isoz::FormatError& e) {
    if (whole) isoz::fuzz::fail((std::string("decode by bricks refuses a stream the strict decoder accepts: ") + e.what()).c_str());
  }
  return 0;
}
