// The whole pipeline against exact surfaces: a level set sampled from the
// exact signed distance f of a sphere, a torus and a cube, built, placed
// (barycenter or QEF), encoded, decoded and meshed; the decoded mesh's distance
// to the exact surface stays under bounds derived from the voxel size h, the
// curvature and the quantisation. Distances to the exact surface are exact:
// |f(x)| is the distance of x to the surface because f is a signed distance.
//
// The bounds (h = voxel size; kappa bounds the norm of f's Hessian within a
// few cells of the surface; for the sphere of radius R, kappa = 1 / (R - d),
// for the torus of radii R > r, kappa = max(1 / (r - d), 1 / (R - r - d)) at
// distance d from the surface):
//
//  * Edge crossing c (root of the linear interpolant L of the samples along a
//    grid edge of length h): |f(c)| = |f(c) - L(c)| <= kappa h^2 / 8 (linear
//    interpolation error), plus the float rounding of the samples (eta below)
//    and the clamp of crossings to [1e-3, 1 - 1e-3] of their edge (f is
//    1-Lipschitz: <= 1e-3 h).
//  * Barycenter m of crossings c_i: for any x = sum w_i c_i (w_i >= 0, sum 1),
//    f(c_i) >= f(x) + grad f(x).(c_i - x) - kappa/2 |c_i - x|^2, and the other
//    way round, so |f(x)| <= max |f(c_i)| + kappa/2 sum w_i |c_i - x|^2. The
//    points lie in a cell of side h, so sum w_i |c_i - m|^2 (their variance)
//    <= 3 (h/2)^2. Hence |f(m)| <= kappa h^2 / 8 + 3 kappa h^2 / 8 + clamp + eta
//    = kappa h^2 / 2 + 1e-3 h + eta.
//  * Quantisation: each residual (placed vertex minus the decoder's predicted
//    point, in the orthonormal local frame) has coordinates of magnitude at
//    most rmax = max |placed - predicted| (measured; at most sqrt(3) h, as
//    both points lie in the vertex's unit cell), so the global range of an
//    axis is at most 2 rmax wide, its step (hi - lo) / bins at most
//    2 rmax / bins, and the error (to the bin centre) at most half that:
//    |decoded - placed| <= rmax sqrt(2 / bt^2 + 1 / bn^2) = dq.
//  * A point x of a decoded triangle with vertices v_i (longest edge l): as
//    for the barycenter, |f(x)| <= max |f(v_i)| + kappa/2 sum w_i |v_i - x|^2,
//    and sum w_i |v_i - x|^2 = 1/2 sum_ij w_i w_j |v_i - v_j|^2 <= l^2 / 3.
//    So mesh -> surface <= (vertex bound) + kappa l^2 / 6, l measured.
//  * Surface -> mesh: a surface point y has the points y -/+ (sqrt(3)/2 h) n
//    at depth sqrt(3)/2 h inside / outside (reach > that), so the grid points
//    nearest to them (within sqrt(3)/2 h) are inside / outside and lie within
//    sqrt(3) h of y; the closed mesh separates them, so it crosses their
//    segment within sqrt(3) h of y; the decoded mesh moves each point of it by
//    at most dq more. Bound: sqrt(3) h + dq.
//  * RMS: at most the mean of each side's bound terms with the quantisation
//    term replaced by its RMS: uniform error in a bin of step s has RMS s/sqrt(12),
//    so dq_rms = rmax / sqrt(3) sqrt(2 / bt^2 + 1 / bn^2) (s at its bound 2 rmax / bins).
#include <catch2/catch.hpp>

#include <openvdb/openvdb.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>

#include "isoz/codec.h"
#include "isoz/core/codec/surface_vertices.h"
#include "isoz/decoder.h"
#include "isoz/input.h"
#include "isoz/input/vertex_placement.h"
#include "isoz/metrics/triangle_index.h"
#include "isoz/topology.h"
#include "support/quantisation_bound.h"

