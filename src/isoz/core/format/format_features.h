// What a stream holds beyond its octree: its context scheme and the format
// features it uses. A StreamHeader holds one (StreamHeader::features); the
// coding loops ask it, never the version numbers. Each feature's bit, first
// minor and the feature it requires are in header_bits.h (kFeatureBits), the
// one table that the header's writer and reader, formatMinorFor and
// `isoz info` share: a new feature is a field here and a row there (a
// static_assert there keeps the two the same length).
#pragma once

#include <cstdint>

namespace isoz {

// Context modelling of the octree bits. Paper is exactly Lee et al. 2003
// (15-bit sign context, previous-leaf-bit leaf context, every unsent sign
// transmitted); Isoz adds knowledge of which neighbours are known and infers
// signs that a leaf already implies. Both are decoded by every decoder.
enum class ContextScheme : std::uint8_t { Paper = 0, Isoz = 1 };

struct FormatFeatures {
  // The octree's and the geometry's contexts (Isoz: with mixed geometry and
  // ranked bins, geometry_traversal.h).
  ContextScheme scheme = ContextScheme::Isoz;
  // An inter frame of a sequence: its octree contexts also see the previous
  // frame (reference/sign_reference.h), without which it does not decode.
  bool interFrame = false;
  // ... and its geometry contexts see the previous frame's decoded vertices,
  // moved by the frame's block motion (reference/vertex_reference.h).
  bool geometryReference = false;
  // 3.1: ... and a vertex whose unit cell (moved by the motion) held a vertex
  // of the previous decoded frame takes its tangent coordinates from that
  // vertex, coding only a normal bin.
  bool referenceTangents = false;
  // 3.2: ... and each such vertex first codes a flag: set, it codes its own
  // tangent bins instead (codec/tangent_flags.h).
  bool tangentFlags = false;
  // 3.2: ... and a smooth motion field (sent in the sequence's frame record)
  // moves the previous decoded surface's plane at a reference to give those
  // vertices' normal bins their context (reference/smooth_motion.h).
  bool smoothMotion = false;
  // 3.3: ... and the referenced vertices' contexts refined, neighbouring-cell
  // references taking their tangents too (codec/refined_references.h).
  bool refinedReferences = false;
  // 3.4: ... and a vertex that takes its reference's tangents is kept
  // strictly inside its own cell (codec/clamped_tangents.h).
  bool clampedTangents = false;

  bool operator==(const FormatFeatures& o) const;  // the scheme and every feature (stream_format.cpp)
  bool operator!=(const FormatFeatures& o) const { return !(*this == o); }
};

}  // namespace isoz
