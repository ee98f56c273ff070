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
//
// Contexts. Paper: the cell's 8 signs. Isoz: for the normal, the cell's 8
// signs and what the already coded face neighbours (-x, -y, -z cells, when
// they come earlier) say: their decoded normal displacement projected on this
// vertex's normal, averaged and quantised like a normal residual (one more
// state for "no such neighbour"); surfaces are smooth, so neighbours move
// alike. For the tangents: the cell's signs and the vertex's sheet.
//
// Inter frames of a sequence whose stream says so: a vertex whose index-space
// unit cell held a vertex in the previous decoded frame (vertex_reference.h)
// codes its bins in contexts of the bins that vertex has in this vertex's
// frame (ReferenceBins): the normal with the neighbour state above, each
// tangent with whether the normal bin came out equal to the reference's
// (the surface did not move there). Other vertices keep the intra contexts.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <vector>

#include "isoz/core/entropy/bit_model.h"
#include "isoz/core/entropy/logistic_mixer.h"
#include "isoz/core/format/stream_format.h"
#include "isoz/core/octree/sign_octree.h"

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

inline std::size_t tangentContext(ContextScheme s, const SurfaceVertex& v) {
  return s == ContextScheme::Paper ? v.corners : std::size_t(v.corners) * kMaxSheetsPerCell + v.sheet;
}
inline std::size_t tangentContextCount(ContextScheme s) { return s == ContextScheme::Paper ? 256 : 256 * kMaxSheetsPerCell; }
inline std::size_t normalContextCount(ContextScheme s, int binsNormal) {
  return s == ContextScheme::Paper ? 256 : 256 * std::size_t(binsNormal + 1);
}

// Per vertex and axis (x, y, z): 0 when the previous frame had no vertex in
// its cell, else 1 + the bin of that vertex's residual in this vertex's frame.
using ReferenceBins = std::array<std::uint8_t, 4>;

// The reference model's contexts of an inter frame (see the header comment).
inline std::size_t normalReferenceContextCount(int binsNormal) {
  return std::size_t(binsNormal) * (1 + 2 * std::size_t(binsNormal + 2));
}
inline std::size_t tangentReferenceContextCount(int binsTangent) { return 3 * std::size_t(binsTangent); }

struct GeometryModels {
  // `reference`: with the models and mixers of an inter frame's vertices
  // that have a reference (see the header comment).
  GeometryModels(ContextScheme s, int binsTangent, int binsNormal, bool reference = false)
      : tangentNodes(1 << binBits(binsTangent)),
        normalNodes(1 << binBits(binsNormal)),
        x(tangentContextCount(s) * tangentNodes),
        y(tangentContextCount(s) * tangentNodes),
        z(normalContextCount(s, binsNormal) * normalNodes),
        xr(reference ? tangentReferenceContextCount(binsTangent) * tangentNodes : 0),
        yr(reference ? tangentReferenceContextCount(binsTangent) * tangentNodes : 0),
        zr(reference ? normalReferenceContextCount(binsNormal) * normalNodes : 0),
        tangentMixer(reference ? 6 * tangentNodes : 0),
        normalMixer(reference ? 2 * normalNodes : 0) {}
  std::size_t tangentNodes, normalNodes;
  // Tables allocated as they are written: garbage may claim 255 normal bins
  // (16.8 M models), and a small stream touches few of them.
  BitModelTable x, y, z;
  BitModelTable xr, yr, zr;  // the reference models
  LogisticMixer<2> tangentMixer;
  LogisticMixer<3> normalMixer;
};

constexpr std::uint32_t kNoNeighbour = ~std::uint32_t(0);

// For each vertex i and axis a, entry 3 i + a: the first vertex of the unit
// cell one step down axis a from vertex i's cell, if that vertex comes before
// i, else kNoNeighbour.
std::vector<std::uint32_t> earlierFaceNeighbours(const SignOctree& octree, const std::vector<SurfaceVertex>& vertices);

// What the earlier face neighbours of each vertex say about its normal
// residual (see the header comment). Built identically by encoder and decoder.
class NormalNeighbourhood {
 public:
  // normals[i]: vertex i's frame normal; dequantize(q): a normal bin's value;
  // bin(r): the bin of a normal value.
  template <class Dequantize, class Bin>
  NormalNeighbourhood(const SignOctree& octree, const std::vector<SurfaceVertex>& vertices,
                      const std::vector<std::array<double, 3>>& normals, Dequantize dequantize, Bin bin, int bins)
      : normals_(normals), neighbours_(earlierFaceNeighbours(octree, vertices)) {
    value_.resize(std::size_t(bins));
    for (int q = 0; q < bins; ++q) value_[std::size_t(q)] = dequantize(q);
    bin_ = [bin](double r) { return bin(r); };
  }

