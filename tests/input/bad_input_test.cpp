// Every kind of bad input is one InputError with a message that says what is wrong.
#include <unistd.h>
#include <catch2/catch.hpp>

#include <chrono>
#include <climits>
#include <cstring>
#include <filesystem>
#include <limits>

#include "input_test_support.h"
#include "isoz/input/vdb_sandbox.h"
#include "isoz/mesh_io.h"
#include "support/run_cli.h"

using namespace isoz;
using namespace isoz::test;
using Catch::Contains;
using openvdb::Coord;

// Whether this test program is built with AddressSanitizer: there the limited
// .vdb read sets no memory limit (isoz/input/vdb_sandbox.h), and says so.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif

namespace {

InputOptions withIso(double iso) {
  InputOptions o;
  o.iso = iso;
  return o;
}

openvdb::FloatGrid::Ptr smallLevelSet(const std::string& name) {
  auto g = openvdb::FloatGrid::create(3.0f);
  g->setName(name);
  g->setGridClass(openvdb::GRID_LEVEL_SET);
  g->tree().setValueOn(Coord(1, 2, 3), -1.0f);
  return g;
}

}  // namespace

TEST_CASE("file-level errors", "[input][errors]") {
  ScratchDir dir;
  CHECK_THROWS_AS(loadInput(dir.file("model.3mf")), InputError);
  CHECK_THROWS_WITH(loadInput(dir.file("model.3mf")), Contains("unknown input format") && Contains(".vdb"));
  CHECK_THROWS_WITH(loadInput(dir.file("missing.vdb")), Contains("no such file"));
  CHECK_THROWS_WITH(loadInput(dir.file("missing_8x8x8_u8.raw.gz"), withIso(1)), Contains("no such file"));
  CHECK_THROWS_WITH(loadInput(dir.file("missing.ply")), Contains("no such file"));
  std::filesystem::create_directories(dir.file("folder.vdb"));
  CHECK_THROWS_WITH(loadInput(dir.file("folder.vdb")), Contains("directory"));

  writeText(dir.file("packed.vdb.gz"), "x");
  CHECK_THROWS_WITH(loadInput(dir.file("packed.vdb.gz")), Contains("gunzip"));
  writeText(dir.file("garbage.vdb"), "this is not a vdb file at all");
  CHECK_THROWS_WITH(loadInput(dir.file("garbage.vdb")), Contains("cannot read the VDB file"));
  writeText(dir.file("garbage.ply"), "ply\nformat nonsense\n");
  CHECK_THROWS_AS(loadInput(dir.file("garbage.ply")), InputError);
  writeText(dir.file("garbage.off.gz"), "not gzip, not off");
  CHECK_THROWS_AS(loadInput(dir.file("garbage.off.gz")), InputError);
  // A gzip stream cut in the middle.
  std::vector<std::uint8_t> bytes(4096);
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = std::uint8_t(i * 7919 >> 3);
  writeGz(dir.file("full_16x16x16_u8.raw.gz"), bytes);
  std::ifstream in(dir.file("full_16x16x16_u8.raw.gz"), std::ios::binary);
  std::vector<std::uint8_t> gz((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  gz.resize(gz.size() / 2);
  writeBytes(dir.file("cut_16x16x16_u8.raw.gz"), gz);
  CHECK_THROWS_AS(loadInput(dir.file("cut_16x16x16_u8.raw.gz"), withIso(100)), InputError);
}

TEST_CASE("raw volume errors", "[input][errors][raw]") {
  ScratchDir dir;
  writeBytes(dir.file("v_4x4x4_u8.raw"), std::vector<std::uint8_t>(64, 9));
  CHECK_THROWS_WITH(loadInput(dir.file("v_4x4x4_u8.raw")), Contains("raw volumes need --iso"));
  writeBytes(dir.file("nodims_u8.raw"), std::vector<std::uint8_t>(64, 9));
  CHECK_THROWS_WITH(loadInput(dir.file("nodims_u8.raw"), withIso(1)), Contains("--dims"));
  writeBytes(dir.file("notype_4x4x4.raw"), std::vector<std::uint8_t>(64, 9));
  CHECK_THROWS_WITH(loadInput(dir.file("notype_4x4x4.raw"), withIso(1)), Contains("--type"));
  CHECK_THROWS_WITH(loadInput(dir.file("v_4x4x4_u8.raw"), withIso(std::nan(""))), Contains("finite"));
  InputOptions spacing = withIso(1);
  spacing.spacing = std::array<double, 3>{1, 0, 1};
  CHECK_THROWS_WITH(loadInput(dir.file("v_4x4x4_u8.raw"), spacing), Contains("spacing"));
  // No sample reaches the iso value.
  CHECK_THROWS_WITH(loadInput(dir.file("v_4x4x4_u8.raw"), withIso(10)),
                    Contains("no sample") && Contains("inside at iso 10") && Contains("[9, 9]"));
}

TEST_CASE("VDB grid choice errors", "[input][errors][vdb]") {
  ScratchDir dir;
  openvdb::initialize();
  auto vec = openvdb::Vec3SGrid::create();
  vec->setName("velocity");
  vec->tree().setValueOn(Coord(0), openvdb::Vec3s(1, 0, 0));
  auto ints = openvdb::Int32Grid::create();
  ints->setName("labels");
  ints->tree().setValueOn(Coord(0), 4);
  writeVdb(dir.file("nofloat.vdb"), {vec, ints});
  CHECK_THROWS_WITH(loadInput(dir.file("nofloat.vdb")),
                    Contains("no float grid") && Contains("velocity") && Contains("labels"));

  // Two float grids that differ (one inside voxel, three), so that choosing
  // the wrong one is seen in the grid itself, not only in its name.
  auto other = smallLevelSet("other");
  other->tree().setValueOn(Coord(5, 2, 3), -1.0f);
  other->tree().setValueOn(Coord(6, 2, 3), -1.0f);
  writeVdb(dir.file("mixed.vdb"), {vec, smallLevelSet("surface"), other});
  auto insideVoxels = [](const InputGrid& g) {
    std::size_t n = 0;
    for (auto it = g.grid->cbeginValueOn(); it; ++it) n += *it < 0;
    return n;
  };
  InputOptions opt;
  opt.gridName = "velocity";
  CHECK_THROWS_WITH(loadInput(dir.file("mixed.vdb"), opt),
                    Contains("not float") && Contains("'other' (level set, float), 'surface' (level set, float)"));
  opt.gridName = "nope";
  CHECK_THROWS_WITH(
      loadInput(dir.file("mixed.vdb"), opt),
      Contains("no grid named 'nope'") && Contains("'other' (level set, float), 'surface' (level set, float)"));
  opt.gridName = "other";
  const InputGrid o = loadInput(dir.file("mixed.vdb"), opt);
  CHECK(o.name == "other");
  CHECK(insideVoxels(o) == 3);
  opt.gridName = "surface";
  const InputGrid s = loadInput(dir.file("mixed.vdb"), opt);
  CHECK(s.name == "surface");
  CHECK(insideVoxels(s) == 1);
  // By default the first float grid as OpenVDB (and vdb_print) lists them: by name.
  const InputGrid first = loadInput(dir.file("mixed.vdb"));
  CHECK(first.name == "other");
  CHECK(insideVoxels(first) == 3);

  auto empty = openvdb::FloatGrid::create(1.0f);
  empty->setName("nothing");
  writeVdb(dir.file("empty.vdb"), {empty});
  // An empty grid is an empty surface, not an error (a simulation's frame
  // before the liquid is emitted): buildOctree says why it is empty.
  const BuiltOctree nothing = buildOctree(loadInput(dir.file("empty.vdb")));
  CHECK_THAT(nothing.stats.emptyReason, Contains("'nothing'") && Contains("is empty"));
  CHECK(nothing.octree.domain().levels == 1);
  CHECK(nothing.octree.surfaceCellCount() == 0);
  writeVdb(dir.file("nogrids.vdb"), {});
  CHECK_THROWS_WITH(loadInput(dir.file("nogrids.vdb")), Contains("no grids"));
}

TEST_CASE("grids whose inside is empty, unbounded, or not affinely placed", "[input][errors]") {
  InputGrid in;
  in.grid = smallLevelSet("ls");
  in.name = "ls";
  CHECK_NOTHROW(buildOctree(in));

  CHECK(buildOctree(in).stats.emptyReason.empty());
  in.iso = -2;  // below every value: an empty surface, and why
  const BuiltOctree nothingInside = buildOctree(in);
  CHECK_THAT(nothingInside.stats.emptyReason, Contains("no point of grid 'ls' is inside at iso -2"));
  CHECK(nothingInside.octree.surfaceCellCount() == 0);
  in.iso = 0;
  in.inside = Inside::Above;  // the background 3 is above 0: inside everywhere
  CHECK_THROWS_WITH(buildOctree(in), Contains("background") && Contains("unbounded") && Contains("--inside below"));
  in.inside = Inside::Below;
  in.iso = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(buildOctree(in), Contains("finite"));
  in.iso = 0;

  // A frustum transform is not affine.
  openvdb::BBoxd box(openvdb::Vec3d(0), openvdb::Vec3d(10));
  in.grid->setTransform(openvdb::math::Transform::createFrustumTransform(box, 0.5, 2.0, 1.0));
  CHECK_THROWS_WITH(buildOctree(in), Contains("not affine"));

  InputGrid none;
  CHECK_THROWS_AS(buildOctree(none), InputError);

  // A fog volume with the level-set convention (inside below 0): its zero background is inside.
  ScratchDir dir;
  auto fog = openvdb::FloatGrid::create(0.0f);
  fog->setName("density");
  fog->setGridClass(openvdb::GRID_FOG_VOLUME);
  fog->tree().setValueOn(Coord(4, 4, 4), 1.0f);
  writeVdb(dir.file("fog.vdb"), {fog});
  InputOptions below;
  below.inside = Inside::Below;
  below.iso = 0;
  const InputGrid f = loadInput(dir.file("fog.vdb"), below);
  CHECK(f.source == SourceKind::FogVolume);
  CHECK_THROWS_WITH(buildOctree(f), Contains("unbounded") && Contains("--inside above"));
  InputOptions above;
  above.inside = Inside::Above;
  above.iso = 0.5;
  const BuiltOctree b = buildOctree(loadInput(dir.file("fog.vdb"), above));
  CHECK(b.stats.surfaceCells == 8);
  CHECK(b.header.source == SourceKind::FogVolume);
}

TEST_CASE("mesh errors", "[input][errors][mesh]") {
  ScratchDir dir;
  writeText(dir.file("nofaces.off"), "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n");
  CHECK_THROWS_WITH(loadInput(dir.file("nofaces.off")),
                    Contains("is a point cloud without normals (3 vertices, no faces)"));
  writeText(dir.file("flat.off"), "OFF\n3 1 0\n0 0 0\n0 0 0\n0 0 0\n3 0 1 2\n");
  CHECK_THROWS_WITH(loadInput(dir.file("flat.off")), Contains("degenerate"));
  writeText(dir.file("tet.off"), "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  InputOptions opt;
  opt.resolution = 2;
  CHECK_THROWS_WITH(loadInput(dir.file("tet.off"), opt), Contains("resolution"));
  InputOptions raw;
  raw.kind = InputKind::Mesh;
  writeText(dir.file("tet.txt"), "OFF\n");
  CHECK_THROWS_WITH(loadInput(dir.file("tet.txt"), raw), Contains(".ply, .obj, .off or .stl"));
}

// Hostile samples and files (issue 9): every one is one InputError, no crash.
TEST_CASE("NaN and infinite samples are refused with their place", "[input][errors][finite]") {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  for (float bad : {nan, inf, -inf}) {
    CAPTURE(bad);
    InputGrid in;
    in.grid = smallLevelSet("ls");
    in.name = "ls";
    in.grid->tree().setValueOn(Coord(5, -6, 7), bad);  // a voxel
    CHECK_THROWS_WITH(buildOctree(in), Contains("grid 'ls'") && Contains("(5, -6, 7)") && Contains("finite"));
    InputGrid tile;
    tile.grid = smallLevelSet("tiles");
    tile.name = "tiles";
    tile.grid->tree().addTile(1, Coord(64, 0, 0), bad, false);  // an inactive tile counts too
    CHECK_THROWS_WITH(buildOctree(tile), Contains("grid 'tiles'") && Contains("(64, 0, 0)") && Contains("finite"));
    InputGrid background;
    background.grid = openvdb::FloatGrid::create(bad);
    background.grid->tree().setValueOn(Coord(1, 2, 3), -1.0f);
    CHECK_THROWS_WITH(buildOctree(background), Contains("background") && Contains("finite"));
  }
  // The same through the files, as the command line meets them.
  ScratchDir dir;
  auto g = smallLevelSet("ls");
  g->tree().setValueOn(Coord(2, 2, 3), nan);
  writeVdb(dir.file("nan.vdb"), {g});
  CHECK_THROWS_AS(buildOctree(loadInput(dir.file("nan.vdb"))), InputError);
  std::vector<std::uint8_t> f32(4 * 4 * 4 * 4, 0);
  const float one = 1.0f;
  std::memcpy(&f32[4 * 21], &one, 4);  // (1, 1, 1) inside
  std::memcpy(&f32[4 * 42], &nan, 4);  // (2, 2, 2)
  writeBytes(dir.file("v_4x4x4_f32.raw"), f32);
  CHECK_THROWS_WITH(buildOctree(loadInput(dir.file("v_4x4x4_f32.raw"), withIso(0.5))),
                    Contains("(2, 2, 2)") && Contains("finite"));
  std::memcpy(&f32[4 * 42], &inf, 4);
  writeGz(dir.file("w_4x4x4_f32.raw.gz"), f32);
  CHECK_THROWS_WITH(buildOctree(loadInput(dir.file("w_4x4x4_f32.raw.gz"), withIso(0.5))), Contains("finite"));
}

TEST_CASE("a grid of tiles only encodes its tiles' surface", "[input][errors][tiles]") {
  // One inside tile of 8^3 voxels in an outside background: a cube of 8^3
  // inside points, whose surface cells are the 9^3 cells touching it minus
  // the 7^3 wholly inside.
  InputGrid in;
  in.grid = openvdb::FloatGrid::create(1.0f);
  in.grid->tree().addTile(1, Coord(16, 8, -8), -1.0f, true);
  in.name = "tiles";
  REQUIRE(in.grid->tree().leafCount() == 0);
  const BuiltOctree b = buildOctree(in);
  CHECK(b.stats.surfaceCells == 9 * 9 * 9 - 7 * 7 * 7);
  CHECK(b.stats.insideMin == std::array<int, 3>{16, 8, -8});
  CHECK(b.stats.insideMax == std::array<int, 3>{23, 15, -1});
  const std::vector<std::uint8_t> bytes = encodeStream(b.octree, b.header);
  CHECK(decodeStream(bytes.data(), bytes.size()).octree == b.octree);
  // Only outside tiles: nothing inside.
  InputGrid out;
  out.grid = openvdb::FloatGrid::create(1.0f);
  out.grid->tree().addTile(1, Coord(0), 2.0f, true);
  out.name = "outside";
  CHECK_THAT(buildOctree(out).stats.emptyReason, Contains("no point of grid 'outside' is inside"));
}

TEST_CASE("raw sizes that do not fit, or whose product overflows", "[input][errors][raw]") {
  ScratchDir dir;
  writeBytes(dir.file("empty.raw"), {});
  InputOptions o = withIso(1);
  o.type = SampleType::F32;
  // 2^30 x 2^30 x 16 u8 is 2^64 bytes: 0 if the product wrapped around.
  o.dims = std::array<int, 3>{1 << 30, 1 << 30, 16};
  CHECK_THROWS_AS(loadInput(dir.file("empty.raw"), o), InputError);
  o.dims = std::array<int, 3>{INT_MAX, INT_MAX, INT_MAX};
  CHECK_THROWS_AS(loadInput(dir.file("empty.raw"), o), InputError);
  o.dims = std::array<int, 3>{4, -4, 4};
  CHECK_THROWS_AS(loadInput(dir.file("empty.raw"), o), InputError);
  o.dims = std::array<int, 3>{4, 0, 4};
  CHECK_THROWS_AS(loadInput(dir.file("empty.raw"), o), InputError);
  // Named so: the name's numbers overflow an int.
  writeBytes(dir.file("big_99999999999x2x2_uint8.raw"), std::vector<std::uint8_t>(16, 0));
  CHECK_THROWS_AS(loadInput(dir.file("big_99999999999x2x2_uint8.raw"), withIso(1)), InputError);
}

TEST_CASE("meshes with NaN coordinates or vertex indices out of range", "[input][errors][mesh]") {
  ScratchDir dir;
  writeText(dir.file("nan.off"), "OFF\n4 4 0\nnan 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  // (OpenMesh's text readers do not parse "nan" or "inf": the file is refused as unreadable.)
  CHECK_THROWS_WITH(loadInput(dir.file("nan.off")), Contains("nan.off"));
  writeText(dir.file("inf.obj"), "v 0 0 0\nv inf 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  CHECK_THROWS_WITH(loadInput(dir.file("inf.obj")), Contains("inf.obj"));
  // A binary PLY carries the NaN itself.
  {
    std::string ply =
        "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
        "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n";
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float xyz[12] = {0, 0, 0, 1, 0, 0, 0, nan, 0, 0, 0, 1};
    ply.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
    const std::int32_t faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    for (const auto& f : faces) {
      ply.push_back(char(3));
      ply.append(reinterpret_cast<const char*>(f), sizeof f);
    }
    writeText(dir.file("nan.ply"), ply);
    CHECK_THROWS_WITH(loadInput(dir.file("nan.ply")),
                      Contains("nan.ply") && Contains("vertex 2") && Contains("finite"));
  }
  writeText(dir.file("index.off"), "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 9\n3 1 2 3\n");
  CHECK_THROWS_WITH(loadInput(dir.file("index.off")), Contains("index.off") && Contains("refers to vertex 9"));
  writeText(dir.file("negative.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 -9\nf 2 3 4\n");
  CHECK_THROWS_WITH(loadInput(dir.file("negative.obj")), Contains("negative.obj") && Contains("refers to vertex"));
}

// Found by fuzz_mesh: OpenMesh's PLY reader never returns on a malformed
// element line, so isoz checks the header grammar first (openmesh/ply_header.h).
TEST_CASE("malformed PLY headers are refused before OpenMesh reads them", "[input][errors][mesh][fuzz]") {
  ScratchDir dir;
  const std::string body =
      "property float x\nproperty float y\nproperty float z\nelement face 4\n"
      "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
      "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const std::string good = "ply\nformat ascii 1.0\nelement vertex 4\n" + body;
  writeText(dir.file("good.ply"), good);
  InputOptions opt;
  opt.resolution = 16;
  CHECK_NOTHROW(loadInput(dir.file("good.ply"), opt));
  const std::pair<std::string, std::string> bad[] = {
      // the fuzzer's input (the hang)
      {std::string("ply\nformat ascii 1.0\nelement ver\xff\xff\xff\xff\xff\xff\xff\xefoperty float x\n") +
           body.substr(body.find('\n') + 1),
       "expected 'element NAME COUNT'"},
      {"ply\nformat ascii 1.0\nproperty float x\nelement vertex 4\n" + body, "a property before any element"},
      {"ply\nformat ascii 1.0\nelement vertex 99999999999\n" + body, "more than the file's"},
      {"ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n", "no end_header"},
      {"ply\nformat ascii 1.0\nelement vertex 4\nproperty half x\n" + body, "expected 'property TYPE NAME'"},
      {"ply\nformat text 1.0\nelement vertex 4\n" + body, "expected 'format"},
  };
  for (const auto& [text, why] : bad) {
    CAPTURE(why);
    writeText(dir.file("bad.ply"), text);
    CHECK_THROWS_WITH(loadInput(dir.file("bad.ply"), opt), Contains("malformed PLY header") && Contains(why));
    CHECK_THROWS_WITH(readMesh(dir.file("bad.ply")), Contains("malformed PLY header") && Contains(why));
  }
}

// Found by fuzz_vdb (tests/fuzz/regressions): a .vdb whose Blosc chunk states
// a 140 TB size. OpenVDB allocates what the file says; a normal build gets
// std::bad_alloc or OpenVDB's own error, and isoz one InputError.
TEST_CASE("a .vdb with an absurd chunk size is one input error", "[input][errors][vdb][fuzz]") {
  const std::string path = std::string(ISOZ_SOURCE_DIR) + "/tests/fuzz/regressions/vdb_blosc_chunk_size.vdb";
  CHECK_THROWS_AS(loadInput(path), InputError);
}

// Corrupt .vdb files on which OpenVDB's own reader allocated 2.6-8.8 GB or
// looped for 13-147 s before its error (fuzz_vdb findings, kept in
// tests/fuzz/regressions/openvdb). isoz reads a .vdb first in a child process
// held to VdbReadLimits: each is now one InputError within the CPU limit.
TEST_CASE("OpenVDB's reader is held to limits on hostile .vdb files", "[input][errors][vdb][fuzz]") {
  const std::filesystem::path dir = std::filesystem::path(ISOZ_SOURCE_DIR) / "tests/fuzz/regressions/openvdb";
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".vdb") continue;
    ++files;
    CAPTURE(entry.path().filename().string());
    // The outcome, not the time (times are the benchmarks'): one InputError
    // that names the file and, for a broken limit, the limit and how to raise it.
    std::string message;
    try {
      loadInput(entry.path().string());
    } catch (const InputError& e) { message = e.what(); }
    CAPTURE(message);
    CHECK_THAT(message, Contains(entry.path().filename().string()));
    if (message.find("the file is corrupt, or raise the limit") != std::string::npos)
      CHECK_THAT(message, (Contains("for more than 2 s of CPU time") || Contains("needs more than 1025 MiB") ||
                           Contains("took more than 13 s of wall time")) &&
                              Contains("--vdb-seconds") && Contains("--vdb-memory"));
  }
  CHECK(files >= 9);
}

// The one finding above that needs no memory to misbehave (OpenVDB loops on
// it, CPU-bound): run by the sanitizer stage too, which leaves the others out
// (tests/sanitize.sh: without a memory limit under AddressSanitizer they make
// OpenVDB allocate gigabytes). Under UBSan the child stops at the invalid
// bool it loads; either way the outcome is one InputError naming the file.
TEST_CASE("a .vdb on which OpenVDB's reader loops is one InputError naming the file", "[input][errors][vdb][fuzz]") {
  const std::string name = "crash-8110da3a67b99adfec01f8ed0506c99d01ee72b5.vdb";
  const std::string path = std::string(ISOZ_SOURCE_DIR) + "/tests/fuzz/regressions/openvdb/" + name;
  CHECK_THROWS_WITH(loadInput(path), Contains(name) && Contains("the file is corrupt"));
}

namespace {

// A small level set in a .vdb file of `dir`.
std::string smallLevelSetFile(ScratchDir& dir) {
  openvdb::initialize();
  const std::string path = dir.file("surface.vdb");
  writeVdb(path, {smallLevelSet("surface")});
  return path;
}

// Options that read a .vdb in this process, without the limited child.
InputOptions inProcessRead() {
  InputOptions o;
  o.vdbLimits.reset();
  return o;
}

}  // namespace

TEST_CASE("a .vdb read in a child process gives the same grid, or the same error, as one in this process",
          "[input][errors][vdb]") {
  ScratchDir dir;
  const std::string path = smallLevelSetFile(dir);
  const InputOptions inProcess = inProcessRead();
  const InputGrid limited = loadInput(path), trusted = loadInput(path, inProcess);
  CHECK(limited.grid->activeVoxelCount() == trusted.grid->activeVoxelCount());
  CHECK(limited.description == trusted.description);

  InputOptions named, namedInProcess;
  named.gridName = namedInProcess.gridName = "no such grid";
  namedInProcess.vdbLimits.reset();
  std::string childMessage, ownMessage;
  try {
    loadInput(path, named);
  } catch (const InputError& e) { childMessage = e.what(); }
  try {
    loadInput(path, namedInProcess);
  } catch (const InputError& e) { ownMessage = e.what(); }
  CHECK_THAT(childMessage, Contains("no grid named 'no such grid'"));
  CHECK(childMessage == ownMessage);

  // A limit a real file breaks names itself and how to raise it, where the
  // memory limit is set; under AddressSanitizer it is not, and the file reads.
  // The limit is on address space beyond what the reading process has, and
  // the child may reuse the heap that process has freed: this test
  // program, after the other [errors] test cases in one process, has freed
  // enough for this file's grid, and the read broke no limit. So the read is
  // the CLI's, a fresh process whatever ran before.
  const Run tight = runIsoz("encode " + path + " -q --vdb-memory 0.000001 -o " + dir.file("tight.isoz"));  // 1 byte
  CAPTURE(tight.out);
  CHECK(input::limitsMemory() == !kAddressSanitizer);
  if (input::limitsMemory()) {
    requireOneErrorLine(tight);
    CHECK(tight.status == 1);
    CHECK_THAT(tight.out, Contains("isoz: error: OpenVDB needs more than 1 MiB to read") && Contains("--vdb-memory"));
  } else {
    requireQuietSuccess(tight);  // no error line, nor a warning
    CHECK(std::filesystem::file_size(dir.file("tight.isoz")) > 0);
  }
}

// The limits themselves, on reads that break them for sure (OpenVDB's own
// misbehaviour on a corrupt file depends on how it reads: the fuzz findings
// that looped in its stream reader fail at once from the mapped file).
TEST_CASE("the limited read ends a read that outruns its CPU time, wall time or memory, and says how to raise each",
          "[input][errors][vdb]") {
  VdbReadLimits limits;
  limits.cpuSeconds = 1;
  limits.memoryBytes = std::uint64_t(64) << 20;
  // The outcomes, not the times: the message names the limit that ended the read.
  CHECK_THROWS_WITH(input::runLimited("spin.vdb", limits,
                                      [] {
                                        volatile std::uint64_t spin = 0;
                                        for (;;) spin = spin + 1;
                                      }),
                    // On a machine so loaded that the child gets less than a quarter of a
                    // core, the wall-clock bound derived from the CPU limit ends it first.
                    (Contains("OpenVDB read spin.vdb for more than 1 s of CPU time") ||
                     Contains("OpenVDB's read of spin.vdb took more than 9 s of wall time")) &&
                        Contains("--vdb-seconds"));
  // A read that blocks uses no CPU: the wall-clock bound (4 x 1 s + 5 s) ends it.
  CHECK_THROWS_WITH(input::runLimited("blocked.vdb", limits,
                                      [] {
                                        for (;;) pause();
                                      }),
                    Contains("OpenVDB's read of blocked.vdb took more than 9 s of wall time"));
  auto big = [] {
    // A call of operator new itself: a new-expression may be elided.
    ::operator delete(::operator new(std::size_t(1) << 30));  // 1 GiB > 64 MiB
  };
  CHECK(input::limitsMemory() == !kAddressSanitizer);
  if (input::limitsMemory())
    CHECK_THROWS_WITH(input::runLimited("big.vdb", limits, big),
                      Contains("OpenVDB needs more than 64 MiB to read big.vdb") && Contains("--vdb-memory"));
  else
    CHECK_NOTHROW(
        input::runLimited("big.vdb", limits, big));  // under AddressSanitizer: no memory limit, said in --help
}

TEST_CASE("the grid a limited read hands back through its pipe is the file's grid, value for value", "[input][vdb]") {
  ScratchDir dir;
  const std::string path = smallLevelSetFile(dir);
  const InputOptions inProcess = inProcessRead();
  // The child hands its grid back through a pipe: it must be the file's grid,
  // value for value, active or not, with its transform, class and name.
  auto requireSameGrid = [](const InputGrid& a, const InputGrid& b) {
    REQUIRE(a.grid->tree().hasSameTopology(b.grid->tree()));
    CHECK(a.grid->tree().background() == b.grid->tree().background());
    CHECK(a.grid->transform() == b.grid->transform());
    CHECK(a.grid->getGridClass() == b.grid->getGridClass());
    CHECK(a.grid->getName() == b.grid->getName());
    CHECK(a.description == b.description);
    std::size_t leaves = 0;
    for (auto leaf = a.grid->tree().cbeginLeaf(); leaf; ++leaf, ++leaves) {
      const auto* other = b.grid->tree().probeConstLeaf(leaf->origin());
      REQUIRE(other);
      REQUIRE(other->getValueMask() == leaf->getValueMask());
      for (openvdb::Index i = 0; i < openvdb::FloatTree::LeafNodeType::SIZE; ++i)
        REQUIRE(other->getValue(i) == leaf->getValue(i));
    }
    for (auto it = a.grid->tree().cbeginValueAll(); it; ++it)
      if (it.isTileValue()) REQUIRE(b.grid->tree().getValue(it.getCoord()) == *it);
    CHECK(leaves > 0);
  };
  requireSameGrid(loadInput(path), loadInput(path, inProcess));
  const std::string bunny = std::string(ISOZ_SHARED_DATA) + "/vdb/bunny_watertight_ls_256.vdb";
  requireSameGrid(loadInput(bunny), loadInput(bunny, inProcess));
}
