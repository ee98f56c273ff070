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
//   surfS    nodes every S voxels fitted to the surfaces alone, no velocity:
//            A's signed distance at x + D(x) made to vanish at B's surface
//            points (Gauss-Newton rounds of isoz's fitSmoothMotion), rounded
//            likewise: what an encoder could fit and send (fitToSurface);
//            "field" is its bytes as isoz codes a 3.2 field
//   dzero, dsurfS  (with --previous-decoded) the same against frame k-1 as
//            the decoder has it (`isoz decode F.isoz -o F.vdb`): unmoved, and
//            a surface fit to it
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
// motion, fit16 / fit32, and surfin16 / surfin32: the surface fits; with
// --previous-decoded also surf16 / surf32, the decoded frame k-1 warped by
// its own surface fit) for liquid_oracle.py, which codes frame k against
// each with isoz itself: the codec's bytes with that reference re-meshed in
// frame k's cells (docs/notes/2026-12-25-remeshed-warp-lab.md).
//
// Not a codec: no decoder reads any of this. The entropies only rank the
// predictors (the coder also sees the neighbours); the codec's own bytes
// come from `isoz encode --sequence --json`.
//
//   isoz_bench_liquid_inter [--field liquid|enright] [--fall V --churn V --seed S] [--write-warped DIR]
//                           [--previous-decoded D0.vdb,D1.vdb,...] [--surface-only] [--rounds N]
//                           FRAME.vdb FRAME.vdb [...]
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <functional>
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

#include "isoz/core/octree/domain.h"
#include "isoz/core/reference/smooth_motion.h"
#include "isoz/mesh_io.h"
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

// A field the encoder could fit from the two surfaces alone (issue 33,
// item 2's design; docs/notes/2026-12-25-remeshed-warp-lab.md): nodes every
// 2^spacingLog2 voxels such that A's signed distance at x + D(x) vanishes at
// B's surface points x, no velocity used. Gauss-Newton: each round
// linearises phiA(x + D(x)) around the current field, which makes one pair
// m . D(x) = m . D0(x) - phiA(x + D0(x)) / |g| per point (m, g: A's unit
// normal and gradient at the current origin), solved by isoz's own fit
// (fitSmoothMotion: smoothness 0.25 per grid edge, a weak anchor to the
// current field, which damps the step; pairs more than 0.75 voxel off
// dropped), rounded to 1/8 voxel as the format's field is. A surface
// sliding along itself shows nothing here, and needs nothing: a Dual
// Contouring vertex depends on the shape in its cell, not on where the
// material went.
template <class Phi>
isoz::SmoothMotion fitToSurface(const Phi& phiA, const std::vector<Vec3d>& points, const isoz::Domain& domain,
                                int spacingLog2, const isoz::SmoothMotion* start, int rounds) {
  isoz::SmoothMotion field = isoz::SmoothMotion::forDomain(domain, spacingLog2, 3);
  if (start) {  // coarse to fine: the coarser field at this one's nodes
    const int spacing = 1 << spacingLog2;
    for (int z = 0; z < field.nodesPerAxis; ++z)
      for (int y = 0; y < field.nodesPerAxis; ++y)
        for (int x = 0; x < field.nodesPerAxis; ++x) {
          const isoz::Vec3 at = start->at({double(field.origin[0] + x * spacing), double(field.origin[1] + y * spacing),
                                           double(field.origin[2] + z * spacing)});
          for (int a = 0; a < 3; ++a)
            field.nodes[field.node(x, y, z)][std::size_t(a)] = std::int32_t(std::lround(at[std::size_t(a)] * 8));
        }
  }
  for (int round = 0; round < rounds; ++round) {
    std::vector<isoz::MotionPair> pairs;
    pairs.reserve(points.size());
    for (const Vec3d& x : points) {
      const isoz::Vec3 d = field.at({x[0], x[1], x[2]});
      const Vec3d o = x + Vec3d(d[0], d[1], d[2]);
      const double phi = phiA(o);
      Vec3d g;
      for (int k = 0; k < 3; ++k) {
        Vec3d h(0.0);
        h[k] = 0.5;
        g[k] = phiA(o + h) - phiA(o - h);
      }
      const double len = g.length();
      if (len < 0.5 || std::abs(phi) > 2.5) continue;  // outside A's band: no surface to meet
      const Vec3d m = g / len;
      pairs.push_back({{x[0], x[1], x[2]}, {m[0], m[1], m[2]}, m[0] * d[0] + m[1] * d[1] + m[2] * d[2] - phi / len});
    }
    field = isoz::fitSmoothMotion(pairs, field);
  }
  // Nodes no point of B reads are left at zero (the basis), free to code,
  // as isoz's codeSmoothMotion leaves them at its prediction.
  std::vector<char> read(field.nodes.size(), 0);
  for (const Vec3d& x : points) {
    std::size_t at[8];
    double w[8];
    field.weights({x[0], x[1], x[2]}, at, w);
    for (int k = 0; k < 8; ++k) read[at[k]] |= w[k] > 0;
  }
  for (std::size_t i = 0; i < read.size(); ++i)
    if (!read[i]) field.nodes[i] = {0, 0, 0};
  return field;
}

