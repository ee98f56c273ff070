// Tangent flags for the bound's few vertices (core/sequence/bound_flags.h):
// with clamped reference tangents (format 3.4), where the reference's
// tangents would place a vertex or two beyond the frame cost's bound, only
// those vertices are flagged to code their own bins (format 3.2, bit 4), so
// the frame keeps reference tangents for the rest instead of falling back to
// every vertex's tangent bins; the 3.4 decoder places every vertex where the
// encoder did, from the key frame on.
#include <catch2/catch.hpp>

#include <algorithm>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "isoz/core/sequence/frame_cost.h"
#include "isoz/sequence.h"
#include "support/sphere_frames.h"

namespace isoz::test {
namespace {

// A moving sphere whose input vertices lie up to `amplitude` voxel off their
// predictions on each axis, independently per frame: at 0.35, reference
// tangents put a few of its ~2,700 vertices a frame beyond the quarter-voxel
// bound (their input near a cell face, their reference's tangents a voxel
// away), and the clamp cannot bring them back.
void jittered(int f, double amplitude, SignOctree& octree, std::vector<Vec3>& positions) {
  octree = sphereOctree({31.3 + 0.4 * f, 30.7 + 0.2 * f, 32.2 + 0.1 * f}, 12);
  positions = predicted(octree);
  std::mt19937 rng{std::uint32_t(23 + f)};
  std::uniform_real_distribution<double> off(-amplitude, amplitude);
  for (Vec3& v : positions)
    for (double& x : v) x += off(rng);
}

CodedFrames encodeJittered(int count, double amplitude, bool boundFlags) {
  EncodeOptions o;
  o.normalError = 0.025;
  SequenceOptions so;
  so.keyInterval = 100;
  so.boundFlags = boundFlags;
  return encodeFrames(count, o, so, [&](int f, SignOctree& octree, std::vector<Vec3>& positions) {
    jittered(f, amplitude, octree, positions);
  });
}

bool flagged(const std::string& coding) { return coding.size() > 6 && coding.substr(coding.size() - 6) == "-flags"; }
bool takesReferenceTangents(const std::string& coding) {
  return coding != "intra" && coding != "inter-tangent-bins" && coding != "inter-octree";
}

}  // namespace

TEST_CASE("bound flags: a frame the bound refused for a few vertices keeps reference tangents for the rest",
          "[sequence][boundflag]") {
  constexpr int kFrames = 4;
  const CodedFrames before = encodeJittered(kFrames, 0.35, false);
  const CodedFrames after = encodeJittered(kFrames, 0.35, true);
  const FrameCost cost = FrameCost::forError(0.025);
  {
    // Frame 1, against the same key frame both ways. The old rule: every
    // coding with reference tangents refused (a vertex beyond the bound),
    // the frame sends every tangent bin. The new: a flagged coding, fewer bytes.
    const SequenceFrameStats& b = before.stats[1];
    const SequenceFrameStats& a = after.stats[1];
    INFO("before: " << b.coding << " " << b.stream.totalBytes << " B; after: " << a.coding << " " << a.stream.totalBytes
                    << " B");
    CHECK_FALSE(takesReferenceTangents(b.coding));
    for (const SequenceCandidateStats& c : b.candidates)
      if (takesReferenceTangents(c.name) && c.refused) CHECK(c.beyondBound > 0);
    CHECK(flagged(a.coding));
    CHECK(a.stream.totalBytes + a.motionBytes < b.stream.totalBytes + b.motionBytes);
  }
  std::size_t refusedFrames = 0;
  for (int f = 1; f < kFrames; ++f) {
    INFO("frame " << f);
    const SequenceFrameStats& a = after.stats[std::size_t(f)];
    const std::size_t vertices = after.input[std::size_t(f)].size();
    // The vertices to flag: those the refused codings with reference
    // tangents put beyond the bound, a handful.
    std::size_t beyond = 0;
    for (const SequenceCandidateStats& c : a.candidates)
      if (takesReferenceTangents(c.name) && !flagged(c.name) && c.refused) beyond = std::max(beyond, c.beyondBound);
    INFO(a.coding << " " << a.stream.totalBytes << " B; " << beyond << " of " << vertices
                  << " vertices beyond the bound unflagged");
    CHECK(beyond * 200 < vertices);
    // Where the bound refused a coding, the frame keeps reference tangents, flagged.
    if (beyond > 0) {
      ++refusedFrames;
      CHECK(flagged(a.coding));
    }
    CHECK(takesReferenceTangents(a.coding));
    // No vertex beyond the bound, measured here from the encoder's decoded
    // vertices and the input (not the choice's report).
    const SignOctree& octree = after.octrees[std::size_t(f)];
    const std::vector<Vec3>& input = after.input[std::size_t(f)];
    const Distortion d =
        measureDistortion(inputNormals(octree, input), input, after.decoded[std::size_t(f)], cost.bound);
    INFO("largest distance along the input normals " << d.largest << " voxel");
    CHECK(d.beyond == 0);
    CHECK(d.largest <= cost.bound);
  }
  CHECK(refusedFrames == kFrames - 1);  // the case this test builds
  // The 3.4 decoder, from the key frame on: the encoder's vertices bit for
  // bit and the exact octree.
  SequenceDecoder dec(after.bytes.data(), after.bytes.size());
  for (int f = 0; f < kFrames; ++f) {
    INFO("frame " << f);
    const DecodedSurface& s = dec.frame(std::size_t(f));
    REQUIRE(s.decoded.complete);
    CHECK(s.decoded.octree == after.octrees[std::size_t(f)]);
    CHECK(s.decoded.vertexPositions == after.decoded[std::size_t(f)]);
    if (f > 0) {
      CHECK(s.decoded.header.tangentFlags);
      CHECK(int(s.decoded.header.versionMinor) == 4);
    }
  }
}

TEST_CASE("bound flags: a sequence whose reference tangents keep the bound keeps its bytes", "[sequence][boundflag]") {
  // 0.1 voxel off: no vertex beyond the bound, no flags offered.
  const CodedFrames before = encodeJittered(3, 0.1, false);
  const CodedFrames after = encodeJittered(3, 0.1, true);
  for (std::size_t f = 1; f < 3; ++f) {
    INFO("frame " << f << ": " << after.stats[f].coding);
    CHECK(takesReferenceTangents(after.stats[f].coding));
    for (const SequenceCandidateStats& c : after.stats[f].candidates) CHECK_FALSE(flagged(c.name));
  }
  CHECK(after.bytes == before.bytes);
}

}  // namespace isoz::test
