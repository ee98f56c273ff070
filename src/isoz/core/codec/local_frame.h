// The local frame of a surface sheet in a unit cell (Section 3.3 of the paper).
//
// Origin: the barycenter of the midpoints of the sheet's sign-changing edges
// (the decoder's predicted vertex). z: the normal of the least-squares plane
// through those midpoints, oriented from the inside corners to the outside
// ones. x: the global x axis projected onto the plane (y when x is nearly
// normal to it). y = z × x. Everything is in cell-local coordinates, and
// depends only on the corner signs and the sheet's edges, so encoder and
// decoder compute it alike (and it is cached per configuration).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "isoz/core/octree/cell_key.h"
#include "isoz/core/util/flat_map.h"

namespace isoz {

struct LocalFrame {
  std::array<double, 3> origin{};
  std::array<std::array<double, 3>, 3> axis{};  // x, y, z (z = normal)

  // Cell-local point -> frame coordinates and back. Inline: an inter
  // frame's reference bins put each candidate in the frame of the vertex, and
  // through a call the result came back through memory, which the caller
  // read in wider loads than the callee's stores (a stall per candidate).
  // The same operations in the same order either way.
  std::array<double, 3> toLocal(const std::array<double, 3>& p) const {
    const std::array<double, 3> d{p[0] - origin[0], p[1] - origin[1], p[2] - origin[2]};
    return {dot(d, axis[0]), dot(d, axis[1]), dot(d, axis[2])};
  }
  std::array<double, 3> toCell(const std::array<double, 3>& q) const {
    std::array<double, 3> p = origin;
    for (int a = 0; a < 3; ++a)
      for (int k = 0; k < 3; ++k) p[std::size_t(k)] += q[std::size_t(a)] * axis[std::size_t(a)][std::size_t(k)];
    return p;
  }

 private:
  static double dot(const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  }
};

// `edges`: bit e set for each sign-changing edge of the sheet (cell_sheets.h numbering).
LocalFrame computeSheetFrame(std::uint8_t corners, std::uint16_t edges);

// Frames of the configurations met so far (a few hundred at most).
class SheetFrameCache {
 public:
  // (The reference is valid until the next configuration is met.)
  const LocalFrame& get(std::uint8_t corners, std::uint16_t edges) { return frames_[index(corners, edges)]; }
  // The configuration's place in frames().
  std::uint32_t index(std::uint8_t corners, std::uint16_t edges) {
    const Key key = (Key(corners) << 16) | edges;
    if (const std::uint32_t* i = index_.find(key)) return *i;
    index_.insert(key, std::uint32_t(frames_.size()));
    frames_.push_back(computeSheetFrame(corners, edges));
    return std::uint32_t(frames_.size() - 1);
  }
  const std::vector<LocalFrame>& frames() const { return frames_; }

 private:
  FlatMap<std::uint32_t> index_;
  std::vector<LocalFrame> frames_;
};

// The frame of every vertex of a list, as its configuration's place in a
// table of the configurations' frames: 4 bytes a vertex where copies of the
// axes took 72, and the table stays in cache while the geometry passes read
// the frames of a vertex's neighbours. Read-only once made, so the normal
// and the tangent pass (two threads) share it.
struct VertexFrames {
  std::vector<std::uint32_t> of;   // per vertex: its frame in `frames`
  std::vector<LocalFrame> frames;  // per configuration met
  const LocalFrame& operator[](std::size_t vertex) const { return frames[of[vertex]]; }
};

}  // namespace isoz
