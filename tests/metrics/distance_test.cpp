// isoz::surfaceDistance against geometry whose distances are known exactly.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <stdexcept>

#include "isoz/distance.h"
#include "metrics/metrics_shapes.h"

using namespace isoz;

namespace {

double norm(const Vec3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }
Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }

// Largest depth of a mesh inscribed in the sphere of radius r (centred at 0)
// below that sphere. A triangle with its vertices on the sphere lies inside its
// circumscribed disk, whose plane is sqrt(r² - ρ²) from the centre (ρ: the
// circumradius, abc / 4K); so every point of the mesh has a radius in
// [r - s, r] with s = max over triangles of r - sqrt(r² - ρ²), the sagitta of
// the cap cut off by the triangle's plane.
double sagitta(const PolygonMesh& m, double r) {
  double s = 0;
  for (std::size_t f = 0; f < m.faceCount(); ++f) {
    const std::uint32_t* v = m.face(f);
    const Vec3 &p = m.positions[v[0]], &q = m.positions[v[1]], &w = m.positions[v[2]];
    const double a = norm(sub(q, w)), b = norm(sub(w, p)), c = norm(sub(p, q));
    const Vec3 u = sub(q, p), x = sub(w, p);
    const double area = 0.5 * norm({u[1] * x[2] - u[2] * x[1], u[2] * x[0] - u[0] * x[2], u[0] * x[1] - u[1] * x[0]});
    const double rho = a * b * c / (4 * area);
    s = std::max(s, r - std::sqrt(r * r - rho * rho));
  }
  return s;
}

void checkSame(const DistanceStats& x, const DistanceStats& y, double eps) {
  CHECK(x.min == Approx(y.min).epsilon(eps).margin(1e-15));
  CHECK(x.mean == Approx(y.mean).epsilon(eps).margin(1e-15));
  CHECK(x.rms == Approx(y.rms).epsilon(eps).margin(1e-15));
  CHECK(x.max == Approx(y.max).epsilon(eps).margin(1e-15));
}

void checkIdentical(const DistanceStats& x, const DistanceStats& y) {
  CHECK(x.min == y.min);
  CHECK(x.mean == y.mean);
  CHECK(x.rms == y.rms);
  CHECK(x.max == y.max);
  CHECK(x.samples == y.samples);
  CHECK(x.faceSamples == y.faceSamples);
  CHECK(x.edgeSamples == y.edgeSamples);
  CHECK(x.vertexSamples == y.vertexSamples);
}

}  // namespace

TEST_CASE("icosphere sagitta shrinks like the square of the subdivision step", "[metrics]") {
  // Level L splits the icosahedron's edges (arc atan 2) into 2^L arcs of
  // θ = atan(2) / 2^L; the triangles are nearly equilateral with chords ≈ rθ,
  // circumradius ≈ rθ/√3, so the sagitta ≈ ρ²/2r = rθ²/6. The 1:4 split
  // makes the inner triangles somewhat larger than that, hence the envelope.
  for (int level = 2; level <= 5; ++level) {
    const double theta = std::atan(2.0) / std::ldexp(1.0, level);
    const double s = sagitta(test::icosphere(level, 1), 1);
    CHECK(s > theta * theta / 6 * 0.9);
    CHECK(s < theta * theta / 6 * 1.6);
  }
}

