// isoz public API: time sequences (.isozs), standard C++ only.
//
//   isoz::SequenceEncoder enc(frames.size(), options, {/*keyInterval=*/30});
//   for (auto& f : frames) enc.add(std::move(f.octree), f.header, &f.positions);
//   write(enc.bytes());
//
//   isoz::SequenceDecoder dec(bytes.data(), bytes.size());
//   const isoz::DecodedSurface& s = dec.frame(12);  // decodes frames 0 (key) .. 12
//
// Consecutive frames of a simulation differ little. An inter frame codes its
// octree bits in contexts that also see the previous frame's sign at the same
// index-space point moved by its block's displacement (sign_reference.h,
// motion_field.h), and its vertices' residual bins mixing its own models
// with models of the previous frame's vertex in the same cell
// (vertex_reference.h): what the previous frame already told the decoder.
// Key frames are ordinary streams.
// Every frame keeps a stream's guarantees: a whole frame decodes to exactly
// its input octree (closed, manifold, the input's topology), a cut one (the
// last frame of a cut file) to a watertight surface.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "isoz/codec.h"
#include "isoz/core/reference/smooth_motion.h"
#include "isoz/core/sequence/sequence_format.h"
#include "isoz/decoder.h"

namespace isoz {

// One way a frame could be coded, as the encoder weighed it.
struct SequenceCandidateStats {
  const char* name = "";
  std::size_t bytes = 0;  // stream and motion
  // Its decoded vertices' distance to the input along the input surface's
  // normals (core/sequence/frame_cost.h): sum of squares (voxels^2), largest
  // (voxels), how many beyond the bound; unknown (-1) without geometry.
  double distortion = -1;
  double largestOffset = -1;
  std::size_t beyondBound = 0;
  // Along the input surface: the largest slide (voxels) and how many slid
  // beyond the slide rule (with tangent flags only, frame_cost.h; else -1, 0).
  double largestSlide = -1;
  std::size_t beyondSlide = 0;
  std::size_t zeroAreaFaces = 0;  // decoded faces whose vertices are on one line (refused where another has fewer)
  double cost = 0;                // bytes + lambda x distortion
  bool refused = false;  // beyond the bound or the slide rule, or more zero-area faces (than the best candidate's)
};

struct SequenceFrameStats {
  bool key = true;
  // How the frame was coded (core/sequence/frame_candidates.h): "intra"
  // (alone), "inter" (against the previous frame), "inter-tangent-bins"
  // (against it, every vertex with its tangent bins: reference tangents
  // would have misplaced vertices, or cost more), "inter-flags" (against it,
  // the vertices that reference tangents would misplace flagged to send
  // their tangent bins: format 3.2) or "inter-octree" (the
  // octree against it, the geometry as a key frame's).
  const char* coding = "intra";
  std::vector<SequenceCandidateStats> candidates;  // every one weighed, the chosen among them
  // An inter frame whose geometry is coded against the previous frame's
  // vertices (false: as a key frame's).
  bool geometryReference = false;
  std::size_t motionBytes = 0;  // the block motion of an inter frame
  StreamStats stream;           // the frame's stream: totalBytes, sign / leaf / geometry parts
  // The trials (core/sequence/frame_candidates.h, Trial bits) coded ahead
  // (SequenceOptions::codeAhead), and those the choice then asked for.
  unsigned trialsAhead = 0, trialsAsked = 0;
};

struct SequenceOptions {
  // A key frame every this many frames (1: every frame intra). A frame whose
  // transform differs from the previous frame's is a key frame too (the
  // frames' index spaces must agree for one to predict the other).
  int keyInterval = 30;
  // Block motion (motion_field.h): send per block the displacement that
  // aligns the previous frame with this one; the signs' and the vertices'
  // references both move by it. Off: they look at the same point of the
  // previous frame, and no motion is sent (motion pays on the shared
  // sequences: docs/RESULTS.md, "Time sequences").
  bool motion = true;
  int motionBlockLog2 = -1;  // -1: motionBlockLog2(L)
  // Code each inter frame also alone, and keep the smaller (then it is a key
  // frame): a sequence is never larger than its frames coded alone (but for
  // the container's few bytes a frame). Costs a second encode of each inter
  // frame (of its octree only when the geometry is coded alike both ways).
  // With geometryReference, a third choice: the inter octree with the
  // geometry coded as a key frame's, when that is the smallest (its size is
  // known from the other two; it is encoded only when kept).
  bool keepCheaper = true;
  // Code an inter frame's geometry in contexts that also see the previous
  // frame's decoded vertex in the same unit cell (vertex_reference.h; bit 6
  // of the contexts byte). Off: the geometry is coded as in a key frame.
  bool geometryReference = true;
  // With geometryReference: a vertex whose unit cell (moved by the motion)
  // held a previous decoded vertex takes its tangent position from it and
  // codes only its normal bin (format 3.1, bit 5 of the contexts byte):
  // fewer bytes and, as the encoder codes the normal where the vertex's
  // fitted plane meets the reference's tangents, no more distance to the
  // input (docs/notes/2026-12-24-reference-tangents.md). Off: every vertex
  // codes its tangent bins (format 3.0 inter frames).
  bool referenceTangents = true;
  // With referenceTangents: where the reference's tangents would place a
  // vertex beyond the frame cost's bound across the surface, or slide it
  // farther than the slide rule along it (frame_cost.h), that vertex codes
  // its own tangent bins, flagged (format 3.2, bit 4 of the contexts byte),
  // instead of the whole frame sending tangent bins; with smoothMotion the
  // flagged frame is also weighed with a field ("inter-field-flags"). A
  // frame with no such vertex sends no flags. Off by default:
  // docs/notes/2026-12-24-flags-and-field.md.
  bool tangentFlags = false;
  // With referenceTangents and motion: also weigh each inter frame with a
  // smooth motion field (a displacement every 32 voxels, in 1/8 voxel
  // steps, fitted to the referenced vertices) that moves the previous
  // decoded surface's plane at each reference to give its normal bin a
  // sharper context (format 3.2, contexts bit 2; the "inter-field" coding;
  // docs/notes/2026-12-24-smooth-motion.md). A frame where it does not pay
  // keeps 3.1's bytes.
  bool smoothMotion = true;
  // With smoothMotion: also weigh each inter frame with the field and
  // refined references (format 3.3, contexts bit 3; the
  // "inter-field-refined" coding; codec/refined_references.h): sharper
  // normal contexts, and a vertex whose reference lies in a neighbouring
  // cell takes its tangents from it too. A frame where it does not pay
  // keeps 3.2's bytes.
  bool refinedReferences = true;
  // With referenceTangents: a vertex that takes its reference's tangents is
  // placed strictly inside its own cell (format 3.4, features bit 0;
  // codec/clamped_tangents.h), so it cannot slide along the surface beyond
  // it; every coding that takes reference tangents does so. Off: 3.3's
  // streams, byte for byte.
  bool clampedTangents = true;
  // Encoder only, the bytes alike either way: code the trials every
  // candidate list codes two at once (FrameTrials::codeAhead), so that the
  // field's serial fit overlaps the other codings. Off: one after another,
  // as the choice asks for them (the tests compare the two).
  bool codeAhead = true;

