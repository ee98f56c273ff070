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
// Mixed geometry (the isoz scheme): one context is too few
// for a small model and too coarse for a large one, so each bit mixes
// several adaptive models (logistic mixing, logistic_mixer.h) with weights
// learnt per node of the bin tree. The normal: the isoz context above, the
// neighbour state alone and the signs alone. Each tangent: the isoz context,
// the normal bin with the number of sign-changing edges, and the normal bin
// with what the earlier face neighbours' decoded tangent displacements say
// (TangentNeighbourhood; for y, also with the x bin). The tangents so depend on the normals: the decoder's tangent
// pass follows the normal pass (NormalProgress) instead of running beside it.
//
// Ranked bins (the isoz scheme): with mixed geometry, a bin
// is sent not as its binary digits but as its rank in the order of the bins'
// distances from a prediction (BinOrder), in a Golomb-Rice code (RankCode:
// below 32 bins, one "is it this one?" bit per rank until the answer is
// yes). The normal's prediction is what the earlier face neighbours say (the
// mean the neighbour state quantises), or, without one, the zero residual;
// each tangent's is the zero residual. Residuals cluster around their
// predictions, so a vertex takes about 5 coded bits on average instead of 11
// (6 tangent and 20 normal bins: 3 + 3 + 5), with the same contexts and
// mixing, and the normal's models also see where in its bin the prediction
// lies: the decoder does half the arithmetic coding work.
//
// Inter frames of a sequence whose stream says so: a vertex whose index-space
// unit cell held a vertex in the previous decoded frame (vertex_reference.h)
// codes its bins in contexts of the bins that vertex has in this vertex's
// frame (ReferenceBins): the normal with the neighbour state above, each
// tangent with whether the normal bin came out equal to the reference's
// (the surface did not move there). Other vertices keep the intra contexts.
// With reference tangents (format 3.1) a vertex with a same-cell reference
// codes no tangent bins at all: the tangent pass skips it, and the caller
// places it at its reference's tangent coordinates (geometry_coding.cpp).
// With tangent flags (format 3.2, tangent_flags.h) such a vertex first codes
// a flag in the normal pass; a flagged one is then coded as a vertex without
// a reference. With refined references (format 3.3, refined_references.h)
// the moved value sees only same-cell referenced neighbours, both reference
// models also see where in its bin the prediction lies, and a vertex with a
// neighbouring-cell reference takes its tangents as a same-cell one does.
#pragma once

#include <array>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <thread>
#include <vector>

#include "isoz/core/codec/local_frame.h"
#include "isoz/core/codec/refined_references.h"
#include "isoz/core/codec/tangent_flags.h"
#include "isoz/core/entropy/bit_model.h"
#include "isoz/core/entropy/logistic_mixer.h"
#include "isoz/core/format/stream_format.h"
#include "isoz/core/octree/sign_octree.h"
#include "isoz/core/octree/surface_vertex.h"

