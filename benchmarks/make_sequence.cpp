// Animated level sets for codec benchmarks: one .vdb file per frame, as a
// simulation writes them (DIR/frame_0000.vdb, frame_0001.vdb, ...), each with
// one FloatGrid level set "surface" of half width 3 voxels.
//
//   isoz_make_sequence enright [--resolution N] [--frames F] [--frames-per-period P] -o DIR
//       Enright's deformation test: a sphere in OpenVDB's EnrightField, P
//       frames a period of 3 time units (default P = F, one period), frame k
//       at t = 3k/P.
//   isoz_make_sequence rigid [--degrees-per-frame D] [--step S] ... -o DIR
//       A non-symmetric solid (cube with a tunnel, a bite and a bump) rotating
//       about a fixed axis and sliding along x, rebuilt each frame.
//   isoz_make_sequence morph [--target PATH.vdb] [--morph-time T] ... -o DIR
//       LevelSetMorphing from a sphere into a shipped level set (armadillo).
//   isoz_make_sequence sphere [--radius R] [--step S] ... -o DIR
//       A sphere translating along x by a fraction of a voxel a frame: the
//       simplest motion, where every frame's surface is exact.
//   isoz_make_sequence liquid [--fall V] [--churn V] [--seed S] [--drop-every K] ... -o DIR
//       Drops falling into a pool in a closed tank, splashing, merging and
//       separating under a churning divergence-free flow (LevelSetAdvection;
//       liquid_field.h), a new drop every K frames, the volume held each
//       frame to the liquid's (the first frame's plus the drops').
//
// Every mode also measures how far the surface moves a frame (volumeToMesh of
// each frame against the one before, sequence_motion.h): per-frame median and
// 90th percentile in voxels on the progress line and in DIR/motion.tsv; and
// each frame's volume (voxels), surfaces and genus (surface_topology.h) in
// DIR/shape.tsv.
//
// Every frame uses the same transform (voxel size 1/N, index origin at world
// 0), so a codec can compare frames voxel by voxel in index space.
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include <openvdb/openvdb.h>
#include <openvdb/tools/Composite.h>
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/LevelSetAdvect.h>
#include <openvdb/tools/LevelSetFilter.h>
#include <openvdb/tools/LevelSetMeasure.h>
#include <openvdb/tools/LevelSetMorph.h>
#include <openvdb/tools/LevelSetPlatonic.h>
#include <openvdb/tools/LevelSetRebuild.h>
#include <openvdb/tools/LevelSetSphere.h>
#include <openvdb/tools/MeshToVolume.h>
#include <CLI/CLI.hpp>

#include "liquid_field.h"
#include "process_stats.h"
#include "sequence_motion.h"

namespace fs = std::filesystem;
using isoz::cli::Stopwatch;
using openvdb::FloatGrid;
using openvdb::Vec3d;
using openvdb::Vec3s;
using openvdb::math::Transform;

namespace {

constexpr float kHalfWidth = 3.0f;  // voxels, OpenVDB's usual narrow band
constexpr const char* kDefaultTarget = "../shared/data/vdb/armadillo_ls_256.vdb";

// A user mistake (bad file, bad directory) rather than a failure while running:
// exit code 2, like a bad option.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Common {
  int resolution = 256;
  int frames = 0;  // each mode's own default: main()
  std::string outDir;
  int threads = 0;
  bool quiet = false;
};

std::string withCommas(std::uint64_t v) {
  std::string s = std::to_string(v);
  for (int i = int(s.size()) - 3; i > 0; i -= 3) s.insert(std::size_t(i), ",");
  return s;
}

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// The one transform all frames share: index (i,j,k) is world (i,j,k)/N.
Transform::Ptr frameTransform(int n) { return Transform::createLinearTransform(1.0 / n); }

// Writes the frames and keeps the numbers for the summary.
class SequenceWriter {
 public:
  SequenceWriter(const Common& c, std::string kind) : c_(c), kind_(std::move(kind)) {
    std::error_code ec;
    fs::create_directories(c.outDir, ec);
    if (ec || !fs::is_directory(c.outDir))
      throw UsageError("cannot create output directory " + c.outDir + (ec ? ": " + ec.message() : ""));
    motionTable_ = std::make_unique<isoz::bench::MotionTable>((fs::path(c.outDir) / "motion.tsv").string());
    shapePath_ = (fs::path(c.outDir) / "shape.tsv").string();
    std::ofstream f(shapePath_);
    f << "frame\ttime\tactive_voxels\tvolume_vox\tsurfaces\tgenus\n";
    if (!f) throw UsageError("cannot write " + shapePath_);
  }

