// Every prefix of a stream: the surface is watertight, its signs agree with
// the encoded (source) octree wherever they are known, geometry only improves,
// and the whole stream decodes to the source octree and to the encoder's
// positions within the quantisation bound. For synthetic shapes and for the
// shipped data set (volumes, level sets, scan-converted meshes).
#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>

#include <openvdb/tools/VolumeToMesh.h>
#include "isoz/distance.h"
#include "isoz/input.h"
#include "isoz/input/vertex_placement.h"
#include "isoz/mesh_io.h"
#include "isoz/stream_decoder.h"
#include "isoz/topology.h"
#include "progressive/progressive_support.h"
#include "progressive/source_distance.h"
#include "support/quantisation_bound.h"
#include "support/shapes.h"
#include "support/shared_data.h"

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
PrefixReport checkAllPrefixes(const isoz::test::TestStream& t, int randomCuts, bool measureLevels) {
  PrefixReport rep;
  const std::vector<std::uint8_t>& bytes = t.bytes;
  const DecodedSurface full = decodeSurface(bytes.data(), bytes.size());
  REQUIRE(full.decoded.complete);
  // Round trip: the whole stream is the octree that was encoded, and the
  // encoder's positions within the quantisation bound.
  REQUIRE(full.decoded.octree == t.octree);
  if (!t.positions.empty()) {
    REQUIRE(full.decoded.vertexPositions.size() == t.positions.size());
    const double bound = quantisationBound(t);
    double worst = 0;
    for (std::size_t i = 0; i < t.positions.size(); ++i) {
      double d2 = 0;
      for (int k = 0; k < 3; ++k)
        d2 += (full.decoded.vertexPositions[i][k] - t.positions[i][k]) *
              (full.decoded.vertexPositions[i][k] - t.positions[i][k]);
      worst = std::max(worst, std::sqrt(d2));
    }
    CHECK(worst <= bound);
  }
  const SignOctree& fullTree = t.octree;  // the source, not the decoder's own decode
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
  std::size_t fed = 0;
  PolygonMesh lastChecked;
  bool haveChecked = false;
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
    // join several sheets, which makes every prefix manifold too). The edges
    // are counted at every prefix tested (countEdges: closed, oriented); the
    // full topology (OpenMesh: manifold vertices, degenerate faces) whenever
    // the connectivity differs from the last one so checked, compared here
    // whole rather than trusting the decoder's remeshing counter.
    {
      const EdgeCount edges = countEdges(s.mesh);
      CHECK(edges.boundary == 0);
      CHECK(edges.repeated == 0);
      CHECK(edges.faceRepeats == 0);
      if (!haveChecked || !sameConnectivity(s.mesh, lastChecked)) {
        const MeshTopology topo = computeTopology(s.mesh);
        CHECK(topo.boundaryEdges == 0);
        CHECK(topo.nonmanifoldEdges == 0);
        CHECK(topo.degenerateFaces == 0);
        CHECK(topo.manifold);
        CHECK((s.mesh.faceCount() == 0 || topo.watertight));
        lastChecked = s.mesh;
        haveChecked = true;
        ++rep.topologyChecks;
      }
    }
    rep.withSurface += s.mesh.faceCount() > 0;
    // Signs: wherever the prefix knows one, it is the source octree's.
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
  // A trend needs three level ends with a surface: fewer is a case that
  // cannot show one, said instead of passed.
  INFO("level ends with a surface: " << e.size());
  REQUIRE(e.size() >= 3);
  CHECK(e.back().second < e.front().second);
  std::size_t pairs = 0, better = 0;
  for (std::size_t i = 0; i < e.size(); ++i)
    for (std::size_t j = i + 1; j < e.size(); ++j) ++pairs, better += e[j].second <= e[i].second;
  CHECK(double(better) >= 0.8 * double(pairs));
}

double longestEdge(const PolygonMesh& mesh) {
  const PolygonMesh tri = triangulated(mesh);
  double l = 0;
  for (std::size_t f = 0; f < tri.faceCount(); ++f)
    for (int k = 0; k < 3; ++k) {
      const Vec3 &a = tri.positions[tri.face(f)[k]], &b = tri.positions[tri.face(f)[(k + 1) % 3]];
      l = std::max(l, std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]));
    }
  return l;
}

struct Encoded : isoz::test::TestStream {
  int levels = 0;
  std::size_t faces = 0;
};