namespace isoz {

constexpr int kMaxSheetsPerCell = 4;  // = kMaxCellSheets of cell_sheets.h

inline int binBits(int bins) {
  int b = 0;
  while ((1 << b) < bins) ++b;
  return b;
}

// The geometry contexts of a stream are its context scheme's (FormatFeatures):
// the paper's single contexts, or the isoz scheme's mixed geometry with ranked bins.
inline std::size_t tangentContext(ContextScheme s, const SurfaceVertex& v) {
  return s == ContextScheme::Paper ? v.corners : std::size_t(v.corners) * kMaxSheetsPerCell + v.sheet;
}
inline std::size_t tangentContextCount(ContextScheme s) {
  return s == ContextScheme::Paper ? 256 : 256 * kMaxSheetsPerCell;
}
inline std::size_t normalContextCount(ContextScheme s, int binsNormal) {
  return s == ContextScheme::Paper ? 256 : 256 * std::size_t(binsNormal + 1);
}
constexpr std::size_t kEdgeCounts = 13;  // sign-changing edges of a sheet: 0..12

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
  // that have a reference (see the header comment); `refined` (3.3): their
  // normal's reference models also by quarter.
  GeometryModels(ContextScheme s, int binsTangent, int binsNormal, bool reference = false, bool refined = false)
      : tangentNodes(1 << binBits(binsTangent)),
        normalNodes(1 << binBits(binsNormal)),
        x(tangentContextCount(s) * tangentNodes),
        y(tangentContextCount(s) * tangentNodes),
        z(normalContextCount(s, binsNormal) * normalNodes),
        xr(reference ? tangentReferenceContextCount(binsTangent) * tangentNodes : 0),
        yr(reference ? tangentReferenceContextCount(binsTangent) * tangentNodes : 0),
        zr(reference ? (refined ? kReferenceQuarters : 1) * normalReferenceContextCount(binsNormal) * normalNodes : 0),
        tangentMixer(reference ? 6 * tangentNodes : 0),
        normalMixer(reference ? 2 * normalNodes : 0),
        zNear(mixed(s) ? std::size_t(binsNormal + 1) * 4 * normalNodes : 0),
        zSigns(mixed(s) ? 256 * 2 * normalNodes : 0),
        zRank(mixed(s) ? normalContextCount(s, binsNormal) * 4 * normalNodes : 0),
        xRank(mixed(s) ? tangentContextCount(s) * tangentNodes : 0),
        yRank(mixed(s) ? tangentContextCount(s) * tangentNodes : 0),
        xEdges(mixed(s) ? kEdgeCounts * std::size_t(binsNormal) * tangentNodes : 0),
        yEdges(mixed(s) ? kEdgeCounts * std::size_t(binsNormal) * tangentNodes : 0),
        xNear(mixed(s) ? std::size_t(binsTangent + 1) * std::size_t(binsNormal) * tangentNodes : 0),
        yNear(mixed(s)
                  ? std::size_t(binsTangent + 1) * std::size_t(binsNormal) * std::size_t(binsTangent) * tangentNodes
                  : 0),
        normalIntraMixer(mixed(s) ? normalNodes : 0),
        tangentIntraMixer(mixed(s) ? 2 * tangentNodes : 0) {}
  // Mixed geometry with ranked bins: the isoz scheme's.
  static bool mixed(ContextScheme s) { return s == ContextScheme::Isoz; }
  std::size_t tangentNodes, normalNodes;
  // Tables allocated as they are written: garbage may claim 255 normal bins
  // (16.8 M models), and a small stream touches few of them.
  BitModelTable x, y, z;
  BitModelTable xr, yr, zr;  // the reference models
  LogisticMixer<2> tangentMixer;
  LogisticMixer<3> normalMixer;
  // Mixed geometry (see the header comment): the normal's neighbour state
  // alone and signs alone; each tangent's edge count x normal bin and
  // neighbour state x normal bin (for y also x the x bin). zNear also x the
  // quarter of its bin the prediction lies in (BinOrder::quarter) and zSigns
  // x its half.
  BitModelTable zNear, zSigns;
  // The first model of each ranked bin (z, x, y keep the binary digits of the
  // paper scheme and of an inter frame's vertices with a reference): the
  // normal's x the quarter too.
  BitModelTable zRank, xRank, yRank;
  BitModelTable xEdges, yEdges, xNear, yNear;
  LogisticMixer<3> normalIntraMixer;
  LogisticMixer<3> tangentIntraMixer;  // x's weight sets, then y's
};

constexpr std::uint32_t kNoNeighbour = ~std::uint32_t(0);

// For each vertex i and axis a, entry 3 i + a: the first vertex of the unit
// cell one step down axis a from vertex i's cell, if that vertex comes before
// i, else kNoNeighbour.
std::vector<std::uint32_t> earlierFaceNeighbours(const SignOctree& octree, const std::vector<SurfaceVertex>& vertices);

// The bin of a residual on one frame axis: clamp(floor((r - lo) / (hi - lo) x
// bins), 0, bins - 1), 0 for an empty range (docs/FORMAT.md, "The geometry
// streams"). One function for the coded bins and the context states alike.
struct AxisQuantizer {
  double lo = 0, width = 0;  // width = hi - lo
  int bins = 1;
  int operator()(double r) const { return binAt(position(r)); }
  // Where r falls, in bin units: bin q spans [q, q + 1); 0 for an empty range.
  double position(double r) const { return width > 0 ? (r - lo) / width * bins : 0.0; }
  // The bin of a position. Clamped before the conversion: a hostile
  // stream's range may put the quotient beyond int (or make it NaN, taken as
  // bin 0).
  // (floor(position) clamped, without the floor: below 0 and NaN give 0,
  // at or above `bins` the last bin, and in between truncation is floor. The
  // same bins as std::floor, which is a library call on baseline x86-64 and
  // a large share of the tangent contexts' time:
  // docs/notes/2026-12-24-figures-from-comments.md.)
  int binAt(double position) const { return !(position >= 0) ? 0 : (position >= bins ? bins - 1 : int(position)); }
};

// sum / count for count 1..3, bit for bit: halving is exact, so only a
// mean of three divides (a division is ~20 cycles on the contexts' path).
inline double meanOf(double sum, int count) { return count == 1 ? sum : (count == 2 ? sum * 0.5 : sum / count); }

