// band_code.h: the narrow band's x86-64-v3 code gives the baseline code's
// band bit for bit (distances, sides, blocks), on a bumpy closed surface and
// on a soup of small random triangles with degenerate ones among them. On a
// CPU without x86-64-v3 (or a build without it) the baseline must be the
// code in use and the v3 code must refuse to run.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include "isoz/levelset/band_code.h"

using namespace isoz::levelset;

namespace {

struct Mesh {
  std::vector<std::array<float, 3>> points;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

// A sphere of radius r with bumps of up to `bump` voxels, slices x stacks
// quads split in two: smooth parts, saddles and vertices of every valence
// the poles give.
Mesh bumpySphere(double r, double bump, int slices, int stacks) {
  Mesh m;
  const double pi = 3.14159265358979323846;
  const double c[3] = {40.3, 37.7, 41.1};
  for (int j = 0; j <= stacks; ++j)
    for (int i = 0; i < slices; ++i) {
      const double th = pi * j / stacks, ph = 2 * pi * i / slices;
      const double rr = r + bump * std::sin(5 * th) * std::cos(3 * ph) + 0.4 * bump * std::sin(11 * ph + 2 * th);
      m.points.push_back({float(c[0] + rr * std::sin(th) * std::cos(ph)),
                          float(c[1] + rr * std::sin(th) * std::sin(ph)), float(c[2] + rr * std::cos(th))});
    }
  for (int j = 0; j < stacks; ++j)
    for (int i = 0; i < slices; ++i) {
      const std::uint32_t a = std::uint32_t(j * slices + i), b = std::uint32_t(j * slices + (i + 1) % slices),
                          d = a + std::uint32_t(slices), e = b + std::uint32_t(slices);
      m.triangles.push_back({a, d, b});
      m.triangles.push_back({b, d, e});
    }
  return m;
}

// Small random triangles (up to 3 voxels wide) in a 40^3 box, a tenth of
// them degenerate (two corners the same, or three on a line), some sharing
// vertices with the previous one.
Mesh randomSoup(std::uint32_t seed, int count) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> box(-20, 20), off(-1.5f, 1.5f), unit(0, 1);
  Mesh m;
  for (int t = 0; t < count; ++t) {
    const std::array<float, 3> a{box(rng), box(rng), box(rng)};
    std::array<float, 3> b{a[0] + off(rng), a[1] + off(rng), a[2] + off(rng)};
    std::array<float, 3> c{a[0] + off(rng), a[1] + off(rng), a[2] + off(rng)};
    const float kind = unit(rng);
    if (kind < 0.05f)
      c = b;  // two corners at one place
    else if (kind < 0.1f)
      c = {a[0] + 2 * (b[0] - a[0]), a[1] + 2 * (b[1] - a[1]), a[2] + 2 * (b[2] - a[2])};  // on a line
    const std::uint32_t n = std::uint32_t(m.points.size());
    if (t > 0 && unit(rng) < 0.3f) {  // share an edge with the last triangle
      const std::array<float, 3>& q = m.points[n - 1];
      m.points.push_back({q[0] + off(rng), q[1] + off(rng), q[2] + off(rng)});
      m.triangles.push_back({n - 1, n - 2, n});
    } else {
      m.points.push_back(a), m.points.push_back(b), m.points.push_back(c);
      m.triangles.push_back({n, n + 1, n + 2});
    }
  }
  return m;
}

// Counts the points whose bits differ between the two codes' bands.
std::size_t differences(const Mesh& m, float halfWidth, bool sides) {
  const auto base = narrowBandDistancesWith(BandCode::baseline, m.points, m.triangles, halfWidth, 6.0f, sides);
  const auto wide = narrowBandDistancesWith(BandCode::x86_64_v3, m.points, m.triangles, halfWidth, 6.0f, sides);
  REQUIRE(base);
  REQUIRE(wide);
  REQUIRE(base->blockOrigins == wide->blockOrigins);
  REQUIRE(base->distance.size() == wide->distance.size());
  REQUIRE(base->behind.size() == wide->behind.size());
  std::size_t finite = 0, differ = 0;
  for (std::size_t i = 0; i < base->distance.size(); ++i) {
    finite += std::isfinite(base->distance[i]);
    differ += std::memcmp(&base->distance[i], &wide->distance[i], sizeof(float)) != 0 ||
              (sides && base->behind[i] != wide->behind[i]);
  }
  INFO(finite << " band points");
  CHECK(finite > 10000);  // a band to compare
  return differ;
}

}  // namespace

TEST_CASE("the band's x86-64-v3 code gives the baseline's band bit for bit", "[levelset][band_code]") {
  if (!bandCodeRuns(BandCode::x86_64_v3)) {
    WARN("no x86-64-v3 here: only the baseline is checked");
    CHECK(bandCodeInUse() == BandCode::baseline);
    const Mesh m = bumpySphere(10, 1, 24, 12);
    CHECK_THROWS_AS(narrowBandDistancesWith(BandCode::x86_64_v3, m.points, m.triangles, 3.0f), std::invalid_argument);
    return;
  }
  const Mesh sphere = bumpySphere(30, 3, 400, 200), soup = randomSoup(35, 20000);
  for (const float w : {3.0f, 2.5f})
    for (const bool sides : {false, true}) {
      INFO("half width " << w << (sides ? ", with sides" : ""));
      CHECK(differences(sphere, w, sides) == 0);
      CHECK(differences(soup, w, sides) == 0);
    }
}