  static std::string frameName(int k) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "frame_%04d.vdb", k);
    return buf;
  }

  // `note` is the mode's own per-frame state ("t=0.600", "angle=...").
  void write(int k, FloatGrid& grid, double time, const std::string& note, double computeSeconds) {
    grid.setName("surface");
    grid.setGridClass(openvdb::GRID_LEVEL_SET);
    // Frame number and time travel with the grid, for tools that read one file.
    grid.insertMeta("sequence", openvdb::StringMetadata(kind_));
    grid.insertMeta("frame", openvdb::Int32Metadata(k));
    grid.insertMeta("time", openvdb::DoubleMetadata(time));
    Stopwatch w;
    const fs::path final = fs::path(c_.outDir) / frameName(k);
    // Written under a temporary name and renamed, so an interrupted run never
    // leaves a truncated frame that looks complete.
    const fs::path tmp = fs::path(c_.outDir) / ("." + frameName(k) + ".tmp");
    {
      openvdb::io::File file(tmp.string());
      openvdb::GridCPtrVec grids{grid.copyGrid()};
      file.write(grids);
      file.close();
    }
    fs::rename(tmp, final);
    writeSeconds_ += w.seconds();
    computeSeconds_ += computeSeconds;
    const std::uint64_t active = grid.activeVoxelCount();
    const std::uint64_t bytes = fs::file_size(final);
    bytes_ += bytes;
    active_.push_back(active);
    Stopwatch m;
    isoz::bench::FrameMotion motion;
    isoz::bench::SurfaceTopology topology;
    std::string moved;
    if (motionMeter_.add(grid, motion, &topology)) {
      motionTable_->row(k, time, motion);
      moved = ", moved " + fixed(motion.median, 2) + " / " + fixed(motion.p90, 2) + " voxels (median / 90th pct)";
    }
    // The inside's volume in voxels (OpenVDB's measure, sub-voxel accurate):
    // what a solver conserves, and what the liquid mode holds constant.
    const double volume = active ? openvdb::tools::levelSetVolume(grid, false) : 0.0;
    volumes_.push_back(volume);
    {
      std::ofstream f(shapePath_, std::ios::app);
      f << k << "\t" << fixed(time, 6) << "\t" << active << "\t" << fixed(volume, 1) << "\t" << topology.surfaces
        << "\t" << topology.genus() << "\n";
      if (!f) throw std::runtime_error("cannot write " + shapePath_);
    }
    motionSeconds_ += m.seconds();
    if (!c_.quiet)
      std::cerr << "frame " << k << "/" << c_.frames << ": " << note << ", " << withCommas(active) << " active voxels, "
                << "volume " << withCommas(std::uint64_t(std::llround(volume))) << " voxels, " << topology.surfaces
                << (topology.surfaces == 1 ? " surface" : " surfaces") << " (genus " << topology.genus() << ")" << moved
                << ", " << fixed(computeSeconds + w.seconds(), 2) << " s\n";
  }

  void summary(double totalSeconds) const {
    const int f = int(active_.size());
    if (f == 0) return;
    std::cerr << kind_ << ": " << f << " frames of " << c_.resolution << "^3 (voxel 1/" << c_.resolution << ") in "
              << c_.outDir << "\n"
              << "  active voxels: first " << withCommas(active_.front()) << ", middle (frame " << f / 2 << ") "
              << withCommas(active_[std::size_t(f / 2)]) << ", last " << withCommas(active_.back()) << "\n"
              << "  volume (voxels): first " << withCommas(std::uint64_t(std::llround(volumes_.front())))
              << ", smallest "
              << withCommas(std::uint64_t(std::llround(*std::min_element(volumes_.begin(), volumes_.end()))))
              << ", largest "
              << withCommas(std::uint64_t(std::llround(*std::max_element(volumes_.begin(), volumes_.end()))))
              << ", last " << withCommas(std::uint64_t(std::llround(volumes_.back())))
              << " (per frame, with surfaces and genus, in " << shapePath_ << ")\n"
              << "  files: " << fixed(double(bytes_) / 1e6, 1) << " MB total, " << fixed(double(bytes_) / 1e6 / f, 2)
              << " MB per frame\n"
              << "  time: " << fixed(totalSeconds, 1) << " s total (" << fixed(totalSeconds / f, 2)
              << " s per frame; simulation " << fixed(computeSeconds_, 1) << " s, writing " << fixed(writeSeconds_, 1)
              << " s, measuring motion " << fixed(motionSeconds_, 1) << " s)\n";
    if (f > 1)
      std::cerr << "  surface motion a frame: median " << fixed(motionTable_->medianOfMedians(), 2)
                << " voxels, 90th percentile " << fixed(motionTable_->medianOfP90(), 2)
                << " voxels (medians over frames 1.." << f - 1 << "; per frame in "
                << (fs::path(c_.outDir) / "motion.tsv").string() << ")\n";
    // Frames left from an earlier, longer run would make DIR look like one sequence.
    if (fs::exists(fs::path(c_.outDir) / frameName(f)))
      std::cerr << "  warning: " << c_.outDir << " also holds " << frameName(f)
                << " (and maybe later frames) from an earlier run\n";
  }

 private:
  const Common& c_;
  std::string kind_;
  std::vector<std::uint64_t> active_;
  std::vector<double> volumes_;
  std::string shapePath_;
  std::uint64_t bytes_ = 0;
  double writeSeconds_ = 0, computeSeconds_ = 0, motionSeconds_ = 0;
  isoz::bench::MotionMeter motionMeter_;
  std::unique_ptr<isoz::bench::MotionTable> motionTable_;
};

// ---------------------------------------------------------------------------
// enright

