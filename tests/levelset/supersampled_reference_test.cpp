// supersampled_grid.h (isoz_bench_vdb_mesh reference --supersample K): the
// reference the sequence BD-rates measure against. On a level-set sphere,
// volumeToMesh of the K-times finer trilinear level is a closed surface of
// the sphere's topology, and its faces lie nearer the grid's trilinear zero
// level (the truth both the codec and OpenVDB approximate) than the grid's
// own volumeToMesh mesh, by about K² (chord error goes with the square of the
// sampling step; its largest error by about K). Distances are measured at every vertex, edge midpoint and
// quad centre as |f| / |grad f| of the trilinear interpolant f (first order,
// exact to ~1e-6 voxel at these sub-voxel distances).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

#include <openvdb/openvdb.h>
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/LevelSetSphere.h>
#include <openvdb/tools/VolumeToMesh.h>

#include "../benchmarks/supersampled_grid.h"

namespace {

struct Mesh {
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec4I> quads;
};

Mesh meshOf(const openvdb::FloatGrid& grid) {
  Mesh m;
  std::vector<openvdb::Vec3I> triangles;
  openvdb::tools::volumeToMesh(grid, m.points, triangles, m.quads, 0.0, 0.0);
  REQUIRE(triangles.empty());  // adaptivity 0 on a closed level set: quads only
  return m;
}

struct Error {
  double mean = 0, max = 0;
};

// Distance of the mesh's vertices, edge midpoints and quad centres to the
// zero level of `grid` (trilinear), in voxels (voxel size 1).
Error toTrilinearZero(const openvdb::FloatGrid& grid, const Mesh& m) {
  openvdb::tools::GridSampler<openvdb::FloatGrid, openvdb::tools::BoxSampler> f(grid);
  auto distance = [&](const openvdb::Vec3d& p) {
    const double h = 1e-4;
    openvdb::Vec3d g;
    for (int a = 0; a < 3; ++a) {
      openvdb::Vec3d lo = p, hi = p;
      lo[a] -= h;
      hi[a] += h;
      g[a] = (f.wsSample(hi) - f.wsSample(lo)) / (2 * h);
    }
    return std::abs(f.wsSample(p)) / g.length();
  };
  Error e;
  std::size_t n = 0;
  auto add = [&](const openvdb::Vec3d& p) {
    const double d = distance(p);
    e.mean += d;
    e.max = std::max(e.max, d);
    ++n;
  };
  for (const auto& p : m.points) add(openvdb::Vec3d(p));
  for (const auto& q : m.quads) {
    openvdb::Vec3d centre(0.0);
    for (int c = 0; c < 4; ++c) {
      centre += openvdb::Vec3d(m.points[q[c]]) / 4;
      add((openvdb::Vec3d(m.points[q[c]]) + openvdb::Vec3d(m.points[q[(c + 1) % 4]])) / 2);  // each edge twice
    }
    add(centre);
  }
  e.mean /= double(n);
  return e;
}

// Every edge in exactly two quads, and V - E + F = 2.
void requireClosedSphere(const Mesh& m) {
  std::map<std::pair<unsigned, unsigned>, int> edges;
  for (const auto& q : m.quads)
    for (int c = 0; c < 4; ++c) ++edges[std::minmax(q[c], q[(c + 1) % 4])];
  for (const auto& [edge, count] : edges) REQUIRE(count == 2);
  CHECK(long(m.points.size()) - long(edges.size()) + long(m.quads.size()) == 2);
}

}  // namespace

TEST_CASE("supersampled reference: a closed sphere about K squared nearer the trilinear zero level", "[supersample]") {
  openvdb::initialize();
  // Off the lattice, so that no sample sits on the surface.
  const auto grid = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(9.3f, {0.31f, -0.17f, 0.42f}, 1.0f, 3.0f);
  const Mesh coarse = meshOf(*grid);
  requireClosedSphere(coarse);
  const Error e1 = toTrilinearZero(*grid, coarse);
  INFO("1x: mean " << e1.mean << " max " << e1.max << " voxels, " << coarse.points.size() << " vertices");
  REQUIRE(e1.mean > 1e-3);  // a chord error to improve on

  for (int k : {2, 4}) {
    const isoz::bench::Supersampled fine = isoz::bench::supersampledNearIso(*grid, 0.0, k);
    CHECK(fine.grid->voxelSize()[0] == Approx(1.0 / k));
    // the fill's signs: the centre inside, a far corner outside
    CHECK(fine.grid->tree().getValue(openvdb::Coord(0)) < 0);
    CHECK(fine.grid->tree().getValue(openvdb::Coord(20 * k)) > 0);
    const Mesh m = meshOf(*fine.grid);
    requireClosedSphere(m);
    const Error ek = toTrilinearZero(*grid, m);
    INFO("K " << k << ": mean " << ek.mean << " max " << ek.max << " voxels, " << m.points.size() << " vertices");
    CHECK(double(m.points.size()) / double(coarse.points.size()) == Approx(k * k).epsilon(0.1));
    const double kk = k * k;
    CHECK(e1.mean / ek.mean > kk / 2);
    CHECK(e1.mean / ek.mean < kk * 2);
    // The largest error falls only about K times: the trilinear level has
    // creases on the cell faces (its normal jumps there), and a chord across
    // a crease is off by the step, not its square.
    CHECK(e1.max / ek.max > 0.75 * k);
  }
  CHECK_THROWS(isoz::bench::supersampledNearIso(*grid, 0.0, 1));
}
