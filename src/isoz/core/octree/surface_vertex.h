// A surface vertex of a sign octree's finest level: one sheet of a unit cell
// whose corners disagree (cell_sheets.h). The codec codes their positions in
// the order of surfaceVertices (core/codec/surface_vertices.h); inter frames
// (core/reference/vertex_reference.h) and vertex placement name them so too.
#pragma once

#include <cstdint>

namespace isoz {

struct SurfaceVertex {
  std::uint32_t cell = 0;    // position of its unit cell in the finest level
  std::uint8_t corners = 0;  // that cell's corner signs
  std::uint8_t sheet = 0;    // sheet index within the cell
  std::uint16_t edges = 0;   // the sheet's sign-changing edges (cell_sheets.h numbering)
};

}  // namespace isoz