  // 0 when no earlier face neighbour exists, else 1 + the bin of the mean
  // projected displacement. z: the normal bins coded so far.
  std::size_t state(std::size_t i, const std::vector<std::uint8_t>& z) const {
    double sum = 0;
    int count = 0;
    for (int a = 0; a < 3; ++a) {
      const std::uint32_t j = neighbours_[i * 3 + std::size_t(a)];
      if (j == kNone) continue;
      const auto& ni = normals_[i];
      const auto& nj = normals_[j];
      sum += value_[z[j]] * (ni[0] * nj[0] + ni[1] * nj[1] + ni[2] * nj[2]);
      ++count;
    }
    return count == 0 ? 0 : 1 + std::size_t(bin_(sum / count));
  }

  // For a vertex with a reference (ref[i][2] > 0): 0 when no earlier face
  // neighbour has one, else 1 + the bin of the reference's normal value moved
  // by the neighbours' mean normal motion (decoded minus reference value,
  // projected on this vertex's normal): a moving surface moves its
  // neighbouring vertices alike.
  std::size_t motionState(std::size_t i, const std::vector<std::uint8_t>& z, const std::vector<ReferenceBins>& ref) const {
    double sum = 0;
    int count = 0;
    for (int a = 0; a < 3; ++a) {
      const std::uint32_t j = neighbours_[i * 3 + std::size_t(a)];
      if (j == kNone || ref[j][2] == 0) continue;
      const auto& ni = normals_[i];
      const auto& nj = normals_[j];
      sum += (value_[z[j]] - value_[ref[j][2] - 1u]) * (ni[0] * nj[0] + ni[1] * nj[1] + ni[2] * nj[2]);
      ++count;
    }
    return count == 0 ? 0 : 1 + std::size_t(bin_(value_[ref[i][2] - 1u] + sum / count));
  }

 private:
  static constexpr std::uint32_t kNone = kNoNeighbour;
  const std::vector<std::array<double, 3>>& normals_;
  std::vector<std::uint32_t> neighbours_;  // 3 per vertex: the -x, -y, -z cell's first vertex
  std::vector<double> value_;
  std::function<int(double)> bin_;
};

template <class Coder>
class GeometryTraversal {
 public:
  GeometryTraversal(ContextScheme scheme, int binsTangent, int binsNormal, GeometryModels& models)
      : scheme_(scheme), binsT_(binsTangent), binsN_(binsNormal), models_(models) {}

