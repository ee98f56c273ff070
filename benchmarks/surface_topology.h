// The topology of a frame's surface, for isoz_make_sequence's per-frame
// report (DIR/shape.tsv): how many closed surfaces it has and their total
// genus, counted on a triangle mesh (volumeToMesh of the level set) from
// Euler's formula. A liquid that merges and separates changes these counts;
// a sequence that keeps them throughout exercises no topology change.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace isoz::bench {

struct SurfaceTopology {
  std::size_t surfaces = 0;  // connected components of the mesh
  long euler = 0;            // V - E + F over the whole mesh
  // Sum of the surfaces' genera, (2 surfaces - euler) / 2: exact for closed
  // manifold surfaces (volumeToMesh's are, away from the grid's edge).
  long genus() const { return (2 * long(surfaces) - euler) / 2; }
};

// Vertices that no triangle uses are not counted.
SurfaceTopology topologyOf(std::size_t vertexCount, const std::vector<std::array<std::uint32_t, 3>>& triangles);

}  // namespace isoz::bench
