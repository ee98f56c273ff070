// Meshes of any quality through the whole pipeline: each is written as a
// file, encoded with --sign auto, decoded, and compared with the input:
// >= 99% of the input's area within 2 voxels of the decoded surface, and
// >= 99% of the decoded vertices within 2 voxels of the input (where the
// encoder does not close a hole with a cap: there, only the cap's share of
// the vertices may lie farther).
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <random>

#include "input_test_support.h"
#include "isoz/codec.h"
#include "isoz/decoder.h"
#include "isoz/input.h"
#include "isoz/input/mesh_input.h"
#include "isoz/input/mesh_sign.h"
#include "isoz/input/vertex_placement.h"
#include "isoz/metrics/triangle_index.h"
#include "isoz/topology.h"
#include "support/shared_data.h"
#include "test_meshes.h"

using namespace isoz;
using namespace isoz::test;

namespace {

struct Fidelity {
  double inputCovered = 0;  // share of the input's area samples within 2 voxels of the decoded surface
  double decodedNear = 0;   // share of the decoded vertices within 2 voxels of the input
  MeshTopology topology;
  std::string note;
  double coverage = -1;  // the encoder's own figure
  std::vector<std::string> warnings;
};

std::vector<Vec3> toVec3(const std::vector<std::array<float, 3>>& p) {
  std::vector<Vec3> out(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) out[i] = {p[i][0], p[i][1], p[i][2]};
  return out;
}

// Area-weighted random points on the triangles.
std::vector<Vec3> areaSamples(const std::vector<Vec3>& p, const std::vector<std::array<std::uint32_t, 3>>& t, int n) {
  std::vector<double> cumulative{0};
  auto sub = [](const Vec3& a, const Vec3& b) { return Vec3{a[0] - b[0], a[1] - b[1], a[2] - b[2]}; };
  for (const auto& f : t) {
    const Vec3 u = sub(p[f[1]], p[f[0]]), v = sub(p[f[2]], p[f[0]]);
    const Vec3 c{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    cumulative.push_back(cumulative.back() + 0.5 * std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]));
  }
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u01(0, 1);
  std::vector<Vec3> out;
  for (int k = 0; k < n; ++k) {
    const double at = u01(rng) * cumulative.back();
    const std::size_t i = std::min<std::size_t>(
        t.size() - 1, std::upper_bound(cumulative.begin(), cumulative.end(), at) - cumulative.begin() - 1);
    double a = u01(rng), b = u01(rng);
    if (a + b > 1) a = 1 - a, b = 1 - b;
    const Vec3 &o = p[t[i][0]], e1 = sub(p[t[i][1]], o), e2 = sub(p[t[i][2]], o);
    out.push_back({o[0] + a * e1[0] + b * e2[0], o[1] + a * e1[1] + b * e2[1], o[2] + a * e1[2] + b * e2[2]});
  }
  return out;
}

double shareWithin(const metrics::TriangleIndex& index, const std::vector<Vec3>& points, double radius) {
  std::size_t near = 0;
  for (const Vec3& q : points) near += index.closest(q).distance2 <= radius * radius;
  return points.empty() ? 0.0 : double(near) / double(points.size());
}

