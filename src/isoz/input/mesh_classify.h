// What kind of triangle mesh a file holds, after welding equal vertices:
// closed and consistently oriented (a solid OpenVDB's flood fill signs
// right), or open, non-manifold, inconsistently oriented (which need the
// winding number). Standard C++ only.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace isoz::input {

struct MeshClass {
  std::size_t triangles = 0;          // non-degenerate after welding
  std::size_t boundaryEdges = 0;      // edges of one triangle
  std::size_t holes = 0;              // connected loops of boundary edges
  std::size_t nonManifoldEdges = 0;   // edges of three or more triangles
  std::size_t inconsistentEdges = 0;  // edges of two triangles that run them the same way
  std::size_t components = 0;         // edge-connected pieces
  bool closed() const { return boundaryEdges == 0 && nonManifoldEdges == 0 && inconsistentEdges == 0; }
  // "open (3 holes, 4,270 boundary edges), 2 components" / "closed"
  std::string describe() const;
};

// Positions equal in all three floats are one vertex. With `boundary`, the
// boundary edges (pairs of indices into points) are appended to it.
MeshClass classifyMesh(const std::vector<std::array<float, 3>>& points,
                       const std::vector<std::array<std::uint32_t, 3>>& triangles,
                       std::vector<std::array<std::uint32_t, 2>>* boundary = nullptr);

// 4270 -> "4,270".
std::string withThousands(std::size_t n);

}  // namespace isoz::input
