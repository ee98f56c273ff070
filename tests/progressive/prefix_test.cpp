// Every prefix of a stream: the surface is watertight, its signs agree with
// the full decode wherever they are known, geometry only improves, and the
// whole stream decodes to the full surface. For synthetic shapes and for the
// shipped data set (volumes, level sets, scan-converted meshes).
#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "isoz/distance.h"
#include "isoz/input.h"
#include "isoz/input/vertex_placement.h"
#include "isoz/mesh_io.h"
#include "isoz/stream_decoder.h"
#include "isoz/topology.h"
#include "progressive/progressive_support.h"
#include "support/shapes.h"

using namespace isoz;
using namespace isoz::test;

namespace {

const std::string kData = ISOZ_SHARED_DATA;

struct PrefixReport {
  std::size_t cuts = 0, withSurface = 0, signsCompared = 0, geometryCuts = 0, topologyChecks = 0;
  std::vector<std::pair<std::size_t, double>> levelEndError;  // (bytes, RMS e-4 to the full decode)
};

// The checks, at every chunk end and at `randomCuts` random byte counts
// (fixed seed): half over the whole stream, half over the octree part (where
// the topology is still changing).
PrefixReport checkAllPrefixes(const std::vector<std::uint8_t>& bytes, int randomCuts, bool measureLevels) {
  PrefixReport rep;
  const DecodedSurface full = decodeSurface(bytes.data(), bytes.size());
  REQUIRE(full.decoded.complete);
  const SignOctree& fullTree = full.decoded.octree;
  const int L = fullTree.depth();
  const std::vector<std::size_t> ends = chunkEnds(bytes);
  const ParsedStream parsed = parseStream(bytes.data(), bytes.size());
  const std::size_t octreeEnd = ends[std::size_t(L) - 1];

  std::vector<std::size_t> cuts(ends.begin(), ends.end());
  std::mt19937 rng(20030727);
  std::uniform_int_distribution<std::size_t> anywhere(parsed.headerBytes, bytes.size());
  std::uniform_int_distribution<std::size_t> inOctree(parsed.headerBytes, octreeEnd);
  for (int i = 0; i < randomCuts; ++i) cuts.push_back(i % 2 ? anywhere(rng) : inOctree(rng));
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());

  const auto points = signSamplePoints(fullTree, 1500, 11);
  std::vector<int> fullSign;
  for (const auto& p : points) fullSign.push_back(fullTree.pointSign(p[0], p[1], p[2]));
  for (int s : fullSign) REQUIRE(s >= 0);  // a complete octree knows every sign

  DistanceOptions dopt;
  dopt.samples = 4000;
  dopt.vertexSamples = false;
  dopt.dropDegenerateFaces = true;

  StreamDecoder decoder;
  std::size_t fed = 0, meshingsChecked = 0;
  double previousError = -1;
  for (std::size_t ci = 0; ci < cuts.size(); ++ci) {
    const std::size_t k = cuts[ci];
    INFO("prefix of " << k << " of " << bytes.size() << " bytes");
    decoder.append(bytes.data() + fed, k - fed);
    fed = k;
    const DecodedSurface& s = decoder.current();
    ++rep.cuts;
    // Watertight: no boundary edge, no edge with more than two faces (the
    // requirement; decodeSurface also splits the vertices where coarse cells
    // join several sheets, which makes every prefix manifold too). Only
    // positions change while the decoder keeps its connectivity, so the
    // topology is counted again only when it remeshed.
    if (decoder.meshings() != meshingsChecked) {
      meshingsChecked = decoder.meshings();
      const MeshTopology t = computeTopology(s.mesh);
      CHECK(t.boundaryEdges == 0);
      CHECK(t.nonmanifoldEdges == 0);
      CHECK(t.degenerateFaces == 0);
      CHECK(t.manifold);
      ++rep.topologyChecks;
    }
    rep.withSurface += s.mesh.faceCount() > 0;
    // Signs: wherever the prefix knows one, it is the full decode's.
    std::size_t wrong = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const int sign = s.decoded.octree.pointSign(points[i][0], points[i][1], points[i][2]);
      if (sign < 0) continue;
      ++rep.signsCompared;
      wrong += sign != fullSign[i];
    }
    CHECK(wrong == 0);
    // The streaming decoder gives what a one-shot decode of the prefix gives.
    if (ci % 9 == 0 || k == bytes.size()) {
      DecodeOptions opt;
      opt.maxBytes = k;
      const DecodedSurface once = decodeSurface(bytes.data(), bytes.size(), opt);
      CHECK(sameMesh(once.mesh, s.mesh));
      CHECK(once.decoded.octree == s.decoded.octree);
    }
    // Geometry phase: each vertex's error to its final position never grows
    // (a residual that arrives puts a frame coordinate at its final value;
    // the frame is orthonormal), so neither does the mean.
    if (s.decoded.levelsComplete == L) {
      const double e = meanSquaredError(s.decoded.vertexPositions, full.decoded.vertexPositions);
      if (previousError >= 0) CHECK(e <= previousError + 1e-12);
      previousError = e;
      ++rep.geometryCuts;
    }
    // Distortion against the full decode at each octree level end.
    if (measureLevels && s.mesh.faceCount() > 0 && std::find(ends.begin(), ends.begin() + L, k) != ends.begin() + L) {
      const DistanceReport r = surfaceDistance(s.mesh, full.mesh, dopt);
      rep.levelEndError.emplace_back(k, r.symmetric.rms_e4);
    }
  }
  // The whole stream, fed piecewise, is the full decode.
  REQUIRE(cuts.back() == bytes.size());
  CHECK(decoder.complete());
  CHECK(sameMesh(decoder.current().mesh, full.mesh));
  CHECK(previousError == 0);
  CHECK(computeTopology(full.mesh).watertight);
  return rep;
}

