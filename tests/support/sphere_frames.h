// Small sequence frames for the sequence tests (frame_cost_test,
// tangent_flags_test, field_and_flags_test, smooth_motion_sequence_test,
// refined_references_test, clamped_tangents_test): a sphere's sign octree
// at 2^6, its predicted vertex positions, a drifting sphere's frames, a
// sequence coded frame by frame, a candidate's report by name, and the
// check that every prefix of a coded frame decodes watertight.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>

#include "dc/mesh_checks.h"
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

// A sphere of radius 14 drifting by `step` voxels a frame (sub-voxel steps:
// the block motion is integer, a field or refined references carry the
// rest), its input vertices the predicted ones moved onto the sphere. Its
// call is encodeFrames' frame(f, octree, positions).
struct DriftingSphere {
  Vec3 step;
  static constexpr double kRadius = 14;
  Vec3 centre(int f) const { return {31.3 + step[0] * f, 30.7 + step[1] * f, 32.2 + step[2] * f}; }
  void operator()(int f, SignOctree& octree, std::vector<Vec3>& positions) const {
    const Vec3 c = centre(f);
    octree = implicitOctree(6, sphere(c[0], c[1], c[2], kRadius));
    positions = predicted(octree);
    for (Vec3& v : positions) {
      const Vec3 d{v[0] - c[0], v[1] - c[1], v[2] - c[2]};
      const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      for (int a = 0; a < 3; ++a) v[a] = c[a] + d[a] * kRadius / n;
    }
  }
};

// A sequence coded frame by frame with SequenceEncoder: frame(f, octree,
// positions) makes frame f's octree and input positions.
struct CodedFrames {
  std::vector<std::uint8_t> bytes;
  std::vector<SequenceFrameStats> stats;
  std::vector<std::vector<Vec3>> decoded, input;  // per frame: the encoder's decoded positions, the input's
  std::vector<SignOctree> octrees;
};
template <class MakeFrame>
CodedFrames encodeFrames(int count, const EncodeOptions& options, const SequenceOptions& sequence, MakeFrame&& frame) {
  SequenceEncoder enc(std::uint32_t(count), options, sequence);
  CodedFrames out;
  for (int f = 0; f < count; ++f) {
    SignOctree octree;
    std::vector<Vec3> positions, decoded;
    frame(f, octree, positions);
    out.octrees.push_back(octree);
    StreamHeader h;
    out.stats.push_back(enc.add(std::move(octree), h, &positions, &decoded));
    out.decoded.push_back(std::move(decoded));
    out.input.push_back(std::move(positions));
  }
  out.bytes = enc.bytes();
  return out;
}

inline const SequenceCandidateStats* candidate(const SequenceFrameStats& s, const std::string& name) {
  for (const SequenceCandidateStats& c : s.candidates)
    if (name == c.name) return &c;
  return nullptr;
}

// Cuts the coded sequence every 97 bytes through frame `frame` (the last
// frame) and decodes each cut as a prefix: a cut inside the frame's header
// is one clear FormatError, any other decodes watertight, and a cut that
// decodes the whole octree decodes the encoder's. Returns how many cuts
// decoded (the caller checks there were enough to mean something).
inline int checkPrefixesOf(const CodedFrames& coded, std::size_t frame) {
  const ParsedSequence parsed = parseSequence(coded.bytes.data(), coded.bytes.size());
  REQUIRE(frame + 1 == parsed.frames.size());
  int decoded = 0;
  for (std::size_t cut = parsed.frames[frame].offset + 1; cut < coded.bytes.size(); cut += 97) {
    INFO("cut at byte " << cut << " of " << coded.bytes.size());
    DecodeOptions o;
    o.allowPrefix = true;
    SequenceDecoder dec(coded.bytes.data(), cut, o);
    if (dec.frameCount() <= frame) continue;
    try {
      const DecodedSurface& s = dec.frame(frame);
      if (s.decoded.octree.depth() == coded.octrees[frame].depth() && s.decoded.complete)
        CHECK(s.decoded.octree == coded.octrees[frame]);
      CHECK(analyze(s.mesh).watertight());
      ++decoded;
    } catch (const FormatError&) {}  // a cut inside the header: one clear error
  }
  return decoded;
}

}  // namespace isoz::test