using namespace isoz;

namespace {

using Sdf = std::function<double(const Vec3&)>;

struct Shape {
  const char* name;
  Sdf f;
  double kappa;   // bound on |Hessian of f| within 2 sqrt(3) h of the surface; 0: not smooth
  double extent;  // |x|, |y|, |z| <= extent holds the surface
  std::function<Vec3(std::mt19937&)> surfacePoint;  // uniform by area
  long genus;
};

constexpr double kH = 0.5;  // voxel size (world units)
// Float rounding of the samples: |f| <= extent ~ 16 near where it is sampled, 2^-24 relative.
constexpr double kEta = 16.0 * 5.96e-8;
constexpr double kClamp = 1e-3 * kH;  // crossings kept 1e-3 of an edge from its ends

double len(const Vec3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }
Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }

Vec3 gaussianDirection(std::mt19937& rng) {
  std::normal_distribution<double> g;
  Vec3 d{g(rng), g(rng), g(rng)};
  const double l = len(d);
  return {d[0] / l, d[1] / l, d[2] / l};
}

// Centres off the lattice, so that no sample sits on the surface.
const Vec3 kC{0.137, -0.211, 0.093};

Shape sphereShape() {
  const double R = 10;  // 20 voxels
  const double d = 2 * std::sqrt(3.0) * kH;
  return {"sphere R=10",
          [=](const Vec3& p) { return len(sub(p, kC)) - R; },
          1 / (R - d),
          R + 1,
          [=](std::mt19937& rng) {
            const Vec3 u = gaussianDirection(rng);
            return Vec3{kC[0] + R * u[0], kC[1] + R * u[1], kC[2] + R * u[2]};
          },
          0};
}

Shape torusShape() {
  const double R = 9, r = 4;  // 18 and 8 voxels, around z
  const double d = 2 * std::sqrt(3.0) * kH;
  return {"torus R=9 r=4",
          [=](const Vec3& p) {
            const Vec3 q = sub(p, kC);
            return std::hypot(std::hypot(q[0], q[1]) - R, q[2]) - r;
          },
          std::max(1 / (r - d), 1 / (R - r - d)),
          R + r + 1,
          [=](std::mt19937& rng) {
            // Area element (R + r cos phi) dtheta dphi: rejection on phi.
            std::uniform_real_distribution<double> u(0, 2 * M_PI), w(0, R + r);
            double phi;
            do phi = u(rng);
            while (w(rng) > R + r * std::cos(phi));
            const double theta = u(rng), rho = R + r * std::cos(phi);
            return Vec3{kC[0] + rho * std::cos(theta), kC[1] + rho * std::sin(theta), kC[2] + r * std::sin(phi)};
          },
          1};
}

constexpr double kB = 6.1;  // cube half side: 12.2 voxels, faces off the lattice

Shape cubeShape() {
  return {"cube 12.2 h",
          [](const Vec3& p) {
            double qmax = -1e300, out2 = 0;
            for (int a = 0; a < 3; ++a) {
              const double q = std::fabs(p[a] - kC[a]) - kB;
              qmax = std::max(qmax, q);
              if (q > 0) out2 += q * q;
            }
            return qmax > 0 ? std::sqrt(out2) : qmax;
          },
          0,
          kB + 1,
          [](std::mt19937& rng) {
            std::uniform_real_distribution<double> u(-kB, kB);
            std::uniform_int_distribution<int> face(0, 5);
            const int f = face(rng);
            Vec3 p{u(rng), u(rng), u(rng)};
            p[f / 2] = f % 2 ? kB : -kB;
            return Vec3{kC[0] + p[0], kC[1] + p[1], kC[2] + p[2]};
          },
          0};
}

