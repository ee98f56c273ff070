// The previous decoded surface's plane at each of its vertices: what the
// smooth motion field (smooth_motion.h, contexts bit 2) moves to predict a
// referenced vertex's normal bin.
//
// The decoder computes it from decoded data only (the previous frame's
// decoded positions and its octree's face neighbours), and must get the
// encoder's bits on every platform: so the normal is an integer vector,
// from the positions' offsets to their neighbours in fixed point (rounded
// once each, exactly), summed in integers. Its length carries no meaning
// (the shift (m . c) / (m . z) does not depend on it).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "isoz/core/util/vec3.h"

namespace isoz {

class ReferencePlanes {
 public:
  // The fixed point of the offsets: 1/kOne voxel.
  static constexpr std::int64_t kOne = 1024;
  // A face neighbour farther than this from the vertex is another sheet's
  // (a thin splash): not part of its plane. Voxels.
  static constexpr double kNeighbourReach = 2.5;
  // Marks a missing neighbour (geometry_traversal.h's kNoNeighbour).
  static constexpr std::uint32_t kNone = ~std::uint32_t(0);

  ReferencePlanes() = default;
  // `positions`: the decoded positions (index space) of the previous
  // frame's surfaceVertices; `earlier`: their earlierFaceNeighbours (3 a
  // vertex: the vertex across its -x, -y, -z faces, or kNone).
  ReferencePlanes(const std::vector<Vec3>& positions, const std::vector<std::uint32_t>& earlier);

  // Vertex i's plane normal (any length; {0, 0, 0}: too few neighbours for a plane).
  const std::array<std::int64_t, 3>& normal(std::size_t i) const { return normals_[i]; }
  std::size_t size() const { return normals_.size(); }

 private:
  std::vector<std::array<std::int64_t, 3>> normals_;
};

}  // namespace isoz