TEST_CASE("concentric spheres: every distance is |R - r| up to the tessellation sagitta", "[metrics]") {
  // Points of a mesh inscribed in the sphere of radius ro (sagitta so) have
  // radii in [ro - so, ro]; likewise [ri - si, ri] for the inner one. From a
  // point of either mesh, the other mesh is at least the difference of radii
  // away, and the radial segment towards it meets it within that band:
  // every one-sided distance lies in [ro - ri - so, ro - ri + si].
  const double r = 1.0;
  for (double R : {1.25, 0.8}) {
    const PolygonMesh a = test::icosphere(5, r);
    const PolygonMesh b = test::transformed(test::icosphere(4, R), [](const Vec3& p) { return test::rotate(p, 0.3); });
    const double sa = sagitta(a, r), sb = sagitta(test::icosphere(4, R), R);
    const double ro = std::max(r, R), ri = std::min(r, R), so = R > r ? sb : sa, si = R > r ? sa : sb;
    const double lo = ro - ri - so - 1e-12, hi = ro - ri + si + 1e-12;
    INFO("R = " << R << ", band [" << lo << ", " << hi << "]");
    CHECK(hi - lo < 0.01);  // the test is tight: a 1.25% band at most

    const DistanceReport rep = surfaceDistance(a, b);
    for (const DistanceStats* s : {&rep.aToB, &rep.bToA, &rep.symmetric}) {
      CHECK(s->min >= lo);
      CHECK(s->max <= hi);
      CHECK(s->mean >= lo);
      CHECK(s->mean <= hi);
      CHECK(s->rms >= lo);
      CHECK(s->rms <= hi);
    }
    CHECK(rep.symmetric.max == Approx(std::fabs(R - r)).margin(std::max(sa, sb)));
    // Default budget: 10 × the larger triangle count, per direction.
    CHECK(rep.a.triangles == 20480);
    CHECK(rep.b.triangles == 5120);
    CHECK(rep.aToB.samples == Approx(204800).margin(2));
    CHECK(rep.bToA.samples == Approx(204800).margin(2));
  }
}

TEST_CASE("unit cube against the cube shifted by d along x: analytic max, mean and rms", "[metrics]") {
  // A = [0,1]³, B = A + (d,0,0), 0 < d <= 1/2. Distances from A's surface to B's:
  //  * face x=0: outside B, straight onto B's face x=d: distance d;
  //  * face x=1: inside B; nearest of B's faces x=1+d (d away) and the four
  //    side faces (y, 1-y, z, 1-z away; B's face x=d is 1-d >= d away):
  //    min(d, t) with t = distance to the square's boundary. P(t > s) = (1-2s)²,
  //    so ∫ min(d,t) = ∫_0^d (1-2s)² ds = (1 - (1-2d)³)/6 and
  //    ∫ min(d,t)² = ∫_0^d 2s(1-2s)² ds = d² - 8d³/3 + 2d⁴;
  //  * the four side faces: the part x >= d lies on B's side face (0), the
  //    strip x < d is outside B, d - x from B's face x=d: ∫_0^d (d-x) dx = d²/2,
  //    ∫_0^d (d-x)² dx = d³/3 each.
  // Over the total area 6; the max is d (all of face x=0). B -> A mirrors this.
  const double d = 0.3;
  const double mean = (d + (1 - std::pow(1 - 2 * d, 3)) / 6 + 4 * d * d / 2) / 6;
  const double meanSquare = (d * d + (d * d - 8 * d * d * d / 3 + 2 * std::pow(d, 4)) + 4 * d * d * d / 3) / 6;

  const PolygonMesh a = test::gridCube(8), b = test::gridCube(8, {d, 0, 0});
  DistanceOptions options;
  options.samples = 200000;
  const DistanceReport rep = surfaceDistance(a, b, options);
  for (const DistanceStats* s : {&rep.aToB, &rep.bToA}) {
    // Face samples are area-uniform with values in [0, d]: the variance of one
    // is at most d²/4 (d⁴/4 for the squares), so 5 standard errors of the
    // independent-sampling estimate bound the (stratified) error generously.
    const double n = double(s->faceSamples);
    REQUIRE(n > 150000);
    CHECK(s->mean == Approx(mean).margin(5 * d / 2 / std::sqrt(n)));
    CHECK(s->rms * s->rms == Approx(meanSquare).margin(5 * d * d / 2 / std::sqrt(n)));
    CHECK(s->max == Approx(d).epsilon(1e-12));
    CHECK(s->min == Approx(0).margin(1e-12));
    CHECK(s->samples == Approx(200000).margin(2));
  }
  CHECK(rep.symmetric.max == Approx(d).epsilon(1e-12));
  CHECK(rep.a.area == Approx(6).epsilon(1e-12));
  CHECK(rep.b.diagonal == Approx(std::sqrt(3.0)).epsilon(1e-12));
  // Check the formulas themselves at a value worked out by hand (d = 0.3):
  // mean = (0.3 + 0.936/6 + 0.18)/6 = 0.106, mean square = 0.1602/6 = 0.0267.
  CHECK(mean == Approx(0.106).epsilon(1e-12));
  CHECK(meanSquare == Approx(0.0267).epsilon(1e-12));
}

