// region_scan.h: the lattice points of a convex region, column by column,
// against brute force over every lattice point of the box, on random
// regions of 3-7 half-spaces, some of them along a lattice axis (where the
// scan makes a half-space a test of the column alone), and half of them with
// a wall within 3e-4 voxels of a lattice point (where the slack decides).
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include "isoz/levelset/region_scan.h"

using namespace isoz::levelset;

namespace {

// g . (p - origin) - c for a lattice point p.
double excess(const HalfSpace& h, const double origin[3], const std::int64_t p[3]) {
  return h.g[0] * (double(p[0]) - origin[0]) + h.g[1] * (double(p[1]) - origin[1]) +
         h.g[2] * (double(p[2]) - origin[2]) - h.c;
}

HalfSpace randomHalfSpace(std::mt19937& rng, bool alongAxis) {
  std::uniform_real_distribution<double> sym(-1, 1);
  HalfSpace h{};
  if (alongAxis) {
    h.g[std::uniform_int_distribution<int>(0, 2)(rng)] = sym(rng) < 0 ? -1 : 1;
  } else {
    double l = 0;
    do {
      for (double& g : h.g) g = sym(rng);
      l = std::sqrt(h.g[0] * h.g[0] + h.g[1] * h.g[1] + h.g[2] * h.g[2]);
    } while (l < 0.1);
    for (double& g : h.g) g /= l;
  }
  h.c = 2.5 * (sym(rng) + 1);  // the origin inside, up to 5 voxels from the wall
  return h;
}

// Scans `trials` random regions of count half-spaces in [minCount,
// maxCount] (with `slab`, two of them the sides of a slab at most a voxel
// thick, as a prism's or a wedge's thin region) and checks every lattice
// point of each box against brute force. Returns the points visited and
// those within the slack of a region's boundary.
std::pair<int, int> checkRandomRegions(std::uint32_t seed, int trials, int minCount, int maxCount, bool slab) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0, 1);
  const double tiny = 1e-9;  // rounding of the bounds' set-up
  int visited = 0, nearWall = 0;
  for (int trial = 0; trial < trials; ++trial) {
    const double origin[3] = {10 + unit(rng), 20 + unit(rng), 30 + unit(rng)};
    const int count = minCount + int(unit(rng) * (maxCount - minCount + 1));
    std::int64_t lo[3], hi[3];
    for (int a = 0; a < 3; ++a)
      lo[a] = std::int64_t(std::floor(origin[a] - 4 * unit(rng))),
      hi[a] = std::int64_t(std::floor(origin[a] + 4 * unit(rng)));
    std::vector<HalfSpace> planes;
    for (int i = 0; i < count; ++i) {
      if (slab && i == 1) {
        // The other side of the first half-space, up to a voxel away.
        HalfSpace h = planes[0];
        for (double& g : h.g) g = -g;
        h.c = unit(rng) - planes[0].c;
        planes.push_back(h);
        continue;
      }
      planes.push_back(randomHalfSpace(rng, unit(rng) < 0.2));
      if (unit(rng) < 0.5) {
        // Its wall through a lattice point of the box, moved by up to 3e-4 voxels.
        std::int64_t q[3];
        for (int a = 0; a < 3; ++a) q[a] = lo[a] + std::int64_t(unit(rng) * double(hi[a] - lo[a] + 1));
        planes.back().c = 0;
        planes.back().c = excess(planes.back(), origin, q) + 3e-4 * (2 * unit(rng) - 1);
      }
    }
    const std::int64_t nx = hi[0] - lo[0] + 1, ny = hi[1] - lo[1] + 1;
    std::vector<int> got(std::size_t(nx * ny * (hi[2] - lo[2] + 1)), 0);
    const auto at = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
      return std::size_t((x - lo[0]) + nx * ((y - lo[1]) + ny * (z - lo[2])));
    };
    bool inBox = true;
    scanRegion(origin, planes.data(), count, lo, hi, [&](std::int64_t x, std::int64_t y, std::int64_t z) {
      const bool in = x >= lo[0] && x <= hi[0] && y >= lo[1] && y <= hi[1] && z >= lo[2] && z <= hi[2];
      inBox = inBox && in;
      if (in) ++got[at(x, y, z)];
    });
    REQUIRE(inBox);
    std::int64_t p[3];
    for (p[2] = lo[2]; p[2] <= hi[2]; ++p[2])
      for (p[1] = lo[1]; p[1] <= hi[1]; ++p[1])
        for (p[0] = lo[0]; p[0] <= hi[0]; ++p[0]) {
          double most = -1e300;
          for (const HalfSpace& h : planes) most = std::max(most, excess(h, origin, p));
          const int g = got[at(p[0], p[1], p[2])];
          REQUIRE(g <= 1);  // each point once
          visited += g;
          nearWall += std::fabs(most - kRegionSlack) < kRegionSlack;
          // In the region (within the slack of every half-space) or not, unless on its boundary.
          if (most <= kRegionSlack - tiny) REQUIRE(g == 1);
          if (most > kRegionSlack + tiny) REQUIRE(g == 0);
        }
  }
  return {visited, nearWall};
}

}  // namespace

TEST_CASE("a region's scan visits each lattice point within the slack of every half-space once, and no other") {
  const auto [visited, nearWall] = checkRandomRegions(35, 3000, 3, 7, false);
  CHECK(visited > 30000);  // the regions are not all empty
  INFO("points within the slack of the region's boundary: " << nearWall);
  CHECK(nearWall > 100);  // where a wrong slack would show
}

// Many half-spaces (more than four bounds on a side, as a vertex's cone can
// have) and thin slabs (as a prism's or a wedge's region: rows of short runs
// of columns with empty columns on both sides): where a scan that takes the
// bounds in groups, or stops a row after its run, would go wrong.
TEST_CASE("a region's scan is exact with many half-spaces and in thin slabs") {
  {
    const auto [visited, nearWall] = checkRandomRegions(36, 1500, 8, 20, false);
    CHECK(visited > 1000);
    CHECK(nearWall > 20);
  }
  {
    const auto [visited, nearWall] = checkRandomRegions(37, 3000, 3, 7, true);
    CHECK(visited > 10000);
    CHECK(nearWall > 100);
  }
}