// Two quirks of LevelSetAdvection::advect matter here. It samples the field
// once per CFL step, at the step's start, and sizes the step by the speed
// there; EnrightField fades to rest at t = 1.5 (cos(pi t / 3) = 0), so near it
// steps would grow to a whole frame with the nearly-zero start velocity and
// the frames around t = 1.5 would lag and then jump. So within `weak` of
// t = 1.5 (|cos| < 0.26, where a CFL step is longer than `maxStep` anyway)
// calls are capped at `maxStep` of time; elsewhere the CFL steps are shorter
// and a cap would only add remainder steps. And it gives up (time not
// reached) when the field is nearly still (max |v| < ~3e-3), as it is at
// t = 1.5 itself: there the start is nudged by 1e-3 until it moves (one or
// two nudges; the surface would have moved ~0.001 voxel at N = 256 meanwhile).
template <typename Advection>
std::size_t advectEnright(Advection& advect, double t0, double t1, double maxStep) {
  const double still = 1.5, weak = 0.25;  // still: the only zero of cos(pi t / 3) in a period
  std::size_t steps = 0;
  auto call = [&](double a, double b) {
    std::size_t n = advect.advect(float(a), float(b));
    while (n == 0 && a + 1e-3 < b) {  // nothing moved: the field is still at a
      a += 1e-3;
      n = advect.advect(float(a), float(b));
    }
    steps += n;
  };
  auto segment = [&](double a, double b) {
    if (a >= still - weak && b <= still + weak) {
      for (; a < b; a = std::min(b, a + maxStep)) call(a, std::min(b, a + maxStep));
    } else {
      call(a, b);
    }
  };
  // Cut the interval where the rule changes (and at the still instant itself).
  for (const double cut : {still - weak, still, still + weak}) {
    if (t0 < cut && cut < t1) {
      segment(t0, cut);
      t0 = cut;
    }
  }
  if (t0 < t1) segment(t0, t1);
  return steps;
}

void runEnright(const Common& c, int framesPerPeriod) {
  SequenceWriter out(c, "enright");
  const double period = 3.0;  // EnrightField's velocity carries cos(pi t / 3)
  const float dx = float(1.0 / c.resolution);
  FloatGrid::Ptr grid = openvdb::tools::createLevelSetSphere<FloatGrid>(0.15f, openvdb::Vec3f(0.35f), dx, kHalfWidth);
  grid->setTransform(frameTransform(c.resolution));  // exactly 1/N, as in the other modes

  using Field = openvdb::tools::EnrightField<float>;
  Field field;
  openvdb::tools::LevelSetAdvection<FloatGrid, Field> advect(*grid, field);
  // The usual choice for this test: fifth-order WENO upwinding, second-order
  // TVD Runge-Kutta in time, first-order renormalisation of the narrow band.
  advect.setSpatialScheme(openvdb::math::HJWENO5_BIAS);
  advect.setTemporalScheme(openvdb::math::TVD_RK2);
  advect.setTrackerSpatialScheme(openvdb::math::HJWENO5_BIAS);
  advect.setTrackerTemporalScheme(openvdb::math::TVD_RK1);

  // One voxel's travel at unit speed, about 2-4 CFL steps of the field at full
  // strength (|v| up to ~2).
  const double maxStep = 1.0 / c.resolution;
  Stopwatch total;
  double t = 0;
  for (int k = 0; k < c.frames; ++k) {
    Stopwatch w;
    const double t1 = period * k / framesPerPeriod;
    std::size_t steps = 0;
    if (k > 0) steps = advectEnright(advect, t, t1, maxStep);
    t = t1;
    std::string note = "t=" + fixed(t, 3);
    if (k > 0) note += " (" + std::to_string(steps) + " CFL steps)";
    out.write(k, *grid, t, note, w.seconds());
  }
  out.summary(total.seconds());
}

// ---------------------------------------------------------------------------
// rigid

// An axis-aligned box as a closed quad mesh, for meshToLevelSet.
void addBox(const Vec3s& lo, const Vec3s& hi, std::vector<Vec3s>& pts, std::vector<openvdb::Vec4I>& quads) {
  const auto base = openvdb::Index32(pts.size());
  for (int i = 0; i < 8; ++i) pts.emplace_back(i & 1 ? hi[0] : lo[0], i & 2 ? hi[1] : lo[1], i & 4 ? hi[2] : lo[2]);
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) quads.emplace_back(base + f[0], base + f[1], base + f[2], base + f[3]);
}

// A solid with no rotational symmetry, centred at the world origin (about
// 0.32 across): a cube of side 0.24 with an off-centre square tunnel (genus 1),
// a spherical bite out of one corner and a spherical bump on one face. Flat
// faces, sharp edges and curved patches, so every kind of surface moves.
FloatGrid::Ptr rigidShape(int n) {
  namespace tools = openvdb::tools;
  const float dx = float(1.0 / n);
  // A wider band than the frames need: the CSG below and the per-frame rebuild
  // only need correct signs near the surface, and the margin keeps them so.
  const float hw = 4.0f;
  FloatGrid::Ptr shape = tools::createLevelSetCube<FloatGrid>(0.24f, openvdb::Vec3f(0.0f), dx, hw);
  const Transform::Ptr xform = shape->transformPtr();

  std::vector<Vec3s> pts;
  std::vector<openvdb::Vec4I> quads;
  addBox(Vec3s(0.015f, -0.075f, -0.2f), Vec3s(0.075f, -0.015f, 0.2f), pts, quads);  // tunnel along z
  FloatGrid::Ptr tunnel = tools::meshToLevelSet<FloatGrid>(*xform, pts, quads, hw);
  tools::csgDifference(*shape, *tunnel);

  FloatGrid::Ptr bite = tools::createLevelSetSphere<FloatGrid>(0.09f, openvdb::Vec3f(0.12f, 0.12f, 0.12f), dx, hw);
  bite->setTransform(xform->copy());
  tools::csgDifference(*shape, *bite);

  FloatGrid::Ptr bump = tools::createLevelSetSphere<FloatGrid>(0.07f, openvdb::Vec3f(-0.12f, 0.03f, -0.04f), dx, hw);
  bump->setTransform(xform->copy());
  tools::csgUnion(*shape, *bump);
  shape->setGridClass(openvdb::GRID_LEVEL_SET);
  return shape;
}

