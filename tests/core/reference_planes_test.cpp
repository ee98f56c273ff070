// ReferencePlanes against its definition, written out plainly: each of a
// vertex's six face offsets rounded on its own with std::nearbyint. The
// constructor rounds each face once (the far side's offset is the negated
// one) and without the library call; the planes must be the same integers,
// or the smooth motion's contexts (and every 3.2+ inter stream) change.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "isoz/core/reference/reference_planes.h"

using namespace isoz;

namespace {

using Fixed = std::array<std::int64_t, 3>;

// The definition (ReferencePlanes before it shared the faces' offsets).
std::vector<Fixed> definedPlanes(const std::vector<Vec3>& positions, const std::vector<std::uint32_t>& earlier) {
  const std::uint32_t kNone = ReferencePlanes::kNone;
  const std::size_t n = positions.size();
  std::vector<Fixed> normals(n, Fixed{0, 0, 0});
  std::vector<std::uint32_t> later(3 * n, kNone);
  for (std::size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) {
      const std::uint32_t j = earlier[3 * i + std::size_t(a)];
      if (j != kNone && j < n) later[3 * std::size_t(j) + std::size_t(a)] = std::uint32_t(i);
    }
  const std::int64_t reach = std::int64_t(ReferencePlanes::kNeighbourReach * double(ReferencePlanes::kOne));
  auto dot = [](const Fixed& a, const Fixed& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  for (std::size_t i = 0; i < n; ++i) {
    auto offset = [&](std::uint32_t j, Fixed& out) {
      if (j == kNone || j >= n) return false;
      for (std::size_t a = 0; a < 3; ++a) {
        const double d = (positions[j][a] - positions[i][a]) * double(ReferencePlanes::kOne);
        if (!(std::fabs(d) <= double(reach))) return false;
        out[a] = std::int64_t(std::nearbyint(d));
      }
      return dot(out, out) <= reach * reach;
    };
    Fixed tangent[3];
    bool has[3] = {false, false, false};
    for (int a = 0; a < 3; ++a) {
      Fixed lo{0, 0, 0}, hi{0, 0, 0};
      const bool l = offset(earlier[3 * i + std::size_t(a)], lo);
      const bool h = offset(later[3 * i + std::size_t(a)], hi);
      if (!l && !h) continue;
      for (std::size_t k = 0; k < 3; ++k) tangent[a][k] = (h ? hi[k] : 0) - (l ? lo[k] : 0);
      has[a] = true;
    }
    Fixed term[3];
    int count = 0;
    for (int a = 0; a < 3; ++a) {
      const int b = (a + 1) % 3;
      if (has[a] && has[b])
        term[count++] = {tangent[a][1] * tangent[b][2] - tangent[a][2] * tangent[b][1],
                         tangent[a][2] * tangent[b][0] - tangent[a][0] * tangent[b][2],
                         tangent[a][0] * tangent[b][1] - tangent[a][1] * tangent[b][0]};
    }
    if (count == 0) continue;
    int largest = 0;
    for (int k = 1; k < count; ++k)
      if (dot(term[k], term[k]) > dot(term[largest], term[largest])) largest = k;
    Fixed m{0, 0, 0};
    for (int k = 0; k < count; ++k) {
      const int sign = dot(term[k], term[largest]) < 0 ? -1 : 1;
      for (std::size_t c = 0; c < 3; ++c) m[c] += sign * term[k][c];
    }
    normals[i] = m;
  }
  return normals;
}

}  // namespace

TEST_CASE("reference planes are their definition: six offsets a vertex, each rounded by nearbyint", "[smooth]") {
  std::mt19937_64 rng(3300);
  for (int round = 0; round < 200; ++round) {
    const std::size_t n = 1 + rng() % 400;
    // Positions on steps of 1/2048 voxel (so that many offsets are ties of
    // the 1/1024 rounding), 1/3 (inexact differences) or any double, in a
    // box small enough that most face neighbours are within reach; a few far
    // off, infinite or NaN.
    const int kind = round % 3;
    std::uniform_real_distribution<double> box(0.0, 4.0);
    std::vector<Vec3> positions(n);
    for (Vec3& p : positions)
      for (double& c : p) {
        const double u = box(rng);
        c = kind == 0 ? std::round(u * 2048) / 2048 : (kind == 1 ? std::round(u * 3) / 3 : u);
        const std::uint64_t odd = rng() % 200;
        if (odd == 0) c += 100;
        if (odd == 1) c = std::numeric_limits<double>::infinity();
        if (odd == 2) c = std::numeric_limits<double>::quiet_NaN();
      }
    // Earlier neighbours: an earlier vertex or none, often a vertex that
    // others name too (several sheets of a cell share the vertex below
    // them: the later side then keeps the last of them).
    std::vector<std::uint32_t> earlier(3 * n, ReferencePlanes::kNone);
    for (std::size_t i = 1; i < n; ++i)
      for (std::size_t a = 0; a < 3; ++a) {
        const std::uint64_t r = rng() % 8;
        if (r == 0) continue;
        earlier[3 * i + a] = std::uint32_t(r < 3 ? std::max<std::size_t>(i, 3) - 3 + rng() % 3 : rng() % i) % i;
      }
    const ReferencePlanes planes(positions, earlier);
    const std::vector<Fixed> expected = definedPlanes(positions, earlier);
    REQUIRE(planes.size() == n);
    std::size_t withPlane = 0;
    for (std::size_t i = 0; i < n; ++i) {
      INFO("round " << round << " vertex " << i);
      REQUIRE(planes.normal(i) == expected[i]);
      withPlane += expected[i] != Fixed{0, 0, 0};
    }
    if (n > 50) REQUIRE(withPlane > n / 4);  // the case is not empty: most vertices have a plane
  }
}
