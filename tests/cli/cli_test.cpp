// The isoz command line as a user meets it: real files, real exit codes.
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "isoz/core/format/stream_format.h"
#include "isoz/report/json_text.h"
#include "support/analytic_sphere.h"
#include "support/run_cli.h"
#include "support/shared_data.h"

namespace {

using isoz::test::Run;
Run run(const std::string& args) { return isoz::test::runIsoz(args); }

std::string data(const std::string& rel) { return isoz::test::sharedDataPath(rel); }
std::string tmp(const std::string& name) { return isoz::test::scratchPath("isoz_cli_test_" + name); }

// What `isoz decode` says of its mesh: the whole status line, as it prints it
// ("check  watertight, manifold, ..." or "NOT watertight, non-manifold, ...";
// a sequence's frame: "mesh  N vertices, ..., watertight, manifold"), so that
// "NOT watertight" never passes for "watertight".
bool decodeSaysWatertightManifold(const std::string& out) {
  static const std::regex line(R"((^|\n)(check +|mesh +[^\n]*, )watertight, manifold)");
  return std::regex_search(out, line) && out.find("NOT watertight") == std::string::npos &&
         out.find("non-manifold") == std::string::npos;
}

// The mesh file itself, read back by `isoz stats --json`: watertight and manifold.
void requireWatertightManifoldFile(const std::string& mesh) {
  Run stats = run("stats --json " + mesh);
  CAPTURE(stats.out);
  REQUIRE(stats.status == 0);
  const nlohmann::json s = nlohmann::json::parse(stats.out);
  CHECK(s["faces"].get<long>() > 0);
  CHECK(s["watertight"].get<bool>());
  CHECK(s["manifold"].get<bool>());
  CHECK(s["boundary_edges"].get<long>() == 0);
  CHECK(s["nonmanifold_edges"].get<long>() == 0);
}

using isoz::test::requireOneErrorLine;

}  // namespace

TEST_CASE("encode, info and decode a shipped volume from the command line", "[cli]") {
  const std::string file = tmp("head.isoz"), mesh = tmp("head.ply");
  Run enc = run("encode " + data("volumes/head_mr_vtk_48x62x42_uint8.raw.gz") + " --iso 60 -o " + file);
  CAPTURE(enc.out);
  REQUIRE(enc.status == 0);
  CHECK(enc.out.find("b/v") != std::string::npos);

  Run info = run("info --json " + file);
  REQUIRE(info.status == 0);
  const nlohmann::json j = nlohmann::json::parse(info.out);
  CHECK(j["vertices"].get<long>() > 1000);
  CHECK(j["levels"].get<int>() == 6);  // 48x62x42 inside fits 2^6 + 1 points
  CHECK(j["bytes_total"].get<long>() == long(std::ifstream(file, std::ios::binary | std::ios::ate).tellg()));
  CHECK(j["bytes_sign"].get<long>() + j["bytes_leaf"].get<long>() + j["bytes_geometry"].get<long>() +
            j["bytes_header"].get<long>() <
        j["bytes_total"].get<long>());
  const double v = j["vertices"].get<double>();
  CHECK(j["bits_per_vertex"]["total"].get<double>() == Approx(8.0 * j["bytes_total"].get<double>() / v));
  CHECK(j["bits_per_vertex"]["connectivity"].get<double>() ==
        Approx(8.0 * (j["bytes_sign"].get<double>() + j["bytes_leaf"].get<double>()) / v));

  Run dec = run("decode " + file + " --check -o " + mesh);
  CAPTURE(dec.out);
  REQUIRE(dec.status == 0);
  CHECK(decodeSaysWatertightManifold(dec.out));
  requireWatertightManifoldFile(mesh);
  Run stats = run("stats --json " + mesh);
  REQUIRE(stats.status == 0);
  const nlohmann::json s = nlohmann::json::parse(stats.out);
  CHECK(s["vertices"].get<long>() == j["vertices"].get<long>());
  std::remove(file.c_str());
  std::remove(mesh.c_str());
}

TEST_CASE("every prefix option decodes to a watertight mesh", "[cli]") {
  const std::string file = tmp("eight.isoz"), mesh = tmp("eight_prefix.off");
  REQUIRE(run("encode " + data("vdb/eight_ls_128.vdb") + " -q -o " + file).status == 0);
  for (const std::string opt : {"--bytes 300", "--fraction 0.5", "--level 3", "--fraction 1"}) {
    Run dec = run("decode " + file + " " + opt + " --check -o " + mesh);
    CAPTURE(opt, dec.out);
    REQUIRE(dec.status == 0);
    CHECK(decodeSaysWatertightManifold(dec.out));
    requireWatertightManifoldFile(mesh);
  }
  std::remove(file.c_str());
  std::remove(mesh.c_str());
}