  // The one home of these options' checks (SequenceEncoder, the command
  // line and the Python module call it): throws std::invalid_argument, one
  // line naming the option as `names` spells it (default: the command line).
  struct Names {
    const char* keyInterval = "--key-interval";
    const char* motionBlock = "--motion-block";
  };
  void validate(const Names& names) const;
  void validate() const;  // the command line's names
};

class SequenceEncoder {
 public:
  SequenceEncoder(std::uint32_t frameCount, const EncodeOptions& options, const SequenceOptions& sequence = {});

  // Codes the next frame (a complete octree; positions as for encodeStream)
  // and keeps its octree as the next frame's reference.
  SequenceFrameStats add(SignOctree octree, const StreamHeader& header,
                         const std::vector<Vec3>* vertexPositions = nullptr,
                         std::vector<Vec3>* decodedPositions = nullptr);
  std::uint32_t framesAdded() const { return writer_.framesWritten(); }
  // The file; std::logic_error before every announced frame was added.
  const std::vector<std::uint8_t>& bytes() const { return writer_.bytes(); }

 private:
  SequenceWriter writer_;
  EncodeOptions options_;
  SequenceOptions sequence_;
  SignOctree previous_;
  GridTransform previousTransform_;
  std::vector<Vec3> previousPositions_;        // its decoded vertices
  bool previousHasGeometry_ = false;           // ... when it had geometry
  std::optional<SmoothMotion> previousField_;  // its smooth motion field (format 3.2), where it had one
};

class SequenceDecoder {
 public:
  // Parses the container (FormatError when it is corrupt; a cut file is an
  // error unless options.allowPrefix). `data` must outlive the decoder.
  // options apply to every frame (limits, threads; allowPrefix to the cut
  // last frame only; a region is not supported).
  SequenceDecoder(const std::uint8_t* data, std::size_t size, const DecodeOptions& options = {});

  const ParsedSequence& container() const { return parsed_; }
  // Frames present in the buffer (all of them unless the file was cut).
  std::size_t frameCount() const { return parsed_.frames.size(); }
  FrameKind kind(std::size_t k) const { return parsed_.frames.at(k).kind; }
  // The key frame that frame k decodes from.
  std::size_t keyFrameOf(std::size_t k) const;

  // Decodes frame k: from its key frame on, or on from the frame decoded last
  // when that is on the way. FormatError for a corrupt frame (or one whose
  // stream disagrees with the container), std::out_of_range for k past the
  // frames present. The result lives until the next call.
  const DecodedSurface& frame(std::size_t k);

 private:
  const std::uint8_t* data_;
  DecodeOptions options_;
  ParsedSequence parsed_;
  std::optional<std::size_t> current_;
  DecodedSurface surface_;
  std::optional<SmoothMotion> field_;  // the smooth motion of frame *current_, where it had one
};

}  // namespace isoz
