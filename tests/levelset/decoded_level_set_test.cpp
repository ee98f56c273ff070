// decodeLevelSet: a whole stream's level set with its band computed brick by
// brick. Against the band of the whole mesh (what decode -o x.vdb wrote
// before), the exact distances of analytic shapes, the decoded octree's
// inside set, and the signs of the shared level sets.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include <openvdb/tools/LevelSetSphere.h>
#include <openvdb/tools/Prune.h>

#include "isoz/core/octree/point_signs.h"
#include "isoz/decoder.h"
#include "isoz/levelset/level_set_output.h"
#include "levelset/level_set_streams.h"
#include "levelset/openvdb_level_set.h"
#include "levelset/point_triangle_distance.h"
#include "levelset/sampled_level_set.h"

using namespace isoz;

namespace {

struct Sphere {
  openvdb::Vec3d c;
  double r;
  double operator()(const openvdb::Vec3d& p) const { return (p - c).length() - r; }
};

struct Torus {  // around the z axis through c
  openvdb::Vec3d c;
  double R, r;
  double operator()(const openvdb::Vec3d& p) const {
    const openvdb::Vec3d q = p - c;
    const double ring = std::sqrt(q.x() * q.x() + q.y() * q.y()) - R;
    return std::sqrt(ring * ring + q.z() * q.z()) - r;
  }
};

// The band's error against the exact distance, in voxels.
template <typename Sdf>
void bandError(const openvdb::FloatGrid& g, const Sdf& sdf, double& rms, double& worst, std::size_t& n) {
  const double voxel = g.voxelSize()[0];
  double sum = 0;
  worst = 0, n = 0;
  for (auto it = g.cbeginValueOn(); it; ++it) {
    const double e = std::fabs(double(*it) - sdf(g.transform().indexToWorld(it.getCoord()))) / voxel;
    sum += e * e, worst = std::max(worst, e), ++n;
  }
  rms = n ? std::sqrt(sum / double(n)) : 0;
}

bool insideAt(const SparseBitGrid& inside, const Domain& d, const openvdb::Coord& c) {
  const std::int64_t n = std::int64_t(1) << d.levels;
  const std::int64_t x = c.x() - d.origin[0], y = c.y() - d.origin[1], z = c.z() - d.origin[2];
  return x >= 0 && y >= 0 && z >= 0 && x < n && y < n && z < n &&
         inside.test(std::uint32_t(x), std::uint32_t(y), std::uint32_t(z));
}

}  // namespace

TEST_CASE("the band brick by brick is the whole mesh's band", "[levelset]") {
  openvdb::initialize();
  const std::vector<std::uint8_t> bytes = test::encodeLevelSet(
      openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(31.3f, openvdb::Vec3f(1.7f, -4.2f, 30.1f), 0.5f), 3,
      "ball");
  const DecodedLevelSet ours = decodeLevelSet(bytes.data(), bytes.size(), {});
  REQUIRE(ours.local);
  REQUIRE(ours.surface.decoded.bricksDecoded > 1);
  // Before: the whole mesh decoded, then its band in one piece.
  SparseBitGrid inside;
  const DecodedSurface s = decodeSurfaceByBricks(bytes.data(), bytes.size(), {}, nullptr, &inside);
  const openvdb::FloatGrid::Ptr before = levelSetGrid(s.mesh, s.decoded.header, &inside);
  CHECK(ours.vertices == s.mesh.vertexCount());
  CHECK(ours.faces == s.mesh.faceCount());
  const openvdb::FloatGrid& g = *ours.grid;
  CHECK(g.getName() == "ball");
  CHECK(g.getGridClass() == openvdb::GRID_LEVEL_SET);
  CHECK(g.background() == before->background());
  CHECK(g.voxelSize() == before->voxelSize());
  REQUIRE(g.activeVoxelCount() > 50000);
  const double voxel = g.voxelSize()[0];
  auto acc = before->getConstAccessor();
  // Both bands are the exact distance to the mesh (narrow_band.h scans every
  // feature's closest-point region), whether the triangles come piece by
  // piece or all at once: the same active set, the same values.
  std::size_t missing = 0, differ = 0, nearer = 0;
  double worst = 0, sum = 0;
  for (auto it = g.cbeginValueOn(); it; ++it) {
    float v;
    if (!acc.probeValue(it.getCoord(), v)) {
      ++missing;
      continue;
    }
    const double e = std::fabs(double(v) - double(*it)) / voxel;
    worst = std::max(worst, e), sum += e;
    if (e > 1e-3) ++differ, nearer += std::fabs(*it) < std::fabs(v);
  }
  const std::size_t active = std::size_t(g.activeVoxelCount());
  INFO(active << " band voxels (before " << before->activeVoxelCount() << "), " << missing
              << " not in the band before, " << differ << " differ by more than 0.001 voxels (" << nearer
              << " of them nearer now), at worst by " << worst << " voxels");
  CHECK(missing == 0);
  CHECK(active == std::size_t(before->activeVoxelCount()));
  // Both are the exact distance to the same triangles, brick by brick or
  // whole: they differ by float rounding only.
  CHECK(differ == 0);
  CHECK(worst <= 1e-4);
  // The same inside tiles and inactive values: every lattice point's value.
  const Domain& d = s.decoded.header.domain;
  const int n = 1 << d.levels;
  std::size_t otherValue = 0;
  auto mine = g.getConstAccessor();
  for (int z = -2; z <= n + 2; z += 1)
    for (int y = -2; y <= n + 2; ++y)
      for (int x = -2; x <= n + 2; ++x) {
        const openvdb::Coord c(d.origin[0] + x, d.origin[1] + y, d.origin[2] + z);
        if (mine.isValueOn(c) || acc.isValueOn(c)) continue;
        otherValue += mine.getValue(c) != acc.getValue(c);
      }
  CHECK(otherValue == 0);
}