TEST_CASE("distance is symmetric in its arguments, zero for identical meshes, relative to the diagonal", "[metrics]") {
  const PolygonMesh sphere = test::transformed(test::icosphere(4, 0.6, {0.5, 0.5, 0.5}), [](const Vec3& p) {
    return Vec3{p[0] + 0.05 * std::sin(9 * p[1]), p[1], p[2] + 0.04 * std::cos(7 * p[0])};
  });
  const PolygonMesh cube = test::gridCube(6, {0.1, 0.05, 0}, 0.9);

  const DistanceReport ab = surfaceDistance(sphere, cube), ba = surfaceDistance(cube, sphere);
  checkSame(ab.symmetric, ba.symmetric, 1e-12);
  checkSame(ab.aToB, ba.bToA, 1e-12);
  checkSame(ab.bToA, ba.aToB, 1e-12);
  CHECK(ab.symmetric.max == std::max(ab.aToB.max, ab.bToA.max));
  CHECK(ab.symmetric.mean == std::max(ab.aToB.mean, ab.bToA.mean));
  CHECK(ab.symmetric.rms == std::max(ab.aToB.rms, ab.bToA.rms));
  CHECK(ab.symmetric.max > 0.05);

  // Reproducible: the same call gives bit-identical results.
  const DistanceReport again = surfaceDistance(sphere, cube);
  checkIdentical(again.aToB, ab.aToB);
  checkIdentical(again.bToA, ab.bToA);

  // Relative values: value / diagonal × 1e4, the diagonal being B's unless asked.
  CHECK(ab.diagonal == Approx(0.9 * std::sqrt(3.0)).epsilon(1e-12));
  CHECK(ba.diagonal == Approx(ab.a.diagonal).epsilon(1e-15));
  for (const DistanceStats* s : {&ab.aToB, &ab.bToA, &ab.symmetric}) {
    CHECK(s->rms_e4 == Approx(s->rms / ab.diagonal * 1e4).epsilon(1e-14));
    CHECK(s->max_e4 == Approx(s->max / ab.diagonal * 1e4).epsilon(1e-14));
    CHECK(s->mean_e4 == Approx(s->mean / ab.diagonal * 1e4).epsilon(1e-14));
  }
  DistanceOptions explicitDiagonal;
  explicitDiagonal.diagonal = DistanceOptions::Diagonal::Explicit;
  explicitDiagonal.explicitDiagonal = 2.0;
  const DistanceReport e = surfaceDistance(sphere, cube, explicitDiagonal);
  CHECK(e.symmetric.rms_e4 == Approx(ab.symmetric.rms * 5000).epsilon(1e-12));
  DistanceOptions unionDiagonal;
  unionDiagonal.diagonal = DistanceOptions::Diagonal::Union;
  const DistanceReport u = surfaceDistance(sphere, cube, unionDiagonal);
  CHECK(u.diagonal >= std::max(u.a.diagonal, u.b.diagonal));
  DistanceOptions aDiagonal;
  aDiagonal.diagonal = DistanceOptions::Diagonal::A;
  CHECK(surfaceDistance(sphere, cube, aDiagonal).diagonal == ab.a.diagonal);

  const DistanceReport same = surfaceDistance(sphere, sphere);
  CHECK(same.symmetric.max <= 1e-12);
  CHECK(same.symmetric.mean <= 1e-12);
  CHECK(same.symmetric.rms <= 1e-12);
}

TEST_CASE("sample budget and kinds follow the options", "[metrics]") {
  const PolygonMesh a = test::gridCube(4), b = test::icosphere(3, 0.7, {0.5, 0.5, 0.5});
  DistanceOptions o;
  o.samples = 10000;
  const DistanceReport rep = surfaceDistance(a, b, o);
  CHECK(rep.aToB.vertexSamples == 98);  // 6·4² quads: 6·4² + 2 vertices (Euler)
  CHECK(rep.aToB.edgeSamples == Approx(2000).margin(1));
  CHECK(rep.aToB.faceSamples == Approx(10000 - 2000 - 98).margin(1));
  o.vertexSamples = false;
  o.edgeSamples = false;
  const DistanceReport faces = surfaceDistance(a, b, o);
  CHECK(faces.aToB.vertexSamples == 0);
  CHECK(faces.aToB.edgeSamples == 0);
  CHECK(faces.aToB.faceSamples == Approx(10000).margin(1));
  o.seed = 2;
  const DistanceReport other = surfaceDistance(a, b, o);
  CHECK(other.aToB.mean != faces.aToB.mean);
  CHECK(other.aToB.mean == Approx(faces.aToB.mean).epsilon(0.02));
}

