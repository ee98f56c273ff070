// Format 3.3, contexts bit 3: refined references (issue 33).
//
// A 3.2 inter frame codes a referenced vertex's normal bin mixing three
// models: the intra context, and two reference models whose contexts hold the
// reference's normal bin (moved by the smooth motion field, bit 2) and the
// "moved" value (the reference's bin moved by the earlier face neighbours'
// mean residual, NormalNeighbourhood::motionState). The lab
// (docs/notes/2026-12-24-referenced-normal-contexts.md) found three defects
// and one lever; with bit 3 (only with bit 5, reference tangents):
//
// 1. the moved value averages only earlier face neighbours whose reference
//    lies in their own cell (and that are not flagged, 3.2): a
//    neighbouring-cell reference's bin came from another cell and carried no
//    field shift, so its residual spoilt the mean;
// 2. with bit 2, a neighbouring-cell reference's normal coordinate takes the
//    field's shift too (SmoothMotionPrediction::shift);
// 3. both reference models' contexts also hold the quarter of its bin the
//    (shifted) reference's normal coordinate falls in, the moved model the
//    quarter of the moved value's bin (referenceQuarter): the bin alone does
//    not say whether the prediction lies near the bin's edge;
// 4. a vertex whose moved unit cell holds no previous vertex but a
//    neighbouring cell does (a vertex moved across a cell face: 12.5% of
//    them on Enright, a quarter of the inter geometry in 3.2) is treated as a
//    same-cell referenced one: it takes the nearest such reference's tangent
//    coordinates and codes only its normal bin (and, with bit 4, a flag).
//
// All of it reads decoded data only, so the encoder and the decoder agree;
// docs/FORMAT.md, "Refined references (3.3)", says it byte by byte and
// docs/notes/2026-12-24-format-3.3.md measures it.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace isoz {

// ReferenceBins[3] (geometry_traversal.h): bit 0 set for a neighbouring-cell
// reference; with bit 3, bits 1-2 the quarter of the reference's bin.
inline bool neighbouringReference(const std::array<std::uint8_t, 4>& bins) { return (bins[3] & 1) != 0; }
inline std::size_t referenceQuarterOf(const std::array<std::uint8_t, 4>& bins) { return std::size_t(bins[3] >> 1); }

// Which quarter (0..3) of its bin a position (AxisQuantizer::position) lies
// in, as BinOrder::quarter: clamped to the bins (a NaN from a hostile
// stream's range to 0), the last bin's top edge in 3. No floor call: the
// position is clamped to [0, bins] first, where truncation is floor.
inline int referenceQuarter(double position, int bins) {
  double p = position >= 0 ? position : 0.0;
  if (p > bins) p = bins;
  const int centre = int(p) < bins - 1 ? int(p) : bins - 1;
  const int q = int(4 * (p - centre));
  return q < 3 ? q : 3;
}

// The reference models' table is kReferenceQuarters times 3.2's with bit 3: each
// context of normalReferenceContexts then takes a quarter.
constexpr std::size_t kReferenceQuarters = 4;

}  // namespace isoz
