// Grid-side helper of benchmarks/peers.sh: everything the peer comparison
// needs OpenVDB for, on exactly the grid isoz encodes (isoz::loadInput).
//
//   isoz_bench_vdb_mesh reference INPUT [--iso V] [--resolution N] [--supersample K] -o ref.ply
//       volumeToMesh of the input grid at its iso value (the reference surface
//       for volumes and .vdb inputs); with --supersample K (>= 2), of the
//       grid's trilinear iso level resampled at 1/K of the voxel size
//       (supersampled_grid.h), a reference with about 1/K² of the chord
//       error. Plus grid facts as JSON: voxel size,
//       background, active bbox, and the median |gradient| of the grid at the
//       surface (value units per world unit; 1 for a level set), which turns a
//       surface tolerance into a value tolerance for ZFP and NanoVDB FpN.
//       mesh_iso is the value it meshes at (see meshIso), for the others.
//   isoz_bench_vdb_mesh save-vdb INPUT [...] -o grid.vdb [--half] [--full]
//       The input grid as a .vdb with OpenVDB's default compression (Blosc +
//       active mask), optionally with float values saved as half. --full (raw
//       volumes only): every sample of the file instead of isoz's sparse grid.
//   isoz_bench_vdb_mesh clean MESH -o out.ply
//       The mesh, triangulated, without its zero-area triangles (isoz distance
//       refuses those; Draco's quantisation makes some).
//   isoz_bench_vdb_mesh mesh GRID.vdb --iso V --inside below|above -o out.ply
//       Reads the first float grid of a .vdb file and meshes it (volumeToMesh).
//   isoz_bench_vdb_mesh read GRID.vdb
//       Reads the first float grid of a .vdb file whole (no delayed loading):
//       the yardstick for isoz decode -o x.vdb (benchmarks/scale.sh).
//   isoz_bench_vdb_mesh dense INPUT [...] -o vol.f32
//       The dense float32 array (x fastest) that ZFP compresses: a raw volume's
//       samples as they are in the file, or a level set's values over its
//       active bounding box grown by one voxel. JSON gives the dims.
//   isoz_bench_vdb_mesh undense INPUT [...] --data vol.f32 [--mesh-iso V] -o out.ply
//       The dense array put back into a grid with the input's transform and
//       background (so the surface closes outside the box as isoz's does) and
//       meshed with volumeToMesh.
//
// Each command prints one JSON object; the seconds it reports are of the
// operation alone (writing, reading, meshing), without loading the input.
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <vector>

#include <openvdb/openvdb.h>
#include <openvdb/tools/Dense.h>
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/VolumeToMesh.h>
#include <nlohmann/json.hpp>

#include "bench_common.h"
#include "isoz/input/raw_volume.h"
#include "isoz/mesh_io.h"
#include "supersampled_grid.h"

using namespace isoz;
using nlohmann::json;

