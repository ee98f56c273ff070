// The winding-number sign pass against the meshToVolume it follows
// (docs/USAGE.md, "Meshes of any quality"): on an open scan at a resolution, the
// time of OpenVDB's unsigned band, of the tree build and of the sign pass,
// and the winding-number queries per second. Also meshToLevelSet's time, the
// closed-mesh path, for reference.
//   isoz_bench_winding dragon_vrip.ply.gz --resolution 1024 --threads 2
#include <tbb/global_control.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <iostream>
#include <memory>

#include "bench_common.h"
#include "isoz/input/mesh_classify.h"
#include "isoz/input/mesh_input.h"
#include "isoz/input/winding_sign.h"

using namespace isoz;

int main(int argc, char** argv) {
  CLI::App app{"Time of the winding-number sign pass against meshToVolume's unsigned band"};
  std::string path;
  int resolution = 1024, threads = 2;
  bool levelSet = false;
  app.add_option("input", path, "Mesh file")->required();
  app.add_option("--resolution", resolution, "Voxels along the longest side")->capture_default_str();
  app.add_option("--threads", threads, "TBB threads")->capture_default_str();
  app.add_flag("--level-set", levelSet, "Also time meshToLevelSet (the closed-mesh path)");
  CLI11_PARSE(app, argc, argv);
  tbb::global_control control(tbb::global_control::max_allowed_parallelism, std::size_t(threads));

  const input::TriangleSoup soup = input::readMeshFile(path);
  std::vector<std::array<float, 3>> points(soup.points.size());
  std::vector<std::array<std::uint32_t, 3>> tris(soup.triangles.size());
  for (std::size_t i = 0; i < points.size(); ++i) points[i] = {soup.points[i][0], soup.points[i][1], soup.points[i][2]};
  for (std::size_t i = 0; i < tris.size(); ++i)
    tris[i] = {soup.triangles[i][0], soup.triangles[i][1], soup.triangles[i][2]};

  bench::Stopwatch t;
  std::vector<std::array<std::uint32_t, 2>> boundary;
  const input::MeshClass cls = input::classifyMesh(points, tris, &boundary);
  const double classifySeconds = t.seconds();

  const openvdb::math::Transform::Ptr xform = input::meshTransform(soup, resolution);
  t.restart();
  const openvdb::FloatGrid::Ptr band = input::soupToUnsignedBand(soup, *xform, 3.0f);
  const double bandSeconds = t.seconds();

  t.restart();
  std::vector<std::array<float, 3>> indexPoints(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const openvdb::Vec3d q = xform->worldToIndex(openvdb::Vec3d(points[i][0], points[i][1], points[i][2]));
    indexPoints[i] = {float(q[0]), float(q[1]), float(q[2])};
  }
  std::vector<std::array<input::WindingNumber::Vec3, 2>> rims(boundary.size());
  for (std::size_t e = 0; e < boundary.size(); ++e)
    for (int k = 0; k < 2; ++k) {
      const auto& p = indexPoints[boundary[e][k]];
      rims[e][k] = {p[0], p[1], p[2]};
    }
  const input::WindingNumber winding(indexPoints, tris);
  const double treeSeconds = t.seconds();

  t.restart();
  input::WindingSignStats stats;
  const openvdb::FloatGrid::Ptr grid = input::signByWindingNumber(*band, winding, rims, &stats);
  const double signSeconds = t.seconds();
  if (!grid) std::cerr << "the sign pass went over its budget (the encoder encodes a shell then)\n";

  double levelSetSeconds = 0;
  if (levelSet) {
    t.restart();
    input::soupToLevelSet(soup, resolution);
    levelSetSeconds = t.seconds();
  }
  nlohmann::json j;
  j["input"] = path;
  j["resolution"] = resolution;
  j["threads"] = threads;
  j["triangles"] = tris.size();
  j["class"] = cls.describe();
  j["seconds"] = {{"classify", classifySeconds},
                  {"unsigned_band", bandSeconds},
                  {"tree", treeSeconds},
                  {"sign", signSeconds},
                  {"level_set", levelSetSeconds}};
  j["band_voxels"] = stats.bandVoxels;
  j["queries"] = stats.queries;
  j["queries_per_second"] = double(stats.queries) / signSeconds;
  j["cap_voxels"] = stats.capVoxels;
  j["terms"] = stats.work;  // far-field nodes and exact triangles summed
  j["terms_per_band_voxel"] = double(stats.work) / double(std::max<std::size_t>(1, stats.bandVoxels));
  j["over_budget"] = stats.overBudget;
  j["island_voxels"] = stats.islandVoxels;
  j["sign_over_band"] = (treeSeconds + signSeconds) / bandSeconds;
  std::cout << j.dump(2) << "\n";
  return 0;
}
