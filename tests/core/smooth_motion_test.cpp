// SmoothMotion (core/reference/smooth_motion.h): the fit recovers a field it
// can represent, ignores pairs far off it, and the bytes round-trip and
// fail cleanly on hostile input.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "isoz/core/format/byte_io.h"
#include "isoz/core/reference/motion_field.h"
#include "isoz/core/reference/smooth_motion.h"

using namespace isoz;

namespace {

const Domain kDomain{{-8, 0, 4}, 7};  // 129 points a side, nodes every 32: 5 a side

// A field of random nodes within `voxels` of the block prediction.
SmoothMotion randomField(const SmoothMotion& prediction, double voxels, std::mt19937& rng) {
  SmoothMotion f = prediction;
  const int range = int(voxels * (1 << f.stepsLog2));
  std::uniform_int_distribution<int> d(-range, range);
  for (auto& n : f.nodes)
    for (auto& c : n) c += d(rng);
  return f;
}

// Pairs at random points of the domain with random unit directions, each
// saying the field's component along its direction.
std::vector<MotionPair> pairsOf(const SmoothMotion& truth, std::size_t count, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0, 128), s(-1, 1);
  std::vector<MotionPair> out;
  while (out.size() < count) {
    Vec3 m{s(rng), s(rng), s(rng)};
    const double len = std::sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
    if (len < 0.1) continue;
    for (double& c : m) c /= len;
    const Vec3 p{kDomain.origin[0] + u(rng), kDomain.origin[1] + u(rng), kDomain.origin[2] + u(rng)};
    const Vec3 d = truth.at(p);
    out.push_back({p, m, m[0] * d[0] + m[1] * d[1] + m[2] * d[2]});
  }
  return out;
}

int largestNodeError(const SmoothMotion& a, const SmoothMotion& b) {
  int e = 0;
  for (std::size_t i = 0; i < a.nodes.size(); ++i)
    for (int c = 0; c < 3; ++c) e = std::max(e, std::abs(a.nodes[i][std::size_t(c)] - b.nodes[i][std::size_t(c)]));
  return e;
}

MotionField blocks() {
  MotionField m = MotionField::forDomain(kDomain, 4);
  for (std::size_t i = 0; i < m.vectors.size(); ++i) m.vectors[i] = {std::int8_t(int(i % 5) - 2), 1, -3};
  return m;
}

}  // namespace

TEST_CASE("the block prediction moves the previous frame back along each block's vector") {
  MotionField m = MotionField::forDomain(kDomain, 4);
  for (auto& v : m.vectors) v = {3, -2, 5};
  const SmoothMotion f = blockPrediction(m, kDomain, 5, 3);
  REQUIRE(f.nodesPerAxis == 5);
  for (const Vec3& p : {Vec3{-8, 0, 4}, Vec3{17.3, 99.9, 60.25}, Vec3{500, -40, 7}}) {
    const Vec3 d = f.at(p);
    // (Weights that sum to 1 within rounding.)
    CHECK(d[0] == Approx(-3).margin(1e-12));
    CHECK(d[1] == Approx(2).margin(1e-12));
    CHECK(d[2] == Approx(-5).margin(1e-12));
  }
}

TEST_CASE("a fitted smooth motion recovers a field it can represent, also with pairs far off it") {
  std::mt19937 rng(7);
  const SmoothMotion prediction = blockPrediction(blocks(), kDomain, 5, 4);
  const SmoothMotion truth = randomField(prediction, 1.5, rng);
  std::vector<MotionPair> pairs = pairsOf(truth, 20000, rng);
  SmoothFitOptions o;
  o.smooth = 1e-4, o.anchor = 1e-4;  // little bias (the corner nodes see few pairs)
  SECTION("exact pairs") {
    o.rounds = 1;
    CHECK(largestNodeError(fitSmoothMotion(pairs, prediction, o), truth) <= 1);  // one step: the rounding
  }
  SECTION("a tenth of the pairs two to four voxels off (another sheet's vertex)") {
    std::uniform_real_distribution<double> off(2, 4);
    for (std::size_t i = 0; i < pairs.size(); i += 10) pairs[i].t += (i % 20 ? 1 : -1) * off(rng);
    std::vector<MotionPair> kept;
    const SmoothMotion fitted = fitSmoothMotion(pairs, prediction, o, &kept);
    // No pair far off is kept, nearly every other one is.
    CHECK(kept.size() >= pairs.size() - pairs.size() / 10 - pairs.size() / 1000);
    for (const MotionPair& q : kept) {
      const Vec3 d = truth.at(q.p);
      REQUIRE(std::fabs(q.m[0] * d[0] + q.m[1] * d[1] + q.m[2] * d[2] - q.t) < 1e-9);
    }
    CHECK(largestNodeError(fitted, truth) <= 1);
  }
}

TEST_CASE("smooth motion bytes round-trip, and hostile bytes fail with a FormatError") {
  std::mt19937 rng(11);
  const MotionField m = blocks();
  const SmoothMotion prediction = blockPrediction(m, kDomain, 5, 3);
  const SmoothMotion field = randomField(prediction, 0.75, rng);
  const std::vector<std::uint8_t> bytes = encodeSmoothMotion(field, prediction);
  CHECK(decodeSmoothMotion(bytes.data(), bytes.size(), kDomain, m) == field);
  // The prediction itself costs next to nothing: 125 nodes' zero flags.
  CHECK(encodeSmoothMotion(prediction, prediction).size() <= 8);

  SECTION("cut short") {
    for (std::size_t size = 0; size + 8 < bytes.size(); ++size)
      CHECK_THROWS_AS(decodeSmoothMotion(bytes.data(), size, kDomain, m), FormatError);
  }
  SECTION("a layout the frame cannot have") {
    for (const auto& header :
         {std::array<std::uint8_t, 2>{0, 3}, std::array<std::uint8_t, 2>{5, 9}, std::array<std::uint8_t, 2>{200, 3}}) {
      std::vector<std::uint8_t> b = bytes;
      b[0] = header[0], b[1] = header[1];
      CHECK_THROWS_AS(decodeSmoothMotion(b.data(), b.size(), kDomain, m), FormatError);
    }
  }
  SECTION("garbage: a field within its bounds, or a FormatError") {
    std::uniform_int_distribution<int> byte(0, 255);
    for (int trial = 0; trial < 200; ++trial) {
      std::vector<std::uint8_t> b(2 + std::size_t(trial) * 3);
      for (auto& c : b) c = std::uint8_t(byte(rng));
      b[0] = 5, b[1] = std::uint8_t(trial % 9);
      try {
        const SmoothMotion f = decodeSmoothMotion(b.data(), b.size(), kDomain, m);
        for (const auto& n : f.nodes)
          for (auto c : n) REQUIRE(std::abs(c) <= SmoothMotion::kMaxVoxels << f.stepsLog2);
      } catch (const FormatError&) {}
    }
  }
}
