// Point clouds with normals (a PLY or OBJ with vertices and no faces),
// signed by the point winding number: points sampled from a sphere and a
// torus, written as files, encoded, decoded, and compared with the exact
// surface: one closed component of the right genus, >= 99% of the points
// within 2 voxels of the decoded surface and >= 99% of the decoded vertices
// within 2 voxels of the exact one. Inward normals give the same solid;
// without normals, the error says they are needed.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <sstream>

#include "input_test_support.h"
#include "isoz/codec.h"
#include "isoz/decoder.h"
#include "isoz/input.h"
#include "isoz/input/vertex_placement.h"
#include "isoz/metrics/triangle_index.h"
#include "isoz/topology.h"

using namespace isoz;
using namespace isoz::test;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Oriented {
  Vec3 p, n;
};

struct Shape {
  std::vector<Oriented> points;
  std::function<double(const Vec3&)> distance;  // exact unsigned distance to the surface
  long genus = 0;
};

// Fibonacci points on the unit sphere, outward normals.
Shape sphere(int n) {
  Shape s;
  const double golden = kPi * (3 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1 - 2 * (i + 0.5) / n, r = std::sqrt(1 - z * z), t = golden * i;
    const Vec3 p{r * std::cos(t), r * std::sin(t), z};
    s.points.push_back({p, p});
  }
  s.distance = [](const Vec3& q) { return std::abs(std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]) - 1); };
  return s;
}

// Area-uniform random points on the torus of radii R, r about z.
Shape torus(int n, double R, double r) {
  Shape s;
  s.genus = 1;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u01(0, 1);
  while (int(s.points.size()) < n) {
    const double u = 2 * kPi * u01(rng), v = 2 * kPi * u01(rng);
    if (u01(rng) * (R + r) > R + r * std::cos(v)) continue;  // area element (R + r cos v)
    const Vec3 nrm{std::cos(u) * std::cos(v), std::sin(u) * std::cos(v), std::sin(v)};
    s.points.push_back(
        {{(R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v)}, nrm});
  }
  s.distance = [R, r](const Vec3& q) { return std::abs(std::hypot(std::hypot(q[0], q[1]) - R, q[2]) - r); };
  return s;
}

std::string ply(const Shape& s, bool normals, double flip = 1) {
  std::ostringstream o;
  o << "ply\nformat ascii 1.0\nelement vertex " << s.points.size()
    << "\nproperty float x\nproperty float y\nproperty float z\n";
  if (normals) o << "property float nx\nproperty float ny\nproperty float nz\n";
  o << "end_header\n";
  o.precision(9);
  for (const Oriented& p : s.points) {
    o << p.p[0] << ' ' << p.p[1] << ' ' << p.p[2];
    if (normals) o << ' ' << flip * p.n[0] << ' ' << flip * p.n[1] << ' ' << flip * p.n[2];
    o << '\n';
  }
  return o.str();
}

std::string obj(const Shape& s) {
  std::ostringstream o;
  o.precision(9);
  for (const Oriented& p : s.points) o << "v " << p.p[0] << ' ' << p.p[1] << ' ' << p.p[2] << '\n';
  for (const Oriented& p : s.points) o << "vn " << p.n[0] << ' ' << p.n[1] << ' ' << p.n[2] << '\n';
  return o.str();
}

struct Result {
  std::string note;
  MeshTopology topology;
  double pointsNear = 0;   // share of the input points within 2 voxels of the decoded surface
  double decodedNear = 0;  // share of the decoded vertices within 2 voxels of the exact surface
};

Result encodeDecode(const std::string& path, const Shape& s, int resolution) {
  InputOptions options;
  options.resolution = resolution;
  InputGrid in = loadInput(path, options);
  const double voxel = in.grid->voxelSize()[0];
  Result r;
  r.note = in.notes.empty() ? "" : in.notes.front();
  std::vector<Vec3> positions;
  const BuiltOctree built = buildOctreeAndPlace(in, Placement::Qef, positions);
  const std::vector<std::uint8_t> bytes =
      encodeStream(built.octree, built.header, EncodeOptions{}, nullptr, &positions);
  const DecodedSurface d = decodeSurface(bytes.data(), bytes.size());
  r.topology = computeTopology(d.mesh);
  const PolygonMesh decoded = triangulated(d.mesh);
  std::vector<metrics::Triangle> tris(decoded.faceCount());
  for (std::size_t i = 0; i < tris.size(); ++i) tris[i] = {decoded.face(i)[0], decoded.face(i)[1], decoded.face(i)[2]};
  const metrics::TriangleIndex toDecoded(decoded.positions, tris, {0, 0, 0}, 10.0);
  std::size_t near = 0;
  for (const Oriented& p : s.points) near += toDecoded.closest(p.p).distance2 <= 4 * voxel * voxel;
  r.pointsNear = double(near) / double(s.points.size());
  near = 0;
  for (const Vec3& v : d.mesh.positions) near += s.distance(v) <= 2 * voxel;
  r.decodedNear = d.mesh.positions.empty() ? 0.0 : double(near) / double(d.mesh.positions.size());
  return r;
}

