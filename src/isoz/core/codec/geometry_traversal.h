// The geometry passes (Section 3.3 of Lee et al. 2003), written once for both directions.
//
// Every surface vertex (one per sheet of each inhomogeneous unit cell, in the
// order of the cells at the finest level, then sheet order) carries a residual:
// its position minus the predicted one, in the sheet's local frame
// (local_frame.h), quantised uniformly over the global range of each frame
// axis into binsTangent (x, y) or binsNormal (z) bins. The normal pass sends
// every vertex's z bin, the tangent pass every x bin then y bin, so a prefix
// of the stream improves the surface along its normals first.
//
// A bin index is sent as its binary digits, most significant first, each bit
// with its own adaptive model per node of the binary tree and per context.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "isoz/core/entropy/bit_model.h"
#include "isoz/core/format/stream_format.h"

namespace isoz {

// A surface vertex of the finest level.
struct SurfaceVertex {
  std::uint32_t cell = 0;      // position of its unit cell in the finest level
  std::uint8_t corners = 0;    // that cell's corner signs
  std::uint8_t sheet = 0;      // sheet index within the cell
  std::uint16_t edges = 0;     // the sheet's sign-changing edges (cell_sheets.h numbering)
};

constexpr int kMaxSheetsPerCell = 4;  // = kMaxCellSheets of cell_sheets.h

inline int binBits(int bins) {
  int b = 0;
  while ((1 << b) < bins) ++b;
  return b;
}

inline std::size_t geometryContext(ContextScheme s, const SurfaceVertex& v) {
  // The paper: the cell's 8 signs. isoz: also which sheet of the cell.
  return s == ContextScheme::Paper ? v.corners : std::size_t(v.corners) * kMaxSheetsPerCell + v.sheet;
}
inline std::size_t geometryContextCount(ContextScheme s) { return s == ContextScheme::Paper ? 256 : 256 * kMaxSheetsPerCell; }

struct GeometryModels {
  GeometryModels(ContextScheme s, int binsTangent, int binsNormal)
      : tangentNodes(1 << binBits(binsTangent)),
        normalNodes(1 << binBits(binsNormal)),
        x(geometryContextCount(s) * tangentNodes),
        y(geometryContextCount(s) * tangentNodes),
        z(geometryContextCount(s) * normalNodes) {}
  std::size_t tangentNodes, normalNodes;
  std::vector<BitModel> x, y, z;
};

template <class Coder>
class GeometryTraversal {
 public:
  GeometryTraversal(ContextScheme scheme, int binsTangent, int binsNormal, GeometryModels& models)
      : scheme_(scheme), binsT_(binsTangent), binsN_(binsNormal), models_(models) {}

  // Codes bins[axis][i] for every vertex (the encoder reads them, the decoder
  // writes them). Returns how many vertices were coded reliably.
  std::size_t normalPass(Coder& coder, const std::vector<SurfaceVertex>& vertices, std::vector<std::uint8_t>& z) {
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      const std::size_t ctx = geometryContext(scheme_, vertices[i]);
      const int q = codeBin(coder, models_.z.data() + ctx * models_.normalNodes, binBits(binsN_), binsN_, z[i]);
      if (coder.unreliable()) return i;
      z[i] = std::uint8_t(q);
    }
    return vertices.size();
  }

  std::size_t tangentPass(Coder& coder, const std::vector<SurfaceVertex>& vertices, std::vector<std::uint8_t>& x,
                          std::vector<std::uint8_t>& y) {
    const int bits = binBits(binsT_);
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      const std::size_t ctx = geometryContext(scheme_, vertices[i]);
      const int qx = codeBin(coder, models_.x.data() + ctx * models_.tangentNodes, bits, binsT_, x[i]);
      const int qy = codeBin(coder, models_.y.data() + ctx * models_.tangentNodes, bits, binsT_, y[i]);
      if (coder.unreliable()) return i;
      x[i] = std::uint8_t(qx);
      y[i] = std::uint8_t(qy);
    }
    return vertices.size();
  }

 private:
  static int codeBin(Coder& coder, BitModel* nodes, int bits, int bins, int value) {
    int node = 1;
    for (int b = bits - 1; b >= 0; --b) {
      const int bit = coder.code(nodes[node], [&] { return (value >> b) & 1; });
      node = node * 2 + bit;
    }
    const int q = node - (1 << bits);
    return q < bins ? q : bins - 1;  // only a corrupted stream can say more
  }

  ContextScheme scheme_;
  int binsT_, binsN_;
  GeometryModels& models_;
};

}  // namespace isoz
