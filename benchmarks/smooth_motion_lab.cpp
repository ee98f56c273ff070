// Would a smooth sub-voxel motion field pay for an inter frame's normal bins?
//
// Issue 33, item 1, for the vertices (docs/notes/2026-12-24-smooth-motion.md).
// Format 3.1 codes a referenced vertex (its unit cell, moved by the block's
// integer motion, held a previous decoded vertex) with its reference's
// tangents and only its normal bin, the reference's normal bin in context.
// The block motion is integer and piecewise constant; a smooth surface
// motion is neither, so the reference misses the new sheet by the
// sub-voxel remainder. This lab fits a coarse grid of displacement vectors
// (trilinear between nodes, least squares along the normal over the matched
// vertex pairs) and codes every inter frame twice with isoz's own geometry
// coder (GeometryTraversal, the normal and tangent passes, real range-coded
// bytes, no format change):
//
//   block    today's 3.1 coding: the reference moved by the block vector
//   smooth   the same references, tangents and coded normal bins; only the
//            reference's normal bin (the context) changes: the previous
//            decoded surface's tangent plane at the reference (through it
//            and its decoded face neighbours), moved by the field instead
//            of the block vector, met on the line of the reference's
//            tangents along the vertex's normal
//
// Both variants so decode the same vertices (equal distortion by
// construction); only the bytes differ. (A first try that moved the
// reference vertex itself by the field, tangents too, lost 16-22%: the
// field's tangential part moves a reference off its cell's tangent range,
// and a normal offset along the frame's z at fixed tangents is the plane's
// motion divided by the tilt, which jumps from cell to cell; a field along
// z alone lost 18%.)
//
// and adds the field's own cost for `smooth`: the adaptive (Krichevsky-
// Trofimov) code length of every node's quantised vector as a residual from
// the block vector at the node or from the previous frame's field (the
// cheaper per frame, plus one bit), over the nodes the frame's referenced
// vertices touch (the decoder knows them before the geometry).
//
// Each variant keeps its own chain of decoded frames (frame 0: nearest bins
// of an intra frame; each inter frame: its own reconstruction), as a
// decoder would. Simplifications, all alike for both variants: one brick a
// frame, no rate-distortion bins, the geometry parameters of --error from
// each frame's own residuals. Distortion is reported as each decoded
// vertex's distance to the plane through its input position fitted to its
// face neighbours (a proxy of the surface distance; the BD-rate measure is
// benchmarks/sequence_bdrate.py).
//
//   isoz_bench_smooth_motion --error 0.025 FRAME.vdb FRAME.vdb [...]
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <vector>

#include "bench_common.h"
#include "isoz/core/codec/geometry_coding.h"
#include "isoz/core/codec/geometry_params.h"
#include "isoz/core/codec/geometry_traversal.h"
#include "isoz/core/codec/local_frame.h"
#include "isoz/core/codec/surface_vertices.h"
#include "isoz/core/entropy/range_coder.h"
#include "isoz/core/octree/cell_key.h"
#include "isoz/core/reference/motion_field.h"
#include "isoz/core/reference/plane_fit.h"
#include "isoz/core/reference/sign_reference.h"
#include "isoz/core/reference/smooth_motion.h"
#include "isoz/core/reference/vertex_reference.h"
#include "isoz/input/vertex_placement.h"

using namespace isoz;