// The field's bytes as isoz codes a 3.2 field (encodeSmoothMotion): against
// zero (no block motion here) or, where given, against the previous frame's
// field, the smaller.
std::size_t fieldBytes(const isoz::SmoothMotion& field, const isoz::SmoothMotion* previous) {
  isoz::SmoothMotion zero = field;
  for (auto& n : zero.nodes) n = {0, 0, 0};
  std::size_t bytes = isoz::encodeSmoothMotion(field, zero).size();
  if (previous && previous->nodes.size() == field.nodes.size())
    bytes = std::min(bytes, isoz::encodeSmoothMotion(field, *previous, isoz::SmoothMotionBasis::PreviousField).size());
  return bytes;
}

// A decoder's cheaper way to the warped reference's Hermite data, timed:
// the previous decoded mesh (index space) moved into this frame by the
// backward field (x with x + D(x) = p, two fixed-point steps from p), and
// its triangles scan-converted onto the lattice lines of all three axes:
// each crossing of a lattice edge with its point and the triangle's normal,
// what a Dual Contouring vertex of the warped surface is computed from. No
// distance band. Returns the crossings; `seconds` the CPU of both steps.
struct Crossing {
  openvdb::Coord edge;  // the edge from `edge` along `axis`
  int axis;
  float t;  // where along it (0..1)
  Vec3d normal;
};
std::vector<Crossing> scanWarpedMesh(const isoz::PolygonMesh& mesh, const openvdb::math::Transform& xform,
                                     const isoz::SmoothMotion& field, double& seconds) {
  const std::clock_t start = std::clock();
  std::vector<Vec3d> p(mesh.positions.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3d q = xform.worldToIndex(Vec3d(mesh.positions[i][0], mesh.positions[i][1], mesh.positions[i][2]));
    Vec3d x = q;
    for (int step = 0; step < 2; ++step) {
      const isoz::Vec3 d = field.at({x[0], x[1], x[2]});
      x = q - Vec3d(d[0], d[1], d[2]);
    }
    p[i] = x;
  }
  std::vector<Crossing> out;
  out.reserve(mesh.positions.size() * 2);
  for (std::size_t f = 0; f < mesh.faceCount(); ++f) {
    const std::uint32_t* v = mesh.face(f);
    for (std::size_t k = 1; k + 1 < mesh.faceSize(f); ++k) {
      const Vec3d& a = p[v[0]];
      const Vec3d& b = p[v[k]];
      const Vec3d& c = p[v[k + 1]];
      const Vec3d n = (b - a).cross(c - a);
      for (int axis = 0; axis < 3; ++axis) {
        const int u = (axis + 1) % 3, w = (axis + 2) % 3;
        const double area = (b[u] - a[u]) * (c[w] - a[w]) - (c[u] - a[u]) * (b[w] - a[w]);
        if (std::abs(area) < 1e-12) continue;  // edge-on to these lines
        const int u0 = int(std::ceil(std::min({a[u], b[u], c[u]}))), u1 = int(std::floor(std::max({a[u], b[u], c[u]})));
        const int w0 = int(std::ceil(std::min({a[w], b[w], c[w]}))), w1 = int(std::floor(std::max({a[w], b[w], c[w]})));
        for (int iu = u0; iu <= u1; ++iu)
          for (int iw = w0; iw <= w1; ++iw) {
            // Barycentric coordinates of the line (iu, iw) in the projected triangle.
            const double l1 = ((iu - a[u]) * (c[w] - a[w]) - (c[u] - a[u]) * (iw - a[w])) / area;
            const double l2 = ((b[u] - a[u]) * (iw - a[w]) - (iu - a[u]) * (b[w] - a[w])) / area;
            if (l1 < 0 || l2 < 0 || l1 + l2 > 1) continue;
            const double t = a[axis] + l1 * (b[axis] - a[axis]) + l2 * (c[axis] - a[axis]);
            openvdb::Coord e;
            e[axis] = int(std::floor(t));
            e[u] = iu;
            e[w] = iw;
            out.push_back({e, axis, float(t - std::floor(t)), n});
          }
      }
    }
  }
  seconds = double(std::clock() - start) / CLOCKS_PER_SEC;
  return out;
}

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

