// isoz rd and isoz render as a user meets them: the real binary, real files.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "isoz/render/render.h"

#include "support/analytic_sphere.h"
#include "support/run_cli.h"
#include "support/shared_data.h"

namespace {

using isoz::test::Run;
Run run(const std::string& args) { return isoz::test::runIsoz(args); }

std::string data(const std::string& rel) { return isoz::test::sharedDataPath(rel); }
std::string tmp(const std::string& name) {
  return isoz::test::scratchPath("isoz_progressive_test_" + std::to_string(::getpid()) + "_" + name);
}

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, sep)) out.push_back(item);
  return out;
}

}  // namespace

TEST_CASE("isoz rd writes the r/d CSV and SVG of a stream", "[cli][rd]") {
  const std::string file = tmp("head.isoz"), csv = tmp("rd.csv"), svg = tmp("rd.svg"), mesh = tmp("head.ply");
  Run enc = run("encode " + data("volumes/head_mr_vtk_48x62x42_uint8.raw.gz") + " --iso 60 -q -o " + file);
  CAPTURE(enc.out);
  REQUIRE(enc.status == 0);

  // Against the full decode: the curve ends at zero distortion.
  Run rd = run("rd " + file + " --csv " + csv + " --plot " + svg + " --samples 3000 --points 4");
  CAPTURE(rd.out);
  REQUIRE(rd.status == 0);
  CHECK(rd.out.find("L5 end") != std::string::npos);
  std::istringstream in(slurp(csv));
  std::string line;
  std::getline(in, line);
  CHECK(line.rfind("bytes,fraction,levels_complete,vertices_with_geometry,rms_e4,max_e4,vertices,faces", 0) == 0);
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) rows.push_back(split(line, ','));
  REQUIRE(rows.size() > 20);
  const auto& last = rows.back();
  CHECK(std::stod(last[1]) == 1.0);
  CHECK(std::stod(last[4]) < 1e-6);  // rms_e4
  CHECK(std::stod(rows.front()[4]) > std::stod(last[4]));
  for (std::size_t i = 1; i < rows.size(); ++i) CHECK(std::stoul(rows[i][0]) > std::stoul(rows[i - 1][0]));
  const std::string plot = slurp(svg);
  CHECK(plot.find("</svg>") != std::string::npos);
  CHECK(plot.find("bytes received (log scale)") != std::string::npos);

  // Against a reference mesh file.
  // Triangulated when written, along the same shorter diagonals that the
  // distance takes (in double precision, before the float rounding), so the
  // two surfaces differ by the rounding only.
  REQUIRE(run("decode " + file + " -o " + mesh + " --triangulate -q").status == 0);
  std::remove(csv.c_str());
  Run rd2 = run("rd " + file + " --reference " + mesh + " --csv " + csv + " --samples 2000 --points 1 -q");
  CAPTURE(rd2.out);
  CHECK(rd2.status == 0);
  CHECK(rd2.out.empty());
  {
    // The reference is the full decode itself, written as float32 PLY: every
    // vertex is at most the float rounding away from it, |x| 2^-24 per
    // coordinate, sqrt(3) max|x| 2^-24 in all, and so is every point of a
    // triangle (a convex combination): the whole stream's rms and max are
    // within that, relative to the diagonal.
    std::istringstream in2(slurp(csv));
    std::getline(in2, line);
    CHECK(line.rfind("bytes,fraction,levels_complete,vertices_with_geometry,rms_e4,max_e4,vertices,faces", 0) == 0);
    std::vector<std::vector<std::string>> rows2;
    while (std::getline(in2, line)) rows2.push_back(split(line, ','));
    REQUIRE(rows2.size() > 5);
    Run st = run("stats --json " + mesh);
    REQUIRE(st.status == 0);
    const nlohmann::json js = nlohmann::json::parse(st.out);
    double maxAbs = 0;
    for (const char* key : {"min", "max"})
      for (const auto& v : js["bbox"][key]) maxAbs = std::max(maxAbs, std::fabs(v.get<double>()));
    const double diagonal = js["bbox"]["diagonal"].get<double>();
    const double roundingE4 = 1e4 * std::sqrt(3.0) * maxAbs * std::ldexp(1.0, -24) / diagonal;
    const auto& end = rows2.back();
    CHECK(std::stod(end[1]) == 1.0);
    CHECK(std::stod(end[4]) <= roundingE4);                 // rms_e4
    CHECK(std::stod(end[5]) <= roundingE4);                 // max_e4
    CHECK(std::stod(rows2.front()[4]) > 100 * roundingE4);  // the first prefix is far from it
    for (std::size_t i = 0; i < rows2.size(); ++i) {
      CAPTURE(i);
      CHECK(std::stod(rows2[i][4]) <= std::stod(rows2[i][5]));  // rms <= max
      if (i) CHECK(std::stoul(rows2[i][0]) > std::stoul(rows2[i - 1][0]));
    }
  }

  // Against an independent reference: the mesh a level set was made from
  // (vdb/eight_ls_128.vdb is meshes/eight.off scan-converted). The curve
  // falls from the first prefix to the whole stream, and the whole stream's
  // point is what `isoz distance` measures between the decoded mesh and the
  // input, to the sampling noise.
  {
    const std::string eight = tmp("eight.isoz"), eightMesh = tmp("eight.ply"), eightCsv = tmp("eight.csv");
    REQUIRE(run("encode " + data("vdb/eight_ls_128.vdb") + " -q -o " + eight).status == 0);
    Run r = run("rd " + eight + " --reference " + data("meshes/eight.off") + " --csv " + eightCsv +
                " --samples 20000 --points 1 -q");
    CAPTURE(r.out);
    REQUIRE(r.status == 0);
    std::istringstream in3(slurp(eightCsv));
    std::getline(in3, line);
    std::vector<std::vector<std::string>> rows3;
    while (std::getline(in3, line)) rows3.push_back(split(line, ','));
    REQUIRE(rows3.size() > 5);
    const double endRms = std::stod(rows3.back()[4]);
    CHECK(std::stod(rows3.back()[1]) == 1.0);
    CHECK(endRms > 0);  // lossy, measured against the input
    CHECK(std::stod(rows3.front()[4]) > 5 * endRms);
    REQUIRE(run("decode " + eight + " --triangulate -q -o " + eightMesh).status == 0);
    Run d = run("distance " + eightMesh + " " + data("meshes/eight.off") + " --json --samples 20000");
    REQUIRE(d.status == 0);
    const double distanceRms = nlohmann::json::parse(d.out)["rms_e4"].get<double>();
    CAPTURE(endRms, distanceRms);
    CHECK(endRms == Approx(distanceRms).epsilon(0.1));
    for (const std::string& f : {eight, eightMesh, eightCsv}) std::remove(f.c_str());
  }

  // Against an analytic reference (support/analytic_sphere.h): a float32
  // volume of a sphere's exact distance, the curve measured against a fine UV
  // sphere inscribed in it. The whole stream's RMS is within the derived
  // bound: a decoded vertex's (placement + quantisation RMS at --error E),
  // plus how far a point of a decoded triangle can sit inside the sphere (its
  // vertices are in neighbouring cells, so its edges are at most 3 voxels and
  // its circumradius sqrt(3): a cap sqrt(3)^2 / (2 (r - 1)) deep), plus the
  // reference's own gap to the sphere; relative to the reference's diagonal.
  {
    const isoz::test::AnalyticSphere sphere;
    const int rings = 128;
    const double e = 0.0125;
    const std::string raw = tmp(sphere.fileName()), stream = tmp("sphere.isoz"), ref = tmp("sphere_ref.off"),
                      sphereCsv = tmp("sphere.csv");
    sphere.writeRaw(raw);
    isoz::test::writeUvSphereOff(sphere, ref, rings);
    REQUIRE(run("encode " + raw + " --iso 0 --error 0.0125 -q -o " + stream).status == 0);
    Run r = run("rd " + stream + " --reference " + ref + " --csv " + sphereCsv + " --samples 20000 --points 4 -q");
    CAPTURE(r.out);
    REQUIRE(r.status == 0);
    std::istringstream in4(slurp(sphereCsv));
    std::getline(in4, line);
    std::vector<std::vector<std::string>> rows4;
    while (std::getline(in4, line)) rows4.push_back(split(line, ','));
    REQUIRE(rows4.size() > 5);
    REQUIRE(std::stod(rows4.back()[1]) == 1.0);
    const double diagonal = 2 * sphere.r * std::sqrt(3.0);  // the reference's bounding box
    const double bound = sphere.placementBound() + sphere.quantisationRms(e) + 3 / (2 * (sphere.r - 1)) +
                         isoz::test::inscribedGap(sphere, rings) + sphere.rounding();
    const double endRms = std::stod(rows4.back()[4]) * 1e-4 * diagonal;
    CAPTURE(endRms, bound);
    CHECK(endRms <= bound);
    CHECK(endRms > 0);
    CHECK(std::stod(rows4.front()[4]) * 1e-4 * diagonal > 2 * bound);  // the first prefix is far from it
    for (const std::string& f : {raw, stream, ref, sphereCsv}) std::remove(f.c_str());
  }

  // Usage errors say what to do.
  Run none = run("rd " + file);
  CHECK(none.status != 0);
  CHECK(none.out.find("--csv") != std::string::npos);
  Run help = run("rd --help");
  CHECK(help.out.find("1e-4") != std::string::npos);
  CHECK(help.out.find("Example") != std::string::npos);
  for (const std::string& f : {file, csv, svg, mesh}) std::remove(f.c_str());
}