namespace {

struct Options {
  double error = 0.025;
  int spacingLog2 = 5;  // 2^5 = 32 index units between field nodes
  int stepsLog2 = 3;    // 1/8 voxel steps
  SmoothFitOptions fit;
};

struct Frame {
  SignOctree octree;
  GeometryResiduals residuals;
  std::vector<Vec3> input;  // index space
};

Frame loadFrame(const std::string& path) {
  const InputGrid grid = loadInput(path, {});
  Frame f{buildOctree(grid).octree, {}, {}};
  const std::vector<Vec3> exact = placeVertices(grid, f.octree, surfaceVertices(f.octree), defaultPlacement(grid));
  f.residuals = geometryResiduals(f.octree, exact);
  const Domain& d = f.octree.domain();
  f.input = exact;
  for (Vec3& p : f.input)
    for (int a = 0; a < 3; ++a) p[a] += double(d.origin[a]);
  return f;
}

struct Variant {
  const char* name = "";
  bool smooth = false;
  std::vector<Vec3> previous;  // the previous frame's decoded vertices, lattice coordinates
  double normalBytes = 0, tangentBytes = 0, fieldBytes = 0, distance = 0, far = 0, vertices = 0, referenced = 0;
  SmoothMotion previousField;     // smooth: the previous inter frame's field
  double temporalFieldBytes = 0;  // the fields as residuals from the previous frame's
};

double clampTangent(const GeometryParams& P, int a, double t) {
  return std::min(std::max(t, double(P.lo[std::size_t(a)])), double(P.hi[std::size_t(a)]));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"isoz smooth motion lab: what a smooth sub-voxel motion field saves of an inter frame's geometry"};
  Options o;
  std::vector<std::string> paths;
  app.add_option("frames", paths, "Consecutive frames (.vdb), at least two")->required()->expected(2, 1 << 20);
  app.add_option("--error", o.error, "Largest normal quantisation error, voxels (isoz encode --error)");
  app.add_option("--spacing-log2", o.spacingLog2, "Nodes every 2^N index units (5: 32)");
  app.add_option("--steps-log2", o.stepsLog2, "Node components in steps of 2^-N voxel (3: 1/8)");
  app.add_option("--smooth", o.fit.smooth, "Weight of a grid edge's difference, against 1 a matched pair");
  app.add_option("--anchor", o.fit.anchor, "Weight of a node's distance from its block vector");
  app.add_option("--rounds", o.fit.rounds, "Least-squares rounds (each drops the pairs beyond --reject voxels)");
  app.add_option("--reject", o.fit.reject, "Voxels along the normal beyond which a pair is dropped");
  CLI11_PARSE(app, argc, argv);