// A level set with the exact signed distance at every voxel of the box that
// holds the shape and 3 voxels more (the gradients need two neighbours).
InputGrid exactGrid(const Shape& s) {
  auto grid = openvdb::FloatGrid::create(float(3 * kH));
  grid->setTransform(openvdb::math::Transform::createLinearTransform(kH));
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  const int n = int(std::ceil(s.extent / kH)) + 3;
  auto acc = grid->getAccessor();
  for (int k = -n; k <= n; ++k)
    for (int j = -n; j <= n; ++j)
      for (int i = -n; i <= n; ++i) acc.setValueOn(openvdb::Coord(i, j, k), float(s.f({i * kH, j * kH, k * kH})));
  InputGrid in;
  in.grid = grid;
  in.iso = 0;
  in.inside = Inside::Below;
  in.source = SourceKind::LevelSet;
  in.name = s.name;
  return in;
}

struct Run {
  std::vector<Vec3> placed, decoded;  // world coordinates of the surface vertices
  double rmax = 0;                    // max |placed - predicted| (world)
  GeometryParams params;              // the bins and ranges the stream carries
  PolygonMesh mesh;                   // decoded, world coordinates
};

// Expert bins, every residual in its nearest bin: what the half-bin
// quantisation term at the top assumes.
EncodeOptions nearestBins(int binsTangent, int binsNormal) {
  EncodeOptions opt;
  opt.binsTangent = binsTangent;
  opt.binsNormal = binsNormal;
  opt.rdoTangent = 0;
  opt.rdoNormal = 0;
  return opt;
}

Run encodeDecode(const Shape& s, Placement placement, const EncodeOptions& opt) {
  const InputGrid in = exactGrid(s);
  const BuiltOctree built = buildOctree(in);
  const std::vector<SurfaceVertex> vertices = surfaceVertices(built.octree);
  const std::vector<Vec3> placed = placeVertices(in, built.octree, vertices, placement);
  std::vector<Vec3> quantised;
  const std::vector<std::uint8_t> bytes = encodeStream(built.octree, built.header, opt, nullptr, &placed, &quantised);
  const std::vector<std::uint8_t> plain = encodeStream(built.octree, built.header, opt);
  const std::vector<Vec3> predicted = decodeStream(plain.data(), plain.size()).vertexPositions;
  REQUIRE(predicted.size() == placed.size());
  const DecodedSurface d = decodeSurface(bytes.data(), bytes.size());
  REQUIRE(d.decoded.complete);
  // Round trip: the decoder rebuilds the source octree and the encoder's quantised positions.
  REQUIRE(d.decoded.octree == built.octree);
  REQUIRE(d.decoded.vertexPositions == quantised);
  const auto& o = built.octree.domain().origin;
  auto world = [&](const Vec3& p) {
    const auto w = built.header.transform.apply(o[0] + p[0], o[1] + p[1], o[2] + p[2]);
    return Vec3{w[0], w[1], w[2]};
  };
  Run r;
  r.params = test::streamGeometryParams(bytes, d.decoded.stats.bricks);
  for (const Vec3& p : placed) r.placed.push_back(world(p));
  for (std::size_t i = 0; i < placed.size(); ++i) r.rmax = std::max(r.rmax, kH * len(sub(placed[i], predicted[i])));
  REQUIRE(r.rmax <= std::sqrt(3.0) * kH);
  for (const Vec3& p : quantised) r.decoded.push_back(world(p));
  r.mesh = d.mesh;
  // The surface vertices come first in the decoded mesh, at the decoded positions.
  REQUIRE(r.mesh.positions.size() >= r.decoded.size());
  for (std::size_t i = 0; i < r.decoded.size(); ++i)
    REQUIRE(len(sub(r.mesh.positions[i], r.decoded[i])) <= 1e-9 * (1 + len(r.decoded[i])));
  return r;
}

struct Stats {
  double max = 0, rms = 0;
};