TEST_CASE("isoz render draws the stages side by side in a PNG", "[cli][render]") {
  const std::string file = tmp("head2.isoz"), png = tmp("stages.png");
  REQUIRE(run("encode " + data("volumes/head_mr_vtk_48x62x42_uint8.raw.gz") + " --iso 60 -q -o " + file).status == 0);
  Run r = run("render " + file + " --bytes 400,L4,50%,end -o " + png +
              " --size 120x100 --view 45,30 --up z --samples 2000");
  CAPTURE(r.out);
  REQUIRE(r.status == 0);
  CHECK(r.out.find("RMS 0.00") != std::string::npos);  // the last stage is the full decode
  const std::string bytes = slurp(png);
  const isoz::render::Image img =
      isoz::render::decodePng(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  CHECK(img.width == 10 + 4 * (120 + 10));
  CHECK(img.height == 52 + 100 + 58 + 10);
  // Every panel has some surface in it (not only background).
  for (int p = 0; p < 4; ++p) {
    std::size_t ink = 0;
    for (int y = 52; y < 152; ++y)
      for (int x = 10 + p * 130; x < 10 + p * 130 + 120; ++x) ink += img.at(x, y) != isoz::render::Rgb{255, 255, 255};
    CHECK(ink > 100);
  }
  Run bad = run("render " + file + " --bytes L99 -o " + png);
  CHECK(bad.status != 0);
  CHECK(bad.out.find("L0..L") != std::string::npos);
  Run badSize = run("render " + file + " -o " + png + " --size 12");
  CHECK(badSize.status != 0);
  CHECK(badSize.out.find("WIDTHxHEIGHT") != std::string::npos);
  std::remove(file.c_str());
  std::remove(png.c_str());
}