TEST_CASE("the band brick by brick is OpenVDB's meshToLevelSet of the whole mesh", "[levelset]") {
  // What decode -o x.vdb wrote before the band was computed per brick:
  // OpenVDB's scan conversion of the whole decoded mesh, signed by its flood fill.
  openvdb::initialize();
  const std::vector<std::uint8_t> bytes = test::encodeLevelSet(
      openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(27.9f, openvdb::Vec3f(-3.1f, 2.2f, 11.4f), 0.5f), 3);
  const DecodedLevelSet ours = decodeLevelSet(bytes.data(), bytes.size(), {});
  REQUIRE(ours.local);
  REQUIRE(ours.surface.decoded.bricksDecoded > 1);
  const DecodedSurface s = decodeSurfaceByBricks(bytes.data(), bytes.size(), {});
  const openvdb::FloatGrid::Ptr vdb = test::openvdbLevelSet(s.mesh, s.decoded.header);
  const double voxel = ours.grid->voxelSize()[0];
  auto acc = vdb->getConstAccessor();
  std::size_t active = 0, both = 0, off = 0;
  double worst = 0, sum = 0;
  for (auto it = ours.grid->cbeginValueOn(); it; ++it) {
    ++active;
    float v;
    if (!acc.probeValue(it.getCoord(), v) || !acc.isValueOn(it.getCoord())) continue;
    ++both;
    // Unsigned: the signs differ by design where quantised vertices moved
    // the surface past a voxel (ours are the octree's, OpenVDB's the mesh's).
    const double e = std::fabs(std::fabs(double(v)) - std::fabs(double(*it))) / voxel;
    worst = std::max(worst, e), sum += e;
    off += e > 1e-3;
  }
  // Where they differ by more than 0.001 voxels, the exact distance to the
  // mesh (every triangle, brute force) at every 200th such voxel says which is right.
  const PolygonMesh tri = triangulated(s.mesh);
  std::vector<openvdb::Vec3d> corner;
  for (const Vec3& p : tri.positions) corner.push_back(ours.grid->transform().worldToIndex({p[0], p[1], p[2]}));
  std::size_t sampled = 0, oursExact = 0, vdbExact = 0, differs = 0;
  double oursWorst = 0, vdbWorst = 0;
  for (auto it = ours.grid->cbeginValueOn(); it; ++it) {
    float v;
    if (!acc.probeValue(it.getCoord(), v) || !acc.isValueOn(it.getCoord())) continue;
    const double a = std::fabs(double(*it)) / voxel, b = std::fabs(double(v)) / voxel;
    if (std::fabs(a - b) <= 1e-3 || differs++ % 200) continue;
    const openvdb::Coord c = it.getCoord();
    const std::array<double, 3> p{double(c.x()), double(c.y()), double(c.z())};
    double exact = std::numeric_limits<double>::infinity();
    for (std::size_t f = 0; f < tri.faceCount(); ++f) {
      const std::uint32_t* t = tri.face(f);
      exact = std::min(exact, test::pointTriangleDistance(p, corner[t[0]], corner[t[1]], corner[t[2]]));
    }
    ++sampled;
    oursExact += std::fabs(a - exact) <= 1e-3, vdbExact += std::fabs(b - exact) <= 1e-3;
    oursWorst = std::max(oursWorst, std::fabs(a - exact)), vdbWorst = std::max(vdbWorst, std::fabs(b - exact));
  }
  INFO(active << " band voxels, OpenVDB's " << vdb->activeVoxelCount() << ", " << both << " in both; " << off
              << " differ by more than 0.001 voxels, mean " << sum / double(both) << ", at worst " << worst << "; of "
              << sampled << " of those against the exact distance, ours within 0.001 at " << oursExact << " (worst "
              << oursWorst << "), OpenVDB's at " << vdbExact << " (worst " << vdbWorst << ")");
  REQUIRE(active > 100000);
  CHECK(double(both) >= 0.999 * double(active));
  CHECK(double(both) >= 0.999 * double(vdb->activeVoxelCount()));
  // OpenVDB's band is not exact (30% of it is off by more than 0.001 voxels
  // here, by up to 0.1 against the exact distance), so the 1e-3 is
  // asserted against the exact distance instead: ours is within it at every
  // sampled voxel where the two differ (3e-6 off at worst: float rounding).
  CHECK(sum / double(both) <= 0.01);
  REQUIRE(sampled > 200);
  CHECK(oursExact == sampled);
  CHECK(double(vdbExact) <= 0.5 * double(sampled));
  CHECK(oursWorst <= 1e-3);
  CHECK(oursWorst <= vdbWorst);
}