// The bins of an axis by the distance of their centres from a position p
// (AxisQuantizer::position), nearest first (ranked bins, see the header
// comment): rank 0 is the bin holding p, then alternately the next bins
// above and below it, starting on the side of p's half of its bin (above
// from the middle on), then the rest of the side that remains. Encoder and
// decoder map ranks and bins alike.
class BinOrder {
 public:
  BinOrder(double p, int bins) : bins_(bins) {
    if (!(p >= 0)) p = 0;  // also NaN (a hostile stream's range)
    if (p > bins) p = bins;
    centre_ = std::min(int(p), bins - 1);
    upFirst_ = p - centre_ >= 0.5;
    quarter_ = std::min(3, int(4 * (p - centre_)));
    both_ = std::min(bins - 1 - centre_, centre_);
  }
  // Which quarter of its bin p lies in (0..3; the last bin's top edge in 3).
  int quarter() const { return quarter_; }
  // The bin of rank r (0 <= r < bins).
  int at(int r) const {
    if (r == 0) return centre_;
    if (r <= 2 * both_) {  // alternating while both sides have bins
      const int offset = (r + 1) / 2;
      return ((r & 1) != 0) == upFirst_ ? centre_ + offset : centre_ - offset;
    }
    const int offset = r - both_;  // the side that remains
    return bins_ - 1 - centre_ > centre_ ? centre_ + offset : centre_ - offset;
  }
  // The rank of a bin (0 <= bin < bins).
  int rankOf(int bin) const {
    const int d = bin - centre_, offset = d < 0 ? -d : d;
    if (offset == 0) return 0;
    if (offset > both_) return offset + both_;
    return 2 * offset - ((d > 0) == upFirst_ ? 1 : 0);
  }

 private:
  int bins_, centre_ = 0, both_ = 0, quarter_ = 0;
  bool upFirst_ = false;
};

// How a rank is sent (ranked bins): Golomb-Rice with parameter k = 0 below
// 32 bins (plain unary), else floor(log2 bins) - 3: the quotient r >> k in
// unary (one "is it this one?" bit per value, at nodes 1 .. qmax; the last
// value qmax = (bins - 1) >> k implied), then the k low bits, most
// significant first, at nodes qmax + t of their binary tree's nodes t = 1 ..
// 2^k - 1. The wide bin ranges of fine quantisation (--error) so take about
// as many bits as their residuals' spread needs, not one a rank; below 32
// bins unary took the fewest bytes (docs/notes/2026-12-benchmark-rounds.md, "Ranked bins").
// qmax + 2^k <= 2^ceil(log2 bins): the nodes of a bin tree hold them.
struct RankCode {
  explicit RankCode(int bins) {
    int floorLog2 = 0;
    while ((2 << floorLog2) <= bins) ++floorLog2;
    k = floorLog2 >= 5 ? floorLog2 - 3 : 0;
    qmax = (bins - 1) >> k;
  }
  int k = 0, qmax = 0;
};

// What the earlier face neighbours of each vertex say about its normal
// residual (see the header comment). Built identically by encoder and decoder.
class NormalNeighbourhood {
 public:
  // frames[i]: vertex i's frame (its z axis is the normal);
  // neighbours: earlierFaceNeighbours of the vertices; both kept by reference.
  // values[q]: a normal bin's value; bin: the normal axis's quantiser.
  NormalNeighbourhood(const std::vector<std::uint32_t>& neighbours, const VertexFrames& frames,
                      std::vector<double> values, AxisQuantizer bin)
      : frames_(frames), neighbours_(neighbours), value_(std::move(values)), bin_(bin) {}

  // The state: 0 when no earlier face neighbour exists, else 1 + the bin of
  // the mean projected displacement; and the position (AxisQuantizer::
  // position) of that mean, or of the zero residual without a neighbour: the
  // prediction of ranked bins. z: the normal bins coded so far.
  struct Prediction {
    std::size_t state;
    double position;
  };
  Prediction predict(std::size_t i, const std::vector<std::uint8_t>& z) const {
    double sum = 0;
    int count = 0;
    for (int a = 0; a < 3; ++a) {
      const std::uint32_t j = neighbours_[i * 3 + std::size_t(a)];
      if (j == kNone) continue;
      const auto& ni = frames_[i].axis[2];
      const auto& nj = frames_[j].axis[2];
      sum += value_[z[j]] * (ni[0] * nj[0] + ni[1] * nj[1] + ni[2] * nj[2]);
      ++count;
    }
    if (count == 0) return {0, bin_.position(0.0)};
    const double p = bin_.position(meanOf(sum, count));
    return {1 + std::size_t(bin_.binAt(p)), p};
  }