void runRigid(const Common& c, double degreesPerFrame, double stepVoxels) {
  SequenceWriter out(c, "rigid");
  Stopwatch total, setup;
  const FloatGrid::Ptr shape = rigidShape(c.resolution);
  const double setupSeconds = setup.seconds();
  const Transform::Ptr frameXform = frameTransform(c.resolution);
  // A fixed, oblique axis, so no face stays parallel to the grid.
  const Vec3d axis = Vec3d(1.0, 2.0, 3.0).unit();
  // The path is centred on the cube centre, whatever the frame count and step.
  const double dxWorld = 1.0 / c.resolution;
  const double x0 = 0.5 - 0.5 * (c.frames - 1) * stepVoxels * dxWorld;
  if (!c.quiet)
    std::cerr << "rigid: shape built in " << fixed(setupSeconds, 2) << " s, " << withCommas(shape->activeVoxelCount())
              << " active voxels at the origin\n";

  for (int k = 0; k < c.frames; ++k) {
    Stopwatch w;
    const double degrees = k * degreesPerFrame + 0.0;  // + 0.0: no "-0.0" in the log
    // The source grid's index space placed in the world by the frame's motion
    // (OpenVDB maps row vectors: index * scale * rotation * translation), then
    // rebuilt into the common frame transform: a fresh narrow band of exactly
    // kHalfWidth voxels each frame, not a resampled one that thins at its edge.
    FloatGrid moved(*shape, openvdb::ShallowCopy());
    Transform::Ptr xf = shape->transform().copy();
    xf->postMult(openvdb::math::rotation<openvdb::Mat4d>(axis, degrees * M_PI / 180.0));
    xf->postTranslate(Vec3d(x0 + k * stepVoxels * dxWorld, 0.5, 0.5));
    moved.setTransform(xf);
    FloatGrid::Ptr frame = openvdb::tools::levelSetRebuild(moved, 0.0f, kHalfWidth, frameXform.get());
    frame->setTransform(frameXform->copy());
    const std::string note = "angle=" + fixed(degrees, 1) + " deg, shift=" + fixed(k * stepVoxels + 0.0, 1) + " voxels";
    out.write(k, *frame, double(k), note, w.seconds());
  }
  out.summary(total.seconds());
}

// ---------------------------------------------------------------------------
// sphere

// An exact sphere level set per frame (createLevelSetSphere), its centre on a
// path along x centred in the cube: a motion with no deformation and no
// resampling error, the easiest case for inter-frame prediction.
void runSphere(const Common& c, double radiusVoxels, double stepVoxels) {
  SequenceWriter out(c, "sphere");
  Stopwatch total;
  const double dx = 1.0 / c.resolution;
  const double x0 = 0.5 - 0.5 * (c.frames - 1) * stepVoxels * dx;
  const double reach = 0.5 * std::abs((c.frames - 1) * stepVoxels) + radiusVoxels + kHalfWidth;
  if (reach >= 0.5 * c.resolution)
    throw UsageError("the sphere leaves the cube: radius " + fixed(radiusVoxels, 1) + " + path " +
                     fixed(std::abs((c.frames - 1) * stepVoxels), 1) + " voxels for --resolution " +
                     std::to_string(c.resolution) + " (keep radius + path / 2 + 3 below N / 2)");
  for (int k = 0; k < c.frames; ++k) {
    Stopwatch w;
    const double x = x0 + k * stepVoxels * dx;
    FloatGrid::Ptr frame = openvdb::tools::createLevelSetSphere<FloatGrid>(
        float(radiusVoxels * dx), openvdb::Vec3f(float(x), 0.5f, 0.5f), float(dx), kHalfWidth);
    frame->setTransform(frameTransform(c.resolution));
    out.write(k, *frame, double(k), "shift=" + fixed(k * stepVoxels + 0.0, 2) + " voxels", w.seconds());
  }
  out.summary(total.seconds());
}

// ---------------------------------------------------------------------------
// morph

