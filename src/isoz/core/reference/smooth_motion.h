// A smooth motion field for inter frames' geometry (issue 33, item 1).
//
// The block motion (motion_field.h) is integer and piecewise constant: it
// says which previous cell to look in. A deforming surface's motion is
// smooth and sub-voxel, so the previous decoded surface, moved by the block
// vector, misses the new sheet by the sub-voxel remainder. This field is a
// coarse grid of displacement vectors (a node every 2^spacingLog2 index
// units, each in steps of 2^-stepsLog2 voxel), trilinear between nodes: where
// a previous decoded point p lies in this frame is p + at(p). The encoder
// fits it by least squares over matched vertex pairs along their normals
// (fitSmoothMotion) and sends each node as a residual from the block field
// (blockPrediction). docs/notes/2026-12-24-smooth-motion.md measures what it
// saves (benchmarks/smooth_motion_lab.cpp); it is not in the format yet.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "isoz/core/octree/domain.h"
#include "isoz/core/util/vec3.h"

namespace isoz {

struct MotionField;

struct SmoothMotion {
  // |node component| at most this many voxels (MotionField::kMaxDisplacement + 1).
  static constexpr int kMaxVoxels = 64;
  static constexpr int kMaxNodesPerAxis = 65;

  int spacingLog2 = 5;
  int stepsLog2 = 3;
  std::array<std::int32_t, 3> origin{0, 0, 0};  // index coordinate of node (0, 0, 0)
  int nodesPerAxis = 0;
  std::vector<std::array<std::int32_t, 3>> nodes;  // x fastest, in steps

  // The nodes over a frame's domain (all zero), or std::invalid_argument for
  // a spacing that needs more than kMaxNodesPerAxis a side or steps finer
  // than 1/256 voxel.
  static SmoothMotion forDomain(const Domain& domain, int spacingLog2, int stepsLog2);

  std::size_t node(int x, int y, int z) const {
    return (std::size_t(z) * std::size_t(nodesPerAxis) + std::size_t(y)) * std::size_t(nodesPerAxis) + std::size_t(x);
  }
  // The 8 nodes and trilinear weights of index-space point p (points beyond
  // the grid take its boundary cell, weights clamped to [0, 1]).
  void weights(const Vec3& p, std::size_t (&at)[8], double (&w)[8]) const;
  // The displacement at index-space point p, in voxels. Same arithmetic in
  // both directions (integer nodes, one order of operations).
  Vec3 at(const Vec3& p) const;
  bool operator==(const SmoothMotion& o) const {
    return spacingLog2 == o.spacingLog2 && stepsLog2 == o.stepsLog2 && origin == o.origin &&
           nodesPerAxis == o.nodesPerAxis && nodes == o.nodes;
  }
};

// The block field as a smooth one: each node takes the negated vector of
// the block holding it (MotionField maps this frame to the previous one;
// SmoothMotion the previous one to this).
SmoothMotion blockPrediction(const MotionField& blocks, const Domain& domain, int spacingLog2, int stepsLog2);

// Encoder: one matched pair says m . at(p) should be t (m a unit direction,
// typically the surface normal; t in voxels).
struct MotionPair {
  Vec3 p, m;
  double t;
};
struct SmoothFitOptions {
  double smooth = 0.25;  // weight of (D_a - D_b)^2 per grid edge, against 1 a pair (a sweep:
                         // docs/notes/2026-12-24-smooth-motion.md)
  double anchor = 0.05;  // weight of (D_a - prediction_a)^2 per node
  int rounds = 3;        // least-squares rounds, each dropping the pairs more than `reject` voxels off
  double reject = 0.75;
};
// The least-squares field (conjugate gradients on the normal equations),
// quantised to the prediction's steps and clamped to kMaxVoxels.
// `kept`, when given, receives the pairs of the last round.
SmoothMotion fitSmoothMotion(const std::vector<MotionPair>& pairs, const SmoothMotion& prediction,
                             const SmoothFitOptions& options = {}, std::vector<MotionPair>* kept = nullptr);

// The field as bytes (u8 spacingLog2, u8 stepsLog2, then each node's
// residual from `prediction`, per component a zero flag, a sign and an
// Elias-gamma magnitude, range coded), and back. decodeSmoothMotion builds
// the prediction from the block motion and throws FormatError for bytes no
// encoder writes (a layout out of range, a node beyond kMaxVoxels, bytes
// that end early).
std::vector<std::uint8_t> encodeSmoothMotion(const SmoothMotion& field, const SmoothMotion& prediction);
SmoothMotion decodeSmoothMotion(const std::uint8_t* data, std::size_t size, const Domain& domain,
                                const MotionField& blocks);

}  // namespace isoz
