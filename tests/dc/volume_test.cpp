// Dual Contouring of shipped scan volumes (gzip'd raw, read with zlib here
// only), and timings of 257^3-sized cases (hidden: run with "[.bench]").
#include <zlib.h>
#include <catch2/catch.hpp>

#include <chrono>
#include <cstring>
#include <memory>
#include <regex>
#include <string>

#include "dc/dc_cases.h"
#include "dc/mesh_checks.h"
#include "isoz/codec.h"
#include "isoz/core/mesh/dual_contour.h"
#include "isoz/core/mesh/sign_topology.h"
#include "support/shared_data.h"

using namespace isoz;
using namespace isoz::test;

namespace {

struct Volume {
  int nx = 0, ny = 0, nz = 0;
  std::vector<float> v;  // x fastest
  float at(int x, int y, int z) const { return v[(std::size_t(z) * ny + y) * nx + x]; }
};

// Reads NAME_XxYxZ_TYPE.raw.gz from the shared data folder; fails the test
// case when the file is missing, unreadable or short.
Volume loadVolume(const std::string& name) {
  Volume vol;
  const std::string path = sharedData("volumes/" + name);
  std::smatch m;
  static const std::regex re(R"(_(\d+)x(\d+)x(\d+)_(uint8|int16le|float32le)\.raw\.gz$)");
  if (!std::regex_search(name, m, re)) FAIL("no size and type in the volume name " << name);
  gzFile f = gzopen(path.c_str(), "rb");
  if (!f) FAIL("cannot open " << path);
  const int nx = std::stoi(m[1]), ny = std::stoi(m[2]), nz = std::stoi(m[3]);
  const std::string type = m[4];
  const std::size_t count = std::size_t(nx) * ny * nz;
  const std::size_t width = type == "uint8" ? 1 : type == "int16le" ? 2 : 4;
  std::vector<unsigned char> raw(count * width);
  std::size_t got = 0;
  while (got < raw.size()) {
    const int r = gzread(f, raw.data() + got, unsigned(std::min<std::size_t>(raw.size() - got, 1 << 30)));
    if (r <= 0) break;
    got += std::size_t(r);
  }
  gzclose(f);
  if (got != raw.size()) FAIL(path << " holds " << got << " bytes, not " << raw.size());
  vol.nx = nx, vol.ny = ny, vol.nz = nz;
  vol.v.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    if (width == 1)
      vol.v[i] = raw[i];
    else if (width == 2)
      vol.v[i] = float(std::int16_t(raw[2 * i] | (raw[2 * i + 1] << 8)));
    else
      std::memcpy(&vol.v[i], &raw[4 * i], 4);
  }
  return vol;
}

// Lattice point p samples voxel p - offset; points outside the volume are outside.
InsideFn above(std::shared_ptr<const Volume> vol, float iso, int ox, int oy, int oz) {
  return [=](int x, int y, int z) {
    const int a = x - ox, b = y - oy, c = z - oz;
    if (a < 0 || b < 0 || c < 0 || a >= vol->nx || b >= vol->ny || c >= vol->nz) return false;
    return vol->at(a, b, c) > iso;
  };
}

double seconds(std::chrono::steady_clock::time_point a) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
}

struct Report {
  MeshTopology topo;
  DualContourStats stats;
  double meshSeconds = 0;
};

Report meshAndCheck(const SignOctree& t, bool components) {
  Report r;
  const auto t0 = std::chrono::steady_clock::now();
  const DualContourMesh dc = dualContour(t, DualContourOptions(), &r.stats);
  r.meshSeconds = seconds(t0);
  r.topo = analyze(dc.mesh);
  INFO(r.topo.summary());
  CHECK(r.topo.closedOrientedManifold());
  CHECK(r.topo.volume > 0);
  CHECK(r.topo.euler() == surfaceEulerCharacteristic(t));
  if (components) CHECK(r.topo.components == signComponents(denseSigns(t)).surfaces);
  return r;
}

}  // namespace