TEST_CASE("the band is the exact distance of a sphere and a torus, to a fiftieth of a voxel", "[levelset]") {
  openvdb::initialize();
  const Sphere sphere{{30.37, 28.09, 32.23}, 14.2};
  const Torus torus{{30.6, 30.35, 29.2}, 9.1, 3.3};
  const double voxel = 0.25;  // world units, so the band is compared in voxels
  for (int shape = 0; shape < 2; ++shape) {
    INFO((shape ? "torus" : "sphere"));
    const double reach = shape ? torus.R + torus.r : sphere.r;
    const openvdb::Vec3d centre = (shape ? torus.c : sphere.c) / voxel;
    const int e = int(std::ceil(reach / voxel)) + 8;
    const openvdb::Coord c(int(centre.x()), int(centre.y()), int(centre.z()));
    const openvdb::CoordBBox box(c.offsetBy(-e), c.offsetBy(e));
    const openvdb::FloatGrid::Ptr input =
        shape ? test::sampledLevelSet(torus, voxel, box) : test::sampledLevelSet(sphere, voxel, box);
    const std::vector<std::uint8_t> bytes = test::encodeLevelSet(input, 3);
    const DecodedLevelSet out = decodeLevelSet(bytes.data(), bytes.size(), {});
    REQUIRE(out.surface.decoded.bricksDecoded > 1);
    double rms = 0, worst = 0;
    std::size_t n = 0;
    if (shape)
      bandError(*out.grid, torus, rms, worst, n);
    else
      bandError(*out.grid, sphere, rms, worst, n);
    INFO("band voxels " << n << ", RMS " << rms << " voxels, max " << worst);
    REQUIRE(n > std::size_t(0.9 * double(input->activeVoxelCount())));
    CHECK(rms <= 0.02);
    // The target (0.054 and 0.057 voxels now, RMS 0.012: the band is
    // the decoded mesh's exact distance, so this is the decoded surface's own error).
    CHECK(worst <= 0.1);
  }
}

