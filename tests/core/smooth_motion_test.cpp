// SmoothMotion (core/reference/smooth_motion.h): the fit recovers a field it
// can represent, ignores pairs far off it, and the bytes round-trip and
// fail cleanly on hostile input.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include "isoz/core/format/byte_io.h"
#include "isoz/core/reference/motion_field.h"
#include "isoz/core/reference/reference_planes.h"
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
      if (b.size() > 2) b[2] = 0;  // the block prediction's basis (another is refused: below)
      try {
        const SmoothMotion f = decodeSmoothMotion(b.data(), b.size(), kDomain, m);
        for (const auto& n : f.nodes)
          for (auto c : n) REQUIRE(std::abs(c) <= SmoothMotion::kMaxVoxels << f.stepsLog2);
      } catch (const FormatError&) {}
    }
  }
}

TEST_CASE(
    "a field coded against the previous frame's decodes only with that field, and costs less where motion "
    "is coherent in time") {
  std::mt19937 rng(5);
  const MotionField m = blocks();
  const SmoothMotion prediction = blockPrediction(m, kDomain, 5, 3);
  const SmoothMotion previous = randomField(prediction, 2, rng);
  SmoothMotion field = previous;  // the previous field, a few nodes moved by a step
  for (std::size_t i = 0; i < field.nodes.size(); i += 7) field.nodes[i][1] += 1;
  const std::vector<std::uint8_t> temporal = encodeSmoothMotion(field, previous, SmoothMotionBasis::PreviousField);
  const std::vector<std::uint8_t> fromBlocks = encodeSmoothMotion(field, prediction, SmoothMotionBasis::Blocks);
  CHECK(temporal[2] == 1);
  CHECK(fromBlocks[2] == 0);
  CHECK(decodeSmoothMotion(temporal.data(), temporal.size(), kDomain, m, &previous) == field);
  CHECK(decodeSmoothMotion(fromBlocks.data(), fromBlocks.size(), kDomain, m, &previous) == field);
  CHECK(decodeSmoothMotion(fromBlocks.data(), fromBlocks.size(), kDomain, m) == field);
  INFO("against the previous field " << temporal.size() << " B, against the blocks " << fromBlocks.size() << " B");
  CHECK(temporal.size() * 3 < fromBlocks.size());
  // Refused: no previous field, one of another layout, a basis no encoder writes.
  CHECK_THROWS_AS(decodeSmoothMotion(temporal.data(), temporal.size(), kDomain, m), FormatError);
  const SmoothMotion other = blockPrediction(m, kDomain, 4, 3);
  CHECK_THROWS_AS(decodeSmoothMotion(temporal.data(), temporal.size(), kDomain, m, &other), FormatError);
  std::vector<std::uint8_t> b = temporal;
  for (std::uint8_t basis : {2, 255}) {
    b[2] = basis;
    CHECK_THROWS_AS(decodeSmoothMotion(b.data(), b.size(), kDomain, m, &previous), FormatError);
  }
}

TEST_CASE("the integer displacement the decoder's contexts read is the trilinear one, to 1/1024 of a cell") {
  std::mt19937 rng(9);
  const MotionField m = blocks();
  const SmoothMotion field = randomField(blockPrediction(m, kDomain, 5, 3), 3, rng);
  std::uniform_real_distribution<double> at(-20, 150);  // beyond the grid too (its boundary cells)
  const double scale = std::ldexp(1.0, -(30 + field.stepsLog2));
  // The largest change of a component over a cell, in voxels: a bound on the rounding.
  double steepest = 0;
  for (const auto& n : field.nodes)
    for (auto c : n) steepest = std::max(steepest, 2.0 * std::abs(c) / double(1 << field.stepsLog2));
  for (int k = 0; k < 500; ++k) {
    const Vec3 p{at(rng), at(rng), at(rng)};
    const Vec3 d = field.at(p);
    const std::array<std::int64_t, 3> q = field.atFixed(p);
    for (int a = 0; a < 3; ++a) REQUIRE(std::fabs(double(q[std::size_t(a)]) * scale - d[a]) <= 3 * steepest / 1024);
  }
  // On a node, exactly its value.
  const Vec3 node{double(kDomain.origin[0] + 64), double(kDomain.origin[1] + 32), double(kDomain.origin[2] + 96)};
  const auto& v = field.nodes[field.node(2, 1, 3)];
  const std::array<std::int64_t, 3> q = field.atFixed(node);
  for (int a = 0; a < 3; ++a)
    CHECK(q[std::size_t(a)] ==
          std::int64_t(v[std::size_t(a)]) * (std::int64_t(1) << 30));  // not a shift: v may be negative
}