  Frame previous = loadFrame(paths[0]);
  EncodeOptions eo;
  eo.normalError = o.error;
  const ContextScheme scheme = ContextScheme::Isoz;
  std::vector<Variant> variants(2);
  variants[0].name = "block (3.1)", variants[0].smooth = false;
  variants[1].name = "smooth", variants[1].smooth = true;
  {  // frame 0: an intra frame's nearest bins
    const GeometryParams P = chooseGeometryParams(eo, {previous.residuals});
    SheetFrameCache cache;
    const OctreeLevel& finest = previous.octree.level(previous.octree.depth());
    std::vector<Vec3> decoded(previous.input.size());
    for (std::size_t i = 0; i < decoded.size(); ++i) {
      const SurfaceVertex& v = previous.residuals.vertices[i];
      Vec3 r;
      for (int a = 0; a < 3; ++a) r[a] = P.dequantize(a, P.quantize(a, previous.residuals.residual[i][a]));
      const Vec3 c = cache.get(v.corners, v.edges).toCell(r);
      const Key k = finest[v.cell].key;
      decoded[i] = {double(keyX(k)) + c[0], double(keyY(k)) + c[1], double(keyZ(k)) + c[2]};
    }
    for (Variant& v : variants) v.previous = decoded;
  }
  std::printf("%-18s %-12s %9s %9s %9s %9s %10s %10s %10s\n", "frame", "variant", "vertices", "refd", "normal B",
              "tangent B", "field B", "total B", "mean dist");
  for (std::size_t k = 1; k < paths.size(); ++k) {
    Frame current = loadFrame(paths[k]);
    const SignOctree& oct = current.octree;
    const Domain& dom = oct.domain();
    const GeometryParams P = chooseGeometryParams(eo, {current.residuals});
    const std::vector<SurfaceVertex>& V = current.residuals.vertices;
    const std::size_t n = V.size();
    const MotionField motion = estimateMotion(oct, SignReference(previous.octree), motionBlockLog2(oct.depth()));
    SheetFrameCache cache;
    VertexFrames frames;
    frames.of.resize(n);
    for (std::size_t i = 0; i < n; ++i) frames.of[i] = cache.index(V[i].corners, V[i].edges);
    frames.frames = cache.frames();
    const std::vector<std::uint32_t> earlier = earlierFaceNeighbours(oct, V);
    std::vector<std::uint32_t> later(3 * n, kNoNeighbour);
    for (std::size_t i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a)
        if (earlier[3 * i + std::size_t(a)] != kNoNeighbour)
          later[3 * std::size_t(earlier[3 * i + std::size_t(a)]) + std::size_t(a)] = std::uint32_t(i);
    // Each vertex's cell (index space) and its surface plane's normal (the
    // encoder's fitted plane through its and its face neighbours' inputs).
    const OctreeLevel& finest = oct.level(oct.depth());
    std::vector<std::array<std::int64_t, 3>> cell(n);
    std::vector<Vec3> planeNormal(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Key key = finest[V[i].cell].key;
      cell[i] = {dom.origin[0] + std::int64_t(keyX(key)), dom.origin[1] + std::int64_t(keyY(key)),
                 dom.origin[2] + std::int64_t(keyZ(key))};
      Vec3 pts[7];
      std::size_t c = 0;
      pts[c++] = current.input[i];
      for (const auto* side : {&earlier, static_cast<const std::vector<std::uint32_t>*>(&later)})
        for (int a = 0; a < 3; ++a) {
          const std::uint32_t j = (*side)[3 * i + std::size_t(a)];
          if (j == kNoNeighbour) continue;
          const Vec3& q = current.input[j];
          const double dx = q[0] - pts[0][0], dy = q[1] - pts[0][1], dz = q[2] - pts[0][2];
          if (dx * dx + dy * dy + dz * dz <= 2.5 * 2.5) pts[c++] = q;
        }
      planeNormal[i] = fittedPlaneNormal(pts, c);
      if (planeNormal[i][0] == 0 && planeNormal[i][1] == 0 && planeNormal[i][2] == 0)
        planeNormal[i] = frames[i].axis[2];
    }
    const NormalNeighbourhood normalNear = P.neighbourhood(earlier, frames);
    const TangentNeighbourhood tangentNear = P.tangentNeighbourhood(earlier, frames);

    for (Variant& var : variants) {
      const VertexReference ref(previous.octree, previous.residuals.vertices, var.previous);
      // The previous decoded surface's normal at each of its vertices.
      std::vector<Vec3> previousNormal;
      if (var.smooth) {
        const std::vector<SurfaceVertex>& PV = previous.residuals.vertices;
        const std::vector<std::uint32_t> pe = earlierFaceNeighbours(previous.octree, PV);
        std::vector<std::uint32_t> pl(pe.size(), kNoNeighbour);
        for (std::size_t i = 0; i < PV.size(); ++i)
          for (int a = 0; a < 3; ++a)
            if (pe[3 * i + std::size_t(a)] != kNoNeighbour)
              pl[3 * std::size_t(pe[3 * i + std::size_t(a)]) + std::size_t(a)] = std::uint32_t(i);
        previousNormal.resize(PV.size());
        for (std::size_t i = 0; i < PV.size(); ++i) {
          Vec3 pts[7];
          std::size_t c = 0;
          pts[c++] = var.previous[i];
          for (const auto* side : {&pe, static_cast<const std::vector<std::uint32_t>*>(&pl)})
            for (int a = 0; a < 3; ++a) {
              const std::uint32_t j = (*side)[3 * i + std::size_t(a)];
              if (j == kNoNeighbour) continue;
              const Vec3& q = var.previous[j];
              const double dx = q[0] - pts[0][0], dy = q[1] - pts[0][1], dz = q[2] - pts[0][2];
              if (dx * dx + dy * dy + dz * dz <= 2.5 * 2.5) pts[c++] = q;
            }
          previousNormal[i] = fittedPlaneNormal(pts, c);  // {0, 0, 0}: no shift
        }
      }
      // Reference bins as referenceBins finds them (the block vector moves
      // the cell; the nearest previous vertex of the moved cell, or of the 26
      // around it), tangents from the reference, the normal target at them
      // (normalsAtReferenceTangents): alike in both variants.
      std::vector<ReferenceBins> bins(n, ReferenceBins{0, 0, 0, 0});
      std::vector<Vec3> local(n, Vec3{0, 0, 0});
      std::vector<std::size_t> chosen(n, 0);  // the reference vertex
      std::vector<double> target(n, 0);       // the normal coordinate coded (unquantised)
      std::vector<std::uint8_t> q[3];
      for (auto& a : q) a.resize(n);
      std::size_t referenced = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const Vec3& r = current.residuals.residual[i];
        for (int a = 0; a < 3; ++a) q[a][i] = std::uint8_t(P.quantize(a, r[a]));
        const std::array<int, 3> mv = motion.at(cell[i][0], cell[i][1], cell[i][2]);
        const std::int64_t g[3] = {cell[i][0] + mv[0], cell[i][1] + mv[1], cell[i][2] + mv[2]};
        double best = INFINITY;
        Vec3 l{0, 0, 0};
        auto consider = [&](std::size_t first, int count) {
          for (int j = 0; j < count; ++j) {
            const Vec3& p = ref.position(first + std::size_t(j));
            const Vec3 t = frames[i].toLocal({p[0] - double(g[0]), p[1] - double(g[1]), p[2] - double(g[2])});
            const double d2 = t[0] * t[0] + t[1] * t[1] + t[2] * t[2];
            if (d2 < best) best = d2, l = t, chosen[i] = first + std::size_t(j);
          }
        };
        std::size_t first = 0;
        const int same = ref.cellVertices(g[0], g[1], g[2], &first);
        if (same > 0) {
          consider(first, same);
        } else {
          const std::uint32_t around = ref.neighbourhood(g[0], g[1], g[2]);
          if (around == 0) continue;
          for (std::uint32_t m = around; m; m &= m - 1) {
            const int c = __builtin_ctz(m);
            consider(first, ref.cellVertices(g[0] + c % 3 - 1, g[1] + c / 3 % 3 - 1, g[2] + c / 9 - 1, &first));
          }
        }
        local[i] = l;
        if (same == 0) {
          bins[i][2] = std::uint8_t(1 + P.quantize(2, l[2]));
          bins[i][3] = 1;
          continue;
        }
        ++referenced;
        for (int a = 0; a < 3; ++a) bins[i][std::size_t(a)] = std::uint8_t(1 + P.quantize(a, l[a]));
        q[0][i] = std::uint8_t(bins[i][0] - 1), q[1][i] = std::uint8_t(bins[i][1] - 1);
        const LocalFrame& fr = frames[i];
        double ml[3];
        const Vec3& m = planeNormal[i];
        for (int a = 0; a < 3; ++a) ml[a] = m[0] * fr.axis[a][0] + m[1] * fr.axis[a][1] + m[2] * fr.axis[a][2];
        double normal = r[2];
        if (std::fabs(ml[2]) >= 0.5) {
          const double tx = clampTangent(P, 0, l[0]), ty = clampTangent(P, 1, l[1]);
          normal += std::max(-1.0, std::min(1.0, -(ml[0] * (tx - r[0]) + ml[1] * (ty - r[1])) / ml[2]));
        }
        target[i] = normal;
        q[2][i] = std::uint8_t(P.quantize(2, normal));
      }
      double thisField = 0;  // this frame's field bytes
      if (var.smooth) {
        // The field D (previous -> this frame's index space) moves the
        // previous decoded surface's tangent plane at each reference (normal
        // m, the plane through the reference and its decoded face
        // neighbours: decoded data) by c = D(p) + mv beyond the block
        // vector; the prediction is where the moved plane meets the line of
        // the reference's tangents along the vertex's normal z: the
        // reference's z plus (m . c) / (m . z). Pairs: the same-cell
        // references, m . D(p) = (target - reference's z)(m . z) - m . mv.
        const SmoothMotion prediction = blockPrediction(motion, dom, o.spacingLog2, o.stepsLog2);
        std::vector<MotionPair> pairs;
        for (std::size_t i = 0; i < n; ++i) {
          if (bins[i][0] == 0) continue;
          const std::array<int, 3> mv = motion.at(cell[i][0], cell[i][1], cell[i][2]);
          const auto& z = frames[i].axis[2];
          const Vec3& m = previousNormal[chosen[i]];
          const double mz = m[0] * z[0] + m[1] * z[1] + m[2] * z[2];
          if (std::fabs(mz) < 0.5) continue;  // no shift there (see below)
          const double t = (target[i] - local[i][2]) * mz - (m[0] * mv[0] + m[1] * mv[1] + m[2] * mv[2]);
          pairs.push_back({ref.position(chosen[i]), m, t});
        }
        auto misfit = [&](const SmoothMotion& field, const std::vector<MotionPair>& ps) {
          double s = 0;
          for (const MotionPair& p : ps) {
            const Vec3 d = field.at(p.p);
            s += std::fabs(p.m[0] * d[0] + p.m[1] * d[1] + p.m[2] * d[2] - p.t);
          }
          return s / double(std::max<std::size_t>(1, ps.size()));
        };
        std::vector<MotionPair> kept;
        SmoothMotion field = fitSmoothMotion(pairs, prediction, o.fit, &kept);
        // Nodes no referenced vertex reads keep the prediction (free to
        // code; the decoder knows the references before the geometry).
        std::vector<bool> read(field.nodes.size(), false);
        for (std::size_t i = 0; i < n; ++i) {
          if (bins[i][2] == 0) continue;
          std::size_t nn[8];
          double w[8];
          field.weights(ref.position(chosen[i]), nn, w);
          for (std::size_t c : nn) read[c] = true;
        }
        for (std::size_t i = 0; i < field.nodes.size(); ++i)
          if (!read[i]) field.nodes[i] = prediction.nodes[i];
        std::fprintf(stderr,
                     "  %zu pairs, mean misfit along the normal (voxels): block field %.4f, fitted %.4f (over the "
                     "%zu pairs kept)\n",
                     pairs.size(), misfit(prediction, pairs), misfit(field, kept), kept.size());
        const std::vector<std::uint8_t> bytes = encodeSmoothMotion(field, prediction);
        if (!(decodeSmoothMotion(bytes.data(), bytes.size(), dom, motion) == field)) {
          std::fprintf(stderr, "isoz: error: the smooth motion did not decode to itself\n");
          return 1;
        }
        thisField = double(bytes.size());
        var.fieldBytes += thisField;
        // The same field as a residual from the previous frame's (its unread
        // nodes then keep that one's values; they change no vertex): the
        // motion of a liquid is coherent in time. Frame 1 has only the block
        // prediction.
        if (var.previousField.nodes.size() == field.nodes.size()) {
          SmoothMotion temporal = field;
          for (std::size_t i = 0; i < field.nodes.size(); ++i)
            if (!read[i]) temporal.nodes[i] = var.previousField.nodes[i];
          var.temporalFieldBytes += double(encodeSmoothMotion(temporal, var.previousField).size());
          var.previousField = temporal;
        } else {
          var.temporalFieldBytes += thisField;
          var.previousField = field;
        }
        const SmoothMotion& quantised = field;
        // The warped reference's normal bin: the context.
        for (std::size_t i = 0; i < n; ++i) {
          if (bins[i][2] == 0) continue;
          const std::array<int, 3> mv = motion.at(cell[i][0], cell[i][1], cell[i][2]);
          const Vec3 d = quantised.at(ref.position(chosen[i]));
          const auto& z = frames[i].axis[2];
          const Vec3& m = previousNormal[chosen[i]];
          const double mz = m[0] * z[0] + m[1] * z[1] + m[2] * z[2];
          if (std::fabs(mz) < 0.5) continue;
          const double shift = (m[0] * (d[0] + mv[0]) + m[1] * (d[1] + mv[1]) + m[2] * (d[2] + mv[2])) / mz;
          bins[i][2] = std::uint8_t(1 + P.quantize(2, local[i][2] + shift));
        }
      }
      {
        std::map<int, double> h;
        double tot = 0;
        for (std::size_t i = 0; i < n; ++i)
          if (bins[i][0] != 0) h[int(q[2][i]) - int(bins[i][2] - 1)] += 1, tot += 1;
        double H = 0;
        for (auto& [v, c] : h) H -= c / tot * std::log2(c / tot);
        std::fprintf(stderr, "  %s: H0(normal bin - reference's) %.3f bits, equal %.3f, of %d bins\n", var.name, H,
                     h[0] / tot, P.binsNormal);
      }
      GeometryModels models(scheme, P.binsTangent, P.binsNormal, true);
      GeometryTraversal<RangeEncoder> traversal(scheme, P.binsTangent, P.binsNormal, models, true);
      RangeEncoder normalCoder, tangentCoder;
      traversal.normalPass(normalCoder, V, q[2], &normalNear, &bins);
      traversal.tangentPass(tangentCoder, V, q[0], q[1], &q[2], &bins, &tangentNear);
      const double nb = double(normalCoder.finish().size()), tb = double(tangentCoder.finish().size());
      // Reconstruct (the decoder's positions) and measure.
      std::vector<Vec3> decoded(n);
      double dist = 0, far = 0;
      for (std::size_t i = 0; i < n; ++i) {
        Vec3 r{P.dequantize(0, q[0][i]), P.dequantize(1, q[1][i]), P.dequantize(2, q[2][i])};
        if (bins[i][0] != 0) r[0] = clampTangent(P, 0, local[i][0]), r[1] = clampTangent(P, 1, local[i][1]);
        const Vec3 c = frames[i].toCell(r);
        decoded[i] = {double(cell[i][0] - dom.origin[0]) + c[0], double(cell[i][1] - dom.origin[1]) + c[1],
                      double(cell[i][2] - dom.origin[2]) + c[2]};
        const Vec3& m = planeNormal[i];
        double e = 0;
        for (int a = 0; a < 3; ++a) e += m[a] * (decoded[i][a] + double(dom.origin[a]) - current.input[i][a]);
        dist += std::fabs(e);
        if (std::fabs(e) > 0.25) far += 1;
      }
      std::printf("%-18s %-12s %9zu %9zu %9.0f %9.0f %10.0f %10.0f %10.4f\n",
                  paths[k].substr(paths[k].find_last_of('/') + 1).c_str(), var.name, n, referenced, nb, tb, thisField,
                  nb + tb + thisField, dist / double(n));
      var.normalBytes += nb, var.tangentBytes += tb;
      var.distance += dist, var.far += far, var.vertices += double(n), var.referenced += double(referenced);
      var.previous = std::move(decoded);
    }
    previous = std::move(current);
  }
  std::printf("\nframes 1-%zu, --error %g, field every %d voxels in 1/%d voxel steps\n", paths.size() - 1, o.error,
              1 << o.spacingLog2, 1 << o.stepsLog2);
  std::printf("%-12s %10s %10s %10s %10s %8s %10s %12s\n", "variant", "normal B", "tangent B", "field B", "total B",
              "ratio", "mean dist", "beyond 0.25");
  const double base = variants[0].normalBytes + variants[0].tangentBytes;
  for (const Variant& v : variants) {
    const double t = v.normalBytes + v.tangentBytes + v.fieldBytes;
    std::printf("%-12s %10.0f %10.0f %10.0f %10.0f %8.3f %10.4f %12.0f\n", v.name, v.normalBytes, v.tangentBytes,
                v.fieldBytes, t, t / base, v.distance / v.vertices, v.far);
  }
  std::printf("(the smooth fields as residuals from the previous frame's field, not the block motion: %.0f B)\n",
              variants[1].temporalFieldBytes);
  return 0;
}