Stats vertexDistance(const Shape& s, const std::vector<Vec3>& v) {
  Stats st;
  for (const Vec3& p : v) {
    const double d = std::fabs(s.f(p));
    st.max = std::max(st.max, d);
    st.rms += d * d;
  }
  st.rms = std::sqrt(st.rms / double(v.size()));
  return st;
}

// Mesh -> exact surface on area-uniform samples of the triangulated mesh (plus
// its vertices for the maximum); also the longest triangle edge.
Stats meshToSurface(const Shape& s, const PolygonMesh& mesh, double* longestEdge) {
  const PolygonMesh tri = triangulated(mesh);
  std::vector<double> cumulative;
  double area = 0, l = 0;
  for (std::size_t f = 0; f < tri.faceCount(); ++f) {
    const std::uint32_t* t = tri.face(f);
    const Vec3 &a = tri.positions[t[0]], &b = tri.positions[t[1]], &c = tri.positions[t[2]];
    const Vec3 e1 = sub(b, a), e2 = sub(c, a);
    const Vec3 x{e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    area += 0.5 * len(x);
    cumulative.push_back(area);
    l = std::max({l, len(e1), len(e2), len(sub(c, b))});
  }
  *longestEdge = l;
  Stats st;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  const int samples = 200000;
  for (int i = 0; i < samples; ++i) {
    const std::size_t f =
        std::size_t(std::lower_bound(cumulative.begin(), cumulative.end(), u(rng) * area) - cumulative.begin());
    const std::uint32_t* t = tri.face(std::min(f, tri.faceCount() - 1));
    double a = u(rng), b = u(rng);
    if (a + b > 1) a = 1 - a, b = 1 - b;
    Vec3 p;
    for (int k = 0; k < 3; ++k)
      p[k] = tri.positions[t[0]][k] + a * (tri.positions[t[1]][k] - tri.positions[t[0]][k]) +
             b * (tri.positions[t[2]][k] - tri.positions[t[0]][k]);
    const double d = std::fabs(s.f(p));
    st.max = std::max(st.max, d);
    st.rms += d * d;
  }
  st.rms = std::sqrt(st.rms / samples);
  for (const Vec3& p : mesh.positions) st.max = std::max(st.max, std::fabs(s.f(p)));
  return st;
}

// Exact surface -> mesh on area-uniform samples of the exact surface.
Stats surfaceToMesh(const Shape& s, const PolygonMesh& mesh) {
  const PolygonMesh tri = triangulated(mesh);
  std::vector<metrics::Triangle> tris;
  for (std::size_t f = 0; f < tri.faceCount(); ++f) tris.push_back({tri.face(f)[0], tri.face(f)[1], tri.face(f)[2]});
  const metrics::TriangleIndex index(tri.positions, tris, kC, 2 * s.extent);
  Stats st;
  std::mt19937 rng(9);
  const int samples = 50000;
  for (int i = 0; i < samples; ++i) {
    const double d = std::sqrt(index.closest(s.surfacePoint(rng)).distance2);
    st.max = std::max(st.max, d);
    st.rms += d * d;
  }
  st.rms = std::sqrt(st.rms / samples);
  return st;
}

// Quantisation bounds (see the top): worst case and RMS, world units. The
// factor 1 + 1e-6 covers the float storage of the range (rounded outward).
double quantMax(double rmax, int bt, int bn) {
  return rmax * std::sqrt(2.0 / (bt * bt) + 1.0 / (bn * bn)) * (1 + 1e-6);
}
double quantRms(double rmax, int bt, int bn) { return quantMax(rmax, bt, bn) / std::sqrt(3.0); }

// The default encoder's: rate-distortion optimised tangent bins, a tangent
// residual within one and a half of its axis's bins (the nearest bin's
// neighbour), the normal one within half a bin, the bins' widths those the
// stream carries (support/quantisation_bound.h); world units.
double quantMaxOptimised(const GeometryParams& p, const EncodeOptions& o) { return kH * test::quantisationBound(p, o); }

// A thin plate: 12.2 x 12.2 voxels, 2.4 voxels thick (a box; faces off the
// lattice). Its two large faces are 2.4 voxels apart, so the central
// differences of the corners between them straddle the mid-plane.
constexpr double kPlateHalf[3] = {6.1, 6.1, 0.6};

Shape plateShape() {
  return {"plate 2.4 h",
          [](const Vec3& p) {
            double qmax = -1e300, out2 = 0;
            for (int a = 0; a < 3; ++a) {
              const double q = std::fabs(p[a] - kC[a]) - kPlateHalf[a];
              qmax = std::max(qmax, q);
              if (q > 0) out2 += q * q;
            }
            return qmax > 0 ? std::sqrt(out2) : qmax;
          },
          0,
          kPlateHalf[0] + 1,
          [](std::mt19937& rng) {
            std::uniform_real_distribution<double> u(-1, 1);
            Vec3 p{u(rng) * kPlateHalf[0], u(rng) * kPlateHalf[1], u(rng) < 0 ? -kPlateHalf[2] : kPlateHalf[2]};
            return Vec3{kC[0] + p[0], kC[1] + p[1], kC[2] + p[2]};
          },
          0};
}

}  // namespace

