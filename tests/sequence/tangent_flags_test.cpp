// Per-vertex tangent flags (format 3.2, contexts bit 4; codec/tangent_flags.h):
// where reference tangents would place a few vertices beyond the frame
// cost's bound, those vertices code their own tangent bins, flagged, and
// the rest of the frame keeps its reference tangents.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <fstream>
#include <random>
#include <string>

#include "isoz/core/codec/surface_vertices.h"
#include "isoz/core/sequence/frame_cost.h"
#include "isoz/sequence.h"
#include "support/implicit_octree.h"
#include "support/shapes.h"
#include "support/sphere_frames.h"

namespace isoz::test {
namespace {

// A moving sphere whose input vertices lie up to `amplitude` voxel off
// their predictions on each axis, independently per frame (frame_cost_test.cpp's
// case): at 0.7 reference tangents put some vertices a frame beyond the bound.
struct Jittered {
  std::vector<SignOctree> octrees;
  std::vector<std::vector<Vec3>> positions;
};
Jittered jitteredSpheres(int frames, double amplitude) {
  Jittered j;
  for (int f = 0; f < frames; ++f) {
    j.octrees.push_back(sphereOctree({31.3 + 0.4 * f, 30.7 + 0.2 * f, 32.2 + 0.1 * f}, 12));
    std::vector<Vec3> p = predicted(j.octrees.back());
    std::mt19937 rng{std::uint32_t(11 + f)};
    std::uniform_real_distribution<double> off(-amplitude, amplitude);
    for (Vec3& v : p)
      for (double& x : v) x += off(rng);
    j.positions.push_back(std::move(p));
  }
  return j;
}

}  // namespace

TEST_CASE(
    "tangent flags: the vertices reference tangents misplace code their own bins, and the decoder agrees bit for bit",
    "[sequence][tanflag]") {
  const Jittered in = jitteredSpheres(4, 0.7);
  EncodeOptions o;
  o.normalError = 0.05;
  SequenceOptions so;
  so.clampedTangents = false;  // 3.1-3.3's placement, which these tests pin (3.4's: clamped_tangents_test.cpp)
  so.keyInterval = 100;
  so.tangentFlags = true;
  SequenceEncoder enc(std::uint32_t(in.octrees.size()), o, so);
  const FrameCost cost = FrameCost::forError(o.normalError);
  std::vector<std::vector<Vec3>> decoded(in.octrees.size());
  std::size_t flaggedFrames = 0;
  for (std::size_t f = 0; f < in.octrees.size(); ++f) {
    INFO("frame " << f);
    StreamHeader h;
    const SequenceFrameStats s = enc.add(in.octrees[f], h, &in.positions[f], &decoded[f]);
    const Distortion d =
        measureDistortion(inputNormals(in.octrees[f], in.positions[f]), in.positions[f], decoded[f], cost.bound);
    INFO("chosen " << s.coding << ": largest distance along the input normals " << d.largest << " voxel");
    CHECK(d.largest <= cost.bound);
    if (f == 0) continue;
    const SequenceCandidateStats* tangents = candidate(s, "inter");
    const SequenceCandidateStats* flags = candidate(s, "inter-flags");
    const SequenceCandidateStats* bins = candidate(s, "inter-tangent-bins");
    REQUIRE(tangents);
    REQUIRE(bins);
    INFO("inter " << tangents->bytes << " B (" << tangents->beyondBound << " beyond), tangent bins " << bins->bytes
                  << " B");
    // The flags' candidate is offered exactly where reference tangents misplace a vertex
    // (across the surface, or along it beyond the slide rule).
    CHECK((flags != nullptr) == (tangents->beyondBound > 0 || tangents->beyondSlide > 0));
    if (!flags) {
      CHECK(std::string(s.coding) == "inter");
      continue;
    }
    INFO("inter-flags " << flags->bytes << " B, largest " << flags->largestOffset << " voxel");
    CHECK(flags->beyondBound == 0);
    CHECK_FALSE(flags->refused);
    // A few flags and their vertices' bins: far fewer bytes than every
    // vertex's tangent bins, a few more than none.
    CHECK(flags->bytes < bins->bytes);
    CHECK(flags->bytes > tangents->bytes);
    CHECK(std::string(s.coding) == "inter-flags");
    ++flaggedFrames;
  }
  CHECK(flaggedFrames >= 2);  // the case this test builds

  const std::vector<std::uint8_t>& bytes = enc.bytes();
  if (const char* golden = std::getenv("ISOZ_WRITE_GOLDEN")) {  // tests/data/golden/flagged_tangents.isozs
    std::ofstream out(golden, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  }
  SequenceDecoder dec(bytes.data(), bytes.size());
  for (std::size_t f = 0; f < in.octrees.size(); ++f) {
    INFO("frame " << f);
    const DecodedSurface& s = dec.frame(f);
    REQUIRE(s.decoded.complete);
    CHECK(s.decoded.vertexPositions == decoded[f]);  // where the encoder placed them, bit for bit
    // Exact topology: the octree is lossless, the mesh the input octree's.
    CHECK(s.decoded.octree == in.octrees[f]);
    if (s.decoded.header.features.tangentFlags) CHECK(int(s.decoded.header.versionMinor) == 2);
  }
  CHECK(dec.frame(1).decoded.header.features.tangentFlags);
}

TEST_CASE("tangent flags: a frame with no misplaced vertex sends no flags and keeps format 3.1's bytes",
          "[sequence][tanflag]") {
  // Vertices at their predictions: the reference tangents misplace none.
  std::vector<SignOctree> octrees;
  for (int f = 0; f < 3; ++f) octrees.push_back(sphereOctree({31.3 + 0.4 * f, 30.7 + 0.2 * f, 32.2 + 0.1 * f}, 12));
  EncodeOptions o;
  o.normalError = 0.05;
  auto encode = [&](bool flags) {
    SequenceOptions so;
    so.keyInterval = 100;
    so.tangentFlags = flags;
    SequenceEncoder enc(std::uint32_t(octrees.size()), o, so);
    for (const SignOctree& octree : octrees) {
      StreamHeader h;
      const std::vector<Vec3> p = predicted(octree);
      const SequenceFrameStats s = enc.add(octree, h, &p);
      CHECK(candidate(s, "inter-flags") == nullptr);
    }
    return enc.bytes();
  };
  CHECK(encode(true) == encode(false));
}

}  // namespace isoz::test