FloatGrid::Ptr readLevelSet(const std::string& path) {
  if (!fs::is_regular_file(path)) throw UsageError("target " + path + " not found (pass --target PATH.vdb)");
  openvdb::io::File file(path);
  try {
    file.open();
  } catch (const openvdb::Exception& e) { throw UsageError("cannot read " + path + " as a .vdb file: " + e.what()); }
  FloatGrid::Ptr best, anyFloat;
  for (auto it = file.beginName(); it != file.endName() && !best; ++it) {
    FloatGrid::Ptr g = openvdb::gridPtrCast<FloatGrid>(file.readGrid(it.gridName()));
    if (!g) continue;
    if (g->getGridClass() == openvdb::GRID_LEVEL_SET)
      best = g;
    else if (!anyFloat)
      anyFloat = g;
  }
  file.close();
  if (!best) {
    throw UsageError(anyFloat ? path + ": its float grids are not level sets (grid class)"
                              : path + " holds no float grid");
  }
  if (!best->transform().isLinear()) throw UsageError(path + ": the level set has a non-linear (frustum) transform");
  return best;
}

// The target's surface scaled so its longest side is `fit` of the unit cube,
// centred at (0.5, 0.5, 0.5), rebuilt into the frame transform.
FloatGrid::Ptr fitTarget(FloatGrid& in, int n, double fit) {
  // Bounding box of the inside (values < 0), not of the band around it.
  openvdb::CoordBBox box;
  for (auto it = in.cbeginValueOn(); it; ++it)
    if (*it < 0) box.expand(it.getCoord());
  if (box.empty()) throw UsageError("target level set has no inside (no negative values)");
  const openvdb::BBoxd world = in.transform().indexToWorld(box);
  const Vec3d ext = world.extents();
  const double longest = std::max({ext[0], ext[1], ext[2]});
  if (!(longest > 0)) throw UsageError("target level set is empty");
  FloatGrid moved(in, openvdb::ShallowCopy());
  Transform::Ptr xf = in.transform().copy();
  xf->postTranslate(-world.getCenter());
  xf->postScale(fit / longest);
  xf->postTranslate(Vec3d(0.5));
  moved.setTransform(xf);
  // Rebuilding (mesh the zero surface, then distances) is what makes the
  // scaled values true distances again; a plain resample would keep the old units.
  const Transform::Ptr frameXform = frameTransform(n);
  FloatGrid::Ptr out = openvdb::tools::levelSetRebuild(moved, 0.0f, kHalfWidth, frameXform.get());
  out->setTransform(frameXform->copy());
  out->setGridClass(openvdb::GRID_LEVEL_SET);
  return out;
}

// How far the surface has to travel: the symmetric Hausdorff distance between
// the sphere and the target, in world units. The target's narrow band is too
// thin to measure it, so the target is rebuilt on a coarse grid (1/64) with a
// band that covers the whole cube.
double morphDistance(const FloatGrid& target, const Vec3d& centre, double radius) {
  const Transform::Ptr coarse = Transform::createLinearTransform(1.0 / 64);
  const FloatGrid::Ptr wide = openvdb::tools::levelSetRebuild(target, 0.0f, 80.0f, 80.0f, coarse.get());
  openvdb::tools::GridSampler<FloatGrid, openvdb::tools::BoxSampler> sample(*wide);
  double d = 0;
  // Sphere -> target: points on the sphere, about 1 degree apart.
  for (int i = 0; i <= 180; ++i) {
    const double theta = M_PI * i / 180;
    const int ring = std::max(1, int(std::lround(360 * std::sin(theta))));
    for (int j = 0; j < ring; ++j) {
      const double phi = 2 * M_PI * j / ring;
      const Vec3d p =
          centre + radius * Vec3d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
      d = std::max(d, std::abs(double(sample.wsSample(p))));
    }
  }
  // Target -> sphere: voxels at the target's surface, distance to the sphere exactly.
  const double half = 0.5 * target.voxelSize()[0];
  for (auto it = target.cbeginValueOn(); it; ++it) {
    if (std::abs(*it) > half) continue;
    const Vec3d p = target.indexToWorld(it.getCoord());
    d = std::max(d, std::abs((p - centre).length() - radius));
  }
  return d;
}

// How far the morph still has to go, in voxels: the mean |a - b| over the
// voxels at a's surface (|a| < 1 voxel), where b has the other grid's values
// (capped at the band, 3). Taken both ways: a part of the target the sphere
// has not reached shows only from the target's side.
double gapVoxels(const FloatGrid& a, const FloatGrid& b) {
  const double dx = a.voxelSize()[0];
  auto acc = b.getConstAccessor();
  double sum = 0;
  std::uint64_t count = 0;
  for (auto it = a.cbeginValueOn(); it; ++it) {
    if (std::abs(*it) >= dx) continue;
    sum += std::abs(double(*it) - acc.getValue(it.getCoord()));
    ++count;
  }
  return count ? sum / count / dx : 0.0;
}