TEST_CASE("decoded sphere and torus stay within the derived distance of the exact surface", "[accuracy]") {
  for (const Shape& s : {sphereShape(), torusShape()}) {
    for (const auto& [bt, bn] : {std::pair<int, int>{6, 20}, std::pair<int, int>{64, 64}}) {
      CAPTURE(s.name, bt, bn);
      // Barycenter placement: the derivation above.
      const double placeBound = s.kappa * kH * kH / 2 + kClamp + kEta;
      const Run r = encodeDecode(s, Placement::Barycenter, nearestBins(bt, bn));
      const Stats placed = vertexDistance(s, r.placed);
      CHECK(placed.max <= placeBound);
      // Each decoded vertex is within dq of its placed one...
      double moved = 0;
      for (std::size_t i = 0; i < r.placed.size(); ++i) moved = std::max(moved, len(sub(r.decoded[i], r.placed[i])));
      const double dq = quantMax(r.rmax, bt, bn);
      CHECK(moved <= dq);
      const Stats vert = vertexDistance(s, r.decoded);
      CHECK(vert.max <= placeBound + dq);
      // ... and the faces and the surface stay close.
      double l = 0;
      const Stats m2s = meshToSurface(s, r.mesh, &l);
      const Stats s2m = surfaceToMesh(s, r.mesh);
      CHECK(m2s.max <= placeBound + dq + s.kappa * l * l / 6);
      CHECK(s2m.max <= std::sqrt(3.0) * kH + dq);
      CHECK(m2s.rms <= placeBound + quantRms(r.rmax, bt, bn) + s.kappa * l * l / 6);
      const MeshTopology t = computeTopology(r.mesh);
      CHECK(t.watertight);
      CHECK(t.components == 1);
      REQUIRE(t.genus);
      CHECK(*t.genus == s.genus);
      std::printf(
          "%-14s bins %2d/%2d: placed max %.4f h (bound %.4f h); moved by quantisation max %.4f h (bound %.4f h); "
          "decoded vertices max %.4f h (bound %.4f h); mesh->surface max %.4f h (bound %.4f h), rms %.4f h "
          "(bound %.4f h); surface->mesh max %.4f h (bound %.4f h); longest edge %.3f h\n",
          s.name, bt, bn, placed.max / kH, placeBound / kH, moved / kH, dq / kH, vert.max / kH, (placeBound + dq) / kH,
          m2s.max / kH, (placeBound + dq + s.kappa * l * l / 6) / kH, m2s.rms / kH,
          (placeBound + quantRms(r.rmax, bt, bn) + s.kappa * l * l / 6) / kH, s2m.max / kH,
          (std::sqrt(3.0) * kH + dq) / kH, l / kH);
    }
  }
}

