// How well could any motion predict the next frame of a generated sequence?
//
// Issue 33 (docs/notes/2026-12-24-liquid-inter.md): the closed-tank liquid's
// inter frames cost 0.876 of intra although its surface moves only half a
// voxel a frame. isoz_make_sequence knows the true velocity (liquid_field.h,
// or OpenVDB's EnrightField), so this lab compares, for each pair of frames
// (A = frame k-1, B = frame k), what the previous frame says about B when it
// is moved by
//
//   zero     nothing (the reference where it was)
//   true     the true motion: each point of B traced back over the frame
//            (RK4, 8 substeps) to where it came from in A; what is left is
//            the surface's change that no motion explains (the advection's
//            numerical diffusion, the band's renormalisation, the volume
//            correction, a new drop): what a perfect motion leaves
//   sampleS  the true backward displacement sampled every S voxels (S = 16,
//            32: the smooth motion field's spacings, format 3.2), rounded to
//            1/8 voxel and trilinear between nodes, as the format carries it
//   fitS     the same nodes fitted by least squares to the true
//            displacement's normal part at the surface (all a referenced
//            vertex needs), rounded likewise: the best such a field could do
//
// Two measures per predictor:
//   normal   at each point where B's surface crosses a lattice edge, A's
//            signed distance (voxels) at the predicted origin: the normal
//            offset a referenced vertex's normal bin must code. Printed:
//            median and 90th percentile of |offset|, its signed mean, the
//            share beyond 0.25 voxel, and the memoryless entropy (bits) of
//            the offset quantised to the normal bin width 2e for each
//            --error e: an ideal coder's bits per vertex for the normal bin
//            with that prediction and no other context.
//   signs    lattice points of A's or B's band whose sign in B differs from
//            A's at the predicted origin, against B's surface edges (a
//            measure of its area).
//
// --write-warped DIR writes frame k-1 moved to frame k's time (by the true
// motion and by fit16 / fit32) for liquid_oracle.py, which codes frame k
// against each with isoz itself: the codec's bytes with a perfect reference.
//
// Not a codec: no decoder reads any of this. The entropies only rank the
// predictors (the coder also sees the neighbours); the codec's own bytes
// come from `isoz encode --sequence --json`.
//
//   isoz_bench_liquid_inter [--field liquid|enright] [--fall V --churn V --seed S] [--write-warped DIR]
//                           FRAME.vdb FRAME.vdb [...]
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <openvdb/io/File.h>
#include <openvdb/math/Stencils.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/LevelSetUtil.h>
#include <openvdb/tools/Morphology.h>
#include <openvdb/tools/SignedFloodFill.h>
#include <openvdb/tools/VelocityFields.h>
#include <CLI/CLI.hpp>

#include "liquid_field.h"