void runMorph(const Common& c, const std::string& targetPath, std::optional<double> morphTime) {
  SequenceWriter out(c, "morph");
  Stopwatch total, setup;
  const FloatGrid::Ptr target = fitTarget(*readLevelSet(targetPath), c.resolution, 0.7);
  const Vec3d centre(0.5);
  const double radius = 0.3;
  const float dx = float(1.0 / c.resolution);
  FloatGrid::Ptr source =
      openvdb::tools::createLevelSetSphere<FloatGrid>(float(radius), openvdb::Vec3f(0.5f), dx, kHalfWidth);
  source->setTransform(frameTransform(c.resolution));  // identical to the target's: aligned sampling

  // The morph speed is (source - target) at each voxel, and the target is
  // clamped at its background (3 voxels), so far from the target the surface
  // moves 3 voxels per unit of morph time; the last 3 voxels close
  // exponentially (time constant 1). Default length: cover the largest gap D
  // at full speed, then 3 time constants (within ~0.15 voxel; later frames
  // would hardly change).
  double T = 0;
  if (morphTime) {
    T = *morphTime;
  } else {
    const double d = morphDistance(*target, centre, radius);
    T = std::max(0.0, d * c.resolution / kHalfWidth - 1.0) + 3.0;
    if (!c.quiet)
      std::cerr << "morph: largest sphere-target gap " << fixed(d * c.resolution, 1) << " voxels, morph time "
                << fixed(T, 2) << "\n";
  }
  if (!c.quiet)
    std::cerr << "morph: target " << targetPath << ", " << withCommas(target->activeVoxelCount())
              << " active voxels, set up in " << fixed(setup.seconds(), 2) << " s\n";

  openvdb::tools::LevelSetMorphing<FloatGrid> morph(*source, *target);
  morph.setSpatialScheme(openvdb::math::HJWENO5_BIAS);
  morph.setTemporalScheme(openvdb::math::TVD_RK2);
  morph.setTrackerSpatialScheme(openvdb::math::HJWENO5_BIAS);
  morph.setTrackerTemporalScheme(openvdb::math::TVD_RK1);

  // Frame 0 is the sphere and frame F-1 reaches morph time T: equal steps.
  const double step = c.frames > 1 ? T / (c.frames - 1) : 0.0;
  double t = 0;
  for (int k = 0; k < c.frames; ++k) {
    Stopwatch w;
    const double t1 = k * step;
    std::size_t steps = 0;
    if (k > 0) steps = morph.advect(float(t), float(t1));
    t = t1;
    std::string note = "t=" + fixed(t, 3);
    if (k > 0) note += " (" + std::to_string(steps) + " CFL steps)";
    note += ", gap to target " + fixed(gapVoxels(*source, *target), 3) + " / " + fixed(gapVoxels(*target, *source), 3) +
            " voxels";
    out.write(k, *source, t, note, w.seconds());
  }
  out.summary(total.seconds());
}

// ---------------------------------------------------------------------------
// liquid

// The pool (a slab whose top lies half a voxel below LiquidField::kFloor, where
// the drift stops) and five drops above it, two of them close enough to merge
// on the way down.
FloatGrid::Ptr liquidStart(int n) {
  namespace tools = openvdb::tools;
  const float dx = float(1.0 / n);
  const Transform::Ptr xform = frameTransform(n);
  const float top = float(isoz::bench::LiquidField::kFloor) - 0.5f * dx;
  FloatGrid::Ptr pool = tools::createLevelSetBox<FloatGrid>(
      openvdb::math::BBox<Vec3s>(Vec3s(0.2f, 0.16f, 0.2f), Vec3s(0.8f, top, 0.8f)), *xform, kHalfWidth);
  struct Drop {
    float x, y, z, r;
  };
  const Drop drops[] = {{0.45f, 0.52f, 0.50f, 0.09f},
                        {0.62f, 0.58f, 0.42f, 0.06f},  // touches the first soon
                        {0.35f, 0.74f, 0.62f, 0.07f},
                        {0.60f, 0.82f, 0.65f, 0.05f},
                        {0.50f, 0.90f, 0.35f, 0.04f}};
  for (const Drop& d : drops) {
    FloatGrid::Ptr s = tools::createLevelSetSphere<FloatGrid>(d.r, openvdb::Vec3f(d.x, d.y, d.z), dx, kHalfWidth);
    s->setTransform(xform->copy());
    tools::csgUnion(*pool, *s);
  }
  pool->setTransform(xform->copy());
  pool->setGridClass(openvdb::GRID_LEVEL_SET);
  return pool;
}

struct LiquidOptions {
  double fallVoxels = 2.0, churnVoxels = 3.0;  // voxels a frame at 256^3
  unsigned seed = 7;
  int dropEvery = 12;      // frames between new drops (0: none)
  bool keepVolume = true;  // the volume correction below
  // The band's renormalisation after each CFL step: first order (the default,
  // cheaper) or fifth-order WENO as Enright's. A first-order renormalisation
  // moves the zero crossing a little every step, a change of the surface that
  // no motion explains (docs/notes/2026-12-24-liquid-inter.md measures it).
  bool wenoRenormalise = false;
};

// A new drop from the tap: above the pool's middle, under the returning flow.
FloatGrid::Ptr tapDrop(int n, std::mt19937& rng) {
  std::uniform_real_distribution<float> across(0.32f, 0.68f), radius(0.03f, 0.05f);
  const float x = across(rng), z = across(rng), r = radius(rng);
  FloatGrid::Ptr s =
      openvdb::tools::createLevelSetSphere<FloatGrid>(r, openvdb::Vec3f(x, 0.84f, z), float(1.0 / n), kHalfWidth);
  s->setTransform(frameTransform(n));
  return s;
}