// The octree phase improves the surface on average: the distortion at level
// ends falls from the first to the last, and later levels are better than
// earlier ones in most pairs.
void checkLevelTrend(const PrefixReport& rep) {
  const auto& e = rep.levelEndError;
  if (e.size() < 3) return;
  CHECK(e.back().second < e.front().second);
  std::size_t pairs = 0, better = 0;
  for (std::size_t i = 0; i < e.size(); ++i)
    for (std::size_t j = i + 1; j < e.size(); ++j) ++pairs, better += e[j].second <= e[i].second;
  CHECK(double(better) >= 0.8 * double(pairs));
}

struct Encoded {
  std::vector<std::uint8_t> bytes;
  int levels = 0;
  std::size_t faces = 0;
};

Encoded encodeFile(const std::string& path, const InputOptions& opt) {
  const InputGrid in = loadInput(path, opt);
  const BuiltOctree built = buildOctree(in);
  const std::vector<Vec3> positions =
      placeVertices(in, built.octree, surfaceVertices(built.octree), defaultPlacement(in));
  Encoded e;
  e.bytes = encodeStream(built.octree, built.header, {}, nullptr, &positions);
  e.levels = built.octree.depth();
  e.faces = positions.size();  // about one face per vertex on a closed DC mesh
  return e;
}

void checkShipped(const std::string& relative, const InputOptions& opt, const std::string& referenceMesh = "") {
  // (The level trend costs a Metro distance per level: measured on the models
  // below 100k faces, which are most of them.)
  const std::string path = kData + "/" + relative;
  if (!std::filesystem::exists(path)) {
    WARN("skipped: " << path << " is not there");
    return;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const Encoded e = encodeFile(path, opt);
  const PrefixReport rep = checkAllPrefixes(e.bytes, 50, e.faces < 100000);
  CHECK(rep.withSurface > 0);
  CHECK(rep.signsCompared > 0);
  checkLevelTrend(rep);
  // The distortion of the last prefix is the full decode's.
  if (!referenceMesh.empty()) {
    const PolygonMesh ref = readMesh(kData + "/" + referenceMesh);
    const DecodedSurface full = decodeSurface(e.bytes.data(), e.bytes.size());
    DecodeOptions opt2;
    opt2.maxBytes = e.bytes.size();
    const DecodedSurface last = decodeSurface(e.bytes.data(), e.bytes.size(), opt2);
    DistanceOptions d;
    d.samples = 5000;
    const DistanceReport a = surfaceDistance(last.mesh, ref, d), b = surfaceDistance(full.mesh, ref, d);
    CHECK(a.symmetric.rms_e4 == b.symmetric.rms_e4);
    CHECK(a.symmetric.max_e4 == b.symmetric.max_e4);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%-42s %2d levels %7zu bytes %7zu faces %3zu prefixes (%zu meshes) %6.2f s\n", relative.c_str(), e.levels,
              e.bytes.size(), e.faces, rep.cuts, rep.topologyChecks, seconds);
}

InputOptions resolution(int r) {
  InputOptions o;
  o.resolution = r;
  return o;
}

InputOptions iso(double v) {
  InputOptions o;
  o.iso = v;
  return o;
}

}  // namespace

TEST_CASE("every prefix of synthetic shapes is watertight and agrees with the full decode", "[prefix]") {
  SECTION("sphere") {
    checkLevelTrend(checkAllPrefixes(syntheticStream(6, sphere(31.3, 32.6, 30.2, 20.5)).bytes, 50, true));
  }
  SECTION("torus") {
    checkLevelTrend(checkAllPrefixes(syntheticStream(6, torus(32, 32, 32, 17, 6.5)).bytes, 50, true));
  }
  SECTION("nested shells") { checkAllPrefixes(syntheticStream(6, nestedShells(32, 6, 13, 22)).bytes, 50, false); }
  SECTION("gyroid, paper contexts") {
    checkAllPrefixes(syntheticStream(6, gyroid(32, 27, 14), ContextScheme::Paper).bytes, 50, false);
  }
  SECTION("boxes without geometry") {
    checkAllPrefixes(syntheticStream(5, box(3, 5, 4, 20, 11, 27), ContextScheme::Isoz, false).bytes, 50, false);
  }
  SECTION("random signs") { checkAllPrefixes(syntheticStream(4, randomSigns(3, 0.5, 16)).bytes, 50, false); }
}

