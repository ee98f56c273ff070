// How much of an inter frame could a skip mode copy from the previous one?
//
// Issue 33's item 3: a flag per block saying "this block's signs (and
// vertices) are the previous frame's, moved by the block's displacement",
// nothing else coded for it. Before a format carries such a flag, this lab
// counts, for each pair of consecutive frames, with the block motion isoz's
// encoder sends (estimateMotion, integer displacements per 16-voxel block):
//
//   signs     blocks of 2^g voxels a side (g = 2, 3, 4; 4 is the motion
//             block) in which every point of the child grid of every refined
//             cell (the points a sign pass may code, and the known ones
//             among them) has the moved previous frame's sign: a lossless
//             skip of their signs. Reported: such blocks among the blocks
//             that hold any such point, and the share of the points in them.
//   vertices  the previous frame's vertex (decoded: nearest bins of its own
//             --error parameters) in the moved unit cell, moved back by the
//             displacement, as a copy of this frame's vertex: its distance
//             from the exact vertex along the vertex's normal (the error
//             --error bounds) and in 3-D, and the vertices of blocks of 2^g
//             voxels whose every vertex has a copy within --error along the
//             normal (a vertex skip at that bound).
//
//   isoz_bench_skip_potential [--error E] FRAME.vdb FRAME.vdb [FRAME.vdb ...]
//
// docs/notes/2026-12-24-skip-mode.md gives the figures and what they decide.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <vector>

#include "bench_common.h"
#include "isoz/core/codec/geometry_coding.h"
#include "isoz/core/codec/geometry_params.h"
#include "isoz/core/codec/local_frame.h"
#include "isoz/core/codec/surface_vertices.h"
#include "isoz/core/octree/cell_key.h"
#include "isoz/core/reference/motion_field.h"
#include "isoz/core/reference/sign_reference.h"
#include "isoz/core/reference/vertex_reference.h"
#include "isoz/input/vertex_placement.h"
#include "lab_frame.h"

using namespace isoz;

namespace {

using Frame = bench::LabFrame;  // lab_frame.h

constexpr int kGranularities = 3;  // blocks of 2^2, 2^3, 2^4 voxels

// Per granularity: block (by its index within the frame's domain) -> still skippable.
struct BlockMap {
  int log2 = 0;
  std::int64_t perAxis = 0;
  std::vector<std::uint8_t> visited, ok;
  std::vector<std::size_t> count;
  BlockMap(int g, int levels) : log2(g), perAxis(((std::int64_t(1) << levels) >> g) + 1) {
    const std::size_t n = std::size_t(perAxis * perAxis * perAxis);
    visited.assign(n, 0), ok.assign(n, 1), count.assign(n, 0);
  }
  // Lattice point (of the frame's domain, 0 .. 2^levels) -> block.
  std::size_t of(std::int64_t x, std::int64_t y, std::int64_t z) const {
    return std::size_t(((z >> log2) * perAxis + (y >> log2)) * perAxis + (x >> log2));
  }
  void add(std::size_t b, bool good) {
    visited[b] = 1, ++count[b];
    if (!good) ok[b] = 0;
  }
  // Blocks visited, of them skippable, items, of them in skippable blocks.
  std::array<std::size_t, 4> totals() const {
    std::array<std::size_t, 4> t{0, 0, 0, 0};
    for (std::size_t b = 0; b < ok.size(); ++b) {
      t[0] += visited[b], t[1] += visited[b] && ok[b], t[2] += count[b], t[3] += ok[b] ? count[b] : 0;
    }
    return t;
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"isoz skip potential lab: how much of an inter frame a skip per block could copy"};
  std::vector<std::string> paths;
  double error = 0.025;
  app.add_option("--error", error, "The frames' normal error bound (voxels), as isoz encode --error")
      ->check(CLI::PositiveNumber);
  app.add_option("frames", paths, "Consecutive frames (.vdb), at least two")->required()->expected(2, 1 << 20);
  CLI11_PARSE(app, argc, argv);