namespace {

struct Surface {
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
  std::vector<openvdb::Vec4I> quads;
};

Surface meshGrid(const openvdb::FloatGrid& grid, double iso) {
  Surface s;
  openvdb::tools::volumeToMesh(grid, s.points, s.triangles, s.quads, iso, 0.0);
  return s;
}

// volumeToMesh orders corners clockwise seen from the side above iso; the
// written mesh is counter-clockwise seen from outside.
PolygonMesh toPolygonMesh(const Surface& s, Inside inside) {
  const bool reverse = inside == Inside::Below;
  PolygonMesh m;
  m.positions.reserve(s.points.size());
  for (const auto& p : s.points) m.addVertex({double(p[0]), double(p[1]), double(p[2])});
  for (const auto& t : s.triangles) {
    if (reverse)
      m.addFace({t[2], t[1], t[0]});
    else
      m.addFace({t[0], t[1], t[2]});
  }
  for (const auto& q : s.quads) {
    if (reverse)
      m.addFace({q[3], q[2], q[1], q[0]});
    else
      m.addFace({q[0], q[1], q[2], q[3]});
  }
  return m;
}

// Triangulates (quads along the shorter diagonal) and drops the triangles of
// zero area at float precision, with the test isoz distance applies (which
// refuses such faces): volumeToMesh makes some where quads fold onto an edge,
// and Draco's quantisation where it merges vertices. They carry no surface.
PolygonMesh nondegenerateTriangles(const PolygonMesh& mesh, std::size_t* dropped) {
  PolygonMesh tri = triangulated(mesh), out;
  for (auto& p : tri.positions) p = {double(float(p[0])), double(float(p[1])), double(float(p[2]))};
  out.positions = tri.positions;
  auto sub = [](const Vec3& a, const Vec3& b) { return Vec3{a[0] - b[0], a[1] - b[1], a[2] - b[2]}; };
  auto dot = [](const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  *dropped = 0;
  for (std::size_t f = 0; f < tri.faceCount(); ++f) {
    const std::uint32_t* v = tri.face(f);
    const Vec3 &a = tri.positions[v[0]], &b = tri.positions[v[1]], &c = tri.positions[v[2]];
    const Vec3 u = sub(b, a), w = sub(c, a);
    const Vec3 n{u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    const double longest2 = std::max({dot(u, u), dot(w, w), dot(sub(c, b), sub(c, b))});
    if (!(std::sqrt(dot(n, n)) > 8 * std::numeric_limits<double>::epsilon() * longest2)) {
      ++*dropped;
      continue;
    }
    out.addFace(v, 3);
  }
  return out;
}

double bboxDiagonal(const Surface& s) {
  openvdb::BBoxd box;
  for (const auto& p : s.points) box.expand(openvdb::Vec3d(p));
  return s.points.empty() ? 0.0 : box.extents().length();
}

json writeSurface(const Surface& s, Inside inside, const std::string& path) {
  std::size_t dropped = 0;
  writeMesh(nondegenerateTriangles(toPolygonMesh(s, inside), &dropped), path);
  return {{"vertices", s.points.size()},
          {"triangles", s.triangles.size()},
          {"quads", s.quads.size()},
          {"dropped_degenerate", dropped},
          {"bbox_diagonal", bboxDiagonal(s)}};
}

// Median |grad f| (value units per world unit) at up to 200k surface points.
double medianGradient(const openvdb::FloatGrid& grid, const Surface& s) {
  openvdb::tools::GridSampler<openvdb::FloatGrid, openvdb::tools::BoxSampler> sampler(grid);
  const openvdb::Vec3d vs = grid.voxelSize();
  const std::size_t step = std::max<std::size_t>(1, s.points.size() / 200000);
  std::vector<double> g;
  for (std::size_t i = 0; i < s.points.size(); i += step) {
    const openvdb::Vec3d ip = grid.worldToIndex(openvdb::Vec3d(s.points[i]));
    openvdb::Vec3d d;
    for (int a = 0; a < 3; ++a) {
      openvdb::Vec3d lo = ip, hi = ip;
      lo[a] -= 0.5;
      hi[a] += 0.5;
      d[a] = (sampler.isSample(hi) - sampler.isSample(lo)) / vs[a];
    }
    g.push_back(d.length());
  }
  if (g.empty()) return 0;
  std::nth_element(g.begin(), g.begin() + g.size() / 2, g.end());
  return g[g.size() / 2];
}

// The value volumeToMesh is asked for. A sample equal to the iso value is
// inside for isoz (value <= iso below, >= iso above) but lies on the surface
// for volumeToMesh, and a lone such sample (bonsai has one at iso 60) becomes
// a blob of zero area there, which the distance cannot see, while isoz's small
// blob counts as a large error. Moving the iso value by the value change over
// 3e-5 voxels towards the outside makes both agree on every such sample, and
// moves the surface by 3e-5 voxels (~1e-7 of the diagonal) elsewhere.
double meshIso(const InputGrid& in, double gradient) {
  const double delta = 3e-5 * gradient * in.grid->voxelSize()[0];
  return in.inside == Inside::Above ? in.iso - delta : in.iso + delta;
}

struct Dense {
  openvdb::CoordBBox box;
  std::vector<float> values;  // x fastest
};

// A raw volume's samples, exactly as in the file.
Dense rawSamples(const std::string& path, const InputOptions& o) {
  const auto dims = o.dims ? o.dims : input::parseRawDims(path);
  const auto type = o.type ? o.type : input::parseRawType(path);
  if (!dims || !type) throw std::runtime_error("raw volume without size/type in its name: " + path);
  Dense d;
  d.box = openvdb::CoordBBox(openvdb::Coord(0), openvdb::Coord((*dims)[0] - 1, (*dims)[1] - 1, (*dims)[2] - 1));
  const std::size_t n = std::size_t((*dims)[0]) * (*dims)[1] * (*dims)[2];
  std::vector<std::uint8_t> bytes(n * input::bytesPerSample(*type));
  gzFile f = gzopen(path.c_str(), "rb");
  if (!f) throw std::runtime_error("cannot open " + path);
  std::size_t got = 0;
  while (got < bytes.size()) {
    const int r = gzread(f, bytes.data() + got, unsigned(std::min<std::size_t>(bytes.size() - got, 1u << 30)));
    if (r <= 0) break;
    got += std::size_t(r);
  }
  gzclose(f);
  if (got != bytes.size()) throw std::runtime_error("short raw volume " + path);
  d.values.resize(n);
  input::decodeSamples(bytes.data(), n, *type, d.values.data());
  return d;
}

Dense denseOf(const std::string& path, const InputGrid& in, const InputOptions& o) {
  if (in.source == SourceKind::RawVolume) return rawSamples(path, o);
  Dense d;
  d.box = in.grid->evalActiveVoxelBoundingBox();
  d.box.expand(1);
  d.values.resize(d.box.volume());
  openvdb::tools::Dense<float, openvdb::tools::LayoutXYZ> dense(d.box, d.values.data());
  openvdb::tools::copyToDense(*in.grid, dense);
  return d;
}

openvdb::FloatGrid::Ptr gridFromDense(Dense& d, const InputGrid& in) {
  auto grid = openvdb::FloatGrid::create(in.grid->background());
  grid->setTransform(in.grid->transform().copy());
  grid->setGridClass(in.grid->getGridClass());
  grid->setName(in.grid->getName());
  openvdb::tools::Dense<float, openvdb::tools::LayoutXYZ> dense(d.box, d.values.data());
  openvdb::tools::copyFromDense(dense, *grid, 0.0f);
  return grid;
}

json boxJson(const openvdb::CoordBBox& b) {
  return {{"min", {b.min().x(), b.min().y(), b.min().z()}}, {"max", {b.max().x(), b.max().y(), b.max().z()}}};
}

std::uintmax_t fileBytes(const std::string& path) { return std::filesystem::file_size(path); }

// The first float grid of the .vdb file at `path` (an error if it has none).
// delayLoad: OpenVDB's File::open(delayLoad), leaves read on first access.
openvdb::FloatGrid::Ptr firstFloatGrid(const std::string& path, bool delayLoad) {
  openvdb::io::File file(path);
  file.open(delayLoad);
  openvdb::FloatGrid::Ptr grid;
  for (auto it = file.beginName(); it != file.endName() && !grid; ++it)
    grid = openvdb::gridPtrCast<openvdb::FloatGrid>(file.readGrid(it.gridName()));
  file.close();
  if (!grid) throw std::runtime_error("no float grid in " + path);
  return grid;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"OpenVDB side of benchmarks/peers.sh (one JSON object per command)"};
  app.require_subcommand(1);
  bench::InputArgs in;
  std::string out, data, gridPath, insideName = "below";
  double iso = 0;
  int supersample = 1;
  bool half = false, full = false;

  auto* ref = app.add_subcommand("reference", "volumeToMesh of the input grid, and grid facts");
  auto* save = app.add_subcommand("save-vdb", "the input grid as a .vdb (default compression)");
  auto* dense = app.add_subcommand("dense", "the dense float32 volume for ZFP");
  auto* undense = app.add_subcommand("undense", "a dense float32 volume back to a grid, meshed");
  for (auto* c : {ref, save, dense, undense}) {
    in.add(*c);
    c->add_option("-o,--output", out)->required();
  }
  ref->add_option("--supersample", supersample,
                  "mesh the trilinear iso level sampled K times finer (1: the grid itself, the default)")
      ->check(CLI::Range(1, 16));
  save->add_flag("--half", half, "save float values as half");
  save->add_flag("--full", full, "raw volumes: every sample of the file, not isoz's sparse grid");
  std::optional<double> meshIsoValue;
  undense->add_option("--mesh-iso", meshIsoValue, "iso value for volumeToMesh (default: the input's)");
  undense->add_option("--data", data, "float32 array written by 'dense' (or decompressed)")->required();
  std::string meshIn;
  auto* clean = app.add_subcommand("clean", "a mesh file without its zero-area triangles (for isoz distance)");
  clean->add_option("mesh", meshIn)->required();
  clean->add_option("-o,--output", out)->required();
  auto* mesh = app.add_subcommand("mesh", "volumeToMesh of the first float grid of a .vdb file");
  mesh->add_option("grid", gridPath)->required();
  mesh->add_option("--iso", iso);
  mesh->add_option("--inside", insideName)->check(CLI::IsMember({"below", "above"}));
  mesh->add_option("-o,--output", out)->required();
  auto* read = app.add_subcommand("read", "reads the first float grid of a .vdb file whole");
  read->add_option("grid", gridPath)->required();
  CLI11_PARSE(app, argc, argv);

  try {
    openvdb::initialize();
    json j;
    if (clean->parsed()) {
      std::size_t dropped = 0;
      const PolygonMesh m = readMesh(meshIn);
      writeMesh(nondegenerateTriangles(m, &dropped), out);
      j["vertices"] = m.vertexCount();
      j["dropped_degenerate"] = dropped;
      std::cout << j.dump() << "\n";
      return 0;
    }
    if (read->parsed()) {
      bench::Stopwatch t;
      // every leaf read now, as a consumer of the grid would need it
      const openvdb::FloatGrid::Ptr grid = firstFloatGrid(gridPath, false);
      j["read_seconds"] = t.seconds();
      j["active_voxels"] = grid->activeVoxelCount();
      j["memory_bytes"] = grid->memUsage();
      std::cout << j.dump() << "\n";
      return 0;
    }
    if (mesh->parsed()) {
      bench::Stopwatch t;
      const openvdb::FloatGrid::Ptr grid = firstFloatGrid(gridPath, true);
      j["read_seconds"] = t.seconds();
      t.restart();
      const Surface s = meshGrid(*grid, iso);
      j["mesh_seconds"] = t.seconds();
      j["mesh"] = writeSurface(s, insideName == "above" ? Inside::Above : Inside::Below, out);
      std::cout << j.dump() << "\n";
      return 0;
    }

    const InputOptions opt = in.options();
    bench::Stopwatch t;
    const InputGrid input = loadInput(in.path, opt);
    j["load_seconds"] = t.seconds();
    j["iso"] = input.iso;
    j["inside"] = input.inside == Inside::Above ? "above" : "below";
    if (ref->parsed()) {
      t.restart();
      const Surface s0 = meshGrid(*input.grid, input.iso);
      j["mesh_seconds"] = t.seconds();
      const double gradient = medianGradient(*input.grid, s0);
      const double isoMesh = meshIso(input, gradient);
      Surface s;
      if (supersample > 1) {
        t.restart();
        const bench::Supersampled fine = bench::supersampledNearIso(*input.grid, input.iso, supersample);
        s = meshGrid(*fine.grid, isoMesh - input.iso);
        j["supersample_seconds"] = t.seconds();
        j["crossing_cells"] = fine.crossingCells;
        j["fine_active_voxels"] = fine.grid->activeVoxelCount();
      } else {
        s = meshGrid(*input.grid, isoMesh);
      }
      j["supersample"] = supersample;
      j["mesh"] = writeSurface(s, input.inside, out);
      j["mesh_iso"] = isoMesh;
      j["median_gradient"] = gradient;
      j["voxel_size"] = input.grid->voxelSize()[0];
      j["background"] = input.grid->background();
      j["level_set"] = input.grid->getGridClass() == openvdb::GRID_LEVEL_SET;
      j["active_voxels"] = input.grid->activeVoxelCount();
      j["leaf_voxels"] = input.grid->tree().leafCount() * 512;
      j["active_bbox"] = boxJson(input.grid->evalActiveVoxelBoundingBox());
      j["description"] = input.description;
    } else if (save->parsed()) {
      openvdb::FloatGrid::Ptr grid = input.grid;
      if (full) {
        if (input.source != SourceKind::RawVolume) throw std::runtime_error("--full is for raw volumes");
        Dense d = rawSamples(in.path, opt);
        grid = gridFromDense(d, input);
        j["active_voxels"] = grid->activeVoxelCount();
      }
      grid->setSaveFloatAsHalf(half);
      t.restart();
      {
        openvdb::io::File file(out);
        file.write({grid});
        j["compression"] = openvdb::io::compressionToString(file.compression());
      }
      j["write_seconds"] = t.seconds();
      j["bytes"] = fileBytes(out);
    } else if (dense->parsed()) {
      Dense d = denseOf(in.path, input, opt);
      std::ofstream f(out, std::ios::binary);
      f.write(reinterpret_cast<const char*>(d.values.data()), std::streamsize(d.values.size() * sizeof(float)));
      if (!f) throw std::runtime_error("cannot write " + out);
      const auto dim = d.box.dim();
      j["dims"] = {dim.x(), dim.y(), dim.z()};
      j["box"] = boxJson(d.box);
      auto [lo, hi] = std::minmax_element(d.values.begin(), d.values.end());
      j["min"] = *lo;
      j["max"] = *hi;
    } else if (undense->parsed()) {
      Dense d = denseOf(in.path, input, opt);  // for the box (and the count)
      std::ifstream f(data, std::ios::binary);
      f.read(reinterpret_cast<char*>(d.values.data()), std::streamsize(d.values.size() * sizeof(float)));
      if (!f) throw std::runtime_error("cannot read " + std::to_string(d.values.size()) + " floats from " + data);
      t.restart();
      const auto grid = gridFromDense(d, input);
      j["grid_seconds"] = t.seconds();
      t.restart();
      const Surface s = meshGrid(*grid, meshIsoValue ? *meshIsoValue : input.iso);
      j["mesh_seconds"] = t.seconds();
      j["mesh"] = writeSurface(s, input.inside, out);
    }
    std::cout << j.dump() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "isoz_bench_vdb_mesh: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
