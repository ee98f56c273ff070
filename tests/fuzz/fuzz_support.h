// Shared by the libFuzzer targets: what every decode must give, checked
// without OpenMesh (tests/dc/mesh_checks.h counts the mesh's topology).
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "dc/mesh_checks.h"
#include "isoz/decoder.h"

namespace isoz::fuzz {

// The decoder's promise for any stream it accepts: a watertight mesh, and a
// closed oriented 2-manifold when the whole stream decoded. A broken promise
// aborts, so libFuzzer records the input as a crash.
inline void checkSurface(const DecodedSurface& s, const char* what) {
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

// A broken promise of another kind: said, then recorded as a crash.
[[noreturn]] inline void fail(const char* what) {
  std::fprintf(stderr, "%s\n", what);
  std::abort();
}

// Bounds for fuzzing: small enough that an execution stays fast (the cost
// of an execution is that of the surface it decodes), large enough for the
// small seed streams (about a thousand vertices). Past them a decode ends
// in a LimitError, which is exercised too.
inline DecodeOptions fuzzOptions() {
  DecodeOptions o;
  o.maxVertices = std::size_t(1) << 13;
  o.threads = 1;
  return o;
}

}  // namespace isoz::fuzz