Encoded encodeFile(const std::string& path, const InputOptions& opt) {
  const InputGrid in = loadInput(path, opt);
  BuiltOctree built = buildOctree(in);
  Encoded e;
  e.positions = placeVertices(in, built.octree, surfaceVertices(built.octree), defaultPlacement(in));
  e.bytes = encodeStream(built.octree, built.header, {}, nullptr, &e.positions);
  const std::vector<std::uint8_t> plain = encodeStream(built.octree, built.header);
  e.predicted = decodeStream(plain.data(), plain.size()).vertexPositions;
  e.levels = built.octree.depth();
  e.faces = e.positions.size();  // about one face per vertex on a closed DC mesh
  e.octree = std::move(built.octree);
  return e;
}

void checkShipped(const std::string& relative, const InputOptions& opt, const std::string& referenceMesh = "") {
  // (The level trend costs a Metro distance per level: measured on the models
  // below 100k faces, which are most of them.)
  const std::string path = sharedData(relative);  // fails the test case when the file is missing
  const auto t0 = std::chrono::steady_clock::now();
  const Encoded e = encodeFile(path, opt);
  const PrefixReport rep = checkAllPrefixes(e, 50, e.faces < 100000);
  CHECK(rep.withSurface > 0);
  CHECK(rep.signsCompared > 0);
  if (e.faces < 100000) checkLevelTrend(rep);  // measured only there (above)
  // The decoded mesh against the original mesh it was scan-converted from,
  // both ways (source_distance.h: within the placement error plus the
  // quantisation error, largest and RMS). The placement error itself has a
  // loose absolute bound: meshToLevelSet samples the exact distance to the
  // original (with its inside/outside sign), so every cell with a sign change
  // contains a point of the original surface, and the placed vertex (kept in
  // its cell) is within sqrt(3) h of it; a point of a triangle is within
  // l / sqrt(3) of one of its vertices (l: longest edge; the distance is
  // 1-Lipschitz). (Not the other way: features thinner than a voxel vanish.)
  if (!referenceMesh.empty()) {
    const PolygonMesh ref = readMesh(sharedData(referenceMesh));
    const DecodedSurface full = decodeSurface(e.bytes.data(), e.bytes.size());
    const SourceDistance s = checkAgainstSource(relative, e.bytes, full, e.positions, ref);
    CHECK(s.unquantised.aToB.max <= std::sqrt(3.0) * s.h + longestEdge(full.mesh) / std::sqrt(3.0));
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
  SECTION("sphere") { checkLevelTrend(checkAllPrefixes(syntheticStream(6, sphere(31.3, 32.6, 30.2, 20.5)), 50, true)); }
  SECTION("torus") { checkLevelTrend(checkAllPrefixes(syntheticStream(6, torus(32, 32, 32, 17, 6.5)), 50, true)); }
  SECTION("nested shells") { checkAllPrefixes(syntheticStream(6, nestedShells(32, 6, 13, 22)), 50, false); }
  SECTION("gyroid, paper contexts") {
    checkAllPrefixes(syntheticStream(6, gyroid(32, 27, 14), ContextScheme::Paper), 50, false);
  }
  SECTION("boxes without geometry") {
    checkAllPrefixes(syntheticStream(5, box(3, 5, 4, 20, 11, 27), ContextScheme::Isoz, false), 50, false);
  }
  SECTION("random signs") { checkAllPrefixes(syntheticStream(4, randomSigns(3, 0.5, 16)), 50, false); }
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

// Small cases of what the sanitizer stage leaves out of the cases above
// (tests/sanitize.sh): a gzipped PLY with holes, an OBJ, an open mesh (a cube
// without its top: the scan conversion closes it), and an int16 volume, at a
// resolution small enough for AddressSanitizer.
TEST_CASE("prefixes of a gzipped PLY with holes, an OBJ, an open mesh and an int16 volume, small",
          "[prefix][shipped][small]") {
  checkShipped("meshes/bun_zipper.ply.gz", resolution(24));
  checkShipped("meshes/feline_5k.obj", resolution(24));
  const std::string open = (std::filesystem::temp_directory_path() / "isoz_prefix_open_cube.off").string();
  {
    std::FILE* f = std::fopen(open.c_str(), "w");
    REQUIRE(f);
    std::fputs(
        "OFF\n8 10 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
        "3 0 2 1\n3 0 3 2\n3 0 1 5\n3 0 5 4\n3 1 2 6\n3 1 6 5\n3 2 3 7\n3 2 7 6\n3 3 0 4\n3 3 4 7\n",
        f);
    std::fclose(f);
  }
  const Encoded e = encodeFile(open, resolution(16));
  const PrefixReport rep = checkAllPrefixes(e, 20, false);
  CHECK(rep.withSurface > 0);
  std::remove(open.c_str());
  // The int16 volume at a dozen cuts only (its 32k faces are the slow part).
  const Encoded v = encodeFile(sharedData("volumes/headsq_quarter_64x64x93_int16le.raw.gz"), iso(500));
  CHECK(checkAllPrefixes(v, 6, false).withSurface > 0);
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

// The random cuts above sample the prefixes; here every single byte of one
// small real stream (a few KB, so it stays within seconds): each prefix is a
// watertight 2-manifold whose known signs are the source octree's.
TEST_CASE("every byte of a small real stream decodes to a watertight surface", "[prefix][shipped][bytes]") {
  const Encoded e = encodeFile(sharedData("meshes/eight.off"), resolution(32));
  const std::vector<std::uint8_t>& bytes = e.bytes;
  CAPTURE(bytes.size());
  REQUIRE(bytes.size() < 8000);
  const std::size_t headerBytes = parseStream(bytes.data(), bytes.size()).headerBytes;
  const auto points = signSamplePoints(e.octree, 300, 3);
  StreamDecoder decoder;
  std::vector<std::size_t> notWatertight, wrongSigns;
  std::size_t surfaces = 0, meshes = 0;
  PolygonMesh lastChecked;
  bool haveChecked = false;
  for (std::size_t k = 1; k <= bytes.size(); ++k) {
    decoder.append(&bytes[k - 1], 1);
    const DecodedSurface& s = decoder.current();
    if (k < headerBytes) continue;
    // Edges counted at every byte; OpenMesh's full check whenever the connectivity changed.
    bool ok = countEdges(s.mesh).closed();
    if (!haveChecked || !sameConnectivity(s.mesh, lastChecked)) {
      const MeshTopology t = computeTopology(s.mesh);
      ok = ok && (s.mesh.faceCount() == 0 || t.watertight) && t.manifold && t.boundaryEdges == 0 &&
           t.nonmanifoldEdges == 0 && t.degenerateFaces == 0;
      lastChecked = s.mesh;
      haveChecked = true;
      ++meshes;
    }
    if (!ok) notWatertight.push_back(k);
    surfaces += s.mesh.faceCount() > 0;
    for (const auto& p : points) {
      const int sign = s.decoded.octree.pointSign(p[0], p[1], p[2]);
      if (sign >= 0 && sign != e.octree.pointSign(p[0], p[1], p[2])) {
        wrongSigns.push_back(k);
        break;
      }
    }
  }
  const std::size_t firstNotWatertight = notWatertight.empty() ? 0 : notWatertight.front();
  const std::size_t firstWrongSigns = wrongSigns.empty() ? 0 : wrongSigns.front();
  CAPTURE(notWatertight.size(), wrongSigns.size(), firstNotWatertight, firstWrongSigns);
  CHECK(notWatertight.empty());
  CHECK(wrongSigns.empty());
  CHECK(surfaces > bytes.size() / 2);
  CHECK(decoder.complete());
  CHECK(decoder.current().decoded.octree == e.octree);
  std::printf("byte sweep: %zu bytes, %zu prefixes with a surface, %zu connectivities\n", bytes.size(), surfaces,
              meshes);
}

namespace {

// OpenVDB's own mesher (volumeToMesh, adaptivity 0) of the input grid at the
// input's iso value, world coordinates: a reference made without isoz.
PolygonMesh openVdbMesh(const InputGrid& in) {
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(*in.grid, points, triangles, quads, in.iso, 0.0);
  PolygonMesh m;
  for (const openvdb::Vec3s& p : points) m.addVertex({p[0], p[1], p[2]});
  for (const openvdb::Vec3I& t : triangles) {
    const std::uint32_t v[3] = {t[0], t[1], t[2]};
    m.addFace(v, 3);
  }
  for (const openvdb::Vec4I& q : quads) {
    const std::uint32_t v[4] = {q[0], q[1], q[2], q[3]};
    m.addFace(v, 4);
  }
  return m;
}

}  // namespace

// The decoded surface of a level set and of a raw volume against OpenVDB's
// mesh of the same grid at the same iso value, both ways. Both meshers put one
// vertex in each cell whose corners change sign (the same cells: the same
// samples), so a decoded vertex is within the cell's diagonal sqrt(3) h of the
// reference's vertex of that cell plus the quantisation error dq, and the
// other way round; a point of a triangle is within l / sqrt(3) of one of its
// vertices (l: that mesh's longest edge). Each direction: <= sqrt(3) h + dq +
// l / sqrt(3), h the voxel. That bound is loose (about three voxels); the
// tight ones, largest and RMS each way, are checkAgainstSource's: the
// decoded mesh is within the quantisation error of the encoder's unquantised
// mesh, whose own distance to the reference is the placement error.
TEST_CASE("decoded level sets and volumes against OpenVDB's mesh of the same grid, both ways", "[prefix][reference]") {
  for (const auto& [relative, opt] : {std::pair<std::string, InputOptions>{"vdb/sphere.vdb", {}},
                                      {"volumes/hydrogen_orbital_64x64x64_float32le.raw.gz", iso(0.1)},
                                      {"volumes/skull_cgal_64x64x64_float32le.raw.gz", iso(2.9)},
                                      {"volumes/headsq_quarter_64x64x93_int16le.raw.gz", iso(500)},
                                      {"volumes/neghip_66x66x66_uint8.raw.gz", iso(60)}}) {
    CAPTURE(relative);
    const InputGrid in = loadInput(sharedData(relative), opt);
    const PolygonMesh ref = openVdbMesh(in);
    REQUIRE(ref.faceCount() > 0);
    const Encoded e = encodeFile(sharedData(relative), opt);
    const DecodedSurface full = decodeSurface(e.bytes.data(), e.bytes.size());
    REQUIRE(full.decoded.complete);
    const GridTransform& tr = full.decoded.header.transform;
    REQUIRE(tr.isScaleTranslate());
    const double h = std::max({std::fabs(tr.affine[0]), std::fabs(tr.affine[5]), std::fabs(tr.affine[10])});
    // Largest and RMS, both ways, within the placement error plus the
    // quantisation error (source_distance.h) ...
    const SourceDistance s = checkAgainstSource(relative, e.bytes, full, e.positions, ref);
    const DistanceReport& r = s.decoded;
    // ... and the loose absolute bound above, on the largest.
    const double la = longestEdge(full.mesh), lb = longestEdge(ref);
    const double boundA = std::sqrt(3.0) * h + s.dq + la / std::sqrt(3.0),
                 boundB = std::sqrt(3.0) * h + s.dq + lb / std::sqrt(3.0);
    CHECK(r.aToB.max <= boundA);
    CHECK(r.bToA.max <= boundB);
    // Volumes: isoz places a vertex at the barycenter of its cell's linear edge
    // crossings (kept 1e-3 of an edge from its ends), as OpenVDB does, so each
    // decoded vertex is within dq + 1e-3 sqrt(3) h (+ float rounding) of the
    // reference's vertex in the same cell: a tight check of every position.
    // (Where a cell holds two sheets the meshers may split it differently:
    // the skull has such cells, the orbital none.)
    if (defaultPlacement(in) == Placement::Barycenter && relative.find("hydrogen") != std::string::npos) {
      std::map<std::array<long, 3>, std::vector<Vec3>> byCell;
      for (const Vec3& p : ref.positions)
        byCell[{long(std::floor(p[0] / h)), long(std::floor(p[1] / h)), long(std::floor(p[2] / h))}].push_back(p);
      double worst = 0;
      for (std::size_t i = 0; i < full.decoded.vertexPositions.size(); ++i) {
        const Vec3& p = full.mesh.positions[i];
        const std::array<long, 3> c{long(std::floor(p[0] / h)), long(std::floor(p[1] / h)), long(std::floor(p[2] / h))};
        double nearest = 1e300;
        for (long dz = -1; dz <= 1; ++dz)
          for (long dy = -1; dy <= 1; ++dy)
            for (long dx = -1; dx <= 1; ++dx) {
              const auto it = byCell.find({c[0] + dx, c[1] + dy, c[2] + dz});
              if (it == byCell.end()) continue;
              for (const Vec3& q : it->second)
                nearest = std::min(nearest, std::hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]));
            }
        worst = std::max(worst, nearest);
      }
      // The quantisation term from the bins the stream carries (tighter than dq).
      const double bins =
          quantisationBound(streamGeometryParams(e.bytes, full.decoded.stats.bricks), EncodeOptions{}) * h;
      const double vertexBound = bins + 1e-3 * std::sqrt(3.0) * h + 1e-5 * h;
      CHECK(worst <= vertexBound);
      std::printf("%-42s decoded vertices at most %.4f h from OpenVDB's (bound %.4f h)\n", relative.c_str(), worst / h,
                  vertexBound / h);
    }
    std::printf(
        "%-42s decoded -> OpenVDB mesh max %.3f h rms %.3f h (bound %.3f h); OpenVDB -> decoded max %.3f h rms %.3f h "
        "(bound %.3f h)\n",
        relative.c_str(), r.aToB.max / h, r.aToB.rms / h, boundA / h, r.bToA.max / h, r.bToA.rms / h, boundB / h);
  }
}
