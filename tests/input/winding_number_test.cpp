// The fast winding number against the exact sum of solid angles.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "isoz/input/mesh_input.h"
#include "isoz/input/winding_number.h"
#include "support/shared_data.h"
#include "test_meshes.h"

using namespace isoz;
using namespace isoz::test;
using input::WindingNumber;

namespace {

WindingNumber::Vec3 randomPoint(std::mt19937& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  return {u(rng), u(rng), u(rng)};
}

}  // namespace

TEST_CASE("Winding number: 1 inside and 0 outside a closed sphere, -1 inside it turned inside out",
          "[input][winding]") {
  TestMesh sphere = uvSphere(1.0, {0, 0, 0}, 24, 48);
  const WindingNumber w(sphere.points, sphere.triangles);
  std::mt19937 rng(1);
  for (int i = 0; i < 400; ++i) {
    const WindingNumber::Vec3 q = randomPoint(rng, -1.6, 1.6);
    const double r = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
    if (std::abs(r - 1) < 0.05) continue;  // the facets sit inside the unit sphere
    INFO("q at radius " << r);
    CHECK(w(q) == Approx(r < 1 ? 1.0 : 0.0).margin(5e-3));
    CHECK(w.exact(q) == Approx(r < 1 ? 1.0 : 0.0).margin(1e-9));
  }
  sphere.flip();
  const WindingNumber flipped(sphere.points, sphere.triangles);
  CHECK(flipped({0.1, 0.2, -0.3}) == Approx(-1.0).margin(5e-3));
}

TEST_CASE("Winding number: the tree agrees with the exact sum near and far from an open mesh", "[input][winding]") {
  // A sphere with a wide hole, a single face and a flipped small sphere: a soup.
  TestMesh soup = uvSphere(1.0, {0, 0, 0}, 32, 64, 0.9);
  TestMesh inner = uvSphere(0.3, {0.2, -0.1, -0.4}, 12, 24);
  inner.flip();
  soup.append(inner);
  TestMesh face = singleFace();
  for (auto& p : face.points) p[2] += 1.2f;
  soup.append(face);
  const WindingNumber w(soup.points, soup.triangles), fine(soup.points, soup.triangles, 4.0);
  std::mt19937 rng(2);
  double worst = 0, worstFine = 0;
  for (int i = 0; i < 3000; ++i) {
    const WindingNumber::Vec3 q = randomPoint(rng, -2.0, 2.0);
    const double exact = w.exact(q);
    worst = std::max(worst, std::abs(w(q) - exact));
    worstFine = std::max(worstFine, std::abs(fine(q) - exact));
  }
  CHECK(worst < 0.01);
  // The order-2 expansion's error falls as beta^-3: doubling beta divides it
  // by about 8 (at least 4 here; an order-1 expansion would give 4 at best).
  INFO("beta 2: " << worst << ", beta 4: " << worstFine);
  CHECK(worstFine < worst / 5);
  // Points right at the surface (within a thousandth of the radius): the
  // near field is summed exactly there.
  for (std::size_t v = 0; v < soup.points.size(); v += 7) {
    const auto& p = soup.points[v];
    const WindingNumber::Vec3 q{p[0] * 1.001, p[1] * 0.999, p[2] + 1e-3};
    CHECK(w(q) == Approx(w.exact(q)).margin(0.01));
  }
  // Through the hole, w falls smoothly from inside to outside.
  CHECK(w({0, 0, 0}) > 0.6);    // the centre: most of the sphere is around it
  CHECK(w({0, 0, 1.5}) < 0.2);  // above the hole, outside
}

TEST_CASE("Winding number on the shared scans: signs agree with the exact sum except where |w - 0.5| < 0.02",
          "[input][winding][data]") {
  for (const char* file : {"meshes/bun_zipper.ply.gz", "meshes/armadillo_26k.off.gz", "meshes/dragon_10k.obj"}) {
    const input::TriangleSoup soup = input::readMeshFile(sharedData(file));
    std::vector<std::array<float, 3>> points(soup.points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
      points[i] = {soup.points[i][0], soup.points[i][1], soup.points[i][2]};
    std::vector<std::array<std::uint32_t, 3>> tris(soup.triangles.size());
    for (std::size_t i = 0; i < tris.size(); ++i)
      tris[i] = {soup.triangles[i][0], soup.triangles[i][1], soup.triangles[i][2]};
    const WindingNumber w(points, tris);
    // Band voxels at resolution 256: points within 3 voxels of the surface,
    // on the lattice, near random vertices (every query's exact sum costs
    // all triangles, so 2,000 of them).
    double lo[3] = {1e30, 1e30, 1e30}, hi[3] = {-1e30, -1e30, -1e30};
    for (auto& p : points)
      for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], double(p[a])), hi[a] = std::max(hi[a], double(p[a]));
    const double voxel = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]}) / 254;
    std::mt19937 rng(3);
    std::uniform_int_distribution<std::size_t> pick(0, points.size() - 1);
    std::uniform_int_distribution<int> step(-3, 3);
    int queries = 0, agree = 0;
    for (int i = 0; i < 2000; ++i) {
      const auto& p = points[pick(rng)];
      WindingNumber::Vec3 q;
      for (int a = 0; a < 3; ++a) q[a] = lo[a] + (std::round((p[a] - lo[a]) / voxel) + step(rng) + 0.5) * voxel;
      const double fast = w(q), exact = w.exact(q);
      ++queries;
      if ((fast >= 0.5) == (exact >= 0.5))
        ++agree;
      else {
        INFO(file << ": fast " << fast << ", exact " << exact);
        CHECK(std::abs(exact - 0.5) < 0.02);
      }
    }
    INFO(file << ": " << agree << " of " << queries << " signs agree");
    CHECK(agree >= 0.9999 * queries);
  }
}
