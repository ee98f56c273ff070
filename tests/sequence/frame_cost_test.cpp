// The frame choice by rate and distortion (core/sequence/frame_cost.h): the
// distortion of a candidate is its decoded vertices' distance to the input
// along the input mesh's normals, and a candidate that places a vertex
// beyond the bound is refused however few bytes it costs.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "isoz/core/codec/surface_vertices.h"
#include "isoz/core/sequence/frame_cost.h"
#include "isoz/sequence.h"
#include "support/implicit_octree.h"
#include "support/shapes.h"
#include "support/sphere_frames.h"

namespace isoz::test {

TEST_CASE("frame cost: the input normals are the surface's, and distortion counts only the distance along them",
          "[sequence][cost]") {
  const Vec3 c{31.3, 30.7, 32.2};
  const SignOctree octree = sphereOctree(c, 12);
  std::vector<Vec3> p = predicted(octree);
  for (Vec3& v : p) {  // onto the exact sphere
    const Vec3 d{v[0] - c[0], v[1] - c[1], v[2] - c[2]};
    const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (int a = 0; a < 3; ++a) v[a] = c[a] + d[a] * 12 / n;
  }
  const std::vector<Vec3> normals = inputNormals(octree, p);
  REQUIRE(normals.size() == p.size());
  double worst = 1;  // the smallest cosine to the radial direction
  std::vector<Vec3> along = p, across = p;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 d{p[i][0] - c[0], p[i][1] - c[1], p[i][2] - c[2]};
    const Vec3 radial{d[0] / 12, d[1] / 12, d[2] / 12};
    worst = std::min(worst, radial[0] * normals[i][0] + radial[1] * normals[i][1] + radial[2] * normals[i][2]);
    // 0.1 voxel out along the normal; 0.5 voxel along a tangent of it.
    const Vec3& n = normals[i];
    const Vec3 t = std::fabs(n[0]) < 0.9 ? Vec3{0, -n[2], n[1]} : Vec3{-n[2], 0, n[0]};
    const double tl = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
    for (int a = 0; a < 3; ++a) along[i][a] += 0.1 * n[a], across[i][a] += 0.5 * t[a] / tl;
  }
  INFO("largest angle of an input normal to the sphere's " << std::acos(worst) * 180 / M_PI << " degrees");
  CHECK(worst > std::cos(12 * M_PI / 180));  // outward, and close to the sphere's
  const Distortion out = measureDistortion(normals, p, along, 0.25);
  CHECK(out.largest == Approx(0.1));
  CHECK(out.squared == Approx(0.01 * double(p.size())));
  CHECK(out.beyond == 0);
  const Distortion slide = measureDistortion(normals, p, across, 0.25);
  CHECK(slide.largest < 1e-9);
  // The slide is measured with a slide rule only (without one it is never
  // compared with anything finite).
  CHECK(slide.largestSlide == 0);
  const Distortion ruled = measureDistortion(normals, p, across, 0.25, 0.4);
  CHECK(ruled.largestSlide == Approx(0.5));
  CHECK(ruled.slid == p.size());
  CHECK(ruled.squared == slide.squared);
  CHECK(ruled.largest == slide.largest);
  // The bound: a quarter voxel, or the normal bin's width where wider.
  CHECK(FrameCost::forError(0.025).bound == 0.25);
  CHECK(FrameCost::forError(0.2).bound == Approx(0.4));
  CHECK(FrameCost::forError(0.025).lambda == Approx(FrameCost::kLambdaTimesError2 / (0.025 * 0.025)));
}

// A moving sphere whose input vertices lie anywhere near their cells (up to
// 0.7 voxel off their predictions on each axis, independently in each
// frame): the input mesh's normals then stray far from the cells' sheet
// frames, and a referenced vertex placed at its reference's tangents (up
// to a voxel away) on the input's tangent plane needs a shift past the
// encoder's one-voxel cap, or its normal is past the 60-degree guard:
// reference tangents misplace such vertices, and cost fewest bytes.
TEST_CASE("frame cost: a candidate that places a vertex beyond the bound is refused, however cheap",
          "[sequence][cost]") {
  std::vector<SignOctree> octrees;
  std::vector<std::vector<Vec3>> positions;
  for (int f = 0; f < 3; ++f) {
    octrees.push_back(sphereOctree({31.3 + 0.4 * f, 30.7 + 0.2 * f, 32.2 + 0.1 * f}, 12));
    std::vector<Vec3> p = predicted(octrees.back());
    std::mt19937 rng{std::uint32_t(11 + f)};
    std::uniform_real_distribution<double> off(-0.7, 0.7);
    for (Vec3& v : p)
      for (double& x : v) x += off(rng);
    positions.push_back(std::move(p));
  }
  EncodeOptions o;
  o.normalError = 0.05;
  o.rdoTangent = 0;  // nearest bins: without reference tangents every vertex is within the quantiser's reach
  SequenceOptions so;
  so.keyInterval = 100;
  SequenceEncoder enc(std::uint32_t(octrees.size()), o, so);
  const FrameCost cost = FrameCost::forError(o.normalError);
  std::vector<std::vector<Vec3>> decoded(octrees.size());
  std::size_t refusedFrames = 0;
  for (std::size_t f = 0; f < octrees.size(); ++f) {
    INFO("frame " << f);
    StreamHeader h;
    const SequenceFrameStats s = enc.add(octrees[f], h, &positions[f], &decoded[f]);
    // What the choice saw of the chosen coding, and its decoded vertices
    // measured here: none beyond the bound.
    const SequenceCandidateStats* chosen = candidate(s, s.coding);
    REQUIRE(chosen);
    CHECK_FALSE(chosen->refused);
    const Distortion d =
        measureDistortion(inputNormals(octrees[f], positions[f]), positions[f], decoded[f], cost.bound);
    INFO("chosen " << s.coding << ": largest distance along the input normals " << d.largest << " voxel");
    CHECK(d.largest <= cost.bound);
    if (f == 0) continue;
    // The case this test builds: reference tangents are the cheapest way,
    // and misplace vertices.
    const SequenceCandidateStats* tangents = candidate(s, "inter");
    REQUIRE(tangents);
    INFO("reference tangents: " << tangents->bytes << " B, " << tangents->beyondBound << " vertices beyond "
                                << cost.bound << " voxel (largest " << tangents->largestOffset << ")");
    for (const SequenceCandidateStats& c : s.candidates) CHECK(tangents->bytes <= c.bytes);
    CHECK(tangents->beyondBound > 0);
    refusedFrames += tangents->refused;
  }
  CHECK(refusedFrames == octrees.size() - 1);
  // The decoder places every vertex where the encoder did.
  const std::vector<std::uint8_t>& bytes = enc.bytes();
  SequenceDecoder dec(bytes.data(), bytes.size());
  for (std::size_t f = 0; f < octrees.size(); ++f) CHECK(dec.frame(f).decoded.vertexPositions == decoded[f]);
}

}  // namespace isoz::test