  // For a vertex with a reference (ref[i][2] > 0): 0 when no earlier face
  // neighbour has one, else 1 + the bin of the reference's normal value moved
  // by the neighbours' mean normal motion (decoded minus reference value,
  // projected on this vertex's normal): a moving surface moves its
  // neighbouring vertices alike. `refined` (3.3, refined_references.h): only
  // the neighbours with a same-cell reference that are not flagged count,
  // and *quarter receives the quarter of its bin the moved value lies in.
  std::size_t motionState(std::size_t i, const std::vector<std::uint8_t>& z, const std::vector<ReferenceBins>& ref,
                          bool refined = false, const TangentFlags* flags = nullptr, int* quarter = nullptr) const {
    double sum = 0;
    int count = 0;
    for (int a = 0; a < 3; ++a) {
      const std::uint32_t j = neighbours_[i * 3 + std::size_t(a)];
      if (j == kNone || ref[j][2] == 0) continue;
      if (refined && (neighbouringReference(ref[j]) || (flags && flags->set(j)))) continue;
      const auto& ni = frames_[i].axis[2];
      const auto& nj = frames_[j].axis[2];
      sum += (value_[z[j]] - value_[ref[j][2] - 1u]) * (ni[0] * nj[0] + ni[1] * nj[1] + ni[2] * nj[2]);
      ++count;
    }
    if (count == 0) return 0;
    const double p = bin_.position(value_[ref[i][2] - 1u] + meanOf(sum, count));
    if (quarter) *quarter = referenceQuarter(p, bin_.bins);
    return 1 + std::size_t(bin_.binAt(p));
  }

 private:
  static constexpr std::uint32_t kNone = kNoNeighbour;
  const VertexFrames& frames_;
  const std::vector<std::uint32_t>& neighbours_;  // 3 per vertex: the -x, -y, -z cell's first vertex
  std::vector<double> value_;
  AxisQuantizer bin_;
};

// What the earlier face neighbours of each vertex say about its tangent
// residuals (mixed geometry): their decoded tangent displacements (x bin
// along their x axis plus y bin along their y axis), projected on this
// vertex's x and y axes, averaged and quantised like a tangent residual of
// that axis; 0 when no earlier face neighbour exists. Built identically by
// encoder and decoder, in IEEE double.
class TangentNeighbourhood {
 public:
  // frames[i]: vertex i's frame (x and y axes); both kept by reference.
  // values[a][q], bins[a]: the bin values and quantisers of the tangent axes a = 0, 1.
  TangentNeighbourhood(const std::vector<std::uint32_t>& neighbours, const VertexFrames& frames,
                       std::array<std::vector<double>, 2> values, std::array<AxisQuantizer, 2> bins)
      : neighbours_(neighbours), frames_(frames), value_(std::move(values)), bin_(bins) {}

  // {x state, y state} of vertex i; x, y: the tangent bins coded so far.
  std::array<std::size_t, 2> state(std::size_t i, const std::vector<std::uint8_t>& x,
                                   const std::vector<std::uint8_t>& y) const {
    double sx = 0, sy = 0;
    int count = 0;
    const auto& fi = frames_[i].axis;
    for (int a = 0; a < 3; ++a) {
      const std::uint32_t j = neighbours_[i * 3 + std::size_t(a)];
      if (j == kNoNeighbour) continue;
      const auto& fj = frames_[j].axis;
      const double dx = value_[0][x[j]], dy = value_[1][y[j]];
      double t[3];
      for (int k = 0; k < 3; ++k) t[k] = dx * fj[0][std::size_t(k)] + dy * fj[1][std::size_t(k)];
      sx += t[0] * fi[0][0] + t[1] * fi[0][1] + t[2] * fi[0][2];
      sy += t[0] * fi[1][0] + t[1] * fi[1][1] + t[2] * fi[1][2];
      ++count;
    }
    if (count == 0) return {0, 0};
    return {1 + std::size_t(bin_[0](meanOf(sx, count))), 1 + std::size_t(bin_[1](meanOf(sy, count)))};
  }

  // Where the zero residual of tangent axis a falls (AxisQuantizer::position):
  // the prediction of its ranked bins.
  double zeroPosition(int a) const { return bin_[std::size_t(a)].position(0.0); }

 private:
  const std::vector<std::uint32_t>& neighbours_;
  const VertexFrames& frames_;
  std::array<std::vector<double>, 2> value_;
  std::array<AxisQuantizer, 2> bin_;
};

// How far a normal pass running in another thread has come, for a tangent
// pass of mixed geometry that follows it (its contexts read the normal bins).
class NormalProgress {
 public:
  // The normal pass: bins of vertices < count are final; `last` when it stops.
  void publish(std::size_t count, bool last = false) {
    count_.store(count, std::memory_order_release);
    if (last) done_.store(true, std::memory_order_release);
  }
  // The tangent pass: waits until vertex i's normal bin is final, or the
  // normal pass has stopped before it. Returns how many are final.
  std::size_t waitBeyond(std::size_t i) const {
    for (;;) {
      const bool done = done_.load(std::memory_order_acquire);
      const std::size_t c = count_.load(std::memory_order_acquire);
      if (c > i || done) return c;
      std::this_thread::yield();
    }
  }

