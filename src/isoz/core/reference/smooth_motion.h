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
// (blockPrediction) or from the previous frame's field. Format 3.2, contexts
// bit 2 (docs/FORMAT.md, "Smooth motion (3.2)"): SmoothMotionPrediction moves
// the previous decoded surface's plane at a referenced vertex's reference
// (reference_planes.h) by the field, which gives the vertex's normal bin its
// context. docs/notes/2026-12-24-smooth-motion.md measures what it saves.
#pragma once

#include <array>
#include <cstdint>
#include <mutex>
#include <optional>
#include <vector>

#include "isoz/core/octree/domain.h"
#include "isoz/core/reference/reference_planes.h"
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
  // The same displacement in integers, for the decoder's contexts: the
  // point's place in its grid cell in 1/kWeightOne of a cell per axis, the
  // trilinear sum in units of 2^-stepsLog2 / kWeightOne^3 voxel. Integer
  // arithmetic is the same on every platform (at()'s doubles may be fused
  // or reordered by a compiler). |result| < 2^47.
  static constexpr std::int64_t kWeightOne = 1024;
  std::array<std::int64_t, 3> atFixed(const Vec3& p) const;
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
  // Each round's solve stops at this residual relative to the right-hand
  // side's (or at 2,000 iterations): far below a quantisation step.
  double tolerance = 1e-5;
};
// The least-squares field (the normal equations assembled on the nodes,
// preconditioned conjugate gradients: smooth_fit_system.h),
// quantised to the prediction's steps and clamped to kMaxVoxels.
// `kept`, when given, receives the pairs of the last round; `solution` the
// least-squares nodes before quantisation (voxels; the tests compare them).
SmoothMotion fitSmoothMotion(const std::vector<MotionPair>& pairs, const SmoothMotion& prediction,
                             const SmoothFitOptions& options = {}, std::vector<MotionPair>* kept = nullptr,
                             std::vector<Vec3>* solution = nullptr);

// What a field is coded as a residual from (the byte after its layout).
enum class SmoothMotionBasis : std::uint8_t {
  Blocks = 0,         // blockPrediction of the frame's block motion
  PreviousField = 1,  // the previous frame's field (same layout; motion is coherent in time)
};

// The field as bytes (u8 spacingLog2, u8 stepsLog2, u8 basis, then each
// node's residual from `prediction`, per component a zero flag, a sign and
// an Elias-gamma magnitude, range coded), and back. decodeSmoothMotion
// builds the prediction from the block motion or from `previous` (the
// previous frame's field, null where it had none) as the basis byte says,
// and throws FormatError for bytes no encoder writes (a layout out of range
// or unlike the previous field's, a basis it lacks, a node beyond
// kMaxVoxels, bytes that end early). Its work is bounded by the domain: at
// most kMaxNodesPerAxis^3 nodes.
std::vector<std::uint8_t> encodeSmoothMotion(const SmoothMotion& field, const SmoothMotion& prediction,
                                             SmoothMotionBasis basis = SmoothMotionBasis::Blocks);
SmoothMotion decodeSmoothMotion(const std::uint8_t* data, std::size_t size, const Domain& domain,
                                const MotionField& blocks, const SmoothMotion* previous = nullptr);

// Encoder: what an inter frame's referenced vertices say of the field
// (geometry_coding.cpp fills it while it codes a frame without the field):
// one MotionPair per referenced vertex whose reference has a plane within
// 60 degrees of its frame's normal, and every reference point read (the
// nodes no point reads keep their prediction: free). Bricks code at once,
// so add() locks; sortedPairs() orders them by (reference, t, m), so that
// the fit (whose sums depend on the order) is the same every run.
struct SmoothMotionPairs {
  struct Pair {
    std::size_t reference;  // the previous frame's vertex
    MotionPair pair;
  };
  const ReferencePlanes* planes = nullptr;
  // The pair of a referenced vertex whose reference (the previous frame's
  // vertex `reference`, at p) was moved by block vector mv, in a frame of
  // normal z, and whose coded normal coordinate exceeds the reference's by
  // `normalOffset`: m . D(p) = normalOffset (m . z) - m . mv, m the
  // reference's unit plane normal; none without a plane within 60 degrees.
  std::optional<MotionPair> pairFor(std::size_t reference, const Vec3& p, const std::array<int, 3>& mv,
                                    const std::array<double, 3>& z, double normalOffset) const;
  void add(std::vector<Pair>&& pairs, std::vector<Vec3>&& read);
  std::vector<MotionPair> sortedPairs() const;
  const std::vector<Vec3>& read() const { return read_; }

 private:
  std::mutex mutex_;
  std::vector<Pair> pairs_;
  std::vector<Vec3> read_;
};

// Encoder: a frame's field, fitted to the pairs against the block
// prediction, its nodes no pair's point reads set to the basis's (free to
// code), coded against the block prediction and, where `previous` (the
// previous frame's field) has its layout, against that too: the smaller.
// `field` is what the decoder decodes from `bytes`.
struct CodedSmoothMotion {
  SmoothMotion field;
  std::vector<std::uint8_t> bytes;
};
CodedSmoothMotion codeSmoothMotion(const SmoothMotionPairs& pairs, const MotionField& blocks, const Domain& domain,
                                   const SmoothMotion* previous, int spacingLog2 = 5, int stepsLog2 = 3,
                                   const SmoothFitOptions& options = {});

// Contexts bit 2: a referenced vertex's normal bin's context is its
// reference's normal coordinate moved along the vertex's frame normal z to
// where the previous decoded surface's plane at the reference (normal m,
// ReferencePlanes), moved by the field beyond the block vector mv (c =
// D(p) + mv), meets the line of the reference's tangents: the shift
// (m . c) / (m . z), none where the plane is more than 60 degrees from z
// or has no normal. Encoder and decoder compute it alike from decoded data
// only. Neither pointer is owned.
struct SmoothMotionPrediction {
  const SmoothMotion* field = nullptr;
  const ReferencePlanes* planes = nullptr;
  // `reference`: the previous frame's vertex, at index-space point p.
  double shift(std::size_t reference, const Vec3& p, const std::array<int, 3>& mv,
               const std::array<double, 3>& z) const;
};

}  // namespace isoz