TEST_CASE("the previous decoded surface's planes: a tilted sheet's normal, no plane across another sheet") {
  // A sheet z = 0.3 x - 0.2 y + 0.1 sampled near the lattice, its vertices'
  // face neighbours along x and y (kNone at the edges).
  const int N = 9;
  std::vector<Vec3> positions;
  std::vector<std::uint32_t> earlier;
  for (int y = 0; y < N; ++y)
    for (int x = 0; x < N; ++x) {
      const double px = x + 0.25 * (y % 2), py = y + 0.1;  // off the lattice a little, as decoded vertices are
      positions.push_back({px, py, 0.3 * px - 0.2 * py + 0.1});
      const std::uint32_t i = std::uint32_t(positions.size() - 1);
      earlier.push_back(x > 0 ? i - 1 : ReferencePlanes::kNone);
      earlier.push_back(y > 0 ? i - std::uint32_t(N) : ReferencePlanes::kNone);
      earlier.push_back(ReferencePlanes::kNone);
    }
  // One vertex whose +x neighbour is on another sheet, 3 voxels up.
  positions[5 * N + 5][2] += 3;
  const ReferencePlanes planes(positions, earlier);
  REQUIRE(planes.size() == positions.size());
  const Vec3 n{-0.3, 0.2, 1};
  const double nn = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  for (std::size_t i = 0; i < positions.size(); ++i) {
    CAPTURE(i);
    const auto& m = planes.normal(i);
    const double mm = std::sqrt(double(m[0]) * m[0] + double(m[1]) * m[1] + double(m[2]) * m[2]);
    if (i == std::size_t(5 * N + 5)) {  // every neighbour of the moved vertex is beyond reach: no plane
      CHECK(mm == 0);
      continue;
    }
    REQUIRE(mm > 0);
    const double cosine = std::fabs(m[0] * n[0] + m[1] * n[1] + m[2] * n[2]) / (mm * nn);
    CHECK(cosine > 0.999);
  }
  // A vertex with no neighbour: no plane.
  const ReferencePlanes alone({{1, 2, 3}}, {ReferencePlanes::kNone, ReferencePlanes::kNone, ReferencePlanes::kNone});
  CHECK(alone.normal(0) == std::array<std::int64_t, 3>{0, 0, 0});
}

TEST_CASE("the shift of a referenced vertex's normal context is where the moved plane meets its normal line") {
  std::mt19937 rng(2);
  const MotionField m = blocks();
  SmoothMotion field = blockPrediction(m, kDomain, 5, 3);
  const std::array<std::int32_t, 3> c{3, -5, 2};  // (0.375, -0.625, 0.25) voxel everywhere
  for (auto& n : field.nodes) n = c;
  const std::vector<Vec3> positions{{10, 10, 10}, {11, 10.2, 10.1}, {10.1, 11, 9.8}};
  const std::uint32_t kNone = ReferencePlanes::kNone;
  const ReferencePlanes planes(positions, {kNone, kNone, kNone, 0, kNone, kNone, kNone, 0, kNone});
  const SmoothMotionPrediction prediction{&field, &planes};
  const auto& mi = planes.normal(0);
  const Vec3 mv{double(1), double(0), double(-1)};
  std::uniform_real_distribution<double> u(-1, 1);
  int shifted = 0;
  for (int k = 0; k < 200; ++k) {
    Vec3 z{u(rng), u(rng), u(rng) + 1.5};
    const double zl = std::sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2]);
    for (double& x : z) x /= zl;
    const double mz = mi[0] * z[0] + mi[1] * z[1] + mi[2] * z[2];
    const double ml = std::sqrt(double(mi[0]) * mi[0] + double(mi[1]) * mi[1] + double(mi[2]) * mi[2]);
    const double mc = mi[0] * (0.375 + mv[0]) + mi[1] * (-0.625 + mv[1]) + mi[2] * (0.25 + mv[2]);
    const double s = prediction.shift(0, positions[0], {1, 0, -1}, z);
    if (std::fabs(mz) < 0.5 * ml) {
      CHECK(s == 0);
    } else {
      CHECK(s == Approx(mc / mz).margin(1e-12));
      ++shifted;
    }
  }
  CHECK(shifted > 50);
}

