// checkSurface (fuzz_support.h). The libFuzzer targets compile this file
// without coverage (tests/fuzz/CMakeLists.txt): the check is not the code
// under test, and instrumented it was 30-45% of a fuzz_sequence execution
// (its sorts traced every comparison), and its loop counts, which follow the
// mesh's size, were coverage that drew inputs into the corpus for no new
// decoder behaviour (docs/notes/2026-12-24-sequence-fuzz-speed.md).
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "dc/mesh_checks.h"
#include "fuzz_support.h"

namespace isoz::fuzz {

void checkSurface(const DecodedSurface& s, const char* what) {
  for (const Vec3& p : s.mesh.positions)
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
      std::fprintf(stderr, "%s: decoded mesh has a vertex that is not a finite point\n", what);
      std::abort();
    }
  const test::MeshTopology t = test::analyze(s.mesh);
  const bool ok = s.decoded.complete ? t.closedOrientedManifold() : t.watertight();
  if (!ok) {
    std::fprintf(stderr, "%s: decoded mesh breaks the decoder's promise (%s): %s\n", what,
                 s.decoded.complete ? "complete, must be a closed manifold" : "prefix, must be watertight",
                 t.summary().c_str());
    std::abort();
  }
}

}  // namespace isoz::fuzz