  std::array<std::array<std::size_t, 4>, kGranularities> signSum{}, vertexSum{};
  std::array<std::size_t, kGranularities> surfaceSkipSum{};  // blocks with vertices whose signs skip
  std::array<std::size_t, 5> withinSum{};  // vertices with a copy; within error, 2x, 4x along the normal; 3-D within
  std::size_t verticesSum = 0;
  EncodeOptions options;
  options.normalError = error;
  Frame previous = bench::loadLabFrame(paths[0], options);
  for (std::size_t k = 1; k < paths.size(); ++k) {
    Frame current = bench::loadLabFrame(paths[k], options);
    const SignOctree& oct = current.octree;
    const Domain& d = oct.domain();
    const int L = oct.depth();
    SignReference signs(previous.octree);
    const MotionField motion = estimateMotion(oct, signs, motionBlockLog2(L));
    signs.setMotion(&motion);
    const VertexReference reference(previous.octree, previous.residuals.vertices, previous.decoded);

    // Signs: every child-grid point of every refined cell.
    std::vector<BlockMap> signBlocks, vertexBlocks;
    for (int g = 2; g < 2 + kGranularities; ++g) signBlocks.emplace_back(g, L), vertexBlocks.emplace_back(g, L);
    for (int l = 0; l < L; ++l) {
      const OctreeLevel& below = oct.level(l + 1);
      const std::int64_t h = std::int64_t(1) << (L - l - 1);
      std::size_t child = 0;  // level l+1 holds the 8 children of each refined level-l cell in turn
      for (const OctreeCell& cell : oct.level(l).cells()) {
        if (cell.state != CellState::Refined) continue;
        std::uint8_t truth[27], moved[27];
        for (int ch = 0; ch < 8; ++ch)
          for (int c = 0; c < 8; ++c)
            truth[(cornerDx(ch) + cornerDx(c)) + 3 * (cornerDy(ch) + cornerDy(c)) + 9 * (cornerDz(ch) + cornerDz(c))] =
                std::uint8_t((below[child + std::size_t(ch)].corners >> c) & 1);
        child += 8;
        const std::int64_t x = std::int64_t(keyX(cell.key)) << (L - l), y = std::int64_t(keyY(cell.key)) << (L - l),
                           z = std::int64_t(keyZ(cell.key)) << (L - l);
        signs.grid27(d.origin[0] + x, d.origin[1] + y, d.origin[2] + z, h, moved);
        for (int i = 0; i < 27; ++i)
          for (BlockMap& m : signBlocks)
            m.add(m.of(x + i % 3 * h, y + i / 3 % 3 * h, z + i / 9 * h), truth[i] == moved[i]);
      }
    }

    // Vertices: the moved cell's previous vertex, moved back.
    const std::vector<SurfaceVertex>& V = current.residuals.vertices;
    const OctreeLevel& finest = oct.level(L);
    SheetFrameCache frames;
    std::array<std::size_t, 5> within{};
    for (std::size_t i = 0; i < V.size(); ++i) {
      const Key key = finest[V[i].cell].key;
      const std::int64_t c[3] = {std::int64_t(keyX(key)), std::int64_t(keyY(key)), std::int64_t(keyZ(key))};
      const std::array<int, 3> mv = motion.at(d.origin[0] + c[0], d.origin[1] + c[1], d.origin[2] + c[2]);
      std::size_t first = 0;
      const int n = reference.cellVertices(d.origin[0] + c[0] + mv[0], d.origin[1] + c[1] + mv[1],
                                           d.origin[2] + c[2] + mv[2], &first);
      double normal = INFINITY, full = INFINITY;
      const LocalFrame& f = frames.get(V[i].corners, V[i].edges);
      for (int j = 0; j < n; ++j) {
        const Vec3& p = reference.position(first + std::size_t(j));
        Vec3 e;
        for (int a = 0; a < 3; ++a) e[a] = p[a] - mv[std::size_t(a)] - d.origin[a] - current.exact[i][a];
        const auto& nz = f.axis[2];  // the sheet's normal
        const double along = std::fabs(e[0] * nz[0] + e[1] * nz[1] + e[2] * nz[2]);
        const double e3 = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
        if (e3 < full) full = e3, normal = along;
      }
      if (n > 0) ++within[0];
      within[1] += normal <= error, within[2] += normal <= 2 * error, within[3] += normal <= 4 * error;
      within[4] += full <= error;
      for (BlockMap& m : vertexBlocks) m.add(m.of(c[0], c[1], c[2]), normal <= error);
    }

    std::printf(
        "%s: %zu vertices; with a copy %zu, along the normal within --error %zu, 2x %zu, 4x %zu, 3-D within %zu\n",
        paths[k].c_str(), V.size(), within[0], within[1], within[2], within[3], within[4]);
    for (int g = 0; g < kGranularities; ++g) {
      const std::array<std::size_t, 4> s = signBlocks[std::size_t(g)].totals(),
                                       v = vertexBlocks[std::size_t(g)].totals();
      // Of the blocks that hold vertices (the surface crosses them), those whose signs skip.
      const BlockMap &sb = signBlocks[std::size_t(g)], &vb = vertexBlocks[std::size_t(g)];
      std::size_t surfaceSkipped = 0;
      for (std::size_t b = 0; b < vb.visited.size(); ++b) surfaceSkipped += vb.visited[b] && sb.ok[b];
      surfaceSkipSum[std::size_t(g)] += surfaceSkipped;
      std::printf(
          "  blocks of %2d: signs: %zu of %zu blocks skippable (%zu of the %zu with vertices), %.1f%% of the points; "
          "vertices: %zu of %zu blocks, %.1f%% of the vertices\n",
          1 << (g + 2), s[1], s[0], surfaceSkipped, v[0], 100.0 * double(s[3]) / double(std::max<std::size_t>(1, s[2])),
          v[1], v[0], 100.0 * double(v[3]) / double(std::max<std::size_t>(1, v[2])));
      for (int t = 0; t < 4; ++t)
        signSum[std::size_t(g)][std::size_t(t)] += s[std::size_t(t)],
            vertexSum[std::size_t(g)][std::size_t(t)] += v[std::size_t(t)];
    }
    for (int t = 0; t < 5; ++t) withinSum[std::size_t(t)] += within[std::size_t(t)];
    verticesSum += V.size();
    previous = std::move(current);
  }
  std::printf(
      "\n%zu frame pairs at --error %g: %zu vertices, %.1f%% with a copy; copy within --error along the normal %.1f%%, "
      "2x %.1f%%, 4x %.1f%%; 3-D %.1f%%\n",
      paths.size() - 1, error, verticesSum, 100.0 * double(withinSum[0]) / double(verticesSum),
      100.0 * double(withinSum[1]) / double(verticesSum), 100.0 * double(withinSum[2]) / double(verticesSum),
      100.0 * double(withinSum[3]) / double(verticesSum), 100.0 * double(withinSum[4]) / double(verticesSum));
  std::printf("%-10s %22s %22s %22s %22s %22s\n", "block", "sign-skippable blocks", "of those with vertices",
              "their points", "vertex-skip blocks", "their vertices");
  for (int g = 0; g < kGranularities; ++g) {
    const auto& s = signSum[std::size_t(g)];
    const auto& v = vertexSum[std::size_t(g)];
    std::printf("%-10d %21.1f%% %21.1f%% %21.1f%% %21.1f%% %21.1f%%\n", 1 << (g + 2),
                100.0 * double(s[1]) / double(s[0]),
                100.0 * double(surfaceSkipSum[std::size_t(g)]) / double(std::max<std::size_t>(1, v[0])),
                100.0 * double(s[3]) / double(s[2]), 100.0 * double(v[1]) / double(std::max<std::size_t>(1, v[0])),
                100.0 * double(v[3]) / double(std::max<std::size_t>(1, v[2])));
  }
  return 0;
}
