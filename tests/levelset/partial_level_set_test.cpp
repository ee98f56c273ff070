// The level set of a prefix's or a --bbox region's mesh (levelSetGrid with
// no inside points): the local band (band_grid.h, Signs::Mesh), against
// OpenVDB's meshToLevelSet of the same mesh, which is what decode -o x.vdb
// wrote for them before; and a region's grid against the whole decode's.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>

#include <openvdb/tools/LevelSetSphere.h>

#include "isoz/decoder.h"
#include "isoz/levelset/level_set_output.h"
#include "levelset/level_set_streams.h"
#include "levelset/openvdb_level_set.h"
#include "levelset/point_triangle_distance.h"
#include "levelset/sampled_level_set.h"

using namespace isoz;

namespace {

// Inside a closed mesh: an odd number of its triangles crossed by a ray
// along +x from p (nudged off the lattice so that it misses edges and
// vertices), by brute force: independent of both bands' signs.
bool insideByParity(const std::vector<openvdb::Vec3d>& corner, const PolygonMesh& tri, const openvdb::Coord& p) {
  const openvdb::Vec3d o(p.x() + 0.01234, p.y() + 0.00567, p.z() + 0.00891);
  auto cross = [](const openvdb::Vec3d& u, const openvdb::Vec3d& v) { return u.y() * v.z() - u.z() * v.y(); };
  int crossings = 0;
  for (std::size_t f = 0; f < tri.faceCount(); ++f) {
    const std::uint32_t* t = tri.face(f);
    const openvdb::Vec3d A = corner[t[0]] - o, B = corner[t[1]] - o, C = corner[t[2]] - o;
    const double w0 = cross(B, C), w1 = cross(C, A), w2 = cross(A, B);  // the ray's foot in the triangle's yz shadow
    if (!((w0 > 0 && w1 > 0 && w2 > 0) || (w0 < 0 && w1 < 0 && w2 < 0))) continue;
    crossings += (w0 * A.x() + w1 * B.x() + w2 * C.x()) / (w0 + w1 + w2) > 0;
  }
  return crossings % 2 == 1;
}

struct Comparison {
  std::size_t active = 0, theirs = 0, both = 0, signs = 0, signsNear = 0, differ = 0;
  std::size_t sampled = 0, oursExact = 0, otherSigns = 0, oursWrong = 0, lattice = 0;
  std::size_t oursOnly = 0, theirsOnly = 0, onlyWrong = 0;  // active in one band only; of those checked, ours wrong
  double oursWorst = 0;
};

// Ours against OpenVDB's: active sets, signs where both are active, and
// where the values differ by more than 0.001 voxels, the exact distance to
// the mesh (brute force) at every `every`-th such voxel; then the sign of
// every other lattice point of `box` on each axis (tiles, inactive and active values): where
// the two differ, farther than 0.1 voxels from the surface, which is right
// by a ray's parity.
Comparison compare(const openvdb::FloatGrid& ours, const openvdb::FloatGrid& vdb, const PolygonMesh& mesh,
                   const openvdb::CoordBBox& box, std::size_t every) {
  Comparison c;
  const double voxel = ours.voxelSize()[0];
  const PolygonMesh tri = triangulated(mesh);
  std::vector<openvdb::Vec3d> corner;
  for (const Vec3& p : tri.positions) corner.push_back(ours.transform().worldToIndex({p[0], p[1], p[2]}));
  auto acc = vdb.getConstAccessor();
  auto mine = ours.getConstAccessor();
  c.theirs = std::size_t(vdb.activeVoxelCount());
  const double w = 3;
  auto exactAt = [&](const openvdb::Coord& q) {
    const std::array<double, 3> p{double(q.x()), double(q.y()), double(q.z())};
    double exact = std::numeric_limits<double>::infinity();
    for (std::size_t f = 0; f < tri.faceCount(); ++f) {
      const std::uint32_t* t = tri.face(f);
      exact = std::min(exact, test::pointTriangleDistance(p, corner[t[0]], corner[t[1]], corner[t[2]]));
    }
    return exact;
  };
  // In one band only: ours holds exactly the points closer than w (every 10th checked).
  for (auto it = vdb.cbeginValueOn(); it; ++it)
    if (!mine.isValueOn(it.getCoord()) && c.theirsOnly++ % 10 == 0) c.onlyWrong += exactAt(it.getCoord()) < w - 1e-3;
  for (auto it = ours.cbeginValueOn(); it; ++it) {
    ++c.active;
    float v;
    if (!acc.isValueOn(it.getCoord()) && c.oursOnly++ % 10 == 0) c.onlyWrong += exactAt(it.getCoord()) >= w + 1e-4;
    if (!acc.probeValue(it.getCoord(), v)) continue;
    ++c.both;
    const double a = double(*it) / voxel, b = double(v) / voxel;
    if ((a < 0) != (b < 0)) ++c.signs, c.signsNear += std::min(std::fabs(a), std::fabs(b)) < 0.1;
    if (std::fabs(std::fabs(a) - std::fabs(b)) <= 1e-3 || c.differ++ % every) continue;
    const double exact = exactAt(it.getCoord());
    ++c.sampled;
    c.oursExact += std::fabs(std::fabs(a) - exact) <= 1e-3;
    c.oursWorst = std::max(c.oursWorst, std::fabs(std::fabs(a) - exact));
  }
  for (int z = box.min().z(); z <= box.max().z(); z += 2)
    for (int y = box.min().y(); y <= box.max().y(); y += 2)
      for (int x = box.min().x(); x <= box.max().x(); x += 2) {
        const openvdb::Coord q(x, y, z);
        ++c.lattice;
        const float a = mine.getValue(q), b = acc.getValue(q);
        if ((a < 0) == (b < 0) || std::min(std::fabs(a), std::fabs(b)) < 0.1 * voxel) continue;
        ++c.otherSigns;
        c.oursWrong += (a < 0) != insideByParity(corner, tri, q);
      }
  return c;
}

std::string describe(const Comparison& c) {
  return std::to_string(c.active) + " band voxels (OpenVDB's " + std::to_string(c.theirs) + "), " +
         std::to_string(c.both) + " in both, " + std::to_string(c.oursOnly) + " in ours only, " +
         std::to_string(c.theirsOnly) + " in OpenVDB's only (ours wrong at " + std::to_string(c.onlyWrong) +
         " of a tenth of those), " + std::to_string(c.signs) + " with the other sign (" + std::to_string(c.signsNear) +
         " within 0.1 voxels), " + std::to_string(c.differ) + " differ by more than 0.001 voxels; of " +
         std::to_string(c.sampled) + " sampled, ours exact at " + std::to_string(c.oursExact) + " (worst " +
         std::to_string(c.oursWorst) + "); lattice points " + std::to_string(c.lattice) + ", " +
         std::to_string(c.otherSigns) +
         " of them with the other sign farther than 0.1 voxels from the surface, ours wrong at " +
         std::to_string(c.oursWrong);
}

void checkAgainstOpenVdb(const std::vector<std::uint8_t>& bytes, const DecodeOptions& opt, const std::string& what,
                         std::size_t every = 200) {
  INFO(what);
  const DecodedSurface s = decodeSurface(bytes.data(), bytes.size(), opt);
  REQUIRE_FALSE(s.decoded.complete);
  const openvdb::FloatGrid::Ptr ours = levelSetGrid(s.mesh, s.decoded.header);
  const openvdb::FloatGrid::Ptr vdb = test::openvdbLevelSet(s.mesh, s.decoded.header);
  CHECK(ours->getGridClass() == openvdb::GRID_LEVEL_SET);
  CHECK(ours->background() == vdb->background());
  const Domain& d = s.decoded.header.domain;
  const int n = 1 << d.levels;
  const openvdb::Coord lo(d.origin[0] - 3, d.origin[1] - 3, d.origin[2] - 3);
  const openvdb::CoordBBox box(lo, lo.offsetBy(n + 6));
  const Comparison c = compare(*ours, *vdb, s.mesh, box, every);
  INFO(describe(c));
  REQUIRE(c.active > 10000);
  // The same band: OpenVDB's is not exact (its values differ from the
  // exact distance by up to 0.1 voxels, decoded_level_set_test.cpp), so
  // the two active sets differ at the band's edge (0.1-0.3%), and there
  // ours holds exactly the points closer than the half width...
  CHECK(double(c.both) >= 0.99 * double(c.active));
  CHECK(double(c.both) >= 0.99 * double(c.theirs));
  CHECK(c.onlyWrong == 0);
  // ...and the 1e-3 voxels is asserted against the exact distance:
  // ours is within it wherever the two differ.
  CHECK(c.oursExact == c.sampled);
  // The same inside, but where OpenVDB's sign is wrong: every lattice
  // point's (tiles, inactive and band values) farther than a tenth of a
  // voxel from the surface. (On the surface, within rounding, the two
  // differ at thousands of voxels of a coarse prefix whose faces lie on
  // lattice planes: values of +-0.)
  // At a vertex shared by several sheets (split by vertex_split.h) the
  // nearest feature's pseudo-normal is one sheet's, and a voxel or two
  // beside it can take the other side: 2 voxels a split vertex here.
  CHECK(c.oursWrong <= 2 * s.splitVertices);
}

}  // namespace

