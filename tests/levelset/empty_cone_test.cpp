// empty_cone.h: the proof that a vertex's cone holds no lattice point,
// against brute force over every lattice point within the reach, on random
// fans: nearly flat (thin cones and saddles, as on a fine mesh), bent
// (wide cones, where the bound's boxes are large) and folded.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "isoz/levelset/empty_cone.h"

using namespace isoz::levelset;

namespace {

struct Dir {
  double x, y, z;
};

struct Fan {
  Dir P;
  std::vector<Dir> dir;
  std::vector<std::array<int, 2>> faces;  // (a, b): the triangle (P, a, b) in its winding
};

// n edges at increasing angles about a random axis, each raised from the
// plane across it by up to `tilt` radians (either way), the triangles
// between neighbours, wound one way or the other.
Fan randomFan(std::mt19937& rng, int n, double tilt) {
  std::uniform_real_distribution<double> unit(0, 1), sym(-1, 1);
  const double pi = std::acos(-1.0);
  Fan f;
  f.P = {100 + unit(rng), 200 + unit(rng), 300 + unit(rng)};
  // An orthonormal frame about a random axis.
  Dir a{sym(rng), sym(rng), sym(rng)};
  double l = std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
  a = {a.x / l, a.y / l, a.z / l};
  Dir t = std::fabs(a.x) < 0.9 ? Dir{0, -a.z, a.y} : Dir{-a.z, 0, a.x};
  l = std::sqrt(t.x * t.x + t.y * t.y + t.z * t.z);
  t = {t.x / l, t.y / l, t.z / l};
  const Dir s{a.y * t.z - a.z * t.y, a.z * t.x - a.x * t.z, a.x * t.y - a.y * t.x};
  // Angles: n sorted random ones, so that sectors vary (some near a half turn).
  std::vector<double> angle(static_cast<std::size_t>(n));
  for (double& x : angle) x = 2 * pi * unit(rng);
  std::sort(angle.begin(), angle.end());
  const double bias = tilt * sym(rng);  // a common tilt: a convex or concave vertex
  for (int i = 0; i < n; ++i) {
    const double e = std::max(-1.5, std::min(1.5, bias + tilt * sym(rng)));
    const double c = std::cos(angle[std::size_t(i)]), sn = std::sin(angle[std::size_t(i)]);
    const double ce = std::cos(e), se = std::sin(e);
    f.dir.push_back({ce * (c * t.x + sn * s.x) + se * a.x, ce * (c * t.y + sn * s.y) + se * a.y,
                     ce * (c * t.z + sn * s.z) + se * a.z});
  }
  const bool reversed = unit(rng) < 0.5;
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    f.faces.push_back(reversed ? std::array<int, 2>{j, i} : std::array<int, 2>{i, j});
  }
  return f;
}

// Whether some lattice point within `reach` of P is within `slack` of every half-space.
bool bruteForceHoldsPoint(const Fan& f, double reach, double slack) {
  for (int z = int(std::floor(f.P.z - reach)); z <= int(std::ceil(f.P.z + reach)); ++z)
    for (int y = int(std::floor(f.P.y - reach)); y <= int(std::ceil(f.P.y + reach)); ++y)
      for (int x = int(std::floor(f.P.x - reach)); x <= int(std::ceil(f.P.x + reach)); ++x) {
        const double ox = x - f.P.x, oy = y - f.P.y, oz = z - f.P.z;
        if (ox * ox + oy * oy + oz * oz > reach * reach) continue;
        bool inside = true;
        for (const Dir& d : f.dir) inside = inside && d.x * ox + d.y * oy + d.z * oz <= slack;
        if (inside) return true;
      }
  return false;
}

bool proved(const Fan& f, double reach, double slack) {
  return coneHoldsNoLatticePoint(f.P, f.dir.data(), int(f.dir.size()), f.faces.data(), int(f.faces.size()), reach,
                                 slack);
}

}  // namespace

TEST_CASE("a cone proved empty holds no lattice point, and most empty cones of flat fans are proved", "[levelset]") {
  std::mt19937 rng(35);
  const double reach = 3.001, slack = 2e-4;
  // tilt: the edges' angle from the plane across the axis (radians).
  for (const double tilt : {0.02, 0.1, 0.3, 0.8}) {
    int empty = 0, provedEmpty = 0;
    for (int k = 0; k < 3000; ++k) {
      const Fan f = randomFan(rng, 3 + int(rng() % 8), tilt);
      const bool holds = bruteForceHoldsPoint(f, reach, slack);
      const bool proof = proved(f, reach, slack);
      if (proof && holds) FAIL_CHECK("a cone with a lattice point was proved empty (tilt " << tilt << ")");
      empty += !holds, provedEmpty += proof;
    }
    INFO("tilt " << tilt << ": " << empty << " empty cones of 3000, " << provedEmpty << " proved");
    // The bound is for fine meshes: nearly flat fans' empty cones are nearly all proved.
    if (tilt <= 0.1) CHECK(provedEmpty > 0.9 * empty);
    CHECK(provedEmpty <= empty);
  }
}

TEST_CASE("a fan that is not closed, or not one way around, is not proved empty", "[levelset]") {
  std::mt19937 rng(36);
  int flatEmptyProved = 0;
  for (int k = 0; k < 500; ++k) {
    Fan f = randomFan(rng, 6, 0.02);
    flatEmptyProved += proved(f, 3.001, 2e-4);
    Fan open = f;  // a boundary vertex: its cone may be half the ball
    open.faces.pop_back();
    CHECK_FALSE(proved(open, 3.001, 2e-4));
    Fan twisted = f;  // one triangle wound the other way
    std::swap(twisted.faces[0][0], twisted.faces[0][1]);
    CHECK_FALSE(proved(twisted, 3.001, 2e-4));
  }
  CHECK(flatEmptyProved > 250);  // the closed fans were proved (so the refusals above are the fans')
}