TEST_CASE("bonsai and head sub-blocks: manifold final mesh, watertight prefixes", "[dc][volume]") {
  const auto bonsai = std::make_shared<const Volume>(loadVolume("bonsai_256x256x256_uint8.raw.gz"));
  const auto head = std::make_shared<const Volume>(loadVolume("head_mr_vtk_48x62x42_uint8.raw.gz"));
  struct Block {
    const char* name;
    InsideFn inside;
  };
  const std::vector<Block> blocks = {
      {"bonsai 64^3 at (96,96,96), iso 60", above(bonsai, 60, -96, -96, -96)},
      {"bonsai 64^3 at (64,128,0), iso 60", above(bonsai, 60, -64, -128, 0)},
      {"head_mr 48x62x42, iso 60", above(head, 60, 1, 1, 1)},
      {"head_mr 48x62x42, iso 100", above(head, 100, 1, 1, 1)},
  };
  std::size_t faceVertices = 0;
  for (const Block& b : blocks) {
    CAPTURE(b.name);
    const SignOctree t = implicitOctree(6, b.inside);
    const Report r = meshAndCheck(t, true);
    faceVertices += r.stats.faceVertices;
    // Partial decodes: every level, and a few cuts in between.
    StreamStats st;
    const std::vector<std::uint8_t> bytes = encodeStream(t, {}, {}, &st);
    std::size_t cut = st.headerBytes;
    std::vector<std::size_t> cuts;
    for (const LevelStats& ls : st.levels)
      cuts.push_back(cut), cuts.push_back(cut + ls.chunkBytes / 3), cut += ls.chunkBytes;
    for (std::size_t c : cuts) {
      CAPTURE(c);
      DecodeOptions opt;
      opt.maxBytes = c;
      const MeshTopology topo = analyze(dualContour(decodeStream(bytes.data(), bytes.size(), opt).octree).mesh);
      INFO(topo.summary());
      CHECK(topo.watertight());
    }
  }
  WARN("face vertices (doubled edges split) in the sub-blocks: " << faceVertices);
}

TEST_CASE("the whole bonsai at iso 60: a closed manifold with the signs' Euler characteristic", "[dc][volume]") {
  const auto bonsai = std::make_shared<const Volume>(loadVolume("bonsai_256x256x256_uint8.raw.gz"));
  const SignOctree t = implicitOctree(8, above(bonsai, 60, 0, 0, 0));
  const Report r = meshAndCheck(t, true);
  WARN("bonsai 257^3 iso 60: surface cells "
       << t.surfaceCellCount() << ", V " << r.topo.vertices << ", F " << r.topo.faces << ", components "
       << r.topo.components << ", chi " << r.topo.euler() << ", face vertices " << r.stats.faceVertices << ", meshing "
       << r.meshSeconds << " s");
}

TEST_CASE("doubled-edge splits in the shipped CT / MR volumes", "[.bench][volume]") {
  struct Scan {
    const char* file;
    float iso;
  };
  const Scan scans[] = {
      {"bonsai_256x256x256_uint8.raw.gz", 40},
      {"bonsai_256x256x256_uint8.raw.gz", 60},
      {"engine_256x256x128_uint8.raw.gz", 100},
      {"lidc2_chest_ct_256x256x133_uint8.raw.gz", 80},
      {"embryo_256x256x256_uint8.raw.gz", 60},
      {"stent_128x128x256_int16le.raw.gz", 1200},
      {"mri_t1_head_itk_128x128x62_int16le.raw.gz", 100},
  };
  for (const Scan& s : scans) {
    const auto vol = std::make_shared<const Volume>(loadVolume(s.file));
    int levels = 1;
    while ((1 << levels) < std::max({vol->nx, vol->ny, vol->nz}) + 2) ++levels;
    const SignOctree t = implicitOctree(levels, above(vol, s.iso, 1, 1, 1));
    const Report r = meshAndCheck(t, false);
    WARN(s.file << " iso " << s.iso << ": 2^" << levels << " cells, surface cells " << t.surfaceCellCount() << ", V "
                << r.topo.vertices << ", F " << r.topo.faces << ", face vertices " << r.stats.faceVertices
                << ", meshing " << r.meshSeconds << " s");
  }
}

TEST_CASE("meshing time of 257^3 octrees", "[.bench]") {
  struct Big {
    const char* name;
    InsideFn inside;
  };
  const std::vector<Big> bigs = {
      {"sphere r=120", sphere(128.3, 127.6, 128.1, 120)},
      {"gyroid ball r=120 period 40", gyroid(128, 120, 40)},
  };
  for (const Big& b : bigs) {
    const SignOctree t = implicitOctree(8, b.inside);
    for (bool fast : {true, false}) {
      DualContourOptions opt;
      opt.completeFastPath = fast;
      DualContourStats st;
      double best = 1e9;
      std::size_t v = 0, f = 0;
      for (int rep = 0; rep < 3; ++rep) {
        const auto t0 = std::chrono::steady_clock::now();
        const DualContourMesh dc = dualContour(t, opt, &st);
        best = std::min(best, seconds(t0));
        v = dc.mesh.vertexCount(), f = dc.mesh.faceCount();
      }
      WARN(b.name << (st.fastPath ? " [sweep]" : " [general]") << ": surface cells " << t.surfaceCellCount()
                  << ", cells " << t.cellCount() << ", V " << v << ", F " << f << ", face vertices " << st.faceVertices
                  << ", " << best << " s");
    }
    const auto t0 = std::chrono::steady_clock::now();
    const std::int64_t chi = surfaceEulerCharacteristic(t);
    WARN("  chi(surface) from the signs " << chi << " in " << seconds(t0) << " s");
  }
}