namespace {

using openvdb::FloatGrid;
using openvdb::Vec3d;

struct Frame {
  FloatGrid::Ptr grid;
  double time = 0, dx = 1;
  int number = 0;  // the generator's frame number
};

Frame load(const std::string& path) {
  openvdb::io::File file(path);
  file.open();
  Frame f;
  f.grid = openvdb::gridPtrCast<FloatGrid>(file.readGrid("surface"));
  file.close();
  if (!f.grid) throw std::runtime_error(path + ": no FloatGrid 'surface'");
  f.dx = f.grid->voxelSize()[0];
  if (auto t = f.grid->getMetadata<openvdb::DoubleMetadata>("time")) f.time = t->value();
  if (auto k = f.grid->getMetadata<openvdb::Int32Metadata>("frame")) f.number = k->value();
  return f;
}

// World velocity (world units per unit of time) at world point p.
struct Velocity {
  bool enright = false;
  isoz::bench::LiquidField liquid{2.0 / 256, 3.0 / 256, 7};
  openvdb::tools::EnrightField<float> enrightField;
  Vec3d operator()(const Vec3d& p, double t) const {
    const auto v = enright ? enrightField(p, float(t)) : liquid(p, float(t));
    return Vec3d(v[0], v[1], v[2]);
  }
};

// Where the index point x of the frame at time t1 was at time t0 (index units).
Vec3d traceBack(const Velocity& v, const Vec3d& x, double t1, double t0, double dx) {
  const int steps = 8;
  const double h = (t0 - t1) / steps;
  Vec3d p = x * dx;
  double t = t1;
  for (int i = 0; i < steps; ++i) {
    const Vec3d k1 = v(p, t), k2 = v(p + 0.5 * h * k1, t + 0.5 * h), k3 = v(p + 0.5 * h * k2, t + 0.5 * h),
                k4 = v(p + h * k3, t + h);
    p += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    t += h;
  }
  return p / dx;
}

// The backward displacement sampled at nodes every `spacing` index units,
// rounded to 1/8 voxel, trilinear between them (smooth_motion.h's layout).
class NodeField {
 public:
  NodeField(const Velocity& v, const openvdb::CoordBBox& box, int spacing, double t1, double t0, double dx)
      : s_(spacing) {
    for (int a = 0; a < 3; ++a) {
      lo_[a] = int(std::floor(double(box.min()[a]) / s_)) * s_;
      n_[a] = int(std::ceil(double(box.max()[a] + 1 - lo_[a]) / s_)) + 1;
    }
    d_.resize(std::size_t(n_[0]) * n_[1] * n_[2]);
    for (int i = 0; i < n_[0]; ++i)
      for (int j = 0; j < n_[1]; ++j)
        for (int k = 0; k < n_[2]; ++k) {
          const Vec3d x(lo_[0] + i * s_, lo_[1] + j * s_, lo_[2] + k * s_);
          Vec3d d = traceBack(v, x, t1, t0, dx) - x;
          for (int a = 0; a < 3; ++a) d[a] = std::round(d[a] * 8) / 8;
          d_[index(i, j, k)] = d;
        }
  }
  Vec3d at(const Vec3d& x) const {
    std::size_t node[8];
    double w[8];
    corners(x, node, w);
    Vec3d r(0.0);
    for (int k = 0; k < 8; ++k) r += w[k] * d_[node[k]];
    return r;
  }

  // Refits the nodes by least squares to the normal component of the true
  // displacement at surface points (n . D(x) = n . d), as isoz's encoder fits
  // its field to the normal offsets (smooth_motion.h: a smoothness term per
  // grid edge, weight `smooth`, conjugate gradients from the sampled field),
  // then rounds to 1/8 voxel again. Tangential motion costs a referenced
  // vertex nothing, so this is the best a field of this spacing could do.
  void fitNormal(const std::vector<Vec3d>& x, const std::vector<Vec3d>& n, const std::vector<Vec3d>& d, double smooth) {
    const std::size_t m = d_.size();
    auto apply = [&](const std::vector<Vec3d>& v, std::vector<Vec3d>& out) {
      out.assign(m, Vec3d(0.0));
      std::size_t node[8];
      double w[8];
      for (std::size_t i = 0; i < x.size(); ++i) {
        corners(x[i], node, w);
        double r = 0;
        for (int k = 0; k < 8; ++k) r += w[k] * n[i].dot(v[node[k]]);
        for (int k = 0; k < 8; ++k) out[node[k]] += (w[k] * r) * n[i];
      }
      for (int i = 0; i < n_[0]; ++i)
        for (int j = 0; j < n_[1]; ++j)
          for (int k = 0; k < n_[2]; ++k) {
            const std::size_t a = index(i, j, k);
            const int ijk[3] = {i, j, k};
            for (int axis = 0; axis < 3; ++axis) {
              if (ijk[axis] + 1 >= n_[axis]) continue;
              const std::size_t b = index(i + (axis == 0), j + (axis == 1), k + (axis == 2));
              const Vec3d diff = smooth * (v[a] - v[b]);
              out[a] += diff;
              out[b] -= diff;
            }
            out[a] += 1e-6 * v[a];
          }
    };
    std::vector<Vec3d> b(m, Vec3d(0.0)), r, p, q;
    std::size_t node[8];
    double w[8];
    for (std::size_t i = 0; i < x.size(); ++i) {
      corners(x[i], node, w);
      for (int k = 0; k < 8; ++k) b[node[k]] += (w[k] * n[i].dot(d[i])) * n[i];
    }
    apply(d_, q);
    r.resize(m);
    for (std::size_t i = 0; i < m; ++i) r[i] = b[i] - q[i];
    p = r;
    auto dot = [&](const std::vector<Vec3d>& u, const std::vector<Vec3d>& v) {
      double s = 0;
      for (std::size_t i = 0; i < m; ++i) s += u[i].dot(v[i]);
      return s;
    };
    double rr = dot(r, r);
    for (int it = 0; it < 200 && rr > 1e-12; ++it) {
      apply(p, q);
      const double alpha = rr / dot(p, q);
      for (std::size_t i = 0; i < m; ++i) d_[i] += alpha * p[i], r[i] -= alpha * q[i];
      const double next = dot(r, r);
      for (std::size_t i = 0; i < m; ++i) p[i] = r[i] + (next / rr) * p[i];
      rr = next;
    }
    for (Vec3d& v : d_)
      for (int a = 0; a < 3; ++a) v[a] = std::round(v[a] * 8) / 8;
  }