TEST_CASE("quads and polygons are measured as their triangulation", "[metrics]") {
  // Non-planar quads: the surface is the triangulation isoz::triangulated() makes.
  const PolygonMesh quads =
      test::heightField(24, [](double x, double y) { return 0.2 * std::sin(5 * x) * std::cos(4 * y); });
  const PolygonMesh third =
      test::transformed(test::heightField(17, [](double x, double y) { return 0.1 * x * y; }), [](const Vec3& p) {
        return Vec3{p[0] * 1.1, p[1] * 0.9, p[2] + 0.15};
      });
  const DistanceReport q = surfaceDistance(quads, third), t = surfaceDistance(triangulated(quads), third);
  CHECK(q.a.triangles == 2 * 24 * 24);
  checkIdentical(q.aToB, t.aToB);
  checkIdentical(q.bToA, t.bToA);
  CHECK(q.a.area == t.a.area);

  // Planar quads: either diagonal gives the same surface, so the cube and its
  // triangulation along the other diagonals are at distance zero from each
  // other, and at the same distance (to sampling accuracy) from a third mesh.
  const PolygonMesh cube = test::gridCube(5);
  PolygonMesh otherDiagonal;
  otherDiagonal.positions = cube.positions;
  const PolygonMesh tri = triangulated(cube);
  for (std::size_t f = 0; f < cube.faceCount(); ++f) {
    const std::uint32_t* v = cube.face(f);
    // triangulated() fans from one of the two diagonals; take the other.
    const std::uint32_t first = tri.face(2 * f)[0];
    const int s = first == v[0] || first == v[2] ? 1 : 0;
    otherDiagonal.addFace({v[s], v[s + 1], v[(s + 2) % 4]});
    otherDiagonal.addFace({v[s], v[(s + 2) % 4], v[(s + 3) % 4]});
  }
  const DistanceReport zero = surfaceDistance(cube, otherDiagonal);
  CHECK(zero.symmetric.max <= 1e-12);
  const PolygonMesh sphere = test::icosphere(4, 0.8, {0.4, 0.5, 0.6});
  DistanceOptions o;
  o.samples = 100000;
  const DistanceReport c1 = surfaceDistance(cube, sphere, o), c2 = surfaceDistance(otherDiagonal, sphere, o);
  CHECK(c2.aToB.mean == Approx(c1.aToB.mean).epsilon(0.01));
  CHECK(c2.aToB.rms == Approx(c1.aToB.rms).epsilon(0.01));
  CHECK(c2.aToB.max == Approx(c1.aToB.max).epsilon(0.01));
  checkSame(c2.bToA, c1.bToA, 1e-12);  // the same exact surface to measure to

  // Pentagons and hexagons: a hexagonal prism whose vertical edges at even
  // corners are split at mid-height (as Dual Contouring splits a doubled edge),
  // so the caps are hexagons and every side a pentagon with two collinear
  // edges, against a triangulation by hand.
  PolygonMesh prism, fans;
  for (int z = 0; z < 2; ++z)
    for (int i = 0; i < 6; ++i) prism.addVertex({std::cos(i * M_PI / 3), std::sin(i * M_PI / 3), double(z)});
  for (int i = 0; i < 6; i += 2) prism.addVertex({std::cos(i * M_PI / 3), std::sin(i * M_PI / 3), 0.5});
  fans.positions = prism.positions;
  const std::uint32_t bottom[6] = {5, 4, 3, 2, 1, 0}, top[6] = {6, 7, 8, 9, 10, 11};
  prism.addFace(bottom, 6);
  prism.addFace(top, 6);
  for (std::uint32_t k = 1; k + 1 < 6; ++k) {
    fans.addFace({bottom[0], bottom[k], bottom[k + 1]});
    fans.addFace({top[0], top[k], top[k + 1]});
  }
  for (std::uint32_t i = 0; i < 6; ++i) {
    // Rectangle A B C D (bottom i, bottom j, top j, top i) and the split
    // point M of its left (i even) or right (j even) vertical edge.
    const std::uint32_t j = (i + 1) % 6, A = i, B = j, C = j + 6, D = i + 6;
    if (i % 2 == 0) {
      const std::uint32_t M = 12 + i / 2;
      prism.addFace({A, B, C, D, M});
      for (auto t : {std::array<std::uint32_t, 3>{M, A, B}, {M, B, C}, {M, C, D}}) fans.addFace({t[0], t[1], t[2]});
    } else {
      const std::uint32_t M = 12 + (j % 6) / 2;
      prism.addFace({A, B, M, C, D});
      for (auto t : {std::array<std::uint32_t, 3>{M, C, D}, {M, D, A}, {M, A, B}}) fans.addFace({t[0], t[1], t[2]});
    }
  }
  const DistanceReport poly = surfaceDistance(prism, fans);
  CHECK(poly.a.faces == 8);
  CHECK(poly.a.area == Approx(poly.b.area).epsilon(1e-12));
  CHECK(poly.a.area == Approx(2 * 3 * std::sqrt(3.0) / 2 + 6).epsilon(1e-12));
  CHECK(poly.symmetric.max <= 1e-12);
}