TEST_CASE("a prefix's and a region's level set is OpenVDB's band of the same mesh", "[levelset]") {
  openvdb::initialize();
  const std::vector<std::uint8_t> bytes = test::encodeLevelSet(
      openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(29.3f, openvdb::Vec3f(1.7f, -4.2f, 30.1f), 0.5f), 3);
  for (const double fraction : {0.05, 0.2, 0.6}) {
    DecodeOptions opt;
    opt.allowPrefix = true;
    opt.maxBytes = std::size_t(fraction * double(bytes.size()));
    checkAgainstOpenVdb(bytes, opt, "sphere, prefix of " + std::to_string(fraction), 1000);
  }
  DecodeOptions region;
  region.region = DecodeOptions::Box{{-20, -30, 100}, {10, 0, 130}};
  checkAgainstOpenVdb(bytes, region, "sphere, --bbox", 1000);
}

TEST_CASE("a torus's and a shared level set's prefixes and regions are OpenVDB's band of the same mesh",
          "[levelset][data]") {
  openvdb::initialize();
  const std::vector<std::uint8_t> torus = test::encodeLevelSet(
      test::sampledLevelSet(
          [](const openvdb::Vec3d& p) {  // an exact torus around the z axis through (15.3, 15.1, 14.6)
            const openvdb::Vec3d q = p - openvdb::Vec3d(15.3, 15.1, 14.6);
            const double ring = std::sqrt(q.x() * q.x() + q.y() * q.y()) - 9.1;
            return std::sqrt(ring * ring + q.z() * q.z()) - 3.3;
          },
          0.25, openvdb::CoordBBox(openvdb::Coord(0), openvdb::Coord(124)), false),
      3);
  DecodeOptions opt;
  opt.allowPrefix = true;
  opt.maxBytes = torus.size() / 4;
  checkAgainstOpenVdb(torus, opt, "torus, a quarter");
  opt = {};
  opt.region = DecodeOptions::Box{{60, 20, 40}, {90, 50, 70}};
  checkAgainstOpenVdb(torus, opt, "torus, --bbox");
  const InputGrid bunny = loadInput(std::string(ISOZ_SHARED_DATA) + "/vdb/bunny_watertight_ls_256.vdb");
  const std::vector<std::uint8_t> bytes = test::encodeLevelSet(bunny.grid, -1);
  opt = {};
  opt.allowPrefix = true;
  opt.maxBytes = bytes.size() / 10;  // octree levels 8 of 9 (beyond the octree, the octree signs it: cmd_decode.cpp)
  checkAgainstOpenVdb(bytes, opt, "bunny, a tenth", 2000);
}