// Every lattice point of the domain and 3 beyond it: how many the decoded
// octree puts inside, how many of those lie in inside tiles (no leaf), and
// how many of the grid's signs differ from the octree's.
struct SignCount {
  std::size_t in = 0, tiles = 0, wrong = 0;
};
SignCount signsAgainstOctree(const openvdb::FloatGrid& grid, const DecodedSurface& s) {
  const SparseBitGrid inside = insidePoints(s.decoded.octree);
  const Domain& d = s.decoded.header.domain;
  const int n = 1 << d.levels;
  auto acc = grid.getConstAccessor();
  SignCount count;
  for (int z = -3; z <= n + 3; ++z)
    for (int y = -3; y <= n + 3; ++y)
      for (int x = -3; x <= n + 3; ++x) {
        const openvdb::Coord c(d.origin[0] + x, d.origin[1] + y, d.origin[2] + z);
        const bool o = insideAt(inside, d, c);
        count.in += o;
        count.tiles += o && !acc.probeConstLeaf(c);
        count.wrong += (acc.getValue(c) < 0) != o;
      }
  return count;
}

TEST_CASE("the level set's inside voxels and tiles are the decoded octree's", "[levelset]") {
  openvdb::initialize();
  const Torus torus{{60.1, 60.2, 60.3}, 30.4, 16.7};
  const openvdb::CoordBBox box(openvdb::Coord(5), openvdb::Coord(116));
  const std::vector<std::uint8_t> bytes = test::encodeLevelSet(test::sampledLevelSet(torus, 1.0, box), 3);
  const DecodedLevelSet out = decodeLevelSet(bytes.data(), bytes.size(), {});
  const DecodedSurface s = decodeSurface(bytes.data(), bytes.size());
  const SignCount count = signsAgainstOctree(*out.grid, s);
  CHECK(count.in > 150000);
  CHECK(count.tiles > 4096);  // deep inside is tiles, as OpenVDB's level sets have it
  CHECK(count.wrong == 0);
}

TEST_CASE("the level set's signs are the octree's wherever its domain starts, on the leaves' lattice or off it",
          "[levelset]") {
  // The band is signed a leaf at a time (SparseBitGrid::testBlock8): a leaf
  // of the grid meets one leaf of the octree's inside set when the domain's
  // origin is a multiple of 8, and up to eight when it is not.
  openvdb::initialize();
  // Centres that put the domain's origin at (10, 11, 30), (16, 16, 32) (all
  // on the leaves' lattice), (13, 8, 36) and (22, -1, 54).
  bool aligned = false, unaligned = false;
  for (const openvdb::Vec3d shift :
       {openvdb::Vec3d(0, 0, 0), openvdb::Vec3d(6, 5, 2), openvdb::Vec3d(3, -3, 6), openvdb::Vec3d(12, -12, 24)}) {
    CAPTURE(shift);
    const openvdb::Vec3d c = openvdb::Vec3d(40.3, 41.6, 39.8) + shift;
    const Torus torus{c, 20.4, 9.7};
    const openvdb::CoordBBox box(openvdb::Coord::round(c) - openvdb::Coord(34),
                                 openvdb::Coord::round(c) + openvdb::Coord(34));
    const std::vector<std::uint8_t> bytes = test::encodeLevelSet(test::sampledLevelSet(torus, 1.0, box), 3);
    const DecodedLevelSet out = decodeLevelSet(bytes.data(), bytes.size(), {});
    const DecodedSurface s = decodeSurface(bytes.data(), bytes.size());
    const std::array<std::int32_t, 3> o = s.decoded.header.domain.origin;
    CAPTURE(o[0], o[1], o[2]);
    const bool onLattice = o[0] % 8 == 0 && o[1] % 8 == 0 && o[2] % 8 == 0;
    aligned = aligned || onLattice;
    unaligned = unaligned || (o[0] % 8 != 0 && o[1] % 8 != 0 && o[2] % 8 != 0);
    const SignCount count = signsAgainstOctree(*out.grid, s);
    CHECK(count.in > 20000);
    CHECK(count.wrong == 0);
  }
  CHECK(aligned);
  CHECK(unaligned);
}

