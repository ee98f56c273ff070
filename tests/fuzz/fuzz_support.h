// Shared by the libFuzzer targets: what every decode must give, checked
// without OpenMesh (fuzz_support.cpp; tests/dc/mesh_checks.h counts the
// mesh's topology).
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

#include "isoz/decoder.h"

namespace isoz::fuzz {

// The decoder's promise for any stream it accepts: a watertight mesh, and a
// closed oriented 2-manifold when the whole stream decoded. A broken promise
// aborts, so libFuzzer records the input as a crash. Out of line, in
// fuzz_support.cpp, which the libFuzzer targets compile without coverage.
void checkSurface(const DecodedSurface& s, const char* what);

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