// The predictors, by index. dzero, dsurf16 and dsurf32 exist only with
// --previous-decoded: A is then frame k-1 as the decoder has it, and their
// offsets are measured against it. dsurf8 (nodes every 8 voxels, from
// dsurf16) only with --fine too.
enum Predictor {
  kZero,
  kTrue,
  kSample16,
  kSample32,
  kFit16,
  kFit32,
  kSurf16,
  kSurf32,
  kDZero,
  kDSurf16,
  kDSurf32,
  kDSurf8
};
constexpr int kPredictors = 12;
const char* const kNames[kPredictors] = {"zero",   "true",   "sample16", "sample32", "fit16",   "fit32",
                                         "surf16", "surf32", "dzero",    "dsurf16",  "dsurf32", "dsurf8"};

struct RunOptions {
  std::vector<double> errors;
  std::string warpedDir;
  std::vector<std::string> decoded;  // frame k-1 decoded, one per pair (may be empty)
  bool surfaceOnly = false;          // skip the true motion and the fields fitted to it
  int rounds = 4;                    // Gauss-Newton rounds of the surface fits
  bool fine = false;                 // also fit the decoded A every 8 voxels (dsurf8)
  std::vector<std::string> meshes;   // frame k-1's decoded mesh, one per pair: time the mesh warp
};

// Writes the level set `value` over `band` to `path`; returns the CPU
// seconds of the sampling alone (what a decoder's warp would cost).
double writeLevelSet(const FloatGrid& like, const openvdb::BoolGrid& band, double time, int number,
                     const std::function<float(const openvdb::Coord&)>& value, const std::string& path) {
  FloatGrid::Ptr moved = FloatGrid::create(like.background());
  moved->setTransform(like.transform().copy());
  FloatGrid::Accessor out = moved->getAccessor();
  const std::clock_t start = std::clock();
  for (auto it = band.cbeginValueOn(); it; ++it) out.setValue(it.getCoord(), value(it.getCoord()));
  const double seconds = double(std::clock() - start) / CLOCKS_PER_SEC;
  openvdb::tools::signedFloodFill(moved->tree());
  moved->setName("surface");
  moved->setGridClass(openvdb::GRID_LEVEL_SET);
  moved->insertMeta("time", openvdb::DoubleMetadata(time));
  moved->insertMeta("frame", openvdb::Int32Metadata(number));
  openvdb::io::File file(path);
  file.write({moved});
  file.close();
  return seconds;
}

