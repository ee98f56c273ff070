// Format 3.2, contexts bit 4: a per-vertex opt-out of reference tangents.
//
// With reference tangents (3.1, contexts bit 5) a vertex with a same-cell
// reference takes its reference's tangent coordinates and codes only its
// normal bin. Where the sheet has slid or turned under the reference (a thin
// splash, a fold), those tangents put a few vertices a frame off the
// surface, and the encoder's only way out used to be the whole frame with
// tangent bins (docs/notes/2026-12-24-tangent-opt-out.md). With bit 4 each
// such vertex first codes one flag in the normal substream, just before its
// normal bin: 0, it takes the reference's tangents (3.1); 1, it codes its
// normal and tangent bins as a vertex without a reference does
// (docs/FORMAT.md, "Tangent flags").
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "isoz/core/entropy/bit_model.h"
#include "isoz/core/util/vec3.h"

namespace isoz {

// One brick's flags and their model (fresh in every brick, like the other
// geometry models). The encoder fills `flag` before the passes; the decoder
// sizes it to the brick's vertices and the normal pass writes it.
struct TangentFlags {
  BitModel model;
  std::vector<std::uint8_t> flag;  // per vertex: 1 = it codes its own bins

  bool set(std::size_t i) const { return i < flag.size() && flag[i] != 0; }
  // Vertex i's flag, coded (the encoder reads it, the decoder writes it).
  template <class Coder>
  void code(Coder& coder, std::size_t i) {
    const int bit = coder.code(model, [&] { return int(flag[i]); });
    if constexpr (!Coder::kEncoding) flag[i] = std::uint8_t(bit);
  }
};

// The encoder's rule, for one referenced vertex: flag it when its reference's
// tangents (with the normal bin it would code) place it farther than `bound`
// from its input position across the input surface (along its normal there;
// a zero normal: the whole distance), or farther than `slide` along it
// (core/util/surface_offset.h, as frame_cost.h's distortion measures them).
struct TangentFlagRule {
  double bound = std::numeric_limits<double>::infinity();  // voxels, across the surface
  double slide = std::numeric_limits<double>::infinity();  // voxels, along it (infinite: no slide rule)
};
bool tangentFlagNeeded(const Vec3& atReference, const Vec3& input, const Vec3& normal, const TangentFlagRule& rule);

}  // namespace isoz
