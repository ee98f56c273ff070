// How well can the previous decoded frame predict an inter frame's normal bins?
//
// Issue 12 asks an inter frame for at most half of its intra bytes. The
// geometry is nine tenths of a frame and the normal bins two thirds of the
// geometry, so the question is how much of a normal bin the previous frame
// still leaves to send. For each pair of consecutive frames this lab takes
// the previous frame's vertices as a decoder has them (quantised to the
// nearest bins of their own frame's parameters, as `--nearest-bins`
// decodes) and the block motion isoz's encoder sends, and counts, for every
// vertex of the frame, the offset of its normal bin from each prediction:
//
//   intra                 what isoz's intra contexts centre on: the earlier
//                         face neighbours' mean normal displacement
//   plain reference       the nearest previous vertex of the moved cell (or,
//                         if empty, of the 26 around it): isoz's reference
//   moved reference       that plus the earlier neighbours' mean motion along
//                         the normal (isoz's third model, "motionState")
//   moved plane           a plane fitted (weighted least squares) to the
//                         moved previous vertices of the 27 cells around,
//                         where it meets the vertex's normal line, plus the
//                         neighbours' motion as above
//   ... at the true x, y  the same plane met at the vertex's own (decoded)
//                         tangent position: an oracle, since the normal is
//                         sent before the tangents
//
// and prints the order-0 entropy of each offset (bits a vertex), over the
// vertices where every prediction exists. An order-0 entropy is not what a
// context-mixing coder spends (isoz's intra normal takes about 2.2 b/v on
// Enright frames where its intra offset's entropy is 2.9), but the ratios
// between predictors say how much any coder can gain from them.
//
//   isoz_bench_sequence_predictors FRAME.vdb FRAME.vdb [FRAME.vdb ...]
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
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

// Offsets of bins from a prediction, and their order-0 entropy.
struct Histogram {
  std::array<double, 129> count{};
  void add(int offset) { count[std::size_t(std::max(-64, std::min(64, offset)) + 64)] += 1; }
  double total() const {
    double n = 0;
    for (double c : count) n += c;
    return n;
  }
  double entropy() const {
    const double n = total();
    double h = 0;
    for (double c : count)
      if (c > 0) h -= c / n * std::log2(c / n);
    return h;
  }
  double exact() const { return count[64] / total(); }
};

