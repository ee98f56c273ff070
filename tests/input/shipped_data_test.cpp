// The shipped data set: every .vdb and a few volumes and meshes load, build,
// and round-trip through the codec; surface cells match a brute-force count.
#include <catch2/catch.hpp>

#include <sys/resource.h>

#include <chrono>
#include <cstdio>

#include "input_test_support.h"
#include "isoz/codec.h"

using namespace isoz;
using namespace isoz::test;
using openvdb::Coord;

namespace {

const std::string kData = ISOZ_SHARED_DATA;

// Surface cells counted over every unit cell of the inside bbox plus margin,
// with signs from the float grid itself (a dense bitmap of that box).
std::size_t bruteForceSurfaceCells(const InputGrid& in, const BuildStats& st) {
  const Coord lo(st.insideMin[0] - 1, st.insideMin[1] - 1, st.insideMin[2] - 1);
  const Coord hi(st.insideMax[0] + 1, st.insideMax[1] + 1, st.insideMax[2] + 1);
  const Coord dim = hi - lo + Coord(1);
  std::vector<std::uint8_t> s(std::size_t(dim.x()) * dim.y() * dim.z());
  GridSign sign(in);
  auto at = [&](int x, int y, int z) -> std::uint8_t& { return s[(std::size_t(z) * dim.y() + y) * dim.x() + x]; };
  for (int z = 0; z < dim.z(); ++z)
    for (int y = 0; y < dim.y(); ++y)
      for (int x = 0; x < dim.x(); ++x) at(x, y, z) = sign(lo.x() + x, lo.y() + y, lo.z() + z);
  // Nothing outside the bbox is inside, so cells outside this box are all outside.
  std::size_t n = 0;
  for (int z = 0; z + 1 < dim.z(); ++z)
    for (int y = 0; y + 1 < dim.y(); ++y)
      for (int x = 0; x + 1 < dim.x(); ++x) {
        int c = 0;
        for (int k = 0; k < 8; ++k) c += at(x + (k & 1), y + (k >> 1 & 1), z + (k >> 2 & 1));
        n += c != 0 && c != 8;
      }
  return n;
}

void checkModel(const InputGrid& in) {
  const BuiltOctree built = buildOctree(in);
  CHECK(built.stats.surfaceCells > 0);
  CHECK(built.stats.surfaceCells == built.octree.surfaceCellCount());
  CHECK(built.stats.surfaceCells == bruteForceSurfaceCells(in, built.stats));
  CHECK(built.header.source == in.source);
  // The transform is the grid's.
  for (const Coord& ijk : {Coord(0), Coord(17, -5, 3), Coord(built.stats.insideMax[0], 0, built.stats.insideMin[2])}) {
    const openvdb::Vec3d w = in.grid->transform().indexToWorld(ijk);
    const auto a = built.header.transform.apply(ijk.x(), ijk.y(), ijk.z());
    for (int i = 0; i < 3; ++i) CHECK(a[i] == Approx(w[i]).margin(1e-9));
  }
  StreamStats st;
  const std::vector<std::uint8_t> bytes = encodeStream(built.octree, built.header, {}, &st);
  const Decoded d = decodeStream(bytes.data(), bytes.size());
  CHECK(d.complete);
  REQUIRE(d.octree == built.octree);
  CHECK(d.header.gridName == in.name);
  CHECK(d.header.iso == in.iso);
  CHECK(d.header.inside == in.inside);
  CHECK(d.header.transform == built.header.transform);
}

}  // namespace

TEST_CASE("shipped .vdb level sets", "[input][data][vdb]") {
  for (const char* name :
       {"sphere.vdb", "cube.vdb", "bunny_watertight_ls_256.vdb", "armadillo_ls_256.vdb", "eight_ls_128.vdb"}) {
    CAPTURE(name);
    const InputGrid in = loadInput(kData + "/vdb/" + name);
    CHECK(in.source == SourceKind::LevelSet);
    CHECK(in.iso == 0);
    CHECK(in.inside == Inside::Below);
    checkModel(in);
  }
}

TEST_CASE("shipped raw volumes", "[input][data][raw]") {
  struct Vol {
    const char* file;
    double iso;
  };
  for (const Vol& v : {Vol{"neghip_66x66x66_uint8.raw.gz", 40}, Vol{"headsq_quarter_64x64x93_int16le.raw.gz", 1150},
                       Vol{"skull_cgal_64x64x64_float32le.raw.gz", 2.9}, Vol{"engine_256x256x128_uint8.raw.gz", 50}}) {
    CAPTURE(v.file);
    InputOptions opt;
    opt.iso = v.iso;
    const InputGrid in = loadInput(kData + "/volumes/" + v.file, opt);
    CHECK(in.source == SourceKind::RawVolume);
    CHECK(in.inside == Inside::Above);
    checkModel(in);
  }
}

TEST_CASE("shipped meshes scan-convert into the requested resolution", "[input][data][mesh]") {
  struct M {
    const char* file;
    int resolution;
  };
  for (const M& m : {M{"sphere_162v.off", 64}, M{"eight.off", 128}, M{"armadillo_26k.off.gz", 64},
                     M{"feline_5k.obj", 64}, M{"horse.ply.gz", 32}}) {
    CAPTURE(m.file);
    InputOptions opt;
    opt.resolution = m.resolution;
    const InputGrid in = loadInput(kData + "/meshes/" + m.file, opt);
    CHECK(in.source == SourceKind::Mesh);
    CHECK(in.grid->getGridClass() == openvdb::GRID_LEVEL_SET);
    const BuiltOctree built = buildOctree(in);
    // The longest side spans resolution - 2 voxels: the inside plus margin fits 2^L + 1 points.
    CHECK((1 << built.octree.depth()) <= m.resolution);
    const auto& lo = built.stats.insideMin;
    const auto& hi = built.stats.insideMax;
    const int longest = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
    CHECK(longest >= m.resolution - 4);
    checkModel(in);
  }
}

namespace {

double peakMiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;
}

void bench(const std::string& path, InputOptions opt) {
  const auto t0 = std::chrono::steady_clock::now();
  const InputGrid in = loadInput(path, opt);
  const double load = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double afterLoad = peakMiB();
  const BuiltOctree built = buildOctree(in);
  std::printf(
      "%s: load %.3f s, build %.3f s, %zu surface cells, %zu cells, depth %d, %zu leaves in the grid, peak RSS %.0f "
      "MiB after load, %.0f MiB after build\n",
      path.substr(path.rfind('/') + 1).c_str(), load, built.stats.seconds, built.stats.surfaceCells,
      built.octree.cellCount(), built.octree.depth(), std::size_t(in.grid->tree().leafCount()), afterLoad, peakMiB());
}

}  // namespace

// Timings and memory, not checks: run one at a time for meaningful peak RSS,
// e.g. isoz_input_tests "bench bonsai".
TEST_CASE("bench bonsai", "[.][bench]") {
  InputOptions o;
  o.iso = 60;
  bench(kData + "/volumes/bonsai_256x256x256_uint8.raw.gz", o);
}
TEST_CASE("bench engine", "[.][bench]") {
  InputOptions o;
  o.iso = 50;
  bench(kData + "/volumes/engine_256x256x128_uint8.raw.gz", o);
}
TEST_CASE("bench bunny", "[.][bench]") { bench(kData + "/vdb/bunny_watertight_ls_256.vdb", {}); }
TEST_CASE("bench dragon mesh", "[.][bench]") { bench(kData + "/meshes/dragon_10k.obj", {}); }
