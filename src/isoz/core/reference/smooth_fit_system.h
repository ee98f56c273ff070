// The normal equations of the smooth motion field's least squares
// (fitSmoothMotion, smooth_motion.h), assembled once and solved on the nodes.
//
// Each pair "m . D(p) = t" adds w_c w_d (m m^T) to the 3x3 block of the
// nodes (c, d) of its grid cell, so the matrix is a 27-neighbour stencil of
// 3x3 blocks a node: hundreds of nodes (125 at 256^3, 729 at 512^3)
// against tens of thousands of pairs a frame, one per referenced vertex
// (counted at --error 0.025: Enright 240 frames a period 24-26 k at 256^3
// and 76-96 k at 512^3, the liquid at 256^3 160-175 k). An iteration then
// costs a pass over the nodes' blocks, not over the pairs (conjugate
// gradients over the pairs took a quarter of a 512^3 inter encode:
// docs/notes/2026-12-25-smooth-fit-solve.md). The rounds that drop outlier
// pairs subtract those pairs' terms (remove) instead of assembling
// again. Encoder only: the field is coded, so the decoder never solves.
#pragma once

#include <cstdint>
#include <vector>

#include "isoz/core/util/vec3.h"

namespace isoz {

struct SmoothMotion;
struct MotionPair;

class SmoothFitSystem {
 public:
  // The smoothness (smooth per grid edge) and anchor (anchor per node, to
  // `anchorAt`, voxels) terms, with no pairs yet.
  SmoothFitSystem(const SmoothMotion& grid, const std::vector<Vec3>& anchorAt, double smooth, double anchor);

  // Adds (sign +1) or subtracts (sign -1) the pairs' terms.
  void add(const std::vector<MotionPair>& pairs, double sign = 1);

  // Block-Jacobi preconditioned conjugate gradients from x (the last
  // round's solution, or the anchor), until |b - Ax| <= tolerance max(1, |b|)
  // or 2,000 iterations. Returns the iterations taken.
  int solve(std::vector<Vec3>& x, double tolerance) const;

 private:
  // Block (i, neighbour k): k = (dz + 1) * 9 + (dy + 1) * 3 + (dx + 1), row major.
  double* block(std::size_t i, int k) { return &blocks_[(i * 27 + std::size_t(k)) * 9]; }
  const double* block(std::size_t i, int k) const { return &blocks_[(i * 27 + std::size_t(k)) * 9]; }
  void multiply(const std::vector<Vec3>& v, std::vector<Vec3>& y) const;

  const SmoothMotion& grid_;
  std::size_t n_;
  std::vector<double> blocks_;          // n_ x 27 x 9
  std::vector<std::uint32_t> present_;  // per node, a bit per neighbour block ever written
  std::vector<Vec3> b_;
};

}  // namespace isoz
