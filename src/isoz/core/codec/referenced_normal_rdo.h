// Encoder only: rate-distortion optimised normal bins for the vertices that
// take their reference's tangents (format 3.1; issue 33).
//
// Such a vertex codes only its normal bin, and the encoder chooses the bin
// nearest a target: the normal coordinate of its point on the input surface
// at the reference's tangents (geometry_coding.cpp,
// normalsAtReferenceTangents). Where it lies along the surface is already
// set by the reference, so its distance to the true surface has a floor the
// normal bin cannot lower (on Enright 240 the inter frames' mean distance at
// --error 0.003 is 0.730e-4 of the diagonal, intra frames' 0.685), and the
// nearest bin spends bits on precision the floor hides. So the bin may be
// the nearest's neighbour where that saves more bits, in the context models
// as they stand, than lambda x the added squared error in bin widths
// (RateDistortion in geometry_traversal.h, as the tangent bins' optimisation
// does). Not in codings with tangent flags (3.2): their rule judged each
// vertex at its nearest bin. The decoder reads bins whichever way they were
// chosen.
// docs/notes/2026-12-24-format-3.4.md, "2026-12-25".
#pragma once

#include "isoz/core/codec/geometry_params.h"
#include "isoz/core/codec/local_frame.h"

namespace isoz {

// Whether the vertex with tangents `tx`, `ty` lies inside its cell shrunk by
// the clamp's margin at bin `bin` and at both its neighbours, so that the
// clamp (3.4, clamped_tangents.h) moves it at none of them and each bin's
// error is its normal coordinate's distance from the target alone. Where it
// does not, the bin stays the one clampedNormalBin chose.
bool referencedBinsUnclamped(const LocalFrame& frame, const GeometryParams& params, double tx, double ty, int bin);

}  // namespace isoz
