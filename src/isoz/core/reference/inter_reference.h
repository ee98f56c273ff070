// What an inter frame of a sequence is coded against: one value in the
// encoder's and decoder's options instead of loose pointers.
//
// Both parts describe the previous frame as the decoder has it (the octree
// is lossless; the vertices are the previous frame's *decoded* positions),
// so encoder and decoder see the same contexts. Neither is owned.
#pragma once

#include <limits>
#include <vector>

#include "isoz/core/util/vec3.h"

namespace isoz {

class SignReference;            // sign_reference.h: the previous frame's signs, moved by its motion field
class VertexReference;          // vertex_reference.h: the previous frame's decoded vertices
struct SmoothMotionPrediction;  // smooth_motion.h: the frame's smooth motion field, and the planes it moves
struct SmoothMotionPairs;       // smooth_motion.h: what the encoder fits that field to

struct InterReference {
  // The previous frame's signs: set for an inter frame (its octree contexts
  // see them); null for a stand-alone stream or a key frame.
  const SignReference* signs = nullptr;
  // Its decoded vertices, which the geometry contexts then see too (the
  // stream's geometry-reference bit). Ignored without `signs`.
  const VertexReference* vertices = nullptr;
  // With `vertices`: a vertex that has one in its (moved) unit cell takes
  // its tangent coordinates from it and codes only its normal bin (the
  // stream's reference-tangents bit, format 3.1).
  bool referenceTangents = false;
  // Encoder only, with referenceTangents: the input surface's unit normal at
  // each vertex (the whole octree's surfaceVertices order; frame_cost.h's
  // inputNormals), the plane such a vertex's normal bin is placed on; null:
  // a plane fitted to its face neighbours. The decoder reads the bins.
  const std::vector<Vec3>* inputNormals = nullptr;
  // With referenceTangents: each such vertex first codes a flag, set where
  // it codes its own tangent bins instead (the stream's tangent-flags bit,
  // format 3.2; codec/tangent_flags.h). Encoder only: the encoder flags the
  // vertices that the reference's tangents would place farther than
  // `tangentFlagBound` voxels from the input surface (infinite: none), or
  // farther than `tangentFlagSlide` along it (the slide rule; frame_cost.h).
  bool tangentFlags = false;
  double tangentFlagBound = std::numeric_limits<double>::infinity();
  double tangentFlagSlide = std::numeric_limits<double>::infinity();
  // With referenceTangents: the frame's smooth motion field gives the
  // referenced vertices' normal bins their context (format 3.2, contexts
  // bit 2; the field itself travels in the sequence's frame record).
  const SmoothMotionPrediction* smooth = nullptr;
  // Encoder only, with referenceTangents and no `smooth`: receives the
  // pairs the field is fitted to (coding the frame changes no byte).
  SmoothMotionPairs* smoothPairs = nullptr;
  // With referenceTangents: refined reference contexts, and neighbouring-cell
  // references taking their tangents too (format 3.3, contexts bit 3;
  // codec/refined_references.h).
  bool refinedReferences = false;
  // With referenceTangents: such vertices stay inside their own cell
  // (format 3.4, features bit 0; codec/clamped_tangents.h).
  bool clampedTangents = false;

  bool inter() const { return signs != nullptr; }
};

}  // namespace isoz