TEST_CASE("QEF placement keeps the cube's sharp edges, barycenter rounds them", "[accuracy][qef]") {
  const Shape s = cubeShape();
  // A vertex is on a face (away from edges) when exactly one coordinate is
  // near +-kB and the others are 3 h inside; on an edge when two or three are
  // within h of +-kB.
  auto nearFaces = [](const Vec3& p, double within) {
    int n = 0;
    for (int a = 0; a < 3; ++a) n += std::fabs(std::fabs(p[a] - kC[a]) - kB) <= within;
    return n;
  };
  Stats edge[2], face[2];
  const Run runs[2] = {encodeDecode(s, Placement::Barycenter, nearestBins(64, 64)),
                       encodeDecode(s, Placement::Qef, nearestBins(64, 64))};
  // The same vertices (same octree) for both, classified by the barycenter's position.
  std::vector<std::size_t> edgeVertices, faceVertices;
  for (std::size_t i = 0; i < runs[0].placed.size(); ++i) {
    const Vec3& p = runs[0].placed[i];
    if (nearFaces(p, kH) >= 2)
      edgeVertices.push_back(i);
    else if (nearFaces(p, 3 * kH) == 1 && nearFaces(p, kH) == 1)
      faceVertices.push_back(i);
  }
  for (int q = 0; q < 2; ++q) {
    const Placement placement = q ? Placement::Qef : Placement::Barycenter;
    CAPTURE(placementName(placement));
    const Run& r = runs[q];
    std::vector<Vec3> onEdge, onFace;
    for (std::size_t i : edgeVertices) onEdge.push_back(r.placed[i]);
    for (std::size_t i : faceVertices) onFace.push_back(r.placed[i]);
    REQUIRE(onEdge.size() > 12 * 20);  // 12 edges of 24 cells each
    REQUIRE(onFace.size() > 6 * 300);
    edge[q] = vertexDistance(s, onEdge);
    face[q] = vertexDistance(s, onFace);
    // On a face, 3 cells from any edge, f is linear over every sample the
    // placement reads (two grid points along each axis): crossings are exact up
    // to the clamp and the float rounding, their barycenter lies on the plane,
    // and so does the QEF point (all its planes are that plane and its
    // regulariser pulls toward the barycenter).
    CHECK(face[q].max <= kClamp + kEta);
    const MeshTopology t = computeTopology(r.mesh);
    CHECK(t.watertight);
    CHECK(t.components == 1);
    REQUIRE(t.genus);
    CHECK(*t.genus == 0);
    std::printf("cube %-10s: %zu edge vertices max %.4f h rms %.4f h; %zu face vertices max %.2g h\n",
                placementName(placement), onEdge.size(), edge[q].max / kH, edge[q].rms / kH, onFace.size(),
                face[q].max / kH);
  }
  CHECK(edge[1].max < edge[0].max);
  CHECK(edge[1].rms < edge[0].rms);
}