enum Predictor { kIntra, kPlain, kMoved, kPlane, kPlaneAtXY, kPredictors };
const char* const kNames[kPredictors] = {"intra (earlier neighbours)", "plain reference", "moved reference",
                                         "moved plane", "moved plane at the true x, y"};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"isoz sequence predictors lab: how much of an inter frame's normal bins the previous frame predicts"};
  std::vector<std::string> paths;
  app.add_option("frames", paths, "Consecutive frames (.vdb), at least two")->required()->expected(2, 1 << 20);
  CLI11_PARSE(app, argc, argv);

  std::array<Histogram, kPredictors> all;
  Histogram tangentIntra, tangentReference;
  int largestMotion = 0;  // of the block displacements, voxels along one axis
  Frame previous = bench::loadLabFrame(paths[0], EncodeOptions{});
  for (std::size_t k = 1; k < paths.size(); ++k) {
    Frame current = bench::loadLabFrame(paths[k], EncodeOptions{});
    const SignOctree& oct = current.octree;
    const GeometryParams& P = current.params;
    const std::vector<SurfaceVertex>& V = current.residuals.vertices;
    const std::size_t n = V.size();
    SignReference signs(previous.octree);
    const MotionField motion = estimateMotion(oct, signs, motionBlockLog2(oct.depth()));
    const VertexReference reference(previous.octree, previous.residuals.vertices, previous.decoded);
    for (const auto& v : motion.vectors)
      for (int a = 0; a < 3; ++a) largestMotion = std::max(largestMotion, std::abs(int(v[std::size_t(a)])));

    SheetFrameCache cache;
    VertexFrames frames;
    frames.of.resize(n);
    for (std::size_t i = 0; i < n; ++i) frames.of[i] = cache.index(V[i].corners, V[i].edges);
    frames.frames = cache.frames();
    const std::vector<std::uint32_t> neighbours = earlierFaceNeighbours(oct, V);
    const NormalNeighbourhood intra = P.neighbourhood(neighbours, frames);
    const AxisQuantizer zq = P.quantizer(2);

    std::vector<int> qz(n), qx(n), qy(n);
    for (std::size_t i = 0; i < n; ++i) {
      qx[i] = P.quantize(0, current.residuals.residual[i][0]);
      qy[i] = P.quantize(1, current.residuals.residual[i][1]);
      qz[i] = P.quantize(2, current.residuals.residual[i][2]);
    }
    // Per vertex: the plain reference's normal value, the plane's at the
    // frame origin and at the true x, y (NaN: none), and the plain x bin.
    std::vector<double> plain(n, NAN), plane(n, NAN), planeXY(n, NAN);
    std::vector<int> plainX(n, -1);
    const OctreeLevel& finest = oct.level(oct.depth());
    const Domain& d = oct.domain();
    for (std::size_t i = 0; i < n; ++i) {
      const Key key = finest[V[i].cell].key;
      std::int64_t g[3] = {d.origin[0] + std::int64_t(keyX(key)), d.origin[1] + std::int64_t(keyY(key)),
                           d.origin[2] + std::int64_t(keyZ(key))};
      const std::array<int, 3> mv = motion.at(g[0], g[1], g[2]);
      for (int a = 0; a < 3; ++a) g[a] += mv[std::size_t(a)];
      const LocalFrame& f = frames[i];
      auto local = [&](std::size_t j) {
        const Vec3& p = reference.position(j);
        return f.toLocal({p[0] - double(g[0]), p[1] - double(g[1]), p[2] - double(g[2])});
      };
      // The plain reference, as isoz's referenceBins finds it.
      std::size_t first = 0;
      double best = INFINITY;
      const int same = reference.cellVertices(g[0], g[1], g[2], &first);
      // The plane: every previous vertex of the 27 cells, weighted by its
      // tangential distance from the normal line.
      double S[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}, T[3] = {0, 0, 0};
      int count = 0;
      for (int c = 0; c < 27; ++c) {
        const int dx = c % 3 - 1, dy = c / 3 % 3 - 1, dz = c / 9 - 1;
        std::size_t f0 = 0;
        const int m = reference.cellVertices(g[0] + dx, g[1] + dy, g[2] + dz, &f0);
        for (int j = 0; j < m; ++j) {
          const Vec3 r = local(f0 + std::size_t(j));
          const double d2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
          // The same cell's vertices when it has any, else those around.
          if ((same == 0 || c == 13) && d2 < best) {
            best = d2;
            plain[i] = r[2];
            plainX[i] = same > 0 ? P.quantize(0, r[0]) : -1;
          }
          const double t2 = r[0] * r[0] + r[1] * r[1];
          const double w = 1.0 / ((0.3 + t2) * (0.3 + t2));
          const double u[3] = {1, r[0], r[1]};
          for (int a = 0; a < 3; ++a) {
            for (int b = 0; b < 3; ++b) S[a][b] += w * u[a] * u[b];
            T[a] += w * u[a] * r[2];
          }
          ++count;
        }
      }
      if (count >= 4) {
        auto det = [](const double M[3][3]) {
          return M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
                 M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
        };
        const double D = det(S);
        if (std::fabs(D) > 1e-9 * S[0][0] * S[0][0] * S[0][0]) {
          double c[3];
          for (int col = 0; col < 3; ++col) {
            double A[3][3];
            for (int a = 0; a < 3; ++a)
              for (int b = 0; b < 3; ++b) A[a][b] = b == col ? T[a] : S[a][b];
            c[col] = det(A) / D;
          }
          plane[i] = c[0];
          planeXY[i] = c[0] + c[1] * P.dequantize(0, qx[i]) + c[2] * P.dequantize(1, qy[i]);
        }
      }
    }
    // The neighbours' motion along the normal, against a prediction: the
    // mean of (decoded - predicted) over the earlier face neighbours that
    // have one, projected on this normal.
    auto moved = [&](const std::vector<double>& pred, std::size_t i) {
      double sum = 0;
      int c = 0;
      for (int a = 0; a < 3; ++a) {
        const std::uint32_t j = neighbours[i * 3 + std::size_t(a)];
        if (j == kNoNeighbour || std::isnan(pred[j])) continue;
        const auto& ni = frames[i].axis[2];
        const auto& nj = frames[j].axis[2];
        sum += (P.dequantize(2, qz[j]) - pred[j]) * (ni[0] * nj[0] + ni[1] * nj[1] + ni[2] * nj[2]);
        ++c;
      }
      return c == 0 ? NAN : pred[i] + sum / c;
    };
    std::array<Histogram, kPredictors> h;
    std::vector<std::uint8_t> z8(n);
    for (std::size_t i = 0; i < n; ++i) z8[i] = std::uint8_t(qz[i]);
    for (std::size_t i = 0; i < n; ++i) {
      const double mr = moved(plain, i), mp = moved(plane, i), mxy = moved(planeXY, i);
      if (std::isnan(plain[i]) || std::isnan(mr) || std::isnan(mp) || std::isnan(mxy)) continue;
      const NormalNeighbourhood::Prediction pi = intra.predict(i, z8);
      const int bins[kPredictors] = {zq.binAt(pi.position), zq(plain[i]), zq(mr), zq(mp), zq(mxy)};
      for (int p = 0; p < kPredictors; ++p) h[std::size_t(p)].add(qz[i] - bins[p]);
      if (plainX[i] >= 0) {
        tangentIntra.add(qx[i] - P.quantize(0, 0.0));
        tangentReference.add(qx[i] - plainX[i]);
      }
    }
    std::printf("%s: %zu vertices, %.0f with every prediction; H0 of the normal bin's offset, bits:", paths[k].c_str(),
                n, h[0].total());
    for (int p = 0; p < kPredictors; ++p) {
      std::printf(" %.3f", h[std::size_t(p)].entropy());
      for (std::size_t b = 0; b < all[std::size_t(p)].count.size(); ++b)
        all[std::size_t(p)].count[b] += h[std::size_t(p)].count[b];
    }
    std::printf("\n");
    previous = std::move(current);
  }
  std::printf(
      "\n%zu frame pairs, %.0f vertices with every prediction (normal bins: %d, tangent: %d); "
      "largest block motion %d voxels along an axis\n",
      paths.size() - 1, all[0].total(), previous.params.bins(2), previous.params.bins(0), largestMotion);
  std::printf("%-30s %10s %10s %14s\n", "normal bin predicted by", "H0 bits", "vs intra", "exact share");
  for (int p = 0; p < kPredictors; ++p)
    std::printf("%-30s %10.3f %10.3f %14.3f\n", kNames[p], all[std::size_t(p)].entropy(),
                all[std::size_t(p)].entropy() / all[0].entropy(), all[std::size_t(p)].exact());
  std::printf("%-30s %10.3f %10s %14.3f\n", "tangent x: zero residual", tangentIntra.entropy(), "",
              tangentIntra.exact());
  std::printf("%-30s %10.3f %10.3f %14.3f\n", "tangent x: plain reference", tangentReference.entropy(),
              tangentReference.entropy() / tangentIntra.entropy(), tangentReference.exact());
  return 0;
}