 private:
  std::atomic<std::size_t> count_{0};
  std::atomic<bool> done_{false};
};

// Rate-distortion optimised quantisation (the encoder only; the decoder
// reads bins whichever way they were chosen): a residual may take the bin
// next to its nearest when that saves more bits, as the models stand, than
// lambda x the added squared error in bin widths. The bins' values and the
// residuals are the encoder's.
struct RateDistortion {
  double lambdaNormal = 0, lambdaTangent = 0;  // bits per squared bin width; 0: nearest bin
  const std::vector<std::array<double, 3>>* residual = nullptr;
  // A vertex that takes its reference's tangents (3.1) codes the normal
  // coordinate of its point on the input surface at those tangents, not its
  // own residual's: `referencedTarget` holds it (referenced_normal_rdo.h;
  // NaN: its nearest bin stays), weighed with `lambdaReferenced`.
  double lambdaReferenced = 0;
  const std::vector<double>* referencedTarget = nullptr;
  std::array<std::vector<double>, 3> value;  // each axis's bin values
  std::array<double, 3> width{};             // each axis's bin width
};

template <class Coder>
class GeometryTraversal {
 public:
  // `referenceTangents` (format 3.1): the tangent pass skips the vertices
  // with a reference in their own unit cell (their tangents come from it).
  // `flags` (3.2, with referenceTangents): each of those codes a flag first.
  // `refined` (3.3, with referenceTangents): refined_references.h's contexts
  // (the reference bins then carry their quarters).
  GeometryTraversal(ContextScheme scheme, int binsTangent, int binsNormal, GeometryModels& models,
                    bool referenceTangents = false, TangentFlags* flags = nullptr, bool refined = false)
      : scheme_(scheme),
        binsT_(binsTangent),
        binsN_(binsNormal),
        rankT_(binsTangent),
        rankN_(binsNormal),
        referenceTangents_(referenceTangents),
        flags_(referenceTangents ? flags : nullptr),
        refined_(referenceTangents && refined),
        models_(models) {}

  // Codes bins[axis][i] for every vertex (the encoder reads them, the decoder
  // writes them). Returns how many vertices were coded reliably.
  // `neighbourhood` is used by the isoz schemes only; `reference` (one entry
  // per vertex) by inter frames only, with models made for it. `progress`,
  // when given, hears how many vertices are done (for a tangent pass that
  // follows in another thread).
  std::size_t normalPass(Coder& coder, const std::vector<SurfaceVertex>& vertices, std::vector<std::uint8_t>& z,
                         const NormalNeighbourhood* neighbourhood,
                         const std::vector<ReferenceBins>* reference = nullptr, NormalProgress* progress = nullptr,
                         const RateDistortion* rdo = nullptr) {
    const std::size_t n = normalBins(coder, vertices, z, neighbourhood, reference, progress, rdo);
    if (progress) progress->publish(n, true);
    return n;
  }