TEST_CASE("atFixed is the floored trilinear sum bit for bit: off the grid, on its steps, at its far edge, NaN") {
  // The definition, as FORMAT.md states it: u = floor((p - origin) 1024 /
  // spacing), clamped to [0, (nodes - 1) 1024], cell and weight from u.
  auto definition = [](const SmoothMotion& f, const Vec3& p) {
    std::int64_t i0[3], w[3];
    for (int a = 0; a < 3; ++a) {
      const double u = std::floor((p[a] - double(f.origin[std::size_t(a)])) * std::ldexp(1.0, 10 - f.spacingLog2));
      const double top = double(f.nodesPerAxis - 1) * 1024.0;
      const std::int64_t c = !(u >= 0) ? 0 : (u > top ? std::int64_t(top) : std::int64_t(u));
      i0[a] = std::min<std::int64_t>(c / 1024, f.nodesPerAxis - 2);
      w[a] = c - i0[a] * 1024;
    }
    std::array<std::int64_t, 3> out{0, 0, 0};
    for (int c = 0; c < 8; ++c) {
      const int dx = c & 1, dy = c >> 1 & 1, dz = c >> 2;
      const std::int64_t weight = (dx ? w[0] : 1024 - w[0]) * (dy ? w[1] : 1024 - w[1]) * (dz ? w[2] : 1024 - w[2]);
      const auto& n = f.nodes[f.node(int(i0[0]) + dx, int(i0[1]) + dy, int(i0[2]) + dz)];
      for (int a = 0; a < 3; ++a) out[std::size_t(a)] += weight * std::int64_t(n[std::size_t(a)]);
    }
    return out;
  };
  std::mt19937 rng(10);
  const MotionField m = blocks();
  for (int spacing : {3, 5, 7}) {
    CAPTURE(spacing);
    const SmoothMotion field = randomField(blockPrediction(m, kDomain, spacing, 3), 3, rng);
    const double span = double((field.nodesPerAxis - 1) << spacing);  // the grid's far edge, from its origin
    std::uniform_real_distribution<double> at(-20, span + 20);
    std::uniform_int_distribution<int> step(-2048, int(span) * 1024 / (1 << spacing) + 2048);
    std::vector<double> offsets{0,       -0.0,  span,   span - 1e-9, span + 1e-9, span + double(1 << spacing) - 1e-9,
                                -1e-300, 1e300, -1e300, INFINITY,    -INFINITY,   NAN};
    for (int k = 0; k < 2000; ++k) offsets.push_back(at(rng));
    for (int k = 0; k < 2000; ++k) offsets.push_back(double(step(rng)) * double(1 << spacing) / 1024);  // on steps
    std::size_t differ = 0;
    for (std::size_t k = 0; k < offsets.size(); ++k) {
      const double x = offsets[k], y = offsets[(k * 7 + 3) % offsets.size()],
                   z = offsets[(k * 13 + 5) % offsets.size()];
      const Vec3 p{field.origin[0] + x, field.origin[1] + y, field.origin[2] + z};
      differ += field.atFixed(p) != definition(field, p);
    }
    CHECK(differ == 0);
  }
}