TEST_CASE("a --bbox decode's level set is the whole decode's inside the box, and closed beyond it", "[levelset]") {
  // The bricks that meet the box are decoded whole, the rest stays coarse,
  // and the mesh is watertight across: the grid is the level set of all of
  // it (fine in the box, coarse beyond), with no open face at the box's faces.
  openvdb::initialize();
  const std::vector<std::uint8_t> bytes = test::encodeLevelSet(
      openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(29.3f, openvdb::Vec3f(1.7f, -4.2f, 30.1f), 0.5f), 3);
  const DecodedLevelSet whole = decodeLevelSet(bytes.data(), bytes.size(), {});
  DecodeOptions opt;
  const openvdb::CoordBBox box(openvdb::Coord(-20, -30, 100), openvdb::Coord(10, 0, 130));
  opt.region = DecodeOptions::Box{{-20, -30, 100}, {10, 0, 130}};
  const DecodedSurface s = decodeSurface(bytes.data(), bytes.size(), opt);
  REQUIRE(s.decoded.bricksDecoded > 0);
  REQUIRE(s.decoded.bricksDecoded < s.decoded.stats.bricks);
  const openvdb::FloatGrid::Ptr region = levelSetGrid(s.mesh, s.decoded.header);
  const double voxel = region->voxelSize()[0];
  // Inside the box, away from its faces by more than the half width (the
  // bricks' seams with the coarse cells may lie on them): the same voxels, values and signs.
  openvdb::CoordBBox inner = box;
  inner.expand(-5);
  auto acc = region->getConstAccessor();
  std::size_t inBox = 0, missing = 0, differ = 0, otherSign = 0;
  for (auto it = whole.grid->cbeginValueOn(); it; ++it) {
    if (!inner.isInside(it.getCoord())) continue;
    ++inBox;
    float v;
    if (!acc.probeValue(it.getCoord(), v)) {
      ++missing;
      continue;
    }
    // Unsigned: at a few voxels within 0.05 of the surface the octree's sign
    // (the whole decode's) and the mesh's differ by design.
    differ += std::fabs(std::fabs(double(v)) - std::fabs(double(*it))) / voxel > 1e-3;
    otherSign += (v < 0) != (*it < 0) && std::min(std::fabs(v), std::fabs(*it)) > 0.1 * voxel;
  }
  INFO(inBox << " band voxels of the whole decode well inside the box, " << missing << " not in the region's band, "
             << differ << " differ by more than 0.001 voxels, " << otherSign
             << " have the other sign farther than 0.1 voxels from the surface");
  REQUIRE(inBox > 500);
  CHECK(missing == 0);
  CHECK(differ == 0);
  CHECK(otherSign == 0);
  CHECK(region->activeVoxelCount() == Approx(double(whole.grid->activeVoxelCount())).epsilon(0.1));
  // Closed: the centre is inside, far corners outside, and the inside is one
  // region nearly as big as the sphere (an open face at the box would let
  // the flood fill leak; beyond the box the coarse cells' polyhedron is a
  // few percent smaller than the sphere: 7% here).
  const openvdb::Coord centre(3, -8, 60);
  CHECK(acc.getValue(centre) < 0);
  CHECK(acc.getValue(openvdb::Coord(-70, -70, -10)) > 0);
  CHECK(acc.getValue(openvdb::Coord(70, 60, 130)) > 0);
  std::size_t inside = 0, insideWhole = 0;
  auto w = whole.grid->getConstAccessor();
  for (auto it = openvdb::CoordBBox(centre.offsetBy(-64), centre.offsetBy(64)).begin(); it; ++it)
    inside += acc.getValue(*it) < 0, insideWhole += w.getValue(*it) < 0;
  CHECK(double(inside) <= double(insideWhole));
  CHECK(double(inside) >= 0.85 * double(insideWhole));
}

