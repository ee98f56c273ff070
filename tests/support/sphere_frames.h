// Small sequence frames for the frame-choice tests (frame_cost_test,
// tangent_flags_test): a sphere's sign octree at 2^6, its predicted vertex
// positions, and a candidate's report by name.
#pragma once

#include <string>
#include <vector>

#include "isoz/core/codec/surface_vertices.h"
#include "isoz/sequence.h"
#include "support/implicit_octree.h"
#include "support/shapes.h"

namespace isoz::test {

inline SignOctree sphereOctree(const Vec3& c, double r) {
  Domain d;
  d.levels = 6;
  const InsideFn inside = sphere(c[0], c[1], c[2], r);
  ImplicitSignSource src(6, inside);
  return buildSignOctree(d, src.surfaceCells(), src);
}

// The predicted vertex positions (a stream without residuals decodes to them).
inline std::vector<Vec3> predicted(const SignOctree& octree) {
  StreamHeader h;
  const std::vector<std::uint8_t> plain = encodeStream(octree, h);
  return decodeStream(plain.data(), plain.size()).vertexPositions;
}

inline const SequenceCandidateStats* candidate(const SequenceFrameStats& s, const std::string& name) {
  for (const SequenceCandidateStats& c : s.candidates)
    if (name == c.name) return &c;
  return nullptr;
}

}  // namespace isoz::test
