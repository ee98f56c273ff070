// splitWideTriangles: narrow enough, the same surface, still closed and
// consistently oriented, and a hostile size refused before it is cut.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>

#include "isoz/levelset/split_triangles.h"

using isoz::levelset::splitWideTriangles;

namespace {

using Points = std::vector<std::array<float, 3>>;
using Triangles = std::vector<std::array<std::uint32_t, 3>>;

// A closed octahedron, counter-clockwise seen from outside, of radius r, one
// vertex pulled out so that edges differ in width.
void octahedron(float r, Points& p, Triangles& t) {
  p = {{r, 0, 0}, {-r, 0, 0}, {0, r, 0}, {0, -r, 0}, {0, 0, 2.7f * r}, {0, 0, -r}};
  t = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
}

std::array<double, 3> crossOf(const Points& p, const std::array<std::uint32_t, 3>& t) {
  const auto& a = p[t[0]];
  const auto& b = p[t[1]];
  const auto& c = p[t[2]];
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  return {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
}

}  // namespace

TEST_CASE("wide triangles are cut into narrow ones of the same closed, oriented surface", "[levelset]") {
  Points p;
  Triangles t;
  octahedron(100.0f, p, t);
  double area = 0;  // twice the total area
  for (const auto& f : t) {
    const auto c = crossOf(p, f);
    area += std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
  }
  const float width = 6.0f;
  splitWideTriangles(p, t, width, std::size_t(1) << 24);
  REQUIRE(t.size() > 1000);
  double areaAfter = 0, widest = 0;
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;  // directed edge -> count
  for (const auto& f : t) {
    const auto c = crossOf(p, f);
    areaAfter += std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = f[std::size_t(k)], b = f[std::size_t((k + 1) % 3)];
      for (int x = 0; x < 3; ++x)
        widest = std::max(widest, double(std::fabs(p[a][std::size_t(x)] - p[b][std::size_t(x)])));
      ++edges[{a, b}];
    }
  }
  CHECK(widest <= width);
  CHECK(areaAfter == Approx(area).epsilon(1e-5));  // the same (planar) faces
  // Closed and consistently oriented: every directed edge once, and its reverse once.
  std::size_t unmatched = 0;
  for (const auto& [e, n] : edges) unmatched += n != 1 || edges.count({e.second, e.first}) != 1;
  CHECK(unmatched == 0);
}

TEST_CASE("a mesh that would be cut into too many triangles is refused before it is cut", "[levelset]") {
  Points p;
  Triangles t;
  octahedron(1e6f, p, t);
  const std::size_t points = p.size();
  CHECK_THROWS_AS(splitWideTriangles(p, t, 6.0f, std::size_t(1) << 28), std::length_error);
  CHECK(p.size() == points);  // nothing allocated
  CHECK(t.size() == 8);
}
