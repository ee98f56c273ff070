// How far a sequence's surface moves from one frame to the next, in voxels:
// the distance from each vertex of frame k's surface to the surface of frame
// k-1, both surfaces OpenVDB's volumeToMesh of the frame's level set at 0.
// Summarised per frame (median, 90th percentile, mean, max), printed by
// isoz_make_sequence and written to DIR/motion.tsv beside the frames: the
// figure a reader needs to tell a harsh test (Enright at 60 frames a period,
// ~7.5 voxels a frame at 256^3) from what simulation caches hold (a voxel or
// two a frame).
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <openvdb/openvdb.h>

#include "surface_topology.h"

namespace isoz::bench {

struct FrameMotion {
  std::size_t vertices = 0;                       // of frame k's mesh
  double median = 0, p90 = 0, mean = 0, max = 0;  // voxels
};

// Keeps the previous frame's surface (a triangle index of its mesh) between calls.
class MotionMeter {
 public:
  MotionMeter();
  ~MotionMeter();
  MotionMeter(const MotionMeter&) = delete;
  MotionMeter& operator=(const MotionMeter&) = delete;

  // Meshes `grid` and measures it against the previous call's grid. The first
  // call (no previous frame) returns false and only keeps the surface. With
  // `topology`, also counts the mesh's surfaces and genus there.
  bool add(const openvdb::FloatGrid& grid, FrameMotion& out, SurfaceTopology* topology = nullptr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// DIR/motion.tsv: a header, then one line a frame from frame 1 on.
class MotionTable {
 public:
  explicit MotionTable(const std::string& path);
  void row(int frame, double time, const FrameMotion& m);
  // Median over the frames of the per-frame medians (and of the 90th percentiles).
  double medianOfMedians() const;
  double medianOfP90() const;

 private:
  std::string path_;
  std::vector<double> medians_, p90s_;
};

}  // namespace isoz::bench