void runLiquid(const Common& c, const LiquidOptions& o) {
  SequenceWriter out(c, "liquid");
  Stopwatch total;
  FloatGrid::Ptr grid = liquidStart(c.resolution);
  const double dx = 1.0 / c.resolution;
  // Speeds are given in voxels a frame at 256^3 and kept in world units, so a
  // finer grid sees the same flow (more voxels a frame), as a re-simulation would.
  isoz::bench::LiquidField field(o.fallVoxels / 256.0, o.churnVoxels / 256.0, o.seed);
  std::mt19937 tap(o.seed + 1);
  // The volume the liquid should have: the first frame's plus every drop added since.
  double target = openvdb::tools::levelSetVolume(*grid);
  for (int k = 0; k < c.frames; ++k) {
    Stopwatch w;
    std::size_t steps = 0;
    std::string note = "t=" + std::to_string(k);
    if (k > 0) {
      // A new advection each frame: the drops and the volume correction below
      // change the grid's leaves, which an advection's tracker keeps a list of.
      openvdb::tools::LevelSetAdvection<FloatGrid, isoz::bench::LiquidField> advect(*grid, field);
      advect.setSpatialScheme(openvdb::math::HJWENO5_BIAS);
      // TVD-RK2 as for Enright: OpenVDB's CFL number is 0.9/sqrt(3) with it and
      // 0.3/sqrt(3) with RK1, so RK2 takes a third of the steps at twice the cost
      // each. Every step renormalises the band (first order: cheaper; a smooth flow needs no more).
      advect.setTemporalScheme(openvdb::math::TVD_RK2);
      advect.setTrackerSpatialScheme(o.wenoRenormalise ? openvdb::math::HJWENO5_BIAS : openvdb::math::FIRST_BIAS);
      advect.setTrackerTemporalScheme(openvdb::math::TVD_RK1);
      steps = advect.advect(float(k - 1), float(k));  // time in frames
      note += " (" + std::to_string(steps) + " CFL steps)";
      if (o.dropEvery > 0 && k % o.dropEvery == 0) {
        const double before = openvdb::tools::levelSetVolume(*grid);
        openvdb::tools::csgUnion(*grid, *tapDrop(c.resolution, tap));
        target += openvdb::tools::levelSetVolume(*grid) - before;
        note += ", a drop";
      }
      // Advection loses volume where the surface is thin or sharp (numerical
      // diffusion), and a real liquid does not: each frame the whole surface
      // moves along its normal by the lost volume over the area (capped at half
      // a voxel), back to the target. LevelSetFilter::offset renormalises after.
      if (o.keepVolume) {
        openvdb::tools::LevelSetMeasure<FloatGrid> measure(*grid);
        const double volume = measure.volume(), area = measure.area();
        if (area > 0) {
          const double shift = std::clamp((target - volume) / area, -0.5 * dx, 0.5 * dx);
          if (std::abs(shift) > 1e-3 * dx) {
            openvdb::tools::LevelSetFilter<FloatGrid> filter(*grid);
            filter.offset(float(-shift));  // a negative offset grows the inside
          }
          note += ", volume correction " + fixed(shift / dx, 3) + " voxel";
        }
      }
    }
    out.write(k, *grid, double(k), note, w.seconds());
  }
  out.summary(total.seconds());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Animated OpenVDB level sets for codec benchmarks, one file per frame as a simulation writes them:\n"
      "DIR/frame_0000.vdb, frame_0001.vdb, ..., each one FloatGrid level set \"surface\" (half width 3\n"
      "voxels). Every frame has the same transform (voxel size 1/N, index origin at world 0; the\n"
      "motion is inside the unit cube), so a codec can align frames voxel by voxel in index space."};
  app.require_subcommand(1);
  app.footer(
      "Progress goes to stderr, one line per frame, then a summary (active voxels, MB, seconds).\n"
      "Exit codes: 0 done, 2 bad options or input files, 1 a failure while running.");

  Common c;
  double degreesPerFrame = 1.5, stepVoxels = 0.5;
  double sphereRadius = 70, sphereStep = 0.5;
  std::string target = kDefaultTarget;
  std::optional<double> morphTime;
  int framesPerPeriod = 0;
  LiquidOptions liquidOptions;
  bool liquidFreeVolume = false;

  auto* enright = app.add_subcommand(
      "enright",
      "Enright's deformation test: a sphere of radius 0.15 at (0.35, 0.35, 0.35) advected by OpenVDB's\n"
      "EnrightField (WENO5, TVD-RK2), which stretches it into a thin sheet and brings it back over one\n"
      "period of 3 time units; frame k is at t = 3k/F, frame 0 the initial sphere.");
  auto* rigid =
      app.add_subcommand("rigid",
                         "Rigid motion: a solid about 0.32 across with no symmetry (a cube with a square tunnel, a\n"
                         "spherical bite and a bump) rotating about the fixed axis (1,2,3) and sliding along x, path\n"
                         "centred in the cube; each frame is rebuilt exactly from the moved shape (levelSetRebuild).");
  auto* morph = app.add_subcommand(
      "morph", std::string("LevelSetMorphing from a sphere of radius 0.3 at the cube centre into a target level set\n"
                           "(default ") +
                   kDefaultTarget +
                   ", the armadillo, relative to the\n"
                   "repository root), scaled so its longest side is 0.7 and centred; equal morph-time steps,\n"
                   "frame 0 the sphere, the last frame the converged target.");

  auto* sphere = app.add_subcommand(
      "sphere",
      "A sphere (radius --radius voxels) translating along x by --step voxels a frame, its path centred in\n"
      "the cube; every frame an exact level set (createLevelSetSphere).");

  auto* liquid = app.add_subcommand(
      "liquid",
      "A liquid-like surface in a closed tank (walls at 0.04 and 0.96): five drops above a pool (0.2..0.8\n"
      "across, surface at y = 0.3) falling, merging, splashing into the pool and spreading, the splash\n"
      "running up the walls and back over the top, a new drop from a tap every --drop-every frames;\n"
      "LevelSetAdvection (WENO5, TVD-RK2) in a divergence-free velocity tangential at the walls (a pulsing\n"
      "gravity-like drift that stops at the pool plus curl noise). Each frame the surface is offset along\n"
      "its normal to keep the liquid's volume (advection loses it). One time unit a frame.");

  // Each mode's own number of frames, so that its --help shows its own default.
  std::map<const CLI::App*, int> frames = {{enright, 60}, {rigid, 60}, {morph, 60}, {sphere, 60}, {liquid, 240}};
  for (auto* s : {enright, rigid, morph, sphere, liquid}) {
    s->add_option("-o,--output", c.outDir, "Output directory (created if missing)")->required();
    s->add_option("--resolution", c.resolution, "Voxels across the unit cube, N (voxel size 1/N)")
        ->check(CLI::Range(16, 4096))
        ->capture_default_str();
    s->add_option("--frames", frames.at(s), "Number of frames F")->check(CLI::Range(1, 100000))->capture_default_str();
    s->add_option("--threads", c.threads, "Worker threads (0: all cores)")->check(CLI::Range(0, 1024));
    s->add_flag("--quiet", c.quiet, "No per-frame lines, only the summary");
  }
  enright
      ->add_option("--frames-per-period", framesPerPeriod,
                   "Frames over the field's period of 3 time units, P (default: F, so the frames span one period; "
                   "with F < P the first F frames of a finer sampling, less motion a frame)")
      ->check(CLI::Range(1, 100000));
  liquid
      ->add_option("--fall", liquidOptions.fallVoxels,
                   "Drift speed over the pool's middle, voxels a frame at 256^3 (scaled with N)")
      ->check(CLI::Range(0.0, 64.0))
      ->capture_default_str();
  liquid->add_option("--churn", liquidOptions.churnVoxels, "Curl noise speed, voxels a frame at 256^3 (scaled with N)")
      ->check(CLI::Range(0.0, 64.0))
      ->capture_default_str();
  liquid->add_option("--seed", liquidOptions.seed, "Seed of the curl noise's modes and of the drops' sizes and places")
      ->capture_default_str();
  liquid->add_option("--drop-every", liquidOptions.dropEvery, "Frames between new drops from the tap (0: none)")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  liquid->add_flag("--free-volume", liquidFreeVolume,
                   "No volume correction: let advection's numerical loss shrink the liquid (for comparison)");
  std::string renormalise = "first";
  liquid
      ->add_option("--renormalise", renormalise,
                   "The band's renormalisation after each advection step: first (first-order upwind, cheaper) or weno5 "
                   "(as Enright's; moves the surface less where nothing moves it)")
      ->check(CLI::IsMember({"first", "weno5"}))
      ->capture_default_str();
  rigid->add_option("--degrees-per-frame", degreesPerFrame, "Rotation per frame about the axis (1,2,3)")
      ->check(CLI::Range(-360.0, 360.0))
      ->capture_default_str();
  rigid->add_option("--step", stepVoxels, "Translation per frame along x, in voxels")
      ->check(CLI::Range(-64.0, 64.0))
      ->capture_default_str();
  sphere->add_option("--radius", sphereRadius, "Radius, in voxels")->check(CLI::Range(2.0, 1e6))->capture_default_str();
  sphere->add_option("--step", sphereStep, "Translation per frame along x, in voxels")
      ->check(CLI::Range(-64.0, 64.0))
      ->capture_default_str();
  morph->add_option("--target", target, "Target level set (.vdb; the first float level-set grid in it)")
      ->capture_default_str();
  morph
      ->add_option("--morph-time", morphTime,
                   "Morph time of the last frame (default: from the sphere-target gap, so the last frames "
                   "have converged)")
      ->check(CLI::Range(0.001, 1e6));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help or the error
    return code == 0 ? 0 : 2;
  }

  std::unique_ptr<tbb::global_control> threads;
  if (c.threads > 0)
    threads =
        std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, std::size_t(c.threads));
  try {
    openvdb::initialize();
    for (const auto& [mode, f] : frames)
      if (mode->parsed()) c.frames = f;
    liquidOptions.keepVolume = !liquidFreeVolume;
    liquidOptions.wenoRenormalise = renormalise == "weno5";
    if (enright->parsed())
      runEnright(c, framesPerPeriod > 0 ? framesPerPeriod : c.frames);
    else if (liquid->parsed())
      runLiquid(c, liquidOptions);
    else if (rigid->parsed())
      runRigid(c, degreesPerFrame, stepVoxels);
    else if (sphere->parsed())
      runSphere(c, sphereRadius, sphereStep);
    else
      runMorph(c, target, morphTime);
  } catch (const UsageError& e) {
    std::cerr << "isoz_make_sequence: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "isoz_make_sequence: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
