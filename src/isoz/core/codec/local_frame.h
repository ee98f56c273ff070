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

#include "isoz/core/util/flat_map.h"

namespace isoz {

struct LocalFrame {
  std::array<double, 3> origin{};
  std::array<std::array<double, 3>, 3> axis{};  // x, y, z (z = normal)

  // Cell-local point -> frame coordinates and back.
  std::array<double, 3> toLocal(const std::array<double, 3>& p) const;
  std::array<double, 3> toCell(const std::array<double, 3>& q) const;
};

// `edges`: bit e set for each sign-changing edge of the sheet (cell_sheets.h numbering).
LocalFrame computeSheetFrame(std::uint8_t corners, std::uint16_t edges);

// Frames of the configurations met so far (a few hundred at most).
class SheetFrameCache {
 public:
  const LocalFrame& get(std::uint8_t corners, std::uint16_t edges) {
    const Key key = (Key(corners) << 16) | edges;
    if (const std::uint32_t* i = index_.find(key)) return frames_[*i];
    index_.insert(key, std::uint32_t(frames_.size()));
    frames_.push_back(computeSheetFrame(corners, edges));
    return frames_.back();
  }

 private:
  FlatMap<std::uint32_t> index_;
  std::vector<LocalFrame> frames_;
};

}  // namespace isoz