TEST_CASE("bad input gives one clear error line and a non-zero exit", "[cli]") {
  const std::string cut = tmp("cut.isoz"), flipped = tmp("flipped.isoz"), good = tmp("good.isoz");
  REQUIRE(run("encode " + data("meshes/sphere_162v.off") + " --resolution 32 -q -o " + good).status == 0);
  std::ifstream in(good, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  bytes[bytes.size() / 2] ^= 0x20;
  std::ofstream(flipped, std::ios::binary) << bytes;

  requireOneErrorLine(run("info " + cut));
  CHECK(run("info " + cut).out.find("cut short") != std::string::npos);
  requireOneErrorLine(run("info " + flipped));
  CHECK(run("info " + flipped).out.find("CRC") != std::string::npos);
  requireOneErrorLine(run("info /nonexistent/file.isoz"));
  requireOneErrorLine(run("encode -q /nonexistent/volume.raw --iso 3 -o " + tmp("x.isoz")));
  requireOneErrorLine(run("encode -q " + data("volumes/head_mr_vtk_48x62x42_uint8.raw.gz") + " -o " + tmp("x.isoz")));
  requireOneErrorLine(run("encode -q " + data("volumes/head_mr_vtk_48x62x42_uint8.raw.gz") + " --iso 1000 -o " +
                          tmp("x.isoz")));  // no surface at this iso
  requireOneErrorLine(run("encode -q " + data("MANIFEST.md") + " -o " + tmp("x.isoz")));
  requireOneErrorLine(run("decode " + good + " --bytes 10 --level 2 -o " + tmp("x.ply")));
  // Hostile inputs: a NaN sample, a face index past the vertices.
  const std::string nanRaw = tmp("nan_4x4x4_f32.raw"), badOff = tmp("bad_index.off");
  {
    std::string f32(4 * 64, '\0');
    const float one = 1.0f, nan = std::numeric_limits<float>::quiet_NaN();
    std::memcpy(&f32[4 * 21], &one, 4);
    std::memcpy(&f32[4 * 42], &nan, 4);
    std::ofstream(nanRaw, std::ios::binary) << f32;
    std::ofstream(badOff) << "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 9\n3 1 2 3\n";
  }
  requireOneErrorLine(run("encode -q " + nanRaw + " --iso 0.5 -o " + tmp("x.isoz")));
  CHECK(run("encode -q " + nanRaw + " --iso 0.5 -o " + tmp("x.isoz")).out.find("finite") != std::string::npos);
  requireOneErrorLine(run("encode -q " + badOff + " -o " + tmp("x.isoz")));
  std::remove(nanRaw.c_str());
  std::remove(badOff.c_str());
  std::remove(cut.c_str());
  std::remove(flipped.c_str());
  std::remove(good.c_str());
}

TEST_CASE("distance measures a face of zero area as its segment, or drops it when asked", "[cli]") {
  // A unit cube (12 triangles) and, in the other mesh, the same cube with a
  // collinear triangle from its corner (1,1,1) out to (3,3,3): sqrt(12) from it.
  const std::string cube = tmp("cube.off"), sliver = tmp("sliver.off");
  const std::string corners = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n";
  const std::string faces =
      "3 0 2 1\n3 0 3 2\n3 4 5 6\n3 4 6 7\n3 0 1 5\n3 0 5 4\n3 1 2 6\n3 1 6 5\n3 2 3 7\n3 2 7 6\n3 3 0 4\n3 3 4 7\n";
  std::ofstream(cube) << "OFF\n8 12 0\n" << corners << faces;
  std::ofstream(sliver) << "OFF\n10 13 0\n" << corners << "2 2 2\n3 3 3\n" << faces << "3 6 8 9\n";
  Run r = run("distance " + sliver + " " + cube + " --json");
  CAPTURE(r.out);
  REQUIRE(r.status == 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  CHECK(j["zero_area_faces"]["a"].get<long>() == 1);
  CHECK(j["a_to_b"]["max"].get<double>() == Approx(std::sqrt(12.0)));
  Run text = run("distance " + sliver + " " + cube);
  CHECK(text.out.find("1 zero-area face measured as segments or points") != std::string::npos);
  Run dropped = run("distance " + sliver + " " + cube + " --json --drop-degenerate");
  REQUIRE(dropped.status == 0);
  const nlohmann::json d = nlohmann::json::parse(dropped.out);
  CHECK(d["dropped_faces"]["a"].get<long>() == 1);
  CHECK(d["max"].get<double>() <= 1e-12);
  std::remove(cube.c_str());
  std::remove(sliver.c_str());
}

TEST_CASE("encode --error: a finer error gives more bytes and less distortion, bad values are refused", "[cli]") {
  // The distortion is measured against an independent reference: the mesh
  // the level set was made from (vdb/eight_ls_128.vdb is meshes/eight.off
  // scan-converted, data/MANIFEST.md), not against isoz's own finer decode.
  const std::string in = data("vdb/eight_ls_128.vdb") + " -q";
  const std::string ref = data("meshes/eight.off"), file = tmp("err.isoz"), mesh = tmp("err.ply");
  auto rmsToInput = [&](const std::string& decoded) {
    Run dist = run("distance " + decoded + " " + ref + " --json --drop-degenerate");
    CAPTURE(dist.out);
    REQUIRE(dist.status == 0);
    return nlohmann::json::parse(dist.out)["rms_e4"].get<double>();
  };
  long previousBytes = 0;
  double previousRms = 1e9;
  for (const char* e : {"0.1", "0.05", "0.025", "0.0125"}) {
    Run enc = run("encode " + in + " --error " + e + " --json -o " + file);
    CAPTURE(e, enc.out);
    REQUIRE(enc.status == 0);
    const nlohmann::json j = nlohmann::json::parse(enc.out);
    CHECK(j["bins"]["tangent"].get<int>() % 2 == 1);
    CHECK(j["error"]["normal"].get<double>() == Approx(std::atof(e)));
    REQUIRE(run("decode " + file + " --triangulate -q -o " + mesh).status == 0);
    const double rms = rmsToInput(mesh);
    const long bytes = j["bytes_total"].get<long>();
    CAPTURE(bytes, rms);
    CHECK(bytes > previousBytes);
    CHECK(rms < previousRms);
    // --nearest-bins: every residual in its nearest bin, so more bytes. (Not
    // always less RMS: nearest bins minimise each vertex's error, not the
    // surface's; the per-vertex bounds are geometry_codec_test's.) Its
    // distortion at this error is still below that of the coarser error.
    Run nearest = run("encode " + in + " --error " + e + " --nearest-bins --json -o " + file);
    REQUIRE(nearest.status == 0);
    CHECK(nlohmann::json::parse(nearest.out)["bytes_total"].get<long>() > bytes);
    REQUIRE(run("decode " + file + " --triangulate -q -o " + mesh).status == 0);
    requireWatertightManifoldFile(mesh);
    const double nearestRms = rmsToInput(mesh);
    CAPTURE(nearestRms);
    CHECK(nearestRms < previousRms);
    previousBytes = bytes;
    previousRms = rms;
  }
  for (const char* bad : {"--error 0", "--error -0.1", "--error 5", "--error abc", "--error 0.05 --bins-normal 12",
                          "--error 0.05 --no-geometry"}) {
    Run r = run("encode " + in + " " + bad + " -o " + file);
    CAPTURE(bad, r.out);
    CHECK(r.status != 0);
    if (std::string(bad) != "--error abc") CHECK(r.out.rfind("isoz: error: ", 0) == 0);  // else CLI11's message
    CHECK(r.out.find("--error") != std::string::npos);
  }
  std::remove(file.c_str());
  std::remove(mesh.c_str());
}

// The same knob against an analytic reference (support/analytic_sphere.h): a
// float32 volume of a sphere's exact distance, decoded, every vertex within
// the derived bound of the sphere itself and their RMS within the derived RMS.
TEST_CASE("encode --error: the decoded vertices of an analytic sphere are within the derived bounds of it", "[cli]") {
  const isoz::test::AnalyticSphere sphere;
  const std::string raw = tmp(sphere.fileName()), file = tmp("sphere.isoz"), mesh = tmp("sphere.off");
  sphere.writeRaw(raw);
  double previousRms = 1e9;
  for (const double e : {0.1, 0.025, 0.0125}) {
    CAPTURE(e);
    REQUIRE(run("encode " + raw + " --iso 0 --error " + std::to_string(e) + " -q -o " + file).status == 0);
    REQUIRE(run("decode " + file + " -q -o " + mesh).status == 0);
    const auto vertices = isoz::test::readOffVertices(mesh);
    REQUIRE(vertices.size() > 1000);
    const isoz::test::RadialErrors got = isoz::test::radialErrors(sphere, vertices);
    const double maxBound = sphere.placementBound() + sphere.quantisationBound(e) + sphere.rounding();
    const double rmsBound = sphere.placementBound() + sphere.quantisationRms(e) + sphere.rounding();
    CAPTURE(vertices.size(), got.max, maxBound, got.rms, rmsBound);
    CHECK(got.max <= maxBound);
    CHECK(got.rms <= rmsBound);
    CHECK(got.rms < previousRms);
    CHECK(got.max > 0);
    previousRms = got.rms;
  }
  for (const std::string& f : {raw, file, mesh}) std::remove(f.c_str());
}

TEST_CASE("help teaches: every command documents its options", "[cli]") {
  Run help = run("--help");
  CHECK(help.status == 0);
  for (const char* cmd : {"encode", "info", "decode", "stats", "distance"}) {
    CHECK(help.out.find(cmd) != std::string::npos);
    Run sub = run(std::string(cmd) + " --help");
    CAPTURE(cmd, sub.out);
    CHECK(sub.status == 0);
    CHECK(sub.out.find("Options") != std::string::npos);
  }
  CHECK(run("encode --help").out.find("--iso") != std::string::npos);
  CHECK(run("--version").out.find("OpenVDB") != std::string::npos);
}

TEST_CASE("decode of an untrusted file: --max-vertices and --salvage", "[cli][hostile]") {
  const std::string stream = tmp("hostile.isoz"), bad = tmp("hostile_bad.isoz"), mesh = tmp("hostile.ply");
  REQUIRE(run("encode " + data("meshes/sphere_162v.off") + " --resolution 32 -q -o " + stream).status == 0);

  // Past the limit: one error line that names the option to raise.
  Run over = run("decode " + stream + " -o " + mesh + " --max-vertices 100");
  requireOneErrorLine(over);
  CHECK(over.out.find("--max-vertices") != std::string::npos);

  // A flipped byte in the last chunk (the tangent residuals): the CRC finds it.
  std::ifstream in(stream, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  bytes[bytes.size() - 3] = char(bytes[bytes.size() - 3] ^ 0x40);
  std::ofstream(bad, std::ios::binary) << bytes;
  Run strict = run("decode " + bad + " -o " + mesh);
  requireOneErrorLine(strict);
  CHECK(strict.out.find("CRC mismatch") != std::string::npos);

  // --salvage: the octree and the normals survive; stderr says what was dropped.
  Run salvaged = run("decode " + bad + " -o " + mesh + " --salvage --check");
  CAPTURE(salvaged.out);
  REQUIRE(salvaged.status == 0);
  CHECK(salvaged.out.find("isoz: warning: salvaged the first") != std::string::npos);
  CHECK(salvaged.out.find("dropped") != std::string::npos);
  // Which chunk was the last kept, by its layout name, and the bytes kept: the
  // bad byte is in the tangents, so everything up to them.
  const isoz::ChunkLayout layout = isoz::chunkLayout(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  REQUIRE(layout.chunkCount >= 2);
  std::string tangentsFrom = std::to_string(layout.chunkEnds[layout.chunkCount - 2]);
  for (std::size_t i = tangentsFrom.size(); i > 3; i -= 3) tangentsFrom.insert(i - 3, ",");  // as the CLI writes it
  CHECK(salvaged.out.find("salvaged the first " + tangentsFrom + " of ") != std::string::npos);
  CHECK(salvaged.out.find(" chunks whole, the last whole one: geometry normals); dropped") != std::string::npos);
  CHECK(decodeSaysWatertightManifold(salvaged.out));
  requireWatertightManifoldFile(mesh);
}

TEST_CASE("encode of a hostile .vdb: one error line within the read limits", "[cli][hostile]") {
  // A fuzz finding on which OpenVDB's reader loops for 25+ s of CPU at EOF
  // (RootNode::readTopology reading a tile count from the file). The outcome
  // is asserted, not the time it takes: one error line that names the file,
  // the limit it broke with the value in force, and how to raise it.
  const std::string vdb = std::string(ISOZ_SOURCE_DIR) +
                          "/tests/fuzz/regressions/openvdb/crash-8110da3a67b99adfec01f8ed0506c99d01ee72b5.vdb";
  // The CPU limit ends the read, or on a machine so loaded that the child
  // gets less than a quarter of a core, the wall-clock limit derived from it
  // (4 x --vdb-seconds + 5 s): either names the value in force.
  struct Limit {
    std::string option, cpu, wall;
  };
  for (const Limit& l :
       {Limit{"", "more than 2 s of CPU time", "more than 13 s of wall time"},  // the default for a small file
        Limit{"--vdb-seconds 1", "more than 1 s of CPU time", "more than 9 s of wall time"}}) {
    Run r = run("encode " + vdb + " -q " + l.option + " -o " + tmp("hostile_vdb.isoz"));
    CAPTURE(l.option);
    requireOneErrorLine(r);
    CHECK(r.out.find("crash-8110da3a67b99adfec01f8ed0506c99d01ee72b5.vdb") != std::string::npos);
    CHECK((r.out.find(l.cpu) != std::string::npos || r.out.find(l.wall) != std::string::npos));
    CHECK(r.out.find("--vdb-seconds") != std::string::npos);
  }
  // The memory limit, on a valid file, where the limit is enforced: not under
  // AddressSanitizer (it reserves terabytes of address space, so no address
  // space limit is set there), where the file must then read.
  const std::string sphere = data("vdb/sphere.vdb");
  Run tight = run("encode " + sphere + " -q --vdb-memory 1 -o " + tmp("hostile_vdb.isoz"));
#ifdef ISOZ_SANITIZE_BUILD
  isoz::test::requireQuietSuccess(tight);                     // no error line, nor a warning
  CHECK(run("info " + tmp("hostile_vdb.isoz")).status == 0);  // the stream it wrote decodes
#else
  requireOneErrorLine(tight);
  CHECK(tight.out.find("OpenVDB needs more than 1 MiB to read " + sphere) != std::string::npos);
  CHECK(tight.out.find("--vdb-memory") != std::string::npos);
#endif
}

namespace {

// The OFF file `in` scaled by `scale` about the origin, written to `out`.
void writeScaledOff(const std::string& in, double scale, const std::string& out) {
  std::ifstream f(in);
  std::string magic;
  long nv = 0, nf = 0, ne = 0;
  f >> magic >> nv >> nf >> ne;
  REQUIRE(magic == "OFF");
  std::ofstream o(out);
  o.precision(17);
  o << "OFF\n" << nv << " " << nf << " 0\n";
  for (long i = 0; i < nv; ++i) {
    double x, y, z;
    f >> x >> y >> z;
    o << x * scale << " " << y * scale << " " << z * scale << "\n";
  }
  std::string line;
  std::getline(f, line);
  while (std::getline(f, line)) o << line << "\n";
}

nlohmann::json statsOf(const std::string& mesh) {
  const Run r = run("stats --json " + mesh);
  CAPTURE(mesh, r.out);
  REQUIRE(r.status == 0);
  return nlohmann::json::parse(r.out);
}

// The symmetric Hausdorff distance of two meshes, by `isoz distance`.
double hausdorff(const std::string& a, const std::string& b) {
  const Run r = run("distance " + a + " " + b + " --json");
  CAPTURE(a, b, r.out);
  REQUIRE(r.status == 0);
  return nlohmann::json::parse(r.out)["max"].get<double>();
}

}  // namespace

TEST_CASE("a sequence: encode --sequence, info --json frames, decode --frame and --all", "[cli][sequence]") {
  // The same shape three times: the inter frames' octrees cost almost nothing.
  const std::string in = data("meshes/sphere_162v.off");
  const std::string seq = tmp("anim.isozs");
  const Run enc =
      run("encode --sequence " + in + " " + in + " " + in + " --resolution 32 --key-interval 10 -q -o " + seq);
  REQUIRE(enc.status == 0);
  const Run info = run("info " + seq + " --json");
  REQUIRE(info.status == 0);
  const nlohmann::json j = nlohmann::json::parse(info.out);
  REQUIRE(j["frames"].size() == 3);
  CHECK(j["frames"][0]["key"] == true);
  CHECK(j["frames"][1]["key"] == false);
  CHECK(j["frames"][2]["key"] == false);
  for (const auto& f : j["frames"]) CHECK(f["vertices"] == j["frames"][0]["vertices"]);
  CHECK(j["frames"][1]["bytes"].get<double>() < j["frames"][0]["bytes"].get<double>());

  const Run one = run("decode " + seq + " --frame 2 --check -o " + tmp("anim_f2.ply"));
  CAPTURE(one.out);
  CHECK(one.status == 0);
  CHECK(decodeSaysWatertightManifold(one.out));
  requireWatertightManifoldFile(tmp("anim_f2.ply"));
  CHECK(hausdorff(tmp("anim_f2.ply"), in) < 1.0 / 30);  // one voxel: side 1 at resolution 32 is 1/30

  // What a user gets wrong, said in one line.
  const Run noFrame = run("decode " + seq + " -o " + tmp("anim_x.ply"));
  CHECK(noFrame.status == 1);
  CHECK(noFrame.out.find("give --frame K") != std::string::npos);
  const Run past = run("decode " + seq + " --frame 3 -o " + tmp("anim_x.ply"));
  CHECK(past.status == 1);
  CHECK(past.out.find("has frames 0..2") != std::string::npos);
  const Run noOutput = run("encode --sequence " + in + " " + in + " -q");
  CHECK(noOutput.status == 1);
  CHECK(noOutput.out.find("-o anim.isozs") != std::string::npos);
}

TEST_CASE("a sequence of distinct frames: each decoded frame, --frame and --all, is its own input", "[cli][sequence]") {
  // The sphere at scales 1, 1.25, 1.5: a frame swapped, repeated or decoded
  // from the wrong input is an eighth of a side or more away from its own
  // input, while a right one is within a voxel of it (scan conversion at
  // resolution 32: the side over 30).
  const double scales[3] = {1.0, 1.25, 1.5};
  std::string inputs[3], list;
  for (int k = 0; k < 3; ++k) {
    inputs[k] = tmp("scaled_" + std::to_string(k) + ".off");
    writeScaledOff(data("meshes/sphere_162v.off"), scales[k], inputs[k]);
    list += " " + inputs[k];
  }
  const std::string seq = tmp("distinct.isozs"), folder = tmp("distinct_frames/");
  REQUIRE(run("encode --sequence" + list + " --resolution 32 -q -o " + seq).status == 0);
  const Run info = run("info " + seq + " --json");
  REQUIRE(info.status == 0);
  const nlohmann::json j = nlohmann::json::parse(info.out);
  REQUIRE(j["frames"].size() == 3);
  REQUIRE(std::system(("rm -rf " + folder).c_str()) == 0);
  const Run all = run("decode " + seq + " --all -q -o " + folder);
  CAPTURE(all.out);
  REQUIRE(all.status == 0);
  for (int k = 0; k < 3; ++k) {
    CAPTURE(k);
    const std::string single = tmp("distinct_f" + std::to_string(k) + ".ply");
    const Run one = run("decode " + seq + " --frame " + std::to_string(k) + " --check -o " + single);
    CAPTURE(one.out);
    REQUIRE(one.status == 0);
    CHECK(decodeSaysWatertightManifold(one.out));
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04d.ply", k);
    for (const std::string& mesh : {single, folder + name}) {
      CAPTURE(mesh);
      requireWatertightManifoldFile(mesh);
      CHECK(statsOf(mesh)["vertices"] == j["frames"][k]["vertices"]);
      const double voxel = scales[k] / 30;
      for (int other = 0; other < 3; ++other) {
        const double d = hausdorff(mesh, inputs[other]);
        CAPTURE(other, d, voxel);
        if (other == k)
          CHECK(d < voxel);
        else
          CHECK(d > 0.1);
      }
    }
  }
  for (const std::string& f : inputs) std::remove(f.c_str());
  REQUIRE(std::system(("rm -rf " + folder).c_str()) == 0);
}

namespace {

// The isoz binary at `binary`, with the loader's library trace on.
isoz::test::Run runTraced(const std::string& binary, const std::string& args) {
  return isoz::test::runShell("LD_DEBUG=libs " + binary + " " + args);
}

}  // namespace

TEST_CASE("decode runs without OpenVDB, and the commands that need it load the tools module", "[cli]") {
  const std::string file = tmp("module.isoz"), mesh = tmp("module.ply");
#ifdef ISOZ_SANITIZE_BUILD
  // Sanitizer builds link the module's code in (apps/isoz/CMakeLists.txt):
  // what holds there is that no module is loaded and the executable alone,
  // copied to a folder of its own, encodes and decodes.
  const std::string folder = tmp("alone"), alone = folder + "/isoz";
  REQUIRE(std::system(("rm -rf " + folder + " && mkdir " + folder + " && cp " + std::string(ISOZ_BINARY) + " " + alone)
                          .c_str()) == 0);
  const Run enc =
      runTraced(alone, "encode " + data("volumes/head_mr_vtk_48x62x42_uint8.raw.gz") + " --iso 60 -q -o " + file);
  REQUIRE(enc.status == 0);
  CHECK(enc.out.find("libisoz_tools.so") == std::string::npos);
  const Run dec = runTraced(alone, "decode " + file + " -q -o " + mesh);
  REQUIRE(dec.status == 0);
  requireWatertightManifoldFile(mesh);
  REQUIRE(std::system(("rm -rf " + folder).c_str()) == 0);
#else
  const Run enc =
      runTraced(ISOZ_BINARY, "encode " + data("volumes/head_mr_vtk_48x62x42_uint8.raw.gz") + " --iso 60 -q -o " + file);
  REQUIRE(enc.status == 0);
  CHECK(enc.out.find("libisoz_tools.so") != std::string::npos);
  CHECK(enc.out.find("libopenvdb") != std::string::npos);
  const Run dec = runTraced(ISOZ_BINARY, "decode " + file + " -q -o " + mesh);
  CAPTURE(dec.out.substr(0, 2000));
  REQUIRE(dec.status == 0);
  CHECK(dec.out.find("libopenvdb") == std::string::npos);
  CHECK(dec.out.find("libisoz_tools.so") == std::string::npos);
  requireWatertightManifoldFile(mesh);

  // The executable alone, without its module: decode still works, encode
  // and a .vdb output say what is missing, in one line.
  const std::string folder = tmp("alone"), alone = folder + "/isoz";  // a folder of its own: no module beside it
  REQUIRE(std::system(("rm -rf " + folder + " && mkdir " + folder + " && cp " + std::string(ISOZ_BINARY) + " " + alone)
                          .c_str()) == 0);
  const Run aloneDecode = runTraced(alone, "decode " + file + " -q -o " + tmp("alone.ply"));
  REQUIRE(aloneDecode.status == 0);
  for (const std::string args :
       {"encode " + data("volumes/head_mr_vtk_48x62x42_uint8.raw.gz") + " --iso 60 -o " + tmp("alone.isoz"),
        "decode " + file + " -o " + tmp("alone.vdb")}) {
    const Run r = isoz::test::runShell(alone + " " + args);
    requireOneErrorLine(r);
    CHECK(r.out.find("tools module") != std::string::npos);
  }
  REQUIRE(std::system(("rm -rf " + folder).c_str()) == 0);
#endif
}

TEST_CASE("info names the format version and the contexts, a 2.x stream is refused with one error", "[cli]") {
  const std::string file = tmp("mixed.isoz");
  REQUIRE(run("encode " + data("volumes/head_mr_vtk_48x62x42_uint8.raw.gz") + " --iso 60 -q -o " + file).status == 0);
  Run info = run("info " + file + " --json");
  CAPTURE(info.out);
  REQUIRE(info.status == 0);
  const nlohmann::json j = nlohmann::json::parse(info.out);
  CHECK(j["format_version"] == "3.0");
  CHECK(j["contexts"] == "isoz");
  CHECK(run("info " + file).out.find("isoz (mixed geometry, ranked bins)") != std::string::npos);
  const std::string old = std::string(ISOZ_SOURCE_DIR) + "/tests/data/refused/sphere16_octree_v2_0.isoz";
  for (const std::string& command : {"info " + old, "decode " + old + " -o " + tmp("old.obj")}) {
    const Run r = run(command);
    CAPTURE(command);
    CHECK(r.status == 1);
    requireOneErrorLine(r);
    CHECK(r.out.find("isoz format 2.0 stream: this isoz reads format 3.x only; re-encode it from the source") !=
          std::string::npos);
  }
}

namespace {

// The vertices of an OBJ file that isoz wrote ("v x y z" lines), as text, so
// that two decodes compare exactly.
std::vector<std::array<double, 3>> objVertices(const std::string& path) {
  std::ifstream in(path);
  REQUIRE(in);
  std::vector<std::array<double, 3>> out;
  std::string tag;
  while (in >> tag) {
    if (tag == "v") {
      std::array<double, 3> p{};
      in >> p[0] >> p[1] >> p[2];
      out.push_back(p);
    }
    std::string rest;
    std::getline(in, rest);
  }
  return out;
}

std::string fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  REQUIRE(in);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST_CASE("decode --bbox: index space with the domain's origin, argument errors, no sequences", "[cli][bbox]") {
  // eight_ls_128.vdb: voxel 0.00780178, domain origin (-32, -14, -64) in index
  // space, 8 bricks at --brick-level 2. The box is in the input grid's index
  // space, so it must be placed with the origin: every vertex of the full
  // decode inside the box (a voxel in from its faces) is in the --bbox decode,
  // at the same position, and the decode outside it stays coarse (fewer
  // vertices). A box taken as lattice coordinates would miss most of them.
  const std::string file = tmp("bbox.isoz"), full = tmp("bbox_full.obj"), part = tmp("bbox_part.obj");
  REQUIRE(run("encode " + data("vdb/eight_ls_128.vdb") + " --brick-level 2 -q -o " + file).status == 0);
  REQUIRE(run("decode " + file + " -q -o " + full).status == 0);
  const double voxel = 0.00780178;
  const std::array<double, 3> lo{-32, -14, -64}, hi{0, 16, 0};
  const Run r = run("decode " + file + " --bbox -32,-14,-64,0,16,0 --check -o " + part);
  CAPTURE(r.out);
  REQUIRE(r.status == 0);
  CHECK(decodeSaysWatertightManifold(r.out));
  CHECK(r.out.find("bricks 6/8 (--bbox)") != std::string::npos);
  const auto all = objVertices(full), some = objVertices(part);
  CHECK(some.size() < all.size());
  std::set<std::array<double, 3>> have(some.begin(), some.end());
  std::size_t inside = 0, missing = 0;
  for (const auto& p : all) {
    bool in = true;
    for (int a = 0; a < 3; ++a) in = in && p[a] / voxel >= lo[a] + 1 && p[a] / voxel <= hi[a] - 1;
    if (!in) continue;
    ++inside;
    missing += !have.count(p);
  }
  CAPTURE(inside, missing);
  CHECK(inside > 1000);
  CHECK(missing == 0);
  // The whole index domain: every brick, the full mesh's vertices (the
  // region decode orders them its own way).
  REQUIRE(run("decode " + file + " --bbox -32,-14,-64,96,114,64 -q -o " + part).status == 0);
  auto sorted = [](std::vector<std::array<double, 3>> v) {
    std::sort(v.begin(), v.end());
    return v;
  };
  CHECK(sorted(objVertices(part)) == sorted(all));
  // What a user gets wrong, in one line.
  for (const std::string bad : {"--bbox 1,2,3", "--bbox a,b,c,d,e,f"}) {
    const Run e = run("decode " + file + " " + bad + " -o " + part);
    CAPTURE(bad);
    requireOneErrorLine(e);
    CHECK(e.out.find("--bbox") != std::string::npos);
  }
  const std::string seq = std::string(ISOZ_SOURCE_DIR) + "/tests/data/golden/moving_motion.isozs";
  const Run s = run("decode " + seq + " --frame 1 --bbox 0,0,0,4,4,4 -o " + part);
  requireOneErrorLine(s);
  CHECK(s.out.find("--bbox") != std::string::npos);
  for (const std::string& f : {file, full, part}) std::remove(f.c_str());
}

TEST_CASE("decode --max-cells refuses a stream with more octree cells, and names the option", "[cli][hostile]") {
  const std::string file = tmp("cells.isoz");
  REQUIRE(run("encode " + data("vdb/eight_ls_128.vdb") + " -q -o " + file).status == 0);
  const Run over = run("decode " + file + " --max-cells 100 -o " + tmp("cells.ply"));
  requireOneErrorLine(over);
  CHECK(over.out.find("more than 100 octree cells") != std::string::npos);
  CHECK(over.out.find("--max-cells") != std::string::npos);
  CHECK(run("decode " + file + " --max-cells 10000000 -q -o " + tmp("cells.ply")).status == 0);
  std::remove(file.c_str());
}

TEST_CASE(
    "encode and decode --threads change no byte: a multi-brick real stream encoded and decoded on 1 and 2 threads",
    "[cli]") {
  const std::string one = tmp("threads1.isoz"), two = tmp("threads2.isoz");
  const std::string in = data("volumes/head_mr_vtk_48x62x42_uint8.raw.gz") + " --iso 60 --brick-level 2 -q";
  REQUIRE(run("encode " + in + " --threads 1 -o " + one).status == 0);
  REQUIRE(run("encode " + in + " --threads 2 -o " + two).status == 0);
  const Run info = run("info --json " + one);
  REQUIRE(info.status == 0);
  CHECK(nlohmann::json::parse(info.out)["bricks"].get<int>() > 1);
  CHECK(fileBytes(one) == fileBytes(two));
  REQUIRE(run("decode " + one + " --threads 1 -q -o " + tmp("threads1.ply")).status == 0);
  REQUIRE(run("decode " + one + " --threads 2 -q -o " + tmp("threads2.ply")).status == 0);
  CHECK(fileBytes(tmp("threads1.ply")) == fileBytes(tmp("threads2.ply")));
  requireWatertightManifoldFile(tmp("threads1.ply"));
  for (const std::string& f : {one, two, tmp("threads1.ply"), tmp("threads2.ply")}) std::remove(f.c_str());
}

// -q as zstd -q: nothing on success but warnings (what was dropped must still
// be said) and errors, in every command that has it; --json, asked for, still prints.
TEST_CASE("quiet (-q) prints nothing but warnings and errors, in every command", "[cli][quiet]") {
  const std::string vol = data("volumes/head_mr_vtk_48x62x42_uint8.raw.gz");
  const std::string stream = tmp("quiet.isoz"), mesh = tmp("quiet.ply"), seq = tmp("quiet.isozs");
  REQUIRE(run("encode " + vol + " --iso 60 -q -o " + stream).status == 0);
  REQUIRE(run("decode " + stream + " -q -o " + mesh).status == 0);
  const std::string copy = tmp("quiet_copy_48x62x42_uint8.raw.gz");  // a batch needs two names
  std::filesystem::copy_file(vol, copy, std::filesystem::copy_options::overwrite_existing);
  const std::vector<std::string> commands = {
      "encode " + vol + " --iso 60 -o " + tmp("quiet2.isoz"),
      "encode --sequence " + vol + " " + vol + " --iso 60 -o " + seq,
      "encode " + vol + " " + copy + " --iso 60 -o " + tmp("quiet_batch/"),
      "decode " + stream + " -o " + tmp("quiet2.ply"),
      "decode " + stream + " --bytes 2000 -o " + tmp("quiet3.ply"),
      "decode " + seq + " --frame 1 -o " + tmp("quiet4.ply"),
      "decode " + seq + " --all -o " + tmp("quiet_frames/"),
      "decode " + stream + " " + tmp("quiet2.isoz") + " -o " + tmp("quiet_decoded/"),
      "rd " + stream + " --samples 100 --points 0 --no-vertex-samples -j 1 --csv " + tmp("quiet.csv"),
      "render " + stream + " --bytes L4,end -o " + tmp("quiet.png"),
  };
  for (const std::string& c : commands) {
    CAPTURE(c);
    const Run loud = run(c);
    REQUIRE(loud.status == 0);
    CHECK_FALSE(loud.out.empty());  // so that the quiet run below is a test
    const Run quiet = run(c + " -q");
    CHECK(quiet.status == 0);
    CHECK(quiet.out == "");
  }
  // --json is what was asked for: -q leaves it.
  const Run json = run("encode " + vol + " --iso 60 --json -q -o " + tmp("quiet2.isoz"));
  REQUIRE(json.status == 0);
  CHECK(nlohmann::json::parse(json.out)["bytes_total"].get<long>() > 0);
  // A warning stays: a salvaged decode says what it dropped under -q too.
  std::ifstream in(stream, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  bytes[bytes.size() - 3] = char(bytes[bytes.size() - 3] ^ 0x40);
  std::ofstream(tmp("quiet_bad.isoz"), std::ios::binary) << bytes;
  const Run salvaged = run("decode " + tmp("quiet_bad.isoz") + " --salvage -q -o " + tmp("quiet5.ply"));
  CHECK(salvaged.status == 0);
  CHECK(salvaged.out.find("isoz: warning: salvaged the first") != std::string::npos);
  CHECK(salvaged.out.find("decoded ") == std::string::npos);  // no summary
}

// `isoz stats --json` and `isoz-decode info --json` quote their strings with
// report::jsonQuoted: a JSON parser reads every ASCII byte (control
// characters, quote and backslash among them) and UTF-8 back as it was.
TEST_CASE("jsonQuoted: a JSON parser reads the quoted string back as itself", "[cli][json]") {
  std::string ascii;
  for (int c = 1; c < 128; ++c) ascii += char(c);
  for (const std::string& s : {std::string(), ascii, std::string("C:\\meshes\\\"bunny\".ply"),
                               std::string("h\xc3\xa9lico\xc3\xaf"
                                           "de \xe2\x80\x94 \xf0\x9f\x90\x87"),
                               ascii + ascii}) {
    const std::string quoted = isoz::report::jsonQuoted(s);
    CAPTURE(quoted);
    CHECK(nlohmann::json::parse(quoted).get<std::string>() == s);
  }
}

// Bytes that are not well-formed UTF-8 (a Latin-1 name, a stray continuation
// byte, an overlong form, a surrogate, a sequence cut short) each become
// U+FFFD, so the output always parses; well-formed UTF-8 next to them stays.
TEST_CASE("jsonQuoted: bytes that are not UTF-8 become U+FFFD, the rest stays", "[cli][json]") {
  const std::string fffd = "\xef\xbf\xbd";
  const std::pair<std::string, std::string> cases[] = {
      {"sph\xe8re", "sph" + fffd + "re"},
      {"\xff", fffd},
      {"\x80x", fffd + "x"},
      {"\xc0\xaf", fffd + fffd},                        // overlong '/'
      {"\xed\xa0\x80", fffd + fffd + fffd},             // a UTF-16 surrogate
      {"\xf4\x90\x80\x80", fffd + fffd + fffd + fffd},  // beyond U+10FFFF
      {"\xe2\x80", fffd + fffd},                        // cut short
      {"\xc3\xa9\xe8\xf0\x9f\x90\x87", "\xc3\xa9" + fffd + "\xf0\x9f\x90\x87"},
  };
  for (const auto& [in, out] : cases) {
    const std::string quoted = isoz::report::jsonQuoted(in);
    CAPTURE(quoted);
    CHECK(nlohmann::json::parse(quoted).get<std::string>() == out);
  }
}
