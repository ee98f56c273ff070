// Tangent flags with the smooth motion field (format 3.2, contexts bits 4
// and 2 together; docs/FORMAT.md, "Tangent flags (3.2)"), and the flags'
// slide rule (frame_cost.h, FrameCost::slide): a referenced vertex that its
// reference's tangents put farther than the rule along the input surface
// is flagged, though it is on the surface; the flagged frame's unflagged
// vertices fit the field ("inter-field-flags").
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>

#include "isoz/core/codec/tangent_flags.h"
#include "isoz/core/sequence/frame_cost.h"
#include "isoz/sequence.h"
#include "support/implicit_octree.h"
#include "support/shapes.h"
#include "support/sphere_frames.h"

namespace isoz::test {
namespace {

// A sphere drifting by sub-voxel steps (the field pays: smooth_motion_sequence_test's
// case), its vertices on the sphere; every `every`th vertex from frame 1 on
// slid `slide` voxels along the sphere's tangent plane (it stays on the
// surface within 0.01 voxel, so only the slide rule sees it).
struct SlidingSphere {
  static constexpr double kRadius = 14;
  static Vec3 centre(int f) { return {31.3 + 0.35 * f, 30.7 + 0.25 * f, 32.2 - 0.15 * f}; }
  static void frame(int f, double slide, std::size_t every, SignOctree& octree, std::vector<Vec3>& positions) {
    const Vec3 c = centre(f);
    octree = implicitOctree(6, sphere(c[0], c[1], c[2], kRadius));
    positions = predicted(octree);
    for (std::size_t i = 0; i < positions.size(); ++i) {
      Vec3& v = positions[i];
      Vec3 d{v[0] - c[0], v[1] - c[1], v[2] - c[2]};
      const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      for (double& x : d) x /= n;
      for (int a = 0; a < 3; ++a) v[a] = c[a] + d[a] * kRadius;
      if (f == 0 || i % every != 0) continue;
      // A unit tangent: d x (the axis d is least along).
      const int least = std::fabs(d[0]) < std::fabs(d[1]) ? (std::fabs(d[0]) < std::fabs(d[2]) ? 0 : 2)
                                                          : (std::fabs(d[1]) < std::fabs(d[2]) ? 1 : 2);
      Vec3 e{0, 0, 0};
      e[std::size_t(least)] = 1;
      Vec3 t{d[1] * e[2] - d[2] * e[1], d[2] * e[0] - d[0] * e[2], d[0] * e[1] - d[1] * e[0]};
      const double l = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
      for (int a = 0; a < 3; ++a) v[a] += slide * t[a] / l;
    }
  }
};

constexpr double kError = 0.0125;  // narrow normal bins: where the field pays

using Coded = CodedFrames;
Coded encodeSliding(int count, double slide, bool tangentFlags) {
  EncodeOptions o;
  o.normalError = kError;
  SequenceOptions so;
  so.clampedTangents = false;  // 3.1-3.3's placement, which these tests pin (3.4's: clamped_tangents_test.cpp)
  so.keyInterval = 100;
  so.keepCheaper = false;
  so.tangentFlags = tangentFlags;
  return encodeFrames(count, o, so, [slide](int f, SignOctree& octree, std::vector<Vec3>& positions) {
    SlidingSphere::frame(f, slide, 23, octree, positions);
  });
}

}  // namespace

TEST_CASE("tangent flags: the slide rule flags a vertex on the surface that slid along it, the bound alone does not",
          "[sequence][tanflag]") {
  const Vec3 input{10, 10, 10}, normal{0, 0, 1};
  const Vec3 slid{10.6, 10, 10.01};  // 0.6 voxel along the plane, 0.01 across
  CHECK_FALSE(tangentFlagNeeded(slid, input, normal, TangentFlagRule{0.25}));
  CHECK(tangentFlagNeeded(slid, input, normal, TangentFlagRule{0.25, 0.5}));
  CHECK_FALSE(tangentFlagNeeded(slid, input, normal, TangentFlagRule{0.25, 0.7}));
  CHECK(tangentFlagNeeded({10, 10, 10.3}, input, normal, TangentFlagRule{0.25, 0.5}));  // across: the bound
  // The rule at the note's point (0.5 voxel at --error 0.05), scaled with the tangent error.
  CHECK(FrameCost::slideFor(0.05, 0) == Approx(0.5));
  CHECK(FrameCost::slideFor(0.2, 0) == Approx(2.0));
  CHECK(FrameCost::slideFor(0.05, 0.25) == Approx(1.0));
  CHECK(FrameCost::slideFor(0.0125, 0) == Approx(FrameCost::kQuarterVoxel));
  CHECK(std::isinf(FrameCost::slideFor(0, 0)));

  // In a sequence: vertices slid 0.6 voxel along the sphere, none beyond the
  // bound; "inter" slides them, so it is refused and the flags are offered.
  const Coded c = encodeSliding(4, 0.6, true);
  const double slide = FrameCost::slideFor(kError, 0);
  for (std::size_t f = 1; f < c.stats.size(); ++f) {
    INFO("frame " << f << " coded " << c.stats[f].coding);
    const SequenceCandidateStats* inter = candidate(c.stats[f], "inter");
    const SequenceCandidateStats* flags = candidate(c.stats[f], "inter-flags");
    REQUIRE(inter);
    INFO("inter: " << inter->beyondBound << " beyond the bound, " << inter->beyondSlide << " slid beyond " << slide
                   << " voxel (largest " << inter->largestSlide << ")");
    CHECK(inter->beyondBound == 0);
    CHECK(inter->beyondSlide > 0);
    CHECK(inter->refused);
    REQUIRE(flags);
    CHECK(flags->beyondSlide == 0);
    CHECK_FALSE(flags->refused);
    // Whatever was chosen keeps the rule.
    const FrameCost cost = FrameCost::forError(kError);
    const Distortion d =
        measureDistortion(inputNormals(c.octrees[f], c.input[f]), c.input[f], c.decoded[f], cost.bound, slide);
    CHECK(d.largestSlide <= slide);
  }
}

TEST_CASE(
    "tangent flags with the smooth motion field: frames with contexts bits 2 and 4 decode to the encoder's vertices "
    "bit for bit from their key frame",
    "[sequence][tanflag][smooth]") {
  const int count = 5;
  const Coded c = encodeSliding(count, 0.6, true);
  int both = 0;
  for (int f = 0; f < count; ++f) {
    const SequenceFrameStats& s = c.stats[std::size_t(f)];
    INFO("frame " << f << " coded " << s.coding);
    if (f > 0) {
      const SequenceCandidateStats* flags = candidate(s, "inter-flags");
      const SequenceCandidateStats* fieldFlags = candidate(s, "inter-field-flags");
      REQUIRE(flags);
      REQUIRE(fieldFlags);
      INFO("inter-flags " << flags->bytes << " B, inter-field-flags " << fieldFlags->bytes << " B");
      // The field sharpens the unflagged vertices' normal contexts (its bytes included).
      CHECK(fieldFlags->bytes < flags->bytes);
    }
    // Any frame decodes from its key frame alone: a fresh decoder each time.
    SequenceDecoder dec(c.bytes.data(), c.bytes.size());
    const DecodedSurface& d = dec.frame(std::size_t(f));
    REQUIRE(d.decoded.complete);
    CHECK(d.decoded.octree == c.octrees[std::size_t(f)]);  // exact topology
    CHECK(d.decoded.vertexPositions == c.decoded[std::size_t(f)]);
    const bool fieldAndFlags = std::string(s.coding) == "inter-field-flags";
    CHECK((d.decoded.header.features.smoothMotion && d.decoded.header.features.tangentFlags) == fieldAndFlags);
    both += fieldAndFlags;
  }
  CHECK(both >= 3);  // the case this test builds: the RD choice takes both on most frames
  if (const char* golden = std::getenv("ISOZ_WRITE_GOLDEN")) {  // tests/data/golden/field_and_flags.isozs
    std::ofstream out(golden, std::ios::binary);
    out.write(reinterpret_cast<const char*>(c.bytes.data()), std::streamsize(c.bytes.size()));
  }
  // Without tangent flags the slid vertices refuse reference tangents' codings
  // nowhere (the bound sees none), so the stream has no bit 4.
  const Coded plain = encodeSliding(3, 0.6, false);
  SequenceDecoder dec(plain.bytes.data(), plain.bytes.size());
  for (std::size_t f = 0; f < 3; ++f) CHECK_FALSE(dec.frame(f).decoded.header.features.tangentFlags);
}

}  // namespace isoz::test