namespace {

// The fit as it was first written, a pair at a time (each pair's terms added
// to its nodes' sums in memory, conjugate gradients over the pairs): the
// oracle for the fit on assembled normal equations (smooth_fit_system.h).
void solveOnePairAtATime(const SmoothMotion& grid, const std::vector<MotionPair>& pairs,
                         const std::vector<Vec3>& anchor, const SmoothFitOptions& o, std::vector<Vec3>& x) {
  const std::size_t N = x.size();
  const int K = grid.nodesPerAxis;
  auto apply = [&](const std::vector<Vec3>& v, std::vector<Vec3>& y) {
    y.assign(N, Vec3{0, 0, 0});
    for (const MotionPair& q : pairs) {
      std::size_t n[8];
      double w[8];
      grid.weights(q.p, n, w);
      double s = 0;
      for (int c = 0; c < 8; ++c) s += w[c] * (q.m[0] * v[n[c]][0] + q.m[1] * v[n[c]][1] + q.m[2] * v[n[c]][2]);
      for (int c = 0; c < 8; ++c)
        for (int a = 0; a < 3; ++a) y[n[c]][a] += w[c] * q.m[a] * s;
    }
    for (int z = 0; z < K; ++z)
      for (int yy = 0; yy < K; ++yy)
        for (int xx = 0; xx < K; ++xx) {
          const std::size_t i = grid.node(xx, yy, z);
          for (int a = 0; a < 3; ++a) y[i][a] += o.anchor * v[i][a];
          const int c[3] = {xx, yy, z};
          for (int e = 0; e < 3; ++e) {
            if (c[e] + 1 >= K) continue;
            const std::size_t j = i + (e == 0 ? 1 : (e == 1 ? std::size_t(K) : std::size_t(K) * std::size_t(K)));
            for (int a = 0; a < 3; ++a) {
              const double d = o.smooth * (v[i][a] - v[j][a]);
              y[i][a] += d, y[j][a] -= d;
            }
          }
        }
  };
  std::vector<Vec3> b(N, Vec3{0, 0, 0});
  for (const MotionPair& q : pairs) {
    std::size_t n[8];
    double w[8];
    grid.weights(q.p, n, w);
    for (int c = 0; c < 8; ++c)
      for (int a = 0; a < 3; ++a) b[n[c]][a] += w[c] * q.m[a] * q.t;
  }
  for (std::size_t i = 0; i < N; ++i)
    for (int a = 0; a < 3; ++a) b[i][a] += o.anchor * anchor[i][a];
  auto dot = [&](const std::vector<Vec3>& u, const std::vector<Vec3>& v) {
    double s = 0;
    for (std::size_t i = 0; i < N; ++i) s += u[i][0] * v[i][0] + u[i][1] * v[i][1] + u[i][2] * v[i][2];
    return s;
  };
  std::vector<Vec3> r(N), Ap;
  apply(x, Ap);
  for (std::size_t i = 0; i < N; ++i)
    for (int a = 0; a < 3; ++a) r[i][a] = b[i][a] - Ap[i][a];
  std::vector<Vec3> p = r;
  double rr = dot(r, r);
  const double stop = o.tolerance * o.tolerance * std::max(1.0, dot(b, b));
  for (int it = 0; it < 2000 && rr > stop; ++it) {
    apply(p, Ap);
    const double pAp = dot(p, Ap);
    if (!(pAp > 0)) break;
    const double alpha = rr / pAp;
    for (std::size_t i = 0; i < N; ++i)
      for (int a = 0; a < 3; ++a) x[i][a] += alpha * p[i][a], r[i][a] -= alpha * Ap[i][a];
    const double next = dot(r, r);
    for (std::size_t i = 0; i < N; ++i)
      for (int a = 0; a < 3; ++a) p[i][a] = r[i][a] + next / rr * p[i][a];
    rr = next;
  }
}

// fitSmoothMotion's rounds and quantisation around the oracle.
SmoothMotion fitOnePairAtATime(const std::vector<MotionPair>& pairs, const SmoothMotion& prediction,
                               const SmoothFitOptions& o, std::vector<MotionPair>& used, std::vector<Vec3>& x) {
  const double step = 1.0 / double(1 << prediction.stepsLog2);
  std::vector<Vec3> anchor(prediction.nodes.size());
  for (std::size_t i = 0; i < anchor.size(); ++i)
    for (int a = 0; a < 3; ++a) anchor[i][a] = prediction.nodes[i][std::size_t(a)] * step;
  x = anchor;
  used = pairs;
  for (int round = 0; round < o.rounds; ++round) {
    solveOnePairAtATime(prediction, used, anchor, o, x);
    if (round + 1 >= o.rounds) break;
    std::vector<MotionPair> next;
    for (const MotionPair& q : used) {
      std::size_t n[8];
      double w[8];
      prediction.weights(q.p, n, w);
      double s = 0;
      for (int c = 0; c < 8; ++c) s += w[c] * (q.m[0] * x[n[c]][0] + q.m[1] * x[n[c]][1] + q.m[2] * x[n[c]][2]);
      if (std::fabs(s - q.t) <= o.reject) next.push_back(q);
    }
    used.swap(next);
  }
  SmoothMotion out = prediction;
  const double limit = double(SmoothMotion::kMaxVoxels * (1 << prediction.stepsLog2));
  for (std::size_t i = 0; i < x.size(); ++i)
    for (int a = 0; a < 3; ++a) {
      const double v = std::round(x[i][a] / step);
      out.nodes[i][std::size_t(a)] = std::int32_t(!(v >= -limit) ? -limit : (v > limit ? limit : v));
    }
  return out;
}

// The largest difference between two solutions, in voxels.
double largestDifference(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double e = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (int c = 0; c < 3; ++c) e = std::max(e, std::fabs(a[i][std::size_t(c)] - b[i][std::size_t(c)]));
  return e;
}

}  // namespace