// `counts`: which input samples must be covered (default all).
Fidelity encodeDecode(const std::string& path, const InputOptions& options,
                      const std::function<bool(const Vec3&)>& counts = nullptr) {
  InputGrid in = loadInput(path, options);
  const double voxel = in.grid->voxelSize()[0];
  Fidelity f;
  f.note = in.notes.empty() ? "" : in.notes.front();
  f.coverage = in.coverage.value_or(-1);
  f.warnings = in.warnings;
  std::vector<Vec3> positions;
  const BuiltOctree built = buildOctreeAndPlace(in, Placement::Qef, positions);
  const std::vector<std::uint8_t> bytes =
      encodeStream(built.octree, built.header, EncodeOptions{}, nullptr, &positions);
  const DecodedSurface d = decodeSurface(bytes.data(), bytes.size());
  f.topology = computeTopology(d.mesh);

  const input::TriangleSoup soup = input::readMeshFile(path);
  std::vector<std::array<float, 3>> pf(soup.points.size());
  for (std::size_t i = 0; i < pf.size(); ++i) pf[i] = {soup.points[i][0], soup.points[i][1], soup.points[i][2]};
  const std::vector<Vec3> inputPoints = toVec3(pf);
  std::vector<metrics::Triangle> inputTris(soup.triangles.size());
  for (std::size_t i = 0; i < inputTris.size(); ++i)
    inputTris[i] = {soup.triangles[i][0], soup.triangles[i][1], soup.triangles[i][2]};
  const PolygonMesh decoded = triangulated(d.mesh);
  std::vector<metrics::Triangle> decodedTris(decoded.faceCount());
  for (std::size_t i = 0; i < decodedTris.size(); ++i) {
    const std::uint32_t* v = decoded.face(i);
    decodedTris[i] = {v[0], v[1], v[2]};
  }
  const metrics::TriangleIndex toDecoded(decoded.positions, decodedTris, {0, 0, 0}, 10.0);
  const metrics::TriangleIndex toInput(inputPoints, inputTris, {0, 0, 0}, 10.0);
  std::vector<Vec3> samples = areaSamples(inputPoints, inputTris, 4000);
  if (counts)
    samples.erase(std::remove_if(samples.begin(), samples.end(), [&](const Vec3& q) { return !counts(q); }),
                  samples.end());
  f.inputCovered = shareWithin(toDecoded, samples, 2 * voxel);
  f.decodedNear = shareWithin(toInput, d.mesh.positions, 2 * voxel);
  return f;
}

InputOptions at(int resolution, MeshSign sign = MeshSign::Auto) {
  InputOptions o;
  o.resolution = resolution;
  o.sign = sign;
  return o;
}

}  // namespace

TEST_CASE("Open meshes: spheres with holes of several sizes are closed by caps and keep their surface",
          "[input][mesh][winding]") {
  ScratchDir dir;
  const double pi = 3.14159265358979323846;
  for (const double hole : {0.15, 0.6, 1.2}) {  // angular radius of the hole, radians
    CAPTURE(hole);
    writeText(dir.file("holed.off"), uvSphere(1.0, {0, 0, 0}, 40, 80, hole).off());
    const Fidelity f = encodeDecode(dir.file("holed.off"), at(64));
    CHECK(f.note.find("open (1 hole") != std::string::npos);
    CHECK(f.note.find("signed by winding number") != std::string::npos);
    CHECK(f.inputCovered >= 0.99);
    CHECK(f.coverage >= 0.99);
    CHECK(f.warnings.empty());
    // The cap (a disc of radius sin(hole)) is new surface: only its share of
    // the decoded vertices may be farther than 2 voxels from the input.
    const double cap = pi * std::pow(std::sin(hole), 2), kept = 2 * pi * (1 + std::cos(hole));
    CHECK(1 - f.decodedNear <= cap / (cap + kept) + 0.01);
    CHECK(f.topology.watertight);
    CHECK(f.topology.components == 1);
    REQUIRE(f.topology.genus);
    CHECK(*f.topology.genus == 0);
  }
}