TEST_CASE("a face of zero area is measured as the segment or point it is", "[metrics]") {
  // The unit cube with a segment sticking out of it, as a collinear triangle
  // (0,0,0)-(1,1,1)-(2,2,2), as a collinear quad, or as a 2-vertex face; its
  // far end is sqrt(3) from the cube.
  const PolygonMesh cube = test::gridCube(2);
  auto withSegment = [&](const Vec3& from, const Vec3& to, int corners) {
    PolygonMesh m = cube;
    std::vector<std::uint32_t> face;
    for (int k = 0; k < corners; ++k) {
      const double s = corners == 1 ? 0 : double(k) / (corners - 1);
      face.push_back(m.addVertex(
          {from[0] + s * (to[0] - from[0]), from[1] + s * (to[1] - from[1]), from[2] + s * (to[2] - from[2])}));
    }
    m.addFace(face.data(), face.size());
    return m;
  };
  for (int corners : {2, 3, 4}) {
    INFO(corners << " corners");
    const PolygonMesh a = withSegment({0, 0, 0}, {2, 2, 2}, corners);
    const DistanceReport r = surfaceDistance(a, cube);
    CHECK(r.a.zeroAreaFaces == 1);
    CHECK(r.a.faces == cube.faceCount() + 1);
    CHECK(r.a.area == Approx(r.b.area));
    CHECK(r.aToB.max == Approx(std::sqrt(3.0)).epsilon(1e-12));  // its far end, a vertex sample
    CHECK(r.bToA.max <= 1e-12);
    CHECK(r.aToB.mean == Approx(0).margin(1e-12));  // no area: no face sample on it
    // As the reference: the distance is to its points too. A parallel
    // segment 0.1 away (outside the cube) is 0.1 from it, not ~1 from the cube.
    const PolygonMesh b = withSegment({2, 2.1, 2}, {3, 3.1, 3}, corners);
    const PolygonMesh a2 = withSegment({2, 2, 2}, {3, 3, 3}, corners);
    const DistanceReport r2 = surfaceDistance(a2, b);
    CHECK(r2.symmetric.max == Approx(0.1).epsilon(1e-9));  // the ends (the middles are 0.1 x sqrt(2/3) apart)
    DistanceOptions drop;
    drop.dropDegenerateFaces = true;
    const DistanceReport dropped = surfaceDistance(a2, b, drop);
    CHECK(dropped.a.droppedFaces == 1);
    CHECK(dropped.symmetric.max <= 1e-12);  // the cubes alone
  }
}