// One test case per model, so that ctest runs them in parallel.
TEST_CASE("prefixes of vdb/cube.vdb", "[prefix][shipped]") { checkShipped("vdb/cube.vdb", {}); }
TEST_CASE("prefixes of vdb/sphere.vdb", "[prefix][shipped]") { checkShipped("vdb/sphere.vdb", {}); }
TEST_CASE("prefixes of vdb/eight_ls_128.vdb", "[prefix][shipped]") { checkShipped("vdb/eight_ls_128.vdb", {}); }
TEST_CASE("prefixes of vdb/armadillo_ls_256.vdb", "[prefix][shipped]") { checkShipped("vdb/armadillo_ls_256.vdb", {}); }
TEST_CASE("prefixes of vdb/bunny_watertight_ls_256.vdb", "[prefix][shipped]") {
  checkShipped("vdb/bunny_watertight_ls_256.vdb", {});
}
TEST_CASE("prefixes of the head MR volume at iso 60", "[prefix][shipped]") {
  checkShipped("volumes/head_mr_vtk_48x62x42_uint8.raw.gz", iso(60));
}
TEST_CASE("prefixes of meshes/sphere_162v.off at 96", "[prefix][shipped]") {
  checkShipped("meshes/sphere_162v.off", resolution(96), "meshes/sphere_162v.off");
}
TEST_CASE("prefixes of meshes/eight.off at 96", "[prefix][shipped]") {
  checkShipped("meshes/eight.off", resolution(96), "meshes/eight.off");
}
TEST_CASE("prefixes of meshes/triceratops.off at 96", "[prefix][shipped]") {
  checkShipped("meshes/triceratops.off", resolution(96), "meshes/triceratops.off");
}

// The rest of the shipped data: every mesh at a small resolution, every
// volume at an iso value its source suggests (or one inside its material).
TEST_CASE("prefixes of the other shipped meshes at 48", "[prefix][shipped]") {
  for (const char* m : {"meshes/armadillo_26k.off.gz", "meshes/bun_zipper.ply.gz", "meshes/bunny_watertight_30k.obj.gz",
                        "meshes/dragon_10k.obj", "meshes/dragon_vrip.ply.gz", "meshes/fandisk.off",
                        "meshes/feline_5k.obj", "meshes/happy_buddha_10k.obj", "meshes/horse.ply.gz"}) {
    CAPTURE(m);
    checkShipped(m, resolution(48));
  }
}

TEST_CASE("prefixes of the small shipped volumes", "[prefix][shipped]") {
  const std::pair<const char*, double> volumes[] = {
      {"volumes/headsq_quarter_64x64x93_int16le.raw.gz", 500},  // VTK's skin iso value
      {"volumes/skull_cgal_64x64x64_float32le.raw.gz", 2.9},    // CGAL's example iso value
      {"volumes/hydrogen_orbital_64x64x64_float32le.raw.gz", 0.1},
      {"volumes/iron_protein_68x68x68_uint8.raw.gz", 60},
      {"volumes/neghip_66x66x66_uint8.raw.gz", 60},
      {"volumes/mri_avg152t1_91x109x91_uint8.raw.gz", 80},
      {"volumes/mri_t1_head_itk_128x128x62_int16le.raw.gz", 100},
  };
  for (const auto& [file, value] : volumes) {
    CAPTURE(file, value);
    checkShipped(file, iso(value));
  }
}

// One test case each, so that ctest runs them side by side.
TEST_CASE("prefixes of volumes/bonsai at iso 60", "[prefix][shipped][large]") {
  checkShipped("volumes/bonsai_256x256x256_uint8.raw.gz", iso(60));
}
TEST_CASE("prefixes of volumes/engine at iso 50", "[prefix][shipped][large]") {
  checkShipped("volumes/engine_256x256x128_uint8.raw.gz", iso(50));
}
TEST_CASE("prefixes of volumes/stent at iso 1200", "[prefix][shipped][large]") {
  checkShipped("volumes/stent_128x128x256_int16le.raw.gz", iso(1200));
}
TEST_CASE("prefixes of volumes/lidc2_chest_ct at iso 80", "[prefix][shipped][large]") {
  checkShipped("volumes/lidc2_chest_ct_256x256x133_uint8.raw.gz", iso(80));
}
TEST_CASE("prefixes of volumes/embryo at iso 60", "[prefix][shipped][large]") {
  checkShipped("volumes/embryo_256x256x256_uint8.raw.gz", iso(60));
}
TEST_CASE("prefixes of volumes/frog_tissue_labels at label 1 and above", "[prefix][shipped][large]") {
  checkShipped("volumes/frog_tissue_labels_500x470x136_uint8.raw.gz", iso(1));
}
TEST_CASE("prefixes of volumes/liver_labels at the liver's label 127", "[prefix][shipped][large]") {
  checkShipped("volumes/liver_labels_cgal_438x353x165_uint8.raw.gz", iso(127));
}