TEST_CASE("Open sheets: a single face and a fan of non-manifold pages encode as a thin shell",
          "[input][mesh][winding]") {
  ScratchDir dir;
  TestMesh fan;  // four pages on the edge x = y = 0, 0 <= z <= 1 (an edge of four faces)
  fan.points = {{0, 0, 0}, {0, 0, 1},  {1, 0, 0},  {1, 0, 1},  {0, 1, 0},
                {0, 1, 1}, {-1, 0, 0}, {-1, 0, 1}, {0, -1, 0}, {0, -1, 1}};
  for (std::uint32_t p = 0; p < 4; ++p) {
    fan.triangles.push_back({0, 2 + 2 * p, 3 + 2 * p});
    fan.triangles.push_back({0, 3 + 2 * p, 1});
  }
  for (const auto& [name, mesh] : {std::pair<std::string, TestMesh>{"face.off", singleFace()}, {"fan.off", fan}}) {
    CAPTURE(name);
    writeText(dir.file(name), mesh.off());
    const Fidelity f = encodeDecode(dir.file(name), at(64));
    CHECK(f.note.find("thin shell") != std::string::npos);
    if (name == "fan.off") CHECK(f.note.find("non-manifold (1 edge") != std::string::npos);
    CHECK(f.inputCovered >= 0.99);
    CHECK(f.decodedNear >= 0.99);
    CHECK(f.coverage >= 0.99);
    CHECK(f.topology.watertight);
  }
}

TEST_CASE("Soups, flipped components and self-intersecting unions are signed by winding number",
          "[input][mesh][winding]") {
  ScratchDir dir;
  // A soup: every triangle of two spheres on its own vertices, shrunk a
  // little towards its centroid so that no vertex welds (cracks everywhere).
  TestMesh soup;
  for (const TestMesh& s : {uvSphere(1.0, {0, 0, 0}, 24, 48), uvSphere(0.6, {2.0, 0.3, 0}, 16, 32)})
    for (const auto& t : s.triangles) {
      std::array<float, 3> c{0, 0, 0};
      for (int k = 0; k < 3; ++k)
        for (int a = 0; a < 3; ++a) c[a] += s.points[t[k]][a] / 3;
      const std::uint32_t base = std::uint32_t(soup.points.size());
      for (int k = 0; k < 3; ++k) {
        std::array<float, 3> p = s.points[t[k]];
        for (int a = 0; a < 3; ++a) p[a] = c[a] + 0.98f * (p[a] - c[a]);
        soup.points.push_back(p);
      }
      soup.triangles.push_back({base, base + 1, base + 2});
    }
  // An open sphere with a closed, inside-out sphere beside it.
  TestMesh flipped = uvSphere(1.0, {0, 0, 0}, 32, 64, 0.4);
  TestMesh inverted = uvSphere(0.7, {2.2, 0, 0}, 20, 40);
  inverted.flip();
  flipped.append(inverted);
  // Two overlapping closed spheres (w = 2 where they overlap) and an open one through them.
  TestMesh unionMesh = uvSphere(1.0, {0, 0, 0}, 32, 64);
  unionMesh.append(uvSphere(0.8, {0.9, 0.2, 0}, 28, 56));
  unionMesh.append(uvSphere(0.5, {0.0, 0.0, 0.9}, 20, 40, 0.5));
  for (const auto& [name, mesh] :
       {std::pair<std::string, TestMesh>{"soup.off", soup}, {"flipped.off", flipped}, {"union.off", unionMesh}}) {
    CAPTURE(name);
    writeText(dir.file(name), mesh.off());
    // The union's walls inside the other spheres are inside the solid: not
    // surface, and the encoder says how much of the area that is.
    auto outsideTheOthers = [](const Vec3& q) {
      auto in = [&](double x, double y, double z, double r) {
        return (q[0] - x) * (q[0] - x) + (q[1] - y) * (q[1] - y) + (q[2] - z) * (q[2] - z) < (r - 0.02) * (r - 0.02);
      };
      return !in(0, 0, 0, 1.0) && !in(0.9, 0.2, 0, 0.8) && !in(0, 0, 0.9, 0.5);
    };
    const Fidelity f = encodeDecode(dir.file(name), at(96), name == "union.off" ? outsideTheOthers : nullptr);
    CAPTURE(f.note);
    CHECK(f.note.find("signed by winding number") != std::string::npos);
    CHECK(f.inputCovered >= 0.99);
    if (name != "union.off") {
      CHECK(f.coverage >= 0.99);
      CHECK(f.warnings.empty());
    } else {
      CHECK(f.coverage < 0.9);
      REQUIRE(f.warnings.size() == 1);
      CHECK(f.warnings[0].find("of the mesh's area lies within 2 voxels of the encoded surface") != std::string::npos);
    }
    CHECK(f.topology.watertight);
    if (name == "soup.off") {
      CHECK(f.decodedNear >= 0.99);
      CHECK(f.topology.components == 2);
    }
    if (name == "flipped.off") CHECK(f.topology.components == 2);
    if (name == "union.off") CHECK(f.topology.components == 1);  // inner surfaces of the union are not encoded
  }
}

