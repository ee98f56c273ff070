// Which inter frames weigh tangent flags (format 3.2, contexts bit 4), and
// by which rule: the user's (SequenceOptions::tangentFlags, the bound and
// the slide rule) or the bound's few vertices (SequenceOptions::boundFlags,
// the bound alone, for codings whose referenced vertices are clamped into
// their cells, format 3.4). Encoder only: the 3.4 decoder reads both.
//
// Why the bound alone there: before the clamp a referenced vertex could
// slide along the surface any distance, and flagging only the vertices the
// bound sees doubled the Hausdorff distance
// (docs/notes/2026-12-24-liquid-inter.md, "Flags for the bound's few
// vertices"); the slide rule fixed that by flagging thousands. With the clamp
// a vertex cannot leave its cell, so the slide is bounded by the cell, and
// the few vertices no normal bin can bring within the bound (their input on
// a cell face, their reference a voxel away across the sheet) are the only
// ones left to flag: a frame that the bound refused for one or two vertices
// keeps reference tangents for the others.
#pragma once

#include <limits>

#include "isoz/sequence.h"

namespace isoz {

struct FrameFlagRule {
  bool flags = false;  // weigh "inter-flags" (and "inter-field-flags") where "inter" breaks the rule
  double slide = std::numeric_limits<double>::infinity();  // the frame cost's slide rule (infinite: none)
  // The bound's few vertices (boundFlags): with the field and refined
  // references only their refined coding is flagged
  // ("inter-field-refined-flags"; "inter-flags" and "inter-field-flags",
  // which it beat on every liquid frame, cost two encodes and a fit more).
  bool boundOnly = false;
};

// For an inter frame whose referenced vertices take their reference's
// tangents (`referenceTangents`), clamped or not (`clamped`), at the given
// errors (EncodeOptions::normalError, tangentError).
FrameFlagRule frameFlagRule(const SequenceOptions& options, bool referenceTangents, bool clamped, double normalError,
                            double tangentError);

}  // namespace isoz