TEST_CASE("voxels that are not cubes, in a mirroring transform: the local band is OpenVDB's", "[levelset]") {
  // Both measure in index space and scale by the voxel size along x; the
  // sides are taken in index space, where the decoded mesh turns one way
  // whatever the transform's handedness.
  openvdb::initialize();
  const std::vector<std::uint8_t> bytes = test::encodeLevelSet(
      openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(20.3f, openvdb::Vec3f(1.7f, -4.2f, 3.1f), 0.5f), 3);
  DecodeOptions opt;
  opt.allowPrefix = true;
  opt.maxBytes = bytes.size() / 10;
  DecodedSurface s = decodeSurface(bytes.data(), bytes.size(), opt);
  // x mirrored, y stretched by 1.5: world rows of the 3x4 map, and the mesh with them.
  StreamHeader header = s.decoded.header;
  for (int c = 0; c < 4; ++c)
    header.transform.affine[std::size_t(c)] *= -1, header.transform.affine[std::size_t(4 + c)] *= 1.5;
  for (Vec3& p : s.mesh.positions) p[0] = -p[0], p[1] *= 1.5;
  const openvdb::FloatGrid::Ptr ours = levelSetGrid(s.mesh, header);
  const openvdb::FloatGrid::Ptr vdb = test::openvdbLevelSet(s.mesh, header);
  REQUIRE_FALSE(ours->transform().hasUniformScale());
  const Domain& d = header.domain;
  const openvdb::Coord lo(d.origin[0] - 3, d.origin[1] - 3, d.origin[2] - 3);
  const Comparison c = compare(*ours, *vdb, s.mesh, openvdb::CoordBBox(lo, lo.offsetBy((1 << d.levels) + 6)), 1000);
  INFO(describe(c));
  REQUIRE(c.active > 10000);
  CHECK(double(c.both) >= 0.99 * double(c.active));
  CHECK(c.onlyWrong == 0);
  CHECK(c.oursExact == c.sampled);
  CHECK(c.oursWrong <= 2 * s.splitVertices);
  CHECK(ours->tree().getValue(openvdb::Coord(3, -8, 6)) < 0);  // the centre, in index space
}