// The default path, as `isoz encode` runs it on a level set: QEF placement,
// 6 / 20 expert bins, rate-distortion optimised tangent bins; positions taken
// from the DECODED mesh and compared with the exact surface.
//
// QEF placement has no derivation here as tight as the barycenter's: on the
// smooth shapes it is held to the barycenter's derived bound (it solves the
// crossings' tangent planes, which the barycenter only averages), and on the
// faces of the cube and the plate to the exact bound of a flat face (every
// crossing exact, every normal exact: the QEF point is on the plane).
TEST_CASE("the default pipeline (QEF, optimised tangent bins) stays within derived bounds of the exact surface",
          "[accuracy][default]") {
  const EncodeOptions opt;  // the encoder's defaults
  REQUIRE(opt.rdoTangent > 0);
  for (const Shape& s : {sphereShape(), torusShape()}) {
    CAPTURE(s.name);
    const double placeBound = s.kappa * kH * kH / 2 + kClamp + kEta;
    const Run r = encodeDecode(s, Placement::Qef, opt);
    CHECK(vertexDistance(s, r.placed).max <= placeBound);
    const double dq = quantMaxOptimised(r.params, opt);
    std::vector<Vec3> decoded(r.mesh.positions.begin(), r.mesh.positions.begin() + std::ptrdiff_t(r.decoded.size()));
    double moved = 0;
    for (std::size_t i = 0; i < r.placed.size(); ++i) moved = std::max(moved, len(sub(decoded[i], r.placed[i])));
    CHECK(moved <= dq);
    const Stats vert = vertexDistance(s, decoded);
    CHECK(vert.max <= placeBound + dq);
    double l = 0;
    const Stats m2s = meshToSurface(s, r.mesh, &l);
    const Stats s2m = surfaceToMesh(s, r.mesh);
    CHECK(m2s.max <= placeBound + dq + s.kappa * l * l / 6);
    CHECK(s2m.max <= std::sqrt(3.0) * kH + dq);
    const MeshTopology t = computeTopology(r.mesh);
    CHECK(t.watertight);
    REQUIRE(t.genus);
    CHECK(*t.genus == s.genus);
    std::printf(
        "default %-14s: decoded vertices max %.4f h (bound %.4f h), moved by quantisation max %.4f h (bound %.4f h); "
        "mesh->surface max %.4f h (bound %.4f h); surface->mesh max %.4f h (bound %.4f h)\n",
        s.name, vert.max / kH, (placeBound + dq) / kH, moved / kH, dq / kH, m2s.max / kH,
        (placeBound + dq + s.kappa * l * l / 6) / kH, s2m.max / kH, (std::sqrt(3.0) * kH + dq) / kH);
  }
  // Flat faces: the vertices of cells 3 h from any other face are exact but
  // for the clamp and the rounding; decoded, within dq more.
  struct Box {
    Shape shape;
    std::array<double, 3> half;
  };
  for (const Box& b :
       {Box{cubeShape(), {kB, kB, kB}}, Box{plateShape(), {kPlateHalf[0], kPlateHalf[1], kPlateHalf[2]}}}) {
    const Shape& s = b.shape;
    CAPTURE(s.name);
    const Run r = encodeDecode(s, Placement::Qef, opt);
    const double dq = quantMaxOptimised(r.params, opt);
    std::vector<Vec3> onFace;
    for (std::size_t i = 0; i < r.placed.size(); ++i) {
      const Vec3& p = r.placed[i];
      int near = 0, clear = 0;
      for (int a = 0; a < 3; ++a) {
        const double d = std::fabs(std::fabs(p[a] - kC[a]) - b.half[a]);
        near += d <= kH;
        clear += std::fabs(p[a] - kC[a]) <= b.half[a] - 3 * kH;
      }
      if (near == 1 && clear == 2) onFace.push_back(r.mesh.positions[i]);
    }
    REQUIRE(onFace.size() > 2 * 300);
    const Stats face = vertexDistance(s, onFace);
    CHECK(face.max <= kClamp + kEta + dq);
    const MeshTopology t = computeTopology(r.mesh);
    CHECK(t.watertight);
    REQUIRE(t.genus);
    CHECK(*t.genus == 0);
    double l = 0;
    const Stats s2m = surfaceToMesh(s, r.mesh);
    CHECK(s2m.max <= std::sqrt(3.0) * kH + dq);
    std::printf(
        "default %-14s: %zu face vertices decoded max %.4f h (bound %.4f h); surface->mesh max %.4f h (bound %.4f h)\n",
        s.name, onFace.size(), face.max / kH, (kClamp + kEta + dq) / kH, s2m.max / kH, (std::sqrt(3.0) * kH + dq) / kH);
    (void)l;
  }
}
