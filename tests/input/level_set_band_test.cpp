// The .vdb output's own narrow band (narrow_band.h) against brute force, and
// the level set it gives against the stream's signs and OpenVDB's
// meshToLevelSet.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include <openvdb/tools/LevelSetSphere.h>
#include <openvdb/tools/MeshToVolume.h>
#include <tbb/task_arena.h>

#include "isoz/codec.h"
#include "isoz/core/octree/point_signs.h"
#include "isoz/decoder.h"
#include "isoz/input.h"
#include "isoz/levelset/level_set_output.h"
#include "isoz/levelset/narrow_band.h"
#include "levelset/openvdb_level_set.h"
#include "levelset/point_triangle_distance.h"

using namespace isoz;
using namespace isoz::levelset;

namespace {

struct Soup {
  std::vector<std::array<float, 3>> points;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

// A UV sphere with triangles about one voxel wide, off the lattice.
Soup uvSphere(double cx, double cy, double cz, double r, int slices, int stacks) {
  Soup s;
  const double pi = std::acos(-1.0);
  s.points.push_back({float(cx), float(cy), float(cz + r)});
  for (int i = 1; i < stacks; ++i)
    for (int j = 0; j < slices; ++j) {
      const double th = pi * i / stacks, ph = 2 * pi * j / slices;
      s.points.push_back({float(cx + r * std::sin(th) * std::cos(ph)), float(cy + r * std::sin(th) * std::sin(ph)),
                          float(cz + r * std::cos(th))});
    }
  s.points.push_back({float(cx), float(cy), float(cz - r)});
  const std::uint32_t south = std::uint32_t(s.points.size() - 1);
  auto ring = [&](int i, int j) { return std::uint32_t(1 + (i - 1) * slices + (j % slices)); };
  for (int j = 0; j < slices; ++j) {
    s.triangles.push_back({0, ring(1, j), ring(1, j + 1)});
    s.triangles.push_back({south, ring(stacks - 1, j + 1), ring(stacks - 1, j)});
    for (int i = 1; i + 1 < stacks; ++i) {
      s.triangles.push_back({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
      s.triangles.push_back({ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
    }
  }
  return s;
}

// The band's distance at an index point, +inf where it has none.
float bandAt(const NarrowBand& band, int x, int y, int z) {
  for (std::size_t b = 0; b < band.blockOrigins.size(); ++b) {
    const auto& o = band.blockOrigins[b];
    if (x >= o[0] && x < o[0] + 8 && y >= o[1] && y < o[1] + 8 && z >= o[2] && z < o[2] + 8)
      return band.distance[b * NarrowBand::kBlockPoints + std::size_t((x - o[0]) + 8 * (y - o[1]) + 64 * (z - o[2]))];
  }
  return std::numeric_limits<float>::infinity();
}

// The soup's distance at an index point, by brute force over its triangles.
double bruteForceDistance(const Soup& s, int x, int y, int z) {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& t : s.triangles)
    d = std::min(d, test::pointTriangleDistance({double(x), double(y), double(z)}, s.points[t[0]], s.points[t[1]],
                                                s.points[t[2]]));
  return d;
}

// The brute force for many points: exact up to `limit`, some value above
// `limit` beyond it (a triangle whose box is farther than the best so far or
// than the limit is not measured).
class BoundedBruteForce {
 public:
  BoundedBruteForce(const Soup& s, double limit) : s_(s), limit_(limit) {
    for (const auto& t : s.triangles) {
      std::array<double, 6> b{};
      for (int a = 0; a < 3; ++a) {
        b[std::size_t(a)] = std::min({s.points[t[0]][a], s.points[t[1]][a], s.points[t[2]][a]});
        b[std::size_t(a + 3)] = std::max({s.points[t[0]][a], s.points[t[1]][a], s.points[t[2]][a]});
      }
      boxes_.push_back(b);
    }
  }
  double operator()(int x, int y, int z) const {
    const double p[3] = {double(x), double(y), double(z)};
    double d = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < boxes_.size(); ++i) {
      double gap2 = 0;
      for (int a = 0; a < 3; ++a) {
        const double g = std::max({boxes_[i][std::size_t(a)] - p[a], p[a] - boxes_[i][std::size_t(a + 3)], 0.0});
        gap2 += g * g;
      }
      const double bound = std::min(d, limit_);
      if (gap2 > bound * bound) continue;
      const auto& t = s_.triangles[i];
      d = std::min(d,
                   test::pointTriangleDistance({p[0], p[1], p[2]}, s_.points[t[0]], s_.points[t[1]], s_.points[t[2]]));
    }
    return d;
  }

 private:
  const Soup& s_;
  double limit_;
  std::vector<std::array<double, 6>> boxes_;
};

// Every lattice point of the box |x|, |y| <= xyReach, |z| <= zReach against
// the brute force: the points closer than the half width w (to 1e-5), those
// of them the band misses or holds at another distance (the worst by how
// much), and the points beyond w that it holds.
struct BandAgreement {
  std::size_t inBand = 0, inexact = 0, missing = 0, extra = 0;
  double worst = 0;
};

BandAgreement compareWithBruteForce(const NarrowBand& band, const BoundedBruteForce& bruteForce, float w, int xyReach,
                                    int zReach) {
  BandAgreement a;
  for (int z = -zReach; z <= zReach; ++z)
    for (int y = -xyReach; y <= xyReach; ++y)
      for (int x = -xyReach; x <= xyReach; ++x) {
        const double d = bruteForce(x, y, z);
        const float got = bandAt(band, x, y, z);
        if (d < w - 1e-5) {
          ++a.inBand;
          if (!std::isfinite(got)) {
            ++a.missing;
            continue;
          }
          a.worst = std::max(a.worst, std::fabs(double(got) - d));
          a.inexact += std::fabs(double(got) - d) > 1e-5;
        } else if (d > w + 1e-5) {
          a.extra += std::isfinite(got);
        }
      }
  return a;
}
}  // namespace

TEST_CASE("the narrow band holds every point closer than the half width, at its distance", "[input][output]") {
  // Centred off the lattice and across negative coordinates and block edges.
  const Soup s = uvSphere(-3.3, 4.2, 9.6, 6.1, 40, 20);
  const float w = 3.0f;
  const std::optional<NarrowBand> band = narrowBandDistances(s.points, s.triangles, w);
  REQUIRE(band);
  // OpenVDB's meshToLevelSet on the same triangles (voxel 1: index = world), for scale.
  std::vector<openvdb::Vec3s> vp;
  for (const auto& p : s.points) vp.emplace_back(p[0], p[1], p[2]);
  std::vector<openvdb::Vec3I> vt;
  for (const auto& t : s.triangles) vt.emplace_back(t[0], t[1], t[2]);
  openvdb::initialize();
  const auto vdb = openvdb::tools::meshToLevelSet<openvdb::FloatGrid>(
      *openvdb::math::Transform::createLinearTransform(1.0), vp, vt, w);
  auto acc = vdb->getConstAccessor();
  std::size_t inBand = 0, inexact = 0, missing = 0, extra = 0, vdbInexact = 0;
  double worst = 0, sum = 0, vdbWorst = 0, vdbSum = 0;
  for (int z = -2; z <= 21; ++z)
    for (int y = -7; y <= 15; ++y)
      for (int x = -14; x <= 8; ++x) {
        const double d = bruteForceDistance(s, x, y, z);
        const float got = bandAt(*band, x, y, z);
        if (d < w - 1e-4) {
          ++inBand;
          const double vdbErr = std::fabs(std::fabs(double(acc.getValue(openvdb::Coord(x, y, z)))) - d);
          vdbWorst = std::max(vdbWorst, vdbErr);
          vdbSum += vdbErr;
          vdbInexact += vdbErr > 1e-4;
          if (!std::isfinite(got)) {
            ++missing;
            continue;
          }
          const double err = double(got) - d;
          CHECK(err > -1e-4);  // never nearer than the surface: every value is some triangle's distance
          worst = std::max(worst, err);
          sum += err;
          inexact += err > 1e-4;
        } else if (d > w + 1e-4) {
          extra += std::isfinite(got);
        }
      }
  INFO(inBand << " points in the band; isoz: " << inexact << " inexact, mean error " << sum / inBand << ", worst "
              << worst << "; OpenVDB: " << vdbInexact << " inexact, mean " << vdbSum / inBand << ", worst "
              << vdbWorst);
  CHECK(inBand > 2500);
  CHECK(missing == 0);
  CHECK(extra == 0);
  // Every point's nearest feature (a triangle's inside, an edge, a vertex)
  // scans its region, so every value is the exact distance (to float
  // rounding); OpenVDB's band is off at 5% of the points by up to 0.17.
  CHECK(inexact == 0);
  CHECK(worst <= 1e-4);
  CHECK(worst <= vdbWorst);
}

TEST_CASE("the narrow band of a bumpy surface (saddles, sharp and wide vertices) is the brute force's",
          "[input][output]") {
  // A coarse sphere whose vertices move in or out by up to a third of its
  // radius: folded fans, saddles and cones of every width, where the
  // vertices' cones (and empty_cone.h's proof that most hold no point) matter.
  const int slices = GENERATE(24, 16, 10);
  Soup s = uvSphere(2.7, -1.4, 5.3, 5.5, slices, slices / 2);
  std::mt19937 rng(static_cast<std::uint32_t>(slices));
  std::uniform_real_distribution<double> bump(0.7, 1.3);
  for (auto& p : s.points) {
    const double k = bump(rng);
    p = {float(2.7 + (p[0] - 2.7) * k), float(-1.4 + (p[1] + 1.4) * k), float(5.3 + (p[2] - 5.3) * k)};
  }
  const float w = 3.0f;
  const std::optional<NarrowBand> band = narrowBandDistances(s.points, s.triangles, w);
  REQUIRE(band);
  std::size_t inBand = 0, inexact = 0, missing = 0, extra = 0;
  double worst = 0;
  for (int z = -7; z <= 18; ++z)
    for (int y = -14; y <= 12; ++y)
      for (int x = -11; x <= 16; ++x) {
        const double d = bruteForceDistance(s, x, y, z);
        const float got = bandAt(*band, x, y, z);
        if (d < w - 1e-4) {
          ++inBand;
          if (!std::isfinite(got)) {
            ++missing;
            continue;
          }
          worst = std::max(worst, double(got) - d);
          inexact += std::fabs(double(got) - d) > 1e-4;
        } else if (d > w + 1e-4) {
          extra += std::isfinite(got);
        }
      }
  INFO(slices << " slices, " << inBand << " points in the band: " << missing << " missing, " << inexact
              << " inexact, worst " << worst);
  CHECK(inBand > 2000);
  CHECK(missing == 0);
  CHECK(extra == 0);
  CHECK(inexact == 0);
}

namespace {

// A grid of jittered vertices, each quad split along a random diagonal: on
// `surface` (u, v in [0, 1) -> a point), wrapping in u and v when asked.
template <typename Surface>
Soup jitteredGrid(int nu, int nv, bool wrapU, bool wrapV, double jitter, std::uint32_t seed, Surface&& surface) {
  Soup s;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> shake(-jitter, jitter);
  std::bernoulli_distribution flip(0.5);
  const int pu = wrapU ? nu : nu + 1, pv = wrapV ? nv : nv + 1;
  for (int j = 0; j < pv; ++j)
    for (int i = 0; i < pu; ++i) {
      const std::array<double, 3> p = surface(double(i) / nu, double(j) / nv);
      s.points.push_back({float(p[0] + shake(rng)), float(p[1] + shake(rng)), float(p[2] + shake(rng))});
    }
  auto at = [&](int i, int j) { return std::uint32_t((j % pv) * pu + (i % pu)); };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const std::uint32_t a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
      if (flip(rng)) {
        s.triangles.push_back({a, b, c}), s.triangles.push_back({a, c, d});
      } else {
        s.triangles.push_back({a, b, d}), s.triangles.push_back({b, c, d});
      }
    }
  return s;
}

}  // namespace

TEST_CASE("the narrow band of saddles and noise (prisms that hold their halves of the edges' wedges) is exact",
          "[input][output]") {
  // Where a triangle's prism holds its half of an edge's wedge and the wedge
  // is not scanned, the half can reach past the prism's other walls near the
  // edge's ends (an edge bent the other way: a saddle; an obtuse corner):
  // the torus's inside is saddles everywhere, the jitter bends neighbouring
  // edges both ways and the random diagonals make obtuse corners; the egg
  // crate has saddles, bumps, pits and a border.
  const double pi = std::acos(-1.0);
  const int seed = GENERATE(1, 2);
  const bool torus = GENERATE(true, false);
  const double jitter = GENERATE(0.0, 0.12, 0.3);
  const Soup s = torus ? jitteredGrid(60, 26, true, true, jitter, std::uint32_t(seed),
                                      [&](double u, double v) {
                                        const double a = 2 * pi * u, b = 2 * pi * v, r = 9.3 + 4.1 * std::cos(b);
                                        return std::array<double, 3>{0.37 + r * std::cos(a), -0.21 + r * std::sin(a),
                                                                     0.13 + 4.1 * std::sin(b)};
                                      })
                       : jitteredGrid(30, 30, false, false, jitter, std::uint32_t(seed), [&](double u, double v) {
                           const double x = -13.6 + 27 * u, y = -13.2 + 27 * v;
                           return std::array<double, 3>{x, y, 0.3 + 2.6 * std::sin(x / 2.3) * std::sin(y / 1.9)};
                         });
  const float w = 3.0f;
  const std::optional<NarrowBand> band = narrowBandDistances(s.points, s.triangles, w);
  REQUIRE(band);
  const BoundedBruteForce bruteForce(s, w + 1e-3);
  const auto [inBand, inexact, missing, extra, worst] = compareWithBruteForce(*band, bruteForce, w, 17, torus ? 9 : 7);
  INFO((torus ? "torus" : "egg crate") << ", jitter " << jitter << ", seed " << seed << ": " << inBand
                                       << " points in the band: " << missing << " missing, " << inexact
                                       << " inexact, worst " << worst);
  CHECK(inBand > 7000);
  CHECK(missing == 0);
  CHECK(extra == 0);
  CHECK(inexact == 0);
}

// Quads as indexTriangles gives them, fans (c, a, b), (c, b, d), each bent
// along its diagonal c b by a chosen angle, and pentagons and hexagons
// (fans of three and four): `cells` cells 0.6-2.2 voxels wide, turned and
// placed at random in a 24^3 box, each with its own vertices (every edge a
// border but the diagonals), b and d on either side of the diagonal so that
// the two triangles' normals are up to `maxBendDegrees` apart; every eighth
// cell nearly degenerate in each of two ways (d almost on the diagonal, a
// almost b). Made for a
// band that scans a quad as one region (docs/notes/2026-12-25-band-by-polygon.md:
// the region's hull had to hold the other triangle's normal at the
// diagonal's ends and the diagonal's wedge), and kept: fans bent to 80
// degrees, thin triangles and open borders.
Soup bentQuads(int cells, double maxBendDegrees, std::uint32_t seed) {
  Soup s;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double pi = std::acos(-1.0);
  auto add = [&](const std::array<double, 3>& p) {
    s.points.push_back({float(p[0]), float(p[1]), float(p[2])});
    return std::uint32_t(s.points.size() - 1);
  };
  for (int k = 0; k < cells; ++k) {
    const double size = 0.6 + 1.6 * unit(rng), bend = maxBendDegrees * pi / 180 * unit(rng);
    const bool convex = unit(rng) < 0.5;
    // A random rotation (axis and angle) and a place in a 24^3 box.
    const double th = 2 * pi * unit(rng), ph = std::acos(2 * unit(rng) - 1), an = 2 * pi * unit(rng);
    const std::array<double, 3> ax{std::sin(ph) * std::cos(th), std::sin(ph) * std::sin(th), std::cos(ph)};
    const std::array<double, 3> at{-12 + 24 * unit(rng), -12 + 24 * unit(rng), -12 + 24 * unit(rng)};
    auto place = [&](double x, double y, double z) {
      // Rodrigues' rotation of (x, y, z) about ax by an, then the shift.
      const double c = std::cos(an), sn = std::sin(an);
      const double d = ax[0] * x + ax[1] * y + ax[2] * z;
      const std::array<double, 3> cr{ax[1] * z - ax[2] * y, ax[2] * x - ax[0] * z, ax[0] * y - ax[1] * x};
      return std::array<double, 3>{at[0] + x * c + cr[0] * sn + ax[0] * d * (1 - c),
                                   at[1] + y * c + cr[1] * sn + ax[1] * d * (1 - c),
                                   at[2] + z * c + cr[2] * sn + ax[2] * d * (1 - c)};
    };
    const int kind = k % 8;
    if (kind == 6 || kind == 7) {
      // A pentagon or hexagon: a fan from c over a bent arc of corners.
      const int corners = kind == 6 ? 5 : 6;
      std::vector<std::uint32_t> v;
      for (int i = 0; i < corners; ++i) {
        const double a = 2 * pi * i / corners;
        v.push_back(add(
            place(size * std::cos(a), size * std::sin(a), (convex ? 1 : -1) * 0.4 * size * std::sin(bend) * (i % 2))));
      }
      for (int i = 1; i + 1 < corners; ++i) s.triangles.push_back({v[0], v[std::size_t(i)], v[std::size_t(i + 1)]});
      continue;
    }
    // The diagonal c b along x; a on one side (y < 0), d on the other, each
    // triangle turned about the diagonal by half the bend.
    const double half = 0.5 * bend * (convex ? 1 : -1);
    double ay = -size * (0.4 + 0.6 * unit(rng)), dy = size * (0.4 + 0.6 * unit(rng));
    double ax0 = size * unit(rng), dx0 = size * unit(rng), bx = size * (1 + 0.3 * unit(rng));
    if (kind == 4) dy = 1e-4 * size;             // d nearly on the diagonal
    if (kind == 5) ax0 = bx - 1e-5, ay = -1e-5;  // a nearly b
    const std::uint32_t c = add(place(0, 0, 0)), b = add(place(bx, 0, 0));
    const std::uint32_t a = add(place(ax0, ay * std::cos(half), -ay * std::sin(half)));
    const std::uint32_t d = add(place(dx0, dy * std::cos(half), dy * std::sin(half)));
    s.triangles.push_back({c, a, b}), s.triangles.push_back({c, b, d});
  }
  return s;
}

TEST_CASE("the narrow band of bent quads and of pentagons and hexagons is exact", "[input][output]") {
  // Bends of up to 20, 45 and 80 degrees: every point within the half width
  // at the brute force's distance, none missing or extra.
  const double maxBend = GENERATE(20.0, 45.0, 80.0);
  const int seed = GENERATE(1, 2, 3);
  const Soup s = bentQuads(400, maxBend, std::uint32_t(seed));
  const float w = 3.0f;
  const std::optional<NarrowBand> band = narrowBandDistances(s.points, s.triangles, w);
  REQUIRE(band);
  const BoundedBruteForce bruteForce(s, w + 1e-3);
  const auto [inBand, inexact, missing, extra, worst] = compareWithBruteForce(*band, bruteForce, w, 16, 16);
  INFO("bends up to " << maxBend << " degrees, seed " << seed << ": " << inBand << " points in the band: " << missing
                      << " missing, " << inexact << " inexact, worst " << worst);
  CHECK(inBand > 20000);
  CHECK(missing == 0);
  CHECK(extra == 0);
  CHECK(inexact == 0);
}

TEST_CASE("the narrow band does not depend on the thread count", "[input][output]") {
  const Soup s = uvSphere(20.5, 18.25, 21.75, 12.3, 80, 40);
  const std::optional<NarrowBand> two = narrowBandDistances(s.points, s.triangles, 3.0f);
  std::optional<NarrowBand> one;
  tbb::task_arena(1).execute([&] { one = narrowBandDistances(s.points, s.triangles, 3.0f); });
  REQUIRE(one);
  REQUIRE(two);
  CHECK(one->blockOrigins == two->blockOrigins);
  CHECK(std::memcmp(one->distance.data(), two->distance.data(), one->distance.size() * sizeof(float)) == 0);
}

TEST_CASE("the narrow band declines coarse triangles and refuses bad ones", "[input][output]") {
  Soup s;
  s.points = {{0, 0, 0}, {10, 0, 0}, {0, 1, 0}};
  s.triangles = {{0, 1, 2}};
  CHECK_FALSE(narrowBandDistances(s.points, s.triangles, 3.0f));  // 10 voxels wide: OpenVDB's method takes it
  s.points[1] = {1, 0, 0};
  CHECK(narrowBandDistances(s.points, s.triangles, 3.0f));
  s.triangles = {{0, 1, 3}};
  CHECK_THROWS_AS(narrowBandDistances(s.points, s.triangles, 3.0f), std::invalid_argument);
  s.triangles = {{0, 1, 2}};
  s.points[2] = {0, std::numeric_limits<float>::quiet_NaN(), 0};
  CHECK_THROWS_AS(narrowBandDistances(s.points, s.triangles, 3.0f), std::invalid_argument);
  s.points[2] = {0, 1, 0};
  CHECK_THROWS_AS(narrowBandDistances(s.points, s.triangles, 6.0f), std::invalid_argument);  // reach past one block
}

TEST_CASE("a decoded stream's level set has the stream's signs and OpenVDB's distances", "[input][output]") {
  openvdb::initialize();
  // A sphere level set, coded in bricks, so the inside points are gathered brick by brick.
  InputGrid in;
  in.grid = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(23.3f, openvdb::Vec3f(1.7f, -4.2f, 30.1f), 1.0f);
  in.iso = 0;
  in.inside = Inside::Below;
  in.name = "ball";
  BuiltOctree built = buildOctree(in);
  EncodeOptions opt;
  opt.brickLevel = 2;
  const std::vector<std::uint8_t> bytes = encodeStream(built.octree, built.header, opt);
  SparseBitGrid inside;
  const DecodedSurface s = decodeSurfaceByBricks(bytes.data(), bytes.size(), {}, nullptr, &inside);
  REQUIRE(s.decoded.bricksDecoded > 1);

  // The gathered points are the whole octree's.
  const Domain& d = built.header.domain;
  const SparseBitGrid whole = insidePoints(built.octree);
  const std::uint32_t n = std::uint32_t(1) << d.levels;
  std::size_t differ = 0, insideCount = 0;
  for (std::uint32_t z = 0; z < n; ++z)
    for (std::uint32_t y = 0; y < n; ++y)
      for (std::uint32_t x = 0; x < n; ++x) {
        differ += inside.test(x, y, z) != whole.test(x, y, z);
        insideCount += whole.test(x, y, z);
      }
  CHECK(insideCount > 40000);
  CHECK(differ == 0);

  const openvdb::FloatGrid::Ptr ours = levelSetGrid(s.mesh, s.decoded.header, &inside);
  const openvdb::FloatGrid::Ptr theirs = test::openvdbLevelSet(s.mesh, s.decoded.header);
  CHECK(ours->getName() == "ball");
  CHECK(ours->getGridClass() == openvdb::GRID_LEVEL_SET);
  CHECK(ours->background() == Approx(theirs->background()));
  const double voxel = ours->voxelSize()[0];
  // Every active voxel's sign is the stream's; its distance is OpenVDB's
  // (which renormalises its band, so not to the last bit).
  auto acc = theirs->getConstAccessor();
  std::size_t active = 0, compared = 0, signWrong = 0;
  double sumDiff = 0;
  for (auto it = ours->cbeginValueOn(); it; ++it) {
    const openvdb::Coord c = it.getCoord();
    ++active;
    const std::int64_t x = c.x() - d.origin[0], y = c.y() - d.origin[1], z = c.z() - d.origin[2];
    const bool in = x >= 0 && y >= 0 && z >= 0 && x < n && y < n && z < n &&
                    inside.test(std::uint32_t(x), std::uint32_t(y), std::uint32_t(z));
    signWrong += (*it < 0) != in;
    float v;
    if (acc.probeValue(c, v) && (v < 0) == (*it < 0)) {
      ++compared;
      sumDiff += std::fabs(double(v) - double(*it)) / voxel;
    }
  }
  CHECK(signWrong == 0);
  const double ratio = double(active) / double(theirs->activeVoxelCount());
  CHECK(ratio > 0.98);
  CHECK(ratio < 1.02);
  REQUIRE(compared > active * 9 / 10);
  CHECK(sumDiff / double(compared) < 0.03);
  // Inactive values and tiles are signed too: deep inside and far outside.
  const openvdb::Coord centre = ours->transform().worldToIndexCellCentered(openvdb::Vec3d(1.7, -4.2, 30.1));
  CHECK(ours->tree().getValue(centre) < 0);
  CHECK(ours->tree().getValue(centre.offsetBy(200, 0, 0)) > 0);
}