TEST_CASE("degenerate inputs are rejected with std::invalid_argument", "[metrics]") {
  const PolygonMesh good = test::gridCube(2);
  PolygonMesh empty;
  CHECK_THROWS_AS(surfaceDistance(empty, good), std::invalid_argument);
  CHECK_THROWS_AS(surfaceDistance(good, empty), std::invalid_argument);
  PolygonMesh noFaces;
  noFaces.addVertex({0, 0, 0});
  noFaces.addVertex({1, 0, 0});
  CHECK_THROWS_AS(surfaceDistance(noFaces, good), std::invalid_argument);

  PolygonMesh withSliver = good;
  const std::uint32_t p = withSliver.addVertex({0, 0, 0}), q = withSliver.addVertex({1, 1, 1}),
                      r = withSliver.addVertex({2, 2, 2});
  withSliver.addFace({p, q, r});  // collinear: zero area, measured (the next test case) or dropped
  DistanceOptions drop;
  drop.dropDegenerateFaces = true;
  const DistanceReport dropped = surfaceDistance(withSliver, good, drop);
  CHECK(dropped.a.droppedFaces == 1);
  CHECK(dropped.a.zeroAreaFaces == 0);
  CHECK(dropped.symmetric.max <= 1e-12);

  PolygonMesh onlySlivers;
  for (int i = 0; i < 3; ++i) onlySlivers.addVertex({double(i), 0, 0});
  onlySlivers.addFace({0, 1, 2});
  onlySlivers.addFace({0, 0, 1});
  CHECK_THROWS_AS(surfaceDistance(onlySlivers, good), std::invalid_argument);
  CHECK_THROWS_AS(surfaceDistance(onlySlivers, good, drop), std::invalid_argument);

  PolygonMesh twoVertexFace = good;
  twoVertexFace.addFace({0, 1});
  CHECK(surfaceDistance(twoVertexFace, good, drop).a.droppedFaces == 1);

  PolygonMesh badIndex = good;
  badIndex.addFace({0, 1, 9999});
  CHECK_THROWS_WITH(surfaceDistance(badIndex, good), Catch::Contains("out of range"));
  PolygonMesh badStart = good;
  badStart.faceStart.back() += 1;
  CHECK_THROWS_AS(surfaceDistance(badStart, good), std::invalid_argument);
  PolygonMesh noStart = good;
  noStart.faceStart.clear();
  CHECK_THROWS_AS(surfaceDistance(noStart, good), std::invalid_argument);
  PolygonMesh nan = good;
  nan.positions[3][1] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(surfaceDistance(nan, good), Catch::Contains("non-finite"));
  PolygonMesh inf = good;
  inf.positions[0][0] = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(surfaceDistance(good, inf), std::invalid_argument);

  DistanceOptions badOptions;
  badOptions.samplesPerTriangle = 0;
  CHECK_THROWS_AS(surfaceDistance(good, good, badOptions), std::invalid_argument);
  badOptions = {};
  badOptions.diagonal = DistanceOptions::Diagonal::Explicit;
  CHECK_THROWS_AS(surfaceDistance(good, good, badOptions), std::invalid_argument);

  // A quad with a repeated vertex is a triangle, not an error: its zero-area
  // half is dropped silently.
  PolygonMesh repeated;
  for (Vec3 v : {Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}}) repeated.addVertex(v);
  repeated.addFace({0, 1, 1, 2});
  const DistanceReport tri = surfaceDistance(repeated, good);
  CHECK(tri.a.triangles == 1);
  CHECK(tri.a.area == Approx(0.5));
  CHECK(tri.aToB.max == Approx(0).margin(1e-12));  // it lies on the cube's face z = 0
}

TEST_CASE("benchmark: two ~330k-triangle meshes, default (~3.3M) samples per direction", "[.][benchmark]") {
  const PolygonMesh a = test::icosphere(7, 1.0);
  const PolygonMesh b = test::transformed(test::icosphere(7, 1.0), [](const Vec3& p) {
    const double s = 1 + 0.01 * std::sin(11 * p[0]) * std::cos(13 * p[1]) * std::sin(7 * p[2]);
    return test::rotate(Vec3{p[0] * s, p[1] * s, p[2] * s}, 0.01);
  });
  const DistanceReport rep = surfaceDistance(a, b);
  std::cout << "triangles " << rep.a.triangles << " / " << rep.b.triangles << ", samples " << rep.aToB.samples << " + "
            << rep.bToA.samples << ": " << rep.seconds << " s; Hausdorff " << rep.symmetric.max << " ("
            << rep.symmetric.max_e4 << " e-4 of the diagonal), rms " << rep.symmetric.rms << "\n";
  CHECK(rep.symmetric.max < 0.02);
}