  // `z`: every vertex's normal bin (the normal pass came first, or runs in
  // another thread and reports to `progress`); read by inter frames and by
  // mixed geometry. `neighbourhood`: mixed geometry only.
  std::size_t tangentPass(Coder& coder, const std::vector<SurfaceVertex>& vertices, std::vector<std::uint8_t>& x,
                          std::vector<std::uint8_t>& y, const std::vector<std::uint8_t>* z = nullptr,
                          const std::vector<ReferenceBins>* reference = nullptr,
                          const TangentNeighbourhood* neighbourhood = nullptr, const NormalProgress* progress = nullptr,
                          const RateDistortion* rdo = nullptr) {
    const int bits = binBits(binsT_);
    const std::size_t nodes = models_.tangentNodes, bn = std::size_t(binsN_);
    const bool mixed = GeometryModels::mixed(scheme_);
    std::size_t ready = progress ? 0 : vertices.size();
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      if (i >= ready) {
        ready = progress->waitBeyond(i);
        if (i >= ready) return i;  // the normals stopped here: so do the tangents
      }
      const bool intra = !reference || (*reference)[i][0] == 0 || (flags_ && flags_->set(i));
      // Its tangent bins are its reference's, set by the caller in both directions.
      if (!intra && referenceTangents_) continue;
      const std::size_t ctx = tangentContext(scheme_, vertices[i]);
      // Ranked bins have first models of their own (a reference vertex's
      // binary digits keep x and y).
      BitModel* ix = (mixed && intra ? models_.xRank : models_.x).group(ctx * nodes, nodes);
      BitModel* iy = (mixed && intra ? models_.yRank : models_.y).group(ctx * nodes, nodes);
      int qx, qy;
      if (intra) {
        if (mixed) {
          const std::size_t qz = (*z)[i], edges = std::size_t(__builtin_popcount(vertices[i].edges));
          const std::array<std::size_t, 2> near = neighbourhood->state(i, x, y);
          const std::array<BitModel*, 3> mx{ix, models_.xEdges.group((edges * bn + qz) * nodes, nodes),
                                            models_.xNear.group((near[0] * bn + qz) * nodes, nodes)};
          const BinOrder ox(neighbourhood->zeroPosition(0), binsT_);
          if constexpr (Coder::kEncoding)
            if (rdo && rdo->lambdaTangent > 0)
              x[i] = std::uint8_t(chooseBin(*rdo, 0, rdo->lambdaTangent, i, x[i], binsT_, [&](int v) {
                return costRankedBin<3>(mx, models_.tangentIntraMixer, 0, ox, rankT_, v);
              }));
          qx = codeRankedBin<3>(coder, mx, models_.tangentIntraMixer, 0, ox, rankT_, binsT_, x[i]);
          const std::size_t bt = std::size_t(binsT_);
          const std::array<BitModel*, 3> my{
              iy, models_.yEdges.group((edges * bn + qz) * nodes, nodes),
              models_.yNear.group(((near[1] * bn + qz) * bt + std::size_t(qx)) * nodes, nodes)};
          const BinOrder oy(neighbourhood->zeroPosition(1), binsT_);
          if constexpr (Coder::kEncoding)
            if (rdo && rdo->lambdaTangent > 0)
              y[i] = std::uint8_t(chooseBin(*rdo, 1, rdo->lambdaTangent, i, y[i], binsT_, [&](int v) {
                return costRankedBin<3>(my, models_.tangentIntraMixer, nodes, oy, rankT_, v);
              }));
          qy = codeRankedBin<3>(coder, my, models_.tangentIntraMixer, nodes, oy, rankT_, binsT_, y[i]);
        } else {
          qx = codeBin(coder, ix, bits, binsT_, x[i]);
          qy = codeBin(coder, iy, bits, binsT_, y[i]);
        }
      } else {
        const ReferenceBins& r = (*reference)[i];
        const int dzr = std::abs(int((*z)[i]) + 1 - int(r[2]));
        const std::size_t still = dzr == 0 ? 1 : (dzr == 1 ? 2 : 0);
        BitModel* rx = models_.xr.group((std::size_t(r[0] - 1) * 3 + still) * nodes, nodes);
        BitModel* ry = models_.yr.group((std::size_t(r[1] - 1) * 3 + still) * nodes, nodes);
        // One tangent axis's bin; the encoder may choose it by rate and
        // distortion, as for a vertex without a reference.
        auto referencedBin = [&](int axis, std::uint8_t& bin, const std::array<BitModel*, 2>& m, std::size_t set) {
          if constexpr (Coder::kEncoding)
            if (rdo && rdo->lambdaTangent > 0)
              bin = std::uint8_t(chooseBin(*rdo, axis, rdo->lambdaTangent, i, bin, binsT_, [&](int v) {
                return costMixedBin<2>(m, models_.tangentMixer, set, bits, v);
              }));
          return codeMixedBin<2>(coder, m, models_.tangentMixer, set, bits, binsT_, bin);
        };
        qx = referencedBin(0, x[i], {ix, rx}, still * nodes);
        qy = referencedBin(1, y[i], {iy, ry}, (3 + still) * nodes);
      }
      if (coder.unreliable()) return i;
      x[i] = std::uint8_t(qx);
      y[i] = std::uint8_t(qy);
    }
    return vertices.size();
  }

 private:
  static constexpr std::size_t kProgressStep = 4096;  // vertices between reports to a waiting tangent pass

  std::size_t normalBins(Coder& coder, const std::vector<SurfaceVertex>& vertices, std::vector<std::uint8_t>& z,
                         const NormalNeighbourhood* neighbourhood, const std::vector<ReferenceBins>* reference,
                         NormalProgress* progress, const RateDistortion* rdo) {
    const int bits = binBits(binsN_);
    const std::size_t nodes = models_.normalNodes, b1 = std::size_t(binsN_ + 1);
    const bool paper = scheme_ == ContextScheme::Paper, mixed = GeometryModels::mixed(scheme_);
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      if (progress && i % kProgressStep == 0) progress->publish(i);
      const NormalNeighbourhood::Prediction predicted =
          paper ? NormalNeighbourhood::Prediction{0, 0.0} : neighbourhood->predict(i, z);
      const std::size_t near = predicted.state;
      const std::size_t ctx = paper ? vertices[i].corners : std::size_t(vertices[i].corners) * b1 + near;
      std::size_t r = reference ? (*reference)[i][2] : 0;
      if (flags_ && r != 0 && (*reference)[i][0] != 0) {  // 3.2: a flag, then a flagged vertex's bins as intra
        flags_->code(coder, i);
        if (coder.unreliable()) return i;
        if (flags_->set(i)) r = 0;
      }
      int q;
      if (r == 0 && mixed) {
        // Ranked bins also see where in its bin the prediction lies: the
        // order alone does not say how far the nearest bin's centre is.
        const BinOrder order(predicted.position, binsN_);
        const std::size_t quarter = std::size_t(order.quarter());
        const std::size_t corners = vertices[i].corners;
        const std::array<BitModel*, 3> m{models_.zRank.group((ctx * 4 + quarter) * nodes, nodes),
                                         models_.zNear.group((near * 4 + quarter) * nodes, nodes),
                                         models_.zSigns.group((corners * 2 + quarter / 2) * nodes, nodes)};
        if constexpr (Coder::kEncoding)
          if (rdo && rdo->lambdaNormal > 0)
            z[i] = std::uint8_t(chooseBin(*rdo, 2, rdo->lambdaNormal, i, z[i], binsN_, [&](int v) {
              return costRankedBin<3>(m, models_.normalIntraMixer, 0, order, rankN_, v);
            }));
        q = codeRankedBin<3>(coder, m, models_.normalIntraMixer, 0, order, rankN_, binsN_, z[i]);
      } else if (r == 0) {
        q = codeBin(coder, models_.z.group(ctx * nodes, nodes), bits, binsN_, z[i]);
      } else {
        int movedQuarter = 0;
        const std::size_t moved =
            paper ? 0
                  : neighbourhood->motionState(i, z, *reference, refined_, flags_, refined_ ? &movedQuarter : nullptr);
        const std::array<std::size_t, 2> rc =
            normalReferenceContexts(r, neighbouringReference((*reference)[i]), moved, near);
        std::size_t second = rc[0], third = rc[1];
        if (refined_) {  // 3.3: each context by quarter (refined_references.h)
          const std::size_t quarter = referenceQuarterOf((*reference)[i]);
          second = second * kReferenceQuarters + (moved > 0 ? std::size_t(movedQuarter) : quarter);
          third = third * kReferenceQuarters + quarter;
        }
        const std::array<BitModel*, 3> m{models_.z.group(ctx * nodes, nodes), models_.zr.group(second * nodes, nodes),
                                         models_.zr.group(third * nodes, nodes)};
        const std::size_t set = moved > 0 ? nodes : 0;
        if constexpr (Coder::kEncoding)
          if (rdo && rdo->lambdaReferenced > 0 && rdo->referencedTarget && !std::isnan((*rdo->referencedTarget)[i]))
            z[i] = std::uint8_t(
                chooseBinFor(*rdo, 2, rdo->lambdaReferenced, (*rdo->referencedTarget)[i], z[i], binsN_,
                             [&](int v) { return costMixedBin<3>(m, models_.normalMixer, set, bits, v); }));
        q = codeMixedBin<3>(coder, m, models_.normalMixer, set, bits, binsN_, z[i]);
      }
      if (coder.unreliable()) return i;
      z[i] = std::uint8_t(q);
    }
    return vertices.size();
  }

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
  // Bits that coding `value` would take now, in the models and mixer as they
  // stand (nothing learns).
  template <int N>
  static double costMixedBin(const std::array<BitModel*, N>& models, LogisticMixer<N>& mixer, std::size_t firstSet,
                             int bits, int value) {
    double cost = 0;
    int node = 1;
    for (int b = bits - 1; b >= 0; --b) {
      std::array<const BitModel*, N> at;
      for (int m = 0; m < N; ++m) at[std::size_t(m)] = models[std::size_t(m)] + node;
      const std::uint32_t p = mixer.mix(firstSet + std::size_t(node), at);
      const int bit = (value >> b) & 1;
      cost += bitCost(bit ? p : BitModel::kOne - p);
      node = node * 2 + bit;
    }
    return cost;
  }
  // The bits of a rank (RankCode): bit(node, truth) codes one, with the
  // encoder's truth, and returns it. Returns the rank the bits say.
  template <class Bit>
  __attribute__((always_inline)) static int rankBits(const RankCode& code, int rank, Bit&& bit) {
    const int q = rank >> code.k;
    int quotient = 0;
    while (quotient < code.qmax && !bit(1 + quotient, q == quotient)) ++quotient;
    int t = 1;
    for (int b = code.k - 1; b >= 0; --b) t = 2 * t + bit(code.qmax + t, (rank >> b) & 1);
    return (quotient << code.k) | (t - (1 << code.k));
  }
  // costMixedBin for ranked bins.
  template <int N>
  static double costRankedBin(const std::array<BitModel*, N>& models, LogisticMixer<N>& mixer, std::size_t firstSet,
                              const BinOrder& order, const RankCode& code, int value) {
    double cost = 0;
    rankBits(code, order.rankOf(value), [&](int node, int truth) {
      std::array<const BitModel*, N> at;
      for (int m = 0; m < N; ++m) at[std::size_t(m)] = models[std::size_t(m)] + node;
      const std::uint32_t p = mixer.mix(firstSet + std::size_t(node), at);
      cost += bitCost(truth ? p : BitModel::kOne - p);
      return truth;
    });
    return cost;
  }
  // -log2(p / 2^16) for a probability in units of 2^-16, from a table of
  // 4,096 steps: std::log2 per digit slowed the optimised encode
  // (docs/notes/2026-12-24-figures-from-comments.md).
  static double bitCost(std::uint32_t p16) {
    static const std::array<float, 4097> table = [] {
      std::array<float, 4097> t{};
      for (int i = 0; i <= 4096; ++i) t[std::size_t(i)] = float(-std::log2((i + 0.5) / 4096.0));
      return t;
    }();
    return table[std::min<std::uint32_t>(p16 >> 4, 4096)];
  }
  // The bin among `nearest` and its two neighbours with the least bits +
  // lambda x (error / width)^2 (RateDistortion).
  template <class Cost>
  static int chooseBin(const RateDistortion& rdo, int axis, double lambda, std::size_t i, int nearest, int bins,
                       Cost&& cost) {
    return chooseBinFor(rdo, axis, lambda, (*rdo.residual)[i][std::size_t(axis)], nearest, bins, cost);
  }
  // chooseBin for the value r (vertex i's residual there).
  template <class Cost>
  static int chooseBinFor(const RateDistortion& rdo, int axis, double lambda, double r, int nearest, int bins,
                          Cost&& cost) {
    const std::vector<double>& value = rdo.value[std::size_t(axis)];
    const double w = rdo.width[std::size_t(axis)];
    auto distortion = [&](int q) {
      const double e = (r - value[std::size_t(q)]) / w;
      return lambda * e * e;
    };
    int best = nearest;
    double bestCost = cost(nearest) + distortion(nearest);
    for (int q : {nearest - 1, nearest + 1}) {
      if (q < 0 || q >= bins) continue;
      // Bits are never negative: a neighbour whose distortion alone exceeds
      // the best is not asked for its bits (the same choice, fewer mixes).
      const double d = distortion(q);
      if (d >= bestCost) continue;
      const double j = cost(q) + d;
      if (j < bestCost) bestCost = j, best = q;
    }
    return best;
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
  __attribute__((always_inline)) static int codeMixedBin(Coder& coder, const std::array<BitModel*, N>& models,
                                                         LogisticMixer<N>& mixer, std::size_t firstSet, int bits,
                                                         int bins, int value) {
    int node = 1;
    for (int b = bits - 1; b >= 0; --b) {
      std::array<const BitModel*, N> at;
      for (int m = 0; m < N; ++m) at[std::size_t(m)] = models[std::size_t(m)] + node;
      const int bit = mixer.mixAndUpdate(firstSet + std::size_t(node), at, [&](std::uint32_t p) {
        return coder.codeWith(p, [&] { return (value >> b) & 1; });
      });
      for (int m = 0; m < N; ++m) models[std::size_t(m)][node].update(bit);
      node = node * 2 + bit;
    }
    const int q = node - (1 << bits);
    return q < bins ? q : bins - 1;
  }

  // A ranked bin (see the header comment): its rank's bits (RankCode), each
  // a mix of the models at its node.
  template <int N>
  __attribute__((always_inline)) static int codeRankedBin(Coder& coder, const std::array<BitModel*, N>& models,
                                                          LogisticMixer<N>& mixer, std::size_t firstSet,
                                                          const BinOrder& order, const RankCode& code, int bins,
                                                          int value) {
    int rank = 0;
    if constexpr (Coder::kEncoding) rank = order.rankOf(value);
    // The lambda inlined too: out of line (clang's choice, it is called from
    // two loops) it spilled the coder's state to the stack on every bit.
    rank = rankBits(
        code, rank, [&](int node, int truth) __attribute__((always_inline)) {
          std::array<const BitModel*, N> at;
          for (int m = 0; m < N; ++m) at[std::size_t(m)] = models[std::size_t(m)] + node;
          const int bit = mixer.mixAndUpdate(firstSet + std::size_t(node), at,
                                             [&](std::uint32_t p) { return coder.codeWith(p, [&] { return truth; }); });
          for (int m = 0; m < N; ++m) models[std::size_t(m)][node].update(bit);
          return bit;
        });
    return order.at(rank < bins ? rank : bins - 1);  // beyond: only a corrupted stream
  }

  ContextScheme scheme_;
  int binsT_, binsN_;
  RankCode rankT_, rankN_;  // the ranks' codes of the tangent and normal bins
  bool referenceTangents_;
  TangentFlags* flags_;
  bool refined_;  // 3.3 (refined_references.h)
  GeometryModels& models_;
};

}  // namespace isoz