TEST_CASE("the fit on assembled normal equations gives the field a pair at a time gives, to 1e-6 voxel",
          "[smooth][fit]") {
  std::mt19937 rng(11);
  const SmoothMotion prediction = blockPrediction(blocks(), kDomain, 5, 3);
  const SmoothMotion truth = randomField(prediction, 1.5, rng);
  std::vector<MotionPair> pairs = pairsOf(truth, 6000, rng);
  std::uniform_real_distribution<double> off(-1.5, 1.5);
  for (std::size_t i = 0; i < pairs.size(); i += 7) pairs[i].t += off(rng);  // some beyond `reject`: rounds drop them
  // At random (runs of one or two pairs), then by cell (long runs, as a
  // surface's vertex order gives them).
  for (const bool byCell : {false, true}) {
    INFO("pairs by cell " << byCell);
    if (byCell)
      std::stable_sort(pairs.begin(), pairs.end(), [&](const MotionPair& a, const MotionPair& b) {
        std::size_t na[8], nb[8];
        double w[8];
        prediction.weights(a.p, na, w);
        prediction.weights(b.p, nb, w);
        return na[0] < nb[0];
      });
    SmoothFitOptions o;   // the encoder's: 3 rounds ...
    o.tolerance = 1e-10;  // ... both solved to the end (the default stop leaves ~1e-3 voxel of either's own)
    std::vector<MotionPair> kept, keptOracle;
    std::vector<Vec3> solution, solutionOracle;
    const SmoothMotion fitted = fitSmoothMotion(pairs, prediction, o, &kept, &solution);
    const SmoothMotion oracle = fitOnePairAtATime(pairs, prediction, o, keptOracle, solutionOracle);
    // Not the same doubles (other sums in another order, another
    // iteration), the same least squares.
    CHECK(largestDifference(solution, solutionOracle) <= 1e-6);
    CHECK(largestNodeError(fitted, oracle) <= 1);  // a node within 1e-6 of a half step may round either way
    REQUIRE(kept.size() == keptOracle.size());
    CHECK(kept.size() < pairs.size());  // the rounds dropped some: they saw the same misfits
    for (std::size_t k = 0; k < kept.size(); ++k) CHECK(kept[k].t == keptOracle[k].t);
  }
}

TEST_CASE("the assembled fit would fail the oracle without any one of its terms", "[smooth][fit]") {
  // What 1e-6 above distinguishes: a fit missing the smoothness, the
  // anchor, or a pair's terms is far more than 1e-6 voxel from the full one.
  std::mt19937 rng(12);
  const SmoothMotion prediction = blockPrediction(blocks(), kDomain, 5, 3);
  const SmoothMotion truth = randomField(prediction, 1.5, rng);
  std::vector<MotionPair> pairs = pairsOf(truth, 3000, rng);
  std::normal_distribution<double> noise(0, 0.2);
  for (MotionPair& q : pairs) q.t += noise(rng);  // inconsistent pairs: every term moves the solution
  SmoothFitOptions o;
  o.rounds = 1;
  o.tolerance = 1e-10;
  std::vector<MotionPair> used;
  std::vector<Vec3> full, solution;
  fitSmoothMotion(pairs, prediction, o, nullptr, &full);
  fitOnePairAtATime(pairs, prediction, o, used, solution);
  CHECK(largestDifference(full, solution) <= 1e-6);
  SmoothFitOptions noSmooth = o, noAnchor = o;
  noSmooth.smooth = 0;
  noAnchor.anchor = 0;
  fitOnePairAtATime(pairs, prediction, noSmooth, used, solution);
  CHECK(largestDifference(full, solution) > 1e-3);
  fitOnePairAtATime(pairs, prediction, noAnchor, used, solution);
  CHECK(largestDifference(full, solution) > 1e-3);
  fitOnePairAtATime(std::vector<MotionPair>(pairs.begin() + 1, pairs.end()), prediction, o, used, solution);
  CHECK(largestDifference(full, solution) > 1e-6);  // one pair of 3,000 dropped
}