TEST_CASE("the level set's half width and background are the user's", "[levelset]") {
  openvdb::initialize();
  const std::vector<std::uint8_t> bytes = test::encodeLevelSet(
      openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(20.2f, openvdb::Vec3f(0.f), 1.0f), 3);
  const DecodedLevelSet standard = decodeLevelSet(bytes.data(), bytes.size(), {});
  LevelSetOptions o;
  o.halfWidth = 2;
  o.background = 7.5;
  const DecodedLevelSet thin = decodeLevelSet(bytes.data(), bytes.size(), {}, o);
  CHECK(thin.local);
  CHECK(thin.grid->background() == 7.5f);
  CHECK(thin.grid->tree().getValue(openvdb::Coord(60, 0, 0)) == 7.5f);
  CHECK(thin.grid->tree().getValue(openvdb::Coord(0, 0, 0)) == -7.5f);
  float widest = 0;
  for (auto it = thin.grid->cbeginValueOn(); it; ++it) widest = std::max(widest, std::fabs(*it));
  CHECK(widest < 2.0f);
  CHECK(widest > 1.8f);
  CHECK(thin.grid->activeVoxelCount() < standard.grid->activeVoxelCount() * 3 / 4);
  // Up to kMaxLocalHalfWidth (7) the band is local; wider, OpenVDB's meshToLevelSet of the whole mesh.
  o.background.reset();
  for (const float width : {6.5f, 7.5f}) {
    o.halfWidth = width;
    const DecodedLevelSet wide = decodeLevelSet(bytes.data(), bytes.size(), {}, o);
    CHECK(wide.local == (width <= kMaxLocalHalfWidth));
    CHECK(wide.grid->background() == Approx(width));
    CHECK(wide.grid->activeVoxelCount() > standard.grid->activeVoxelCount() * 2);
    float most = 0;
    for (auto it = wide.grid->cbeginValueOn(); it; ++it) most = std::max(most, std::fabs(*it));
    CHECK(most < width);
    CHECK(most > width - 0.2f);
  }
  o.halfWidth = -1;
  CHECK_THROWS_AS(decodeLevelSet(bytes.data(), bytes.size(), {}, o), std::invalid_argument);
}

TEST_CASE("the level set does not depend on the thread count", "[levelset]") {
  openvdb::initialize();
  const std::vector<std::uint8_t> bytes = test::encodeLevelSet(
      openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(25.7f, openvdb::Vec3f(0.4f), 1.0f), 3);
  DecodeOptions one;
  one.threads = 1;
  const DecodedLevelSet a = decodeLevelSet(bytes.data(), bytes.size(), one);
  const DecodedLevelSet b = decodeLevelSet(bytes.data(), bytes.size(), {});
  REQUIRE(a.grid->activeVoxelCount() == b.grid->activeVoxelCount());
  auto acc = b.grid->getConstAccessor();
  std::size_t differ = 0;
  for (auto it = a.grid->cbeginValueOn(); it; ++it)
    differ += !acc.isValueOn(it.getCoord()) || acc.getValue(it.getCoord()) != *it;
  CHECK(differ == 0);
}

TEST_CASE("the band's signs are the original level set's on the shared level sets", "[levelset][data]") {
  openvdb::initialize();
  for (const char* name : {"bunny_watertight_ls_256.vdb", "armadillo_ls_256.vdb", "eight_ls_128.vdb", "sphere.vdb"}) {
    const std::string path = std::string(ISOZ_SHARED_DATA) + "/vdb/" + name;
    const InputGrid in = loadInput(path);
    const std::vector<std::uint8_t> bytes = test::encodeLevelSet(in.grid, -1);
    const DecodedLevelSet out = decodeLevelSet(bytes.data(), bytes.size(), {});
    auto orig = in.grid->getConstAccessor();
    // Where the original is active too (outside its band its inactive values
    // are its background, signed or not).
    std::size_t band = 0, both = 0, flips = 0;
    for (auto it = out.grid->cbeginValueOn(); it; ++it) {
      ++band;
      float v;
      if (!orig.probeValue(it.getCoord(), v)) continue;
      ++both;
      flips += (*it < 0) != (v <= in.iso);  // inside_mask.h: value <= iso is inside
    }
    INFO(name << ": " << band << " band voxels, " << both << " active in the original, " << flips
              << " of them with the other sign");
    CHECK(both > band * 9 / 10);
    CHECK(flips == 0);
  }
}