TEST_CASE("Closed meshes keep OpenVDB's flood fill and its exact grid", "[input][mesh][winding]") {
  ScratchDir dir;
  TestMesh two = uvSphere(1.0, {0, 0, 0}, 24, 48);
  two.append(uvSphere(0.8, {0.9, 0.2, 0}, 20, 40));  // self-intersecting, but closed and oriented
  writeText(dir.file("two.off"), two.off());
  const input::TriangleSoup soup = input::readMeshFile(dir.file("two.off"));
  const input::SignedMesh s = input::signMesh(soup, at(64));
  CHECK(s.used == MeshSign::Closed);
  CHECK(s.note == "mesh: closed, 2 components: signed by OpenVDB's flood fill");
  const openvdb::FloatGrid::Ptr today = input::soupToLevelSet(soup, 64);
  CHECK(s.grid->tree().leafCount() == today->tree().leafCount());
  bool same = s.grid->tree().hasSameTopology(today->tree());
  for (auto a = s.grid->tree().cbeginValueAll(); a && same; ++a) same = *a == today->tree().getValue(a.getCoord());
  CHECK(same);
}

TEST_CASE("The Stanford bunny scan (open) decodes to one closed genus-0 surface covering the scan",
          "[input][mesh][winding][data]") {
  const Fidelity f = encodeDecode(sharedData("meshes/bun_zipper.ply.gz"), at(256));
  CHECK(f.note == "mesh: open (5 holes, 223 boundary edges): signed by winding number (holes closed by caps)");
  CHECK(f.topology.watertight);
  CHECK(f.topology.components == 1);
  REQUIRE(f.topology.genus);
  CHECK(*f.topology.genus == 0);
  CHECK(f.inputCovered >= 0.99);
  CHECK(f.coverage >= 0.99);
}

TEST_CASE("The winding sign pass gives up past its work budget, and the mesh is encoded as a shell",
          "[input][mesh][winding]") {
  // Large random faces crossing everywhere: every query is near most of them.
  input::TriangleSoup soup;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0, 1);
  for (std::uint32_t t = 0; t < 60; ++t) {
    for (int k = 0; k < 3; ++k) soup.points.emplace_back(u(rng), u(rng), u(rng));
    soup.triangles.emplace_back(3 * t, 3 * t + 1, 3 * t + 2);
  }
  const openvdb::math::Transform::Ptr xform = input::meshTransform(soup, 32);
  const openvdb::FloatGrid::Ptr band = input::soupToUnsignedBand(soup, *xform, 3.0f);
  std::vector<std::array<float, 3>> points;
  for (const auto& p : soup.points) {
    const openvdb::Vec3d q = xform->worldToIndex(openvdb::Vec3d(p));
    points.push_back({float(q[0]), float(q[1]), float(q[2])});
  }
  std::vector<std::array<std::uint32_t, 3>> tris;
  for (const auto& t : soup.triangles) tris.push_back({t[0], t[1], t[2]});
  const input::WindingNumber w(points, tris);
  input::WindingSignStats stats;
  CHECK(input::signByWindingNumber(*band, w, {}, &stats, 100000) == nullptr);
  CHECK(stats.overBudget);
  CHECK(stats.work > 100000);
  input::WindingSignStats unbounded;
  CHECK(input::signByWindingNumber(*band, w, {}, &unbounded) != nullptr);
  CHECK(!unbounded.overBudget);
  CHECK(unbounded.work > 100000);
}