void checkSolid(const Result& r, const Shape& s) {
  CHECK(r.note == "mesh: point cloud (" + std::to_string(s.points.size() / 1000) + "," +
                      std::to_string(s.points.size() % 1000 + 1000).substr(1) +
                      " points with normals): signed by point winding number");
  CHECK(r.pointsNear >= 0.99);
  CHECK(r.decodedNear >= 0.99);
  CHECK(r.topology.watertight);
  CHECK(r.topology.components == 1);
  REQUIRE(r.topology.genus);
  CHECK(*r.topology.genus == s.genus);
}

}  // namespace

TEST_CASE("Point clouds: a sphere and a torus sampled with outward normals decode to their closed surface",
          "[input][mesh][winding][pointcloud]") {
  ScratchDir dir;
  const Shape ball = sphere(20000), ring = torus(30000, 1.0, 0.4);
  writeText(dir.file("sphere.ply"), ply(ball, true));
  writeText(dir.file("torus.ply"), ply(ring, true));
  writeText(dir.file("torus.obj"), obj(ring));
  SECTION("sphere, PLY") { checkSolid(encodeDecode(dir.file("sphere.ply"), ball, 64), ball); }
  SECTION("torus, PLY") { checkSolid(encodeDecode(dir.file("torus.ply"), ring, 64), ring); }
  SECTION("torus, OBJ (vn matched to v one to one)") {
    checkSolid(encodeDecode(dir.file("torus.obj"), ring, 64), ring);
  }
}

TEST_CASE("Point clouds: a sphere scanned with a hole is closed by a cap", "[input][mesh][winding][pointcloud]") {
  ScratchDir dir;
  Shape holed = sphere(20000);
  const double rim = 0.7;  // no points above z = 0.7
  holed.points.erase(
      std::remove_if(holed.points.begin(), holed.points.end(), [&](const Oriented& o) { return o.p[2] > rim; }),
      holed.points.end());
  writeText(dir.file("holed.ply"), ply(holed, true));
  const Result r = encodeDecode(dir.file("holed.ply"), holed, 64);
  CHECK(r.pointsNear >= 0.99);
  // Only the cap (a disc of radius sqrt(1 - rim^2)) may lie farther from the sphere.
  const double cap = kPi * (1 - rim * rim), kept = 2 * kPi * (1 + rim);
  CHECK(1 - r.decodedNear <= cap / (cap + kept) + 0.01);
  CHECK(r.topology.watertight);
  CHECK(r.topology.components == 1);
  REQUIRE(r.topology.genus);
  CHECK(*r.topology.genus == 0);
}

TEST_CASE("Point clouds: inward normals give the same solid", "[input][mesh][winding][pointcloud]") {
  ScratchDir dir;
  const Shape ball = sphere(20000), ring = torus(30000, 1.0, 0.4);
  writeText(dir.file("sphere.ply"), ply(ball, true, -1));
  writeText(dir.file("torus.ply"), ply(ring, true, -1));
  checkSolid(encodeDecode(dir.file("sphere.ply"), ball, 64), ball);
  checkSolid(encodeDecode(dir.file("torus.ply"), ring, 64), ring);
}

TEST_CASE("Point clouds: without normals, the error says that isoz needs them", "[input][mesh][winding][pointcloud]") {
  ScratchDir dir;
  const Shape ball = sphere(500);
  writeText(dir.file("bare.ply"), ply(ball, false));
  std::ostringstream o;
  for (const Oriented& p : ball.points) o << "v " << p.p[0] << ' ' << p.p[1] << ' ' << p.p[2] << '\n';
  o << "vn 0 0 1\n";  // one normal for 500 points: not per point
  writeText(dir.file("bare.obj"), o.str());
  for (const char* name : {"bare.ply", "bare.obj"}) {
    CAPTURE(name);
    InputOptions options;
    options.resolution = 32;
    try {
      loadInput(dir.file(name), options);
      FAIL("a point cloud without normals was accepted");
    } catch (const InputError& e) {
      CHECK_THAT(e.what(), Catch::Contains("is a point cloud without normals (500 vertices, no faces): isoz needs "
                                           "per-point normals (nx, ny, nz"));
    }
  }
}