  // Codes bins[axis][i] for every vertex (the encoder reads them, the decoder
  // writes them). Returns how many vertices were coded reliably.
  // `neighbourhood` is used by the Isoz scheme only; `reference` (one entry
  // per vertex) by inter frames only, with models made for it.
  std::size_t normalPass(Coder& coder, const std::vector<SurfaceVertex>& vertices, std::vector<std::uint8_t>& z,
                         const NormalNeighbourhood* neighbourhood, const std::vector<ReferenceBins>* reference = nullptr) {
    const int bits = binBits(binsN_);
    const std::size_t nodes = models_.normalNodes, b1 = std::size_t(binsN_ + 1);
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      const std::size_t near = scheme_ == ContextScheme::Paper ? 0 : neighbourhood->state(i, z);
      const std::size_t ctx = scheme_ == ContextScheme::Paper ? vertices[i].corners
                                                              : std::size_t(vertices[i].corners) * b1 + near;
      const std::size_t r = reference ? (*reference)[i][2] : 0;
      int q;
      if (r == 0) {
        q = codeBin(coder, models_.z.group(ctx * nodes, nodes), bits, binsN_, z[i]);
      } else {
        const std::size_t moved = scheme_ == ContextScheme::Paper ? 0 : neighbourhood->motionState(i, z, *reference);
        const std::array<std::size_t, 2> rc = normalReferenceContexts(r, (*reference)[i][3] != 0, moved, near);
        const std::size_t second = rc[0], third = rc[1];
        q = codeMixedBin<3>(coder, {models_.z.group(ctx * nodes, nodes), models_.zr.group(second * nodes, nodes),
                                    models_.zr.group(third * nodes, nodes)},
                         models_.normalMixer, (moved > 0 ? nodes : 0), bits, binsN_, z[i]);
      }
      if (coder.unreliable()) return i;
      z[i] = std::uint8_t(q);
    }
    return vertices.size();
  }

  // `z`: every vertex's normal bin (the normal pass came first); used with `reference` only.
  std::size_t tangentPass(Coder& coder, const std::vector<SurfaceVertex>& vertices, std::vector<std::uint8_t>& x,
                          std::vector<std::uint8_t>& y, const std::vector<std::uint8_t>* z = nullptr,
                          const std::vector<ReferenceBins>* reference = nullptr) {
    const int bits = binBits(binsT_);
    const std::size_t nodes = models_.tangentNodes;
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      const std::size_t ctx = tangentContext(scheme_, vertices[i]);
      BitModel* ix = models_.x.group(ctx * nodes, nodes);
      BitModel* iy = models_.y.group(ctx * nodes, nodes);
      int qx, qy;
      if (!reference || (*reference)[i][0] == 0) {
        qx = codeBin(coder, ix, bits, binsT_, x[i]);
        qy = codeBin(coder, iy, bits, binsT_, y[i]);
      } else {
        const ReferenceBins& r = (*reference)[i];
        const int dzr = std::abs(int((*z)[i]) + 1 - int(r[2]));
        const std::size_t still = dzr == 0 ? 1 : (dzr == 1 ? 2 : 0);
        BitModel* rx = models_.xr.group((std::size_t(r[0] - 1) * 3 + still) * nodes, nodes);
        BitModel* ry = models_.yr.group((std::size_t(r[1] - 1) * 3 + still) * nodes, nodes);
        qx = codeMixedBin<2>(coder, {ix, rx}, models_.tangentMixer, still * nodes, bits, binsT_, x[i]);
        qy = codeMixedBin<2>(coder, {iy, ry}, models_.tangentMixer, (3 + still) * nodes, bits, binsT_, y[i]);
      }
      if (coder.unreliable()) return i;
      x[i] = std::uint8_t(qx);
      y[i] = std::uint8_t(qy);
    }
    return vertices.size();
  }

 private:
  // The two reference models' contexts of a vertex with a reference (see
  // the header comment): the moved and the plain value, or without a moved
  // one the plain value alone and with `near`. The zr table holds binsN moved
  // values, then per kind of reference (same cell, neighbouring cell) binsN
  // plain values and binsN x (binsN + 1) plain values with `near`.
  std::array<std::size_t, 2> normalReferenceContexts(std::size_t r, bool neighbouring, std::size_t moved,
                                                     std::size_t near) const {
    const std::size_t bn = std::size_t(binsN_);
    const std::size_t kind = bn + (neighbouring ? bn * (bn + 2) : 0);
    const std::size_t plain = kind + r - 1;
    if (moved > 0) return {moved - 1, plain};
    return {plain, kind + bn + (r - 1) * (bn + 1) + near};
  }
  static int codeBin(Coder& coder, BitModel* nodes, int bits, int bins, int value) {
    int node = 1;
    for (int b = bits - 1; b >= 0; --b) {
      const int bit = coder.code(nodes[node], [&] { return (value >> b) & 1; });
      node = node * 2 + bit;
    }
    const int q = node - (1 << bits);
    return q < bins ? q : bins - 1;  // only a corrupted stream can say more
  }
  // codeBin with each node's bit from the mix of an intra and a reference
  // model (weight set firstSet + node); both models learn every bit.
  template <int N>
  static int codeMixedBin(Coder& coder, const std::array<BitModel*, N>& models, LogisticMixer<N>& mixer,
                          std::size_t firstSet, int bits, int bins, int value) {
    int node = 1;
    for (int b = bits - 1; b >= 0; --b) {
      std::array<const BitModel*, N> at;
      for (int m = 0; m < N; ++m) at[std::size_t(m)] = models[std::size_t(m)] + node;
      const std::uint32_t p = mixer.mix(firstSet + std::size_t(node), at);
      const int bit = coder.codeWith(p, [&] { return (value >> b) & 1; });
      mixer.update(bit);
      for (int m = 0; m < N; ++m) models[std::size_t(m)][node].update(bit);
      node = node * 2 + bit;
    }
    const int q = node - (1 << bits);
    return q < bins ? q : bins - 1;
  }

  ContextScheme scheme_;
  int binsT_, binsN_;
  GeometryModels& models_;
};

}  // namespace isoz