 private:
  std::size_t index(int i, int j, int k) const { return (std::size_t(i) * n_[1] + j) * n_[2] + k; }
  void corners(const Vec3d& x, std::size_t node[8], double w[8]) const {
    double f[3];
    int c[3];
    for (int a = 0; a < 3; ++a) {
      const double u = std::clamp((x[a] - lo_[a]) / s_, 0.0, double(n_[a] - 1) - 1e-9);
      c[a] = std::min(int(u), n_[a] - 2);
      f[a] = u - c[a];
    }
    for (int corner = 0; corner < 8; ++corner) {
      w[corner] = 1;
      int ijk[3];
      for (int a = 0; a < 3; ++a) {
        const int bit = (corner >> a) & 1;
        ijk[a] = c[a] + bit;
        w[corner] *= bit ? f[a] : 1 - f[a];
      }
      node[corner] = index(ijk[0], ijk[1], ijk[2]);
    }
  }
  int s_, lo_[3], n_[3];
  std::vector<Vec3d> d_;
};

// Summary of one predictor's normal offsets.
struct Offsets {
  std::vector<double> v;
  void add(double x) { v.push_back(x); }
  double quantile(double q) {
    std::vector<double> a(v.size());
    std::transform(v.begin(), v.end(), a.begin(), [](double x) { return std::abs(x); });
    std::nth_element(a.begin(), a.begin() + std::ptrdiff_t(q * double(a.size() - 1)), a.end());
    return a[std::size_t(q * double(a.size() - 1))];
  }
  double mean() const {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? 0 : s / double(v.size());
  }
  double beyond(double b) const {
    return double(std::count_if(v.begin(), v.end(), [&](double x) { return std::abs(x) > b; })) / double(v.size());
  }
  // Bits per point of the offset quantised to bins of `width` voxels.
  double entropy(double width) const {
    std::map<long, std::size_t> n;
    for (double x : v) ++n[std::lround(x / width)];
    double h = 0;
    for (const auto& [bin, c] : n) {
      const double p = double(c) / double(v.size());
      h -= p * std::log2(p);
    }
    return h;
  }
};

Velocity velocityOf(const std::string& field, double fall, double churn, unsigned seed) {
  Velocity v;
  v.enright = field == "enright";
  v.liquid = isoz::bench::LiquidField(fall / 256.0, churn / 256.0, seed);
  return v;
}

int run(const Velocity& velocity, const std::vector<double>& errors, const std::vector<std::string>& paths,
        const std::string& warpedDir) {
  const char* names[] = {"zero", "true", "sample16", "sample32", "fit16", "fit32"};
  constexpr int kPredictors = 6;
  Offsets total[kPredictors];
  double flipsTotal[kPredictors] = {}, edgesTotal = 0;

  if (!warpedDir.empty()) std::filesystem::create_directories(warpedDir);
  Frame a = load(paths.at(0));
  for (std::size_t f = 1; f < paths.size(); ++f) {
    Frame b = load(paths[f]);
    const double dx = b.dx;
    openvdb::CoordBBox box = b.grid->evalActiveVoxelBoundingBox();
    box.expand(a.grid->evalActiveVoxelBoundingBox());
    box.expand(8);
    FloatGrid::ConstAccessor accB = b.grid->getConstAccessor(), accA = a.grid->getConstAccessor(),
                             accSample = a.grid->getConstAccessor();  // the sampler keeps a reference
    const openvdb::tools::GridSampler<FloatGrid::ConstAccessor, openvdb::tools::BoxSampler> sampleA(
        accSample, a.grid->transform());
    auto phiA = [&](const Vec3d& x) { return double(sampleA.isSample(x)) / dx; };  // voxels
    const openvdb::tools::GridSampler<FloatGrid::ConstAccessor, openvdb::tools::BoxSampler> sampleB(
        accB, b.grid->transform());

    // B's surface points (lattice edge crossings), their normals and true
    // backward displacements.
    std::vector<Vec3d> points, normals, moves;
    for (auto it = b.grid->cbeginValueOn(); it; ++it) {
      const openvdb::Coord c = it.getCoord();
      const double v0 = *it;
      for (int axis = 0; axis < 3; ++axis) {
        openvdb::Coord n = c;
        n[axis] += 1;
        const double v1 = accB.getValue(n);
        if ((v0 < 0) == (v1 < 0)) continue;
        Vec3d x = c.asVec3d();
        x[axis] += v0 / (v0 - v1);
        Vec3d g;
        for (int k = 0; k < 3; ++k) {
          Vec3d h(0.0);
          h[k] = 0.5;
          g[k] = sampleB.isSample(x + h) - sampleB.isSample(x - h);
        }
        points.push_back(x);
        normals.push_back(g.length() > 0 ? g / g.length() : Vec3d(0, 1, 0));
        moves.push_back(traceBack(velocity, x, b.time, a.time, dx) - x);
      }
    }
    const NodeField sample16(velocity, box, 16, b.time, a.time, dx), sample32(velocity, box, 32, b.time, a.time, dx);
    NodeField fit16 = sample16, fit32 = sample32;
    fit16.fitNormal(points, normals, moves, 0.25);
    fit32.fitNormal(points, normals, moves, 0.25);
    const NodeField* fields[] = {&sample16, &sample32, &fit16, &fit32};
    auto origin = [&](int p, const Vec3d& x) -> Vec3d {
      if (p == 0) return x;
      if (p == 1) return traceBack(velocity, x, b.time, a.time, dx);
      return x + fields[p - 2]->at(x);
    };

    // Normal offsets at B's surface edges.
    Offsets frame[kPredictors];
    const std::size_t edges = points.size();
    for (std::size_t i = 0; i < edges; ++i)
      for (int p = 0; p < kPredictors; ++p)
        frame[p].add(p == 1 ? phiA(points[i] + moves[i]) : phiA(origin(p, points[i])));
    // Sign changes over both frames' bands.
    openvdb::BoolGrid::Ptr mask = openvdb::BoolGrid::create(false);
    mask->topologyUnion(*b.grid);
    mask->topologyUnion(*a.grid);
    double flips[kPredictors] = {};
    for (auto it = mask->cbeginValueOn(); it; ++it) {
      const openvdb::Coord c = it.getCoord();
      const bool inB = accB.getValue(c) < 0;
      for (int p = 0; p < kPredictors; ++p) {
        const bool inA = p == 0 ? accA.getValue(c) < 0 : phiA(origin(p, c.asVec3d())) < 0;
        flips[p] += inA != inB;
      }
    }
    if (!warpedDir.empty()) {
      // A's signed distance at each lattice point's origin, over both frames'
      // bands (one voxel wider): A moved to B's time.
      openvdb::BoolGrid::Ptr band = openvdb::BoolGrid::create(false);
      band->topologyUnion(*b.grid);
      band->topologyUnion(*a.grid);
      openvdb::tools::dilateActiveValues(band->tree(), 1);
      const char* kinds[] = {"true", "fit16", "fit32"};
      const int predictor[] = {1, 4, 5};
      for (int w = 0; w < 3; ++w) {
        FloatGrid::Ptr moved = FloatGrid::create(a.grid->background());
        moved->setTransform(b.grid->transform().copy());
        FloatGrid::Accessor out = moved->getAccessor();
        for (auto it = band->cbeginValueOn(); it; ++it)
          out.setValue(it.getCoord(), sampleA.isSample(origin(predictor[w], it.getCoord().asVec3d())));
        openvdb::tools::signedFloodFill(moved->tree());
        moved->setName("surface");
        moved->setGridClass(openvdb::GRID_LEVEL_SET);
        moved->insertMeta("time", openvdb::DoubleMetadata(b.time));
        moved->insertMeta("frame", openvdb::Int32Metadata(b.number));
        char name[64];
        std::snprintf(name, sizeof name, "/%s_%04d.vdb", kinds[w], b.number);
        openvdb::io::File file(warpedDir + name);
        file.write({moved});
        file.close();
      }
    }
    // How far the surface's points travel, and how much of it is along the normal.
    Offsets travel, across;
    for (std::size_t i = 0; i < edges; ++i) {
      travel.add(moves[i].length());
      across.add(normals[i].dot(moves[i]));
    }
    std::printf(
        "frame %zu (t %.3f -> %.3f): %zu surface edges; true travel median %.3f p90 %.3f vox, its normal part median "
        "%.3f p90 %.3f vox\n",
        f, a.time, b.time, edges, travel.quantile(0.5), travel.quantile(0.9), across.quantile(0.5),
        across.quantile(0.9));
    for (int p = 0; p < kPredictors; ++p) {
      std::printf(
          "  %-8s |offset| median %.3f p90 %.3f vox, mean %+.3f, beyond 0.25 vox %.2f%%; sign flips %.0f (%.1f%% of "
          "edges); H",
          names[p], frame[p].quantile(0.5), frame[p].quantile(0.9), frame[p].mean(), 100 * frame[p].beyond(0.25),
          flips[p], 100 * flips[p] / double(edges));
      for (double e : errors) std::printf(" %.2f", frame[p].entropy(2 * e));
      std::printf(" bits (--error");
      for (double e : errors) std::printf(" %g", e);
      std::printf(")\n");
      total[p].v.insert(total[p].v.end(), frame[p].v.begin(), frame[p].v.end());
      flipsTotal[p] += flips[p];
    }
    edgesTotal += double(edges);
    std::fflush(stdout);
    a = std::move(b);
  }
  std::printf("all %zu pairs: %.0f surface edges\n", paths.size() - 1, edgesTotal);
  for (int p = 0; p < kPredictors; ++p) {
    std::printf(
        "  %-8s |offset| median %.3f p90 %.3f vox, mean %+.3f, beyond 0.25 vox %.2f%%; sign flips %.1f%% of edges; H",
        names[p], total[p].quantile(0.5), total[p].quantile(0.9), total[p].mean(), 100 * total[p].beyond(0.25),
        100 * flipsTotal[p] / edgesTotal);
    for (double e : errors) std::printf(" %.2f", total[p].entropy(2 * e));
    std::printf(" bits\n");
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"What the previous frame, moved by no, the true or a sampled true motion, predicts of the next"};
  std::string field = "liquid";
  double fall = 2.0, churn = 3.0;
  unsigned seed = 7;
  std::vector<double> errors{0.1, 0.05, 0.025, 0.0125};
  std::vector<std::string> paths;
  app.add_option("--field", field, "The sequence's velocity: liquid (isoz_make_sequence liquid) or enright")
      ->check(CLI::IsMember({"liquid", "enright"}));
  app.add_option("--fall", fall, "liquid: --fall of isoz_make_sequence (voxels a frame at 256^3)");
  app.add_option("--churn", churn, "liquid: --churn of isoz_make_sequence");
  app.add_option("--seed", seed, "liquid: --seed of isoz_make_sequence");
  app.add_option("--errors", errors, "--error values whose normal bins (2e voxels wide) the entropies use")
      ->delimiter(',');
  std::string warpedDir;
  app.add_option("--write-warped", warpedDir,
                 "Also write each frame k-1 moved to frame k's time by the true motion and by the fitted fields, as "
                 "DIR/{true,fit16,fit32}_NNNN.vdb (NNNN: frame k's number), for `isoz encode --sequence A' B`: the "
                 "codec's own bytes of frame k against a reference moved by that motion");
  app.add_option("frames", paths, "Consecutive frames (.vdb, grid 'surface', 'time' metadata)")->required();
  CLI11_PARSE(app, argc, argv);
  openvdb::initialize();
  try {
    return run(velocityOf(field, fall, churn, seed), errors, paths, warpedDir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "isoz_bench_liquid_inter: error: %s\n", e.what());
    return 1;
  }
}
