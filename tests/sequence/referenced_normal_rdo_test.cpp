// Rate-distortion optimised normal bins of the vertices that take their
// reference's tangents (EncodeOptions::rdoReferencedNormal,
// codec/referenced_normal_rdo.h; encoder only): the frames decode to the
// encoder's vertices bit for bit with one thread and two (the tangent pass
// then follows the normal pass that changes the bins), the same bytes both
// ways; the option changes bins and saves bytes on a drifting sphere; and no
// vertex ends farther from the sphere than one normal bin beyond where the
// nearest bins put it (the choice is the nearest bin or its neighbour).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "dc/mesh_checks.h"
#include "isoz/core/codec/surface_vertices.h"
#include "isoz/sequence.h"
#include "support/implicit_octree.h"
#include "support/shapes.h"
#include "support/sphere_frames.h"

namespace isoz::test {
namespace {

constexpr double kError = 0.0125;  // the normal error: bins 0.025 voxel wide
// sphere_frames.h's drifting sphere (its input vertices on the sphere: an
// exact surface to measure against).
const DriftingSphere kSphere{{0.45, 0.3, -0.2}};
constexpr double kRadius = DriftingSphere::kRadius;
Vec3 centre(int f) { return kSphere.centre(f); }

using Coded = CodedFrames;
Coded encode(int count, double lambda, int threads) {
  EncodeOptions o;
  o.normalError = kError;
  o.rdoReferencedNormal = lambda;
  o.threads = threads;
  SequenceOptions so;
  so.keyInterval = 100;
  so.keepCheaper = false;  // every later frame inter, so every one is measured
  return encodeFrames(count, o, so, kSphere);
}

double largestOffSphere(const std::vector<Vec3>& positions, int f) {
  const Vec3 c = centre(f);
  double largest = 0;
  for (const Vec3& v : positions) {
    const Vec3 d{v[0] - c[0], v[1] - c[1], v[2] - c[2]};
    largest = std::max(largest, std::fabs(std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) - kRadius));
  }
  return largest;
}

}  // namespace

TEST_CASE(
    "referenced normal RDO: frames decode to the encoder's vertices bit for bit with one thread and two, fewer "
    "bytes than the nearest bins, no vertex more than a bin farther off the surface",
    "[sequence][referenced-rdo]") {
  const int count = 5;
  const Coded nearest = encode(count, 0, 1);
  const Coded optimised = encode(count, 16, 1);
  const Coded twoThreads = encode(count, 16, 2);
  CHECK(twoThreads.bytes == optimised.bytes);  // the bytes do not depend on the threads
  std::size_t nearestBytes = 0, optimisedBytes = 0, changedFrames = 0;
  for (int f = 0; f < count; ++f) {
    const std::size_t k = std::size_t(f);
    INFO("frame " << f << " coded " << optimised.stats[k].coding);
    for (const Coded* c : {&optimised, &twoThreads}) {
      SequenceDecoder dec(c->bytes.data(), c->bytes.size());
      const DecodedSurface& s = dec.frame(k);
      CHECK(s.decoded.octree == c->octrees[k]);
      CHECK(s.decoded.vertexPositions == c->decoded[k]);
      CHECK(analyze(s.mesh).watertight());
    }
    if (f == 0) {  // the key frame: no reference, the same bytes
      CHECK(optimised.decoded[k] == nearest.decoded[k]);
      continue;
    }
    REQUIRE(optimised.stats[k].geometryReference);
    nearestBytes += nearest.stats[k].stream.totalBytes;
    optimisedBytes += optimised.stats[k].stream.totalBytes;
    if (optimised.decoded[k] != nearest.decoded[k]) ++changedFrames;
    const double before = largestOffSphere(nearest.decoded[k], f), now = largestOffSphere(optimised.decoded[k], f);
    INFO("largest distance off the sphere: nearest bins " << before << ", optimised " << now << " voxels");
    CHECK(now <= before + 2 * kError + 1e-9);
  }
  INFO("inter frames' bytes: nearest bins " << nearestBytes << ", optimised " << optimisedBytes);
  CHECK(changedFrames == std::size_t(count - 1));
  CHECK(optimisedBytes < nearestBytes);
}

}  // namespace isoz::test