int run(const Velocity& velocity, const std::vector<std::string>& paths, const RunOptions& o) {
  if (!o.decoded.empty() && o.decoded.size() + 1 != paths.size())
    throw std::runtime_error("--previous-decoded needs one file per pair (" + std::to_string(paths.size() - 1) + ")");
  bool active[kPredictors];
  for (int p = 0; p < kPredictors; ++p)
    active[p] = (p < kDZero || !o.decoded.empty()) && (p != kDSurf8 || o.fine) &&
                !(o.surfaceOnly && (p == kTrue || p == kSample16 || p == kSample32 || p == kFit16 || p == kFit32));
  Offsets total[kPredictors];
  double flipsTotal[kPredictors] = {}, edgesTotal = 0;
  std::size_t fieldBytesTotal[kPredictors] = {};

  if (!o.warpedDir.empty()) std::filesystem::create_directories(o.warpedDir);
  Frame a = load(paths.at(0));
  isoz::SmoothMotion previousField[kPredictors];
  for (std::size_t f = 1; f < paths.size(); ++f) {
    Frame b = load(paths[f]);
    Frame dec;
    if (!o.decoded.empty()) dec = load(o.decoded[f - 1]);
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
    FloatGrid::Ptr decGrid = dec.grid ? dec.grid : a.grid;
    FloatGrid::ConstAccessor accDec = decGrid->getConstAccessor();
    const openvdb::tools::GridSampler<FloatGrid::ConstAccessor, openvdb::tools::BoxSampler> sampleDec(
        accDec, decGrid->transform());
    auto phiDec = [&](const Vec3d& x) { return double(sampleDec.isSample(x)) / dx; };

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
        moves.push_back(active[kTrue] ? traceBack(velocity, x, b.time, a.time, dx) - x : Vec3d(0.0));
      }
    }
    std::vector<NodeField> nodeFields;  // sample16, sample32, fit16, fit32
    if (active[kSample16]) {
      nodeFields.emplace_back(velocity, box, 16, b.time, a.time, dx);
      nodeFields.emplace_back(velocity, box, 32, b.time, a.time, dx);
      nodeFields.push_back(nodeFields[0]);
      nodeFields.push_back(nodeFields[1]);
      nodeFields[2].fitNormal(points, normals, moves, 0.25);
      nodeFields[3].fitNormal(points, normals, moves, 0.25);
    }
    // The surface fits: A's (input) and the decoded A's, 32 first, then 16 from it.
    isoz::Domain domain;
    for (int k = 0; k < 3; ++k) domain.origin[std::size_t(k)] = box.min()[k];
    const int extent = std::max({box.dim()[0], box.dim()[1], box.dim()[2]});
    while ((1 << domain.levels) < extent) ++domain.levels;
    isoz::SmoothMotion surf[kPredictors];
    const std::clock_t t0 = std::clock();  // CPU: the machine may be loaded
    surf[kSurf32] = fitToSurface(phiA, points, domain, 5, nullptr, o.rounds);
    surf[kSurf16] = fitToSurface(phiA, points, domain, 4, &surf[kSurf32], o.rounds);
    const double fitSeconds = double(std::clock() - t0) / CLOCKS_PER_SEC;
    if (dec.grid) {
      surf[kDSurf32] = fitToSurface(phiDec, points, domain, 5, nullptr, o.rounds);
      surf[kDSurf16] = fitToSurface(phiDec, points, domain, 4, &surf[kDSurf32], o.rounds);
      if (o.fine) surf[kDSurf8] = fitToSurface(phiDec, points, domain, 3, &surf[kDSurf16], o.rounds);
    }
    std::size_t bytes[kPredictors] = {};
    for (int p : {kSurf16, kSurf32, kDSurf16, kDSurf32, kDSurf8})
      if (active[p]) {
        bytes[p] = fieldBytes(surf[p], f > 1 ? &previousField[p] : nullptr);
        fieldBytesTotal[p] += bytes[p];
        previousField[p] = surf[p];
      }
    if (!o.meshes.empty() && dec.grid) {
      double seconds = 0;
      const isoz::PolygonMesh mesh = isoz::readMesh(o.meshes[f - 1]);
      const std::vector<Crossing> crossings = scanWarpedMesh(mesh, b.grid->transform(), surf[kDSurf16], seconds);
      std::printf(
          "  mesh warp (dsurf16): %zu vertices moved, %zu faces scanned, %zu lattice-edge crossings (B has %zu) "
          "in %.3f s CPU\n",
          mesh.vertexCount(), mesh.faceCount(), crossings.size(), points.size(), seconds);
    }
    auto origin = [&](int p, const Vec3d& x) -> Vec3d {
      switch (p) {
        case kZero:
        case kDZero:
          return x;
        case kTrue:
          return traceBack(velocity, x, b.time, a.time, dx);
        case kSample16:
        case kSample32:
        case kFit16:
        case kFit32:
          return x + nodeFields[std::size_t(p - kSample16)].at(x);
        default: {
          const isoz::Vec3 d = surf[p].at({x[0], x[1], x[2]});
          return x + Vec3d(d[0], d[1], d[2]);
        }
      }
    };
    auto phiOf = [&](int p, const Vec3d& x) { return p >= kDZero ? phiDec(x) : phiA(x); };

    // Normal offsets at B's surface edges.
    Offsets frame[kPredictors];
    const std::size_t edges = points.size();
    for (std::size_t i = 0; i < edges; ++i)
      for (int p = 0; p < kPredictors; ++p)
        if (active[p]) frame[p].add(p == kTrue ? phiA(points[i] + moves[i]) : phiOf(p, origin(p, points[i])));
    // Sign changes over both frames' bands.
    openvdb::BoolGrid::Ptr mask = openvdb::BoolGrid::create(false);
    mask->topologyUnion(*b.grid);
    mask->topologyUnion(*a.grid);
    double flips[kPredictors] = {};
    for (auto it = mask->cbeginValueOn(); it; ++it) {
      const openvdb::Coord c = it.getCoord();
      const bool inB = accB.getValue(c) < 0;
      for (int p = 0; p < kPredictors; ++p) {
        if (!active[p]) continue;
        const bool inA = p == kZero ? accA.getValue(c) < 0 : phiOf(p, origin(p, c.asVec3d())) < 0;
        flips[p] += inA != inB;
      }
    }
    if (!o.warpedDir.empty()) {
      // A's signed distance at each lattice point's origin, over both frames'
      // bands (one voxel wider): A moved to B's time.
      openvdb::BoolGrid::Ptr band = openvdb::BoolGrid::create(false);
      band->topologyUnion(*b.grid);
      band->topologyUnion(*a.grid);
      if (dec.grid) band->topologyUnion(*dec.grid);
      openvdb::tools::dilateActiveValues(band->tree(), 1);
      const std::pair<const char*, int> kinds[] = {{"true", kTrue},       {"fit16", kFit16},     {"fit32", kFit32},
                                                   {"surfin16", kSurf16}, {"surfin32", kSurf32}, {"surf16", kDSurf16},
                                                   {"surf32", kDSurf32},  {"surf8", kDSurf8}};
      for (const auto& kindAndPredictor : kinds) {
        const char* kind = kindAndPredictor.first;
        const int p = kindAndPredictor.second;
        if (!active[p]) continue;
        const auto& sampler = p >= kDZero ? sampleDec : sampleA;
        char name[64];
        std::snprintf(name, sizeof name, "/%s_%04d.vdb", kind, b.number);
        const double seconds = writeLevelSet(
            *b.grid, *band, b.time, b.number,
            [&](const openvdb::Coord& c) { return sampler.isSample(origin(p, c.asVec3d())); }, o.warpedDir + name);
        if (p >= kSurf16)
          std::printf("  warp %s: %zu band points sampled in %.3f s CPU\n", kind, band->activeVoxelCount(), seconds);
      }
    }
    // How far the surface's points travel, and how much of it is along the normal.
    Offsets travel, across;
    for (std::size_t i = 0; i < edges; ++i) {
      travel.add(moves[i].length());
      across.add(normals[i].dot(moves[i]));
    }
    std::printf("frame %zu (t %.3f -> %.3f): %zu surface edges; surface fits (A: 32, then 16) %.2f s CPU", f, a.time,
                b.time, edges, fitSeconds);
    if (active[kTrue])
      std::printf("; true travel median %.3f p90 %.3f vox, its normal part median %.3f p90 %.3f vox",
                  travel.quantile(0.5), travel.quantile(0.9), across.quantile(0.5), across.quantile(0.9));
    std::printf("\n");
    for (int p = 0; p < kPredictors; ++p) {
      if (!active[p]) continue;
      std::printf(
          "  %-8s |offset| median %.3f p90 %.3f vox, mean %+.3f, beyond 0.25 vox %.2f%%; sign flips %.0f (%.1f%% of "
          "edges); H",
          kNames[p], frame[p].quantile(0.5), frame[p].quantile(0.9), frame[p].mean(), 100 * frame[p].beyond(0.25),
          flips[p], 100 * flips[p] / double(edges));
      for (double e : o.errors) std::printf(" %.2f", frame[p].entropy(2 * e));
      std::printf(" bits (--error");
      for (double e : o.errors) std::printf(" %g", e);
      std::printf(")");
      if (bytes[p]) std::printf("; field %zu B", bytes[p]);
      std::printf("\n");
      total[p].v.insert(total[p].v.end(), frame[p].v.begin(), frame[p].v.end());
      flipsTotal[p] += flips[p];
    }
    edgesTotal += double(edges);
    std::fflush(stdout);
    a = std::move(b);
  }
  std::printf("all %zu pairs: %.0f surface edges\n", paths.size() - 1, edgesTotal);
  for (int p = 0; p < kPredictors; ++p) {
    if (!active[p]) continue;
    std::printf(
        "  %-8s |offset| median %.3f p90 %.3f vox, mean %+.3f, beyond 0.25 vox %.2f%%; sign flips %.1f%% of edges; H",
        kNames[p], total[p].quantile(0.5), total[p].quantile(0.9), total[p].mean(), 100 * total[p].beyond(0.25),
        100 * flipsTotal[p] / edgesTotal);
    for (double e : o.errors) std::printf(" %.2f", total[p].entropy(2 * e));
    std::printf(" bits");
    if (fieldBytesTotal[p]) std::printf("; field %zu B", fieldBytesTotal[p]);
    std::printf("\n");
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "What the previous frame, moved by no, the true, a sampled true or a surface-fitted motion, predicts "
      "of the next"};
  std::string field = "liquid";
  double fall = 2.0, churn = 3.0;
  unsigned seed = 7;
  RunOptions o;
  o.errors = {0.1, 0.05, 0.025, 0.0125};
  std::vector<std::string> paths;
  app.add_option("--field", field, "The sequence's velocity: liquid (isoz_make_sequence liquid) or enright")
      ->check(CLI::IsMember({"liquid", "enright"}));
  app.add_option("--fall", fall, "liquid: --fall of isoz_make_sequence (voxels a frame at 256^3)");
  app.add_option("--churn", churn, "liquid: --churn of isoz_make_sequence");
  app.add_option("--seed", seed, "liquid: --seed of isoz_make_sequence");
  app.add_option("--errors", o.errors, "--error values whose normal bins (2e voxels wide) the entropies use")
      ->delimiter(',');
  app.add_option("--write-warped", o.warpedDir,
                 "Also write each frame k-1 moved to frame k's time by the true motion, the fitted fields and the "
                 "surface fits, as DIR/{true,fit16,fit32,surfin16,surfin32}_NNNN.vdb (NNNN: frame k's number; "
                 "surfin: fitted to the input frame k-1 and warping it) and, with --previous-decoded, "
                 "DIR/{surf16,surf32}_NNNN.vdb (the decoded frame k-1 fitted and warped), for `isoz encode "
                 "--sequence A' B`: the codec's own bytes of frame k against a reference moved by that motion");
  std::string decoded;
  app.add_option("--previous-decoded", decoded,
                 "Frame k-1 as the decoder has it (`isoz decode F.isoz -o F.vdb`), one .vdb per pair, comma "
                 "separated: adds the predictors dzero, dsurf16 and dsurf32, measured against it");
  app.add_flag("--surface-only", o.surfaceOnly,
               "Skip the true motion and the fields sampled from or fitted to it (zero and the surface fits only)");
  std::string meshes;
  app.add_option("--mesh-warp", meshes,
                 "With --previous-decoded: frame k-1's decoded mesh (`isoz decode F.isoz -o F.ply`), one per pair, "
                 "comma separated: time moving it by dsurf16 and scan-converting it onto the lattice's edges");
  app.add_flag(
      "--fine", o.fine,
      "With --previous-decoded: also fit the decoded frame k-1 every 8 voxels (dsurf8; writes surf8_NNNN.vdb)");
  app.add_option("--rounds", o.rounds, "Gauss-Newton rounds of the surface fits")->check(CLI::Range(1, 20));
  app.add_option("frames", paths, "Consecutive frames (.vdb, grid 'surface', 'time' metadata)")->required();
  CLI11_PARSE(app, argc, argv);
  auto split = [](const std::string& list, std::vector<std::string>& out) {
    for (std::size_t at = 0; !list.empty();) {
      const std::size_t comma = list.find(',', at);
      out.push_back(list.substr(at, comma - at));
      if (comma == std::string::npos) break;
      at = comma + 1;
    }
  };
  split(decoded, o.decoded);
  split(meshes, o.meshes);
  openvdb::initialize();
  try {
    return run(velocityOf(field, fall, churn, seed), paths, o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "isoz_bench_liquid_inter: error: %s\n", e.what());
    return 1;
  }
}
