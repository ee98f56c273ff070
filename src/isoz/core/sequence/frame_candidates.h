// The ways SequenceEncoder::add may code a frame, and the choice among them.
//
// An inter frame is coded against the previous one and, unless the options
// say always inter, also alone; the frame takes the candidate of least cost
// (frame_cost.h: bytes plus lambda times the distortion of its decoded
// vertices, where the frame gives the input's normals), and refuses one that
// places a vertex beyond the cost's bound. Each candidate is a name, its size,
// its distortion, and the function that gives its coding: a candidate may
// derive its size from what the ones before it coded (FrameTrials keeps every
// stream coded so far, each coded once) and code itself only when it is
// chosen. To add a way of coding a frame, add a Candidate to the list
// frameCandidates() makes, with the trials its size codes whatever it finds
// (Candidate::ahead: FrameTrials::codeAhead codes them two at once); the
// ones before it win ties.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "isoz/codec.h"
#include "isoz/core/reference/motion_field.h"
#include "isoz/core/reference/reference_planes.h"
#include "isoz/core/reference/sign_reference.h"
#include "isoz/core/reference/smooth_motion.h"
#include "isoz/core/reference/vertex_reference.h"
#include "isoz/core/sequence/frame_cost.h"

namespace isoz {

// A frame as one candidate codes it.
struct FrameCoding {
  const char* name = "";                 // the candidate's (SequenceFrameStats::coding)
  bool key = true;                       // coded alone: a key frame
  bool geometryReference = false;        // its geometry refers to the previous frame's vertices
  std::vector<std::uint8_t> stream;      // the frame's stream
  StreamStats stats;                     // ... its parts
  std::vector<Vec3> decoded;             // its decoded vertex positions (when asked for)
  std::optional<Distortion> distortion;  // of `decoded` against the input (when the frame has input normals)
  std::optional<SmoothMotion> field;     // "inter-field(-flags)": the frame's smooth motion (format 3.2) ...
  std::vector<std::uint8_t> fieldBytes;  // ... as the frame record carries it
};

// What an inter frame's smooth motion field (format 3.2) is made from.
struct SmoothMotionFrame {
  const MotionField* blocks = nullptr;      // the frame's block motion
  const ReferencePlanes* planes = nullptr;  // the previous decoded surface's planes
  const SmoothMotion* previous = nullptr;   // the previous frame's field, where it had one
  Domain domain;                            // the frame's
  SmoothMotionPairs* pairs = nullptr;       // filled by the "inter" trial's coding
};

// The trials FrameTrials keeps, a bit each: what a candidate's bytes code
// (Candidate::ahead), what codeAhead coded and what the choice asked for.
enum Trial : unsigned {
  kTrialInter = 1,
  kTrialIntra = 2,
  kTrialIntraOctree = 4,
  kTrialTangentBins = 8,
  kTrialFlags = 16,
  kTrialField = 32,
  kTrialFieldFlags = 64,
  kTrialFieldRefined = 128,
};

struct Candidate;

// How one trial codes the frame (FrameTrials::code): against what, and
// with which of the inter geometry's features.
struct TrialOptions {
  bool againstSigns = true;       // an inter frame (false: a key frame's stream)
  bool againstVertices = true;    // its geometry refers to the previous vertices
  bool withGeometry = true;       // false: the octree alone
  bool referenceTangents = true;  // as the frame says, when against its vertices (3.1)
  bool tangentFlags = false;      // with them, the encoder's flags (3.2, bit 4)
  // With reference tangents: the frame's smooth motion field (3.2, bit 2).
  const SmoothMotionPrediction* smooth = nullptr;
  // With reference tangents and no `smooth`: receives the pairs the field is
  // fitted to (from the vertices that take their reference's tangents).
  SmoothMotionPairs* pairs = nullptr;
  bool refinedReferences = false;  // with reference tangents: format 3.3 (contexts bit 3)
};

// What every candidate codes, and the streams coded so far (each at most
// once: the choice costs no more encodes than it needs).
class FrameTrials {
 public:
  struct Frame {
    const SignOctree& octree;
    const StreamHeader& header;
    const EncodeOptions& options;               // no inter reference
    const std::vector<Vec3>* positions;         // null: no geometry
    bool wantDecoded = false;                   // the decoded positions are needed
    const SignReference* signs = nullptr;       // the previous frame (null: a key frame)
    const VertexReference* vertices = nullptr;  // its vertices, when the geometry may refer to them
    bool referenceTangents = false;             // with vertices: referenced vertices take their tangents (3.1)
    bool tangentFlags = false;                  // ... and may opt out of them, vertex by vertex (3.2)
    std::size_t motionBytes = 0;                // the block motion an inter frame sends
    // With referenceTangents: the smooth motion field's makings (null: no "inter-field" candidate).
    const SmoothMotionFrame* smooth = nullptr;
    // With smooth: also weigh "inter-field-refined" (format 3.3, refined_candidate.cpp).
    bool refinedReferences = false;
    // With referenceTangents: every coding that takes them keeps its vertices in their cells (3.4).
    bool clampedTangents = false;
    // With positions: the input surface's normals at them (inputNormals),
    // for each coding's distortion; null: candidates compare bytes alone.
    const std::vector<Vec3>* normals = nullptr;
    const PolygonMesh* faces = nullptr;  // with normals: the mesh they came from, for zeroAreaFaces
    FrameCost cost = {};
  };
  explicit FrameTrials(const Frame& frame);
  const Frame& frame() const { return frame_; }

  // The frame against the previous one: its signs, and its vertices when
  // the geometry may refer to them.
  const FrameCoding& inter();
  // The frame alone, and its octree alone (with no geometry: what the frame
  // alone costs less its geometry, where that is coded alike both ways).
  const FrameCoding& intra();
  const FrameCoding& intraOctree();
  // With referenceTangents: the frame against the previous one, every
  // vertex with its tangent bins (3.0's inter geometry).
  const FrameCoding& interTangentBins();
  // With tangentFlags: the inter frame whose referenced vertices that the
  // reference's tangents would place beyond the bound or the slide rule
  // code their own tangent bins (codec/tangent_flags.h).
  const FrameCoding& interFlags();
  // With smooth: the inter frame with a smooth motion field fitted to what
  // the inter trial's referenced vertices coded (format 3.2).
  const FrameCoding& interField();
  // With smooth and tangentFlags: the flagged frame (interFlags' flags)
  // with a field fitted to its unflagged referenced vertices (bits 2 and 4).
  const FrameCoding& interFieldFlags();
  // What interFlags' unflagged referenced vertices gave the field's fit
  // (with smooth; empty until interFlags is coded).
  const SmoothMotionPairs& flaggedPairs() const { return *flaggedPairs_; }
  // A coding, moved out (for the candidate chosen; coded first if need be).
  FrameCoding takeInter() { return inter(), std::move(*inter_); }
  FrameCoding takeIntra() { return intra(), std::move(*intra_); }
  FrameCoding takeInterTangentBins() { return interTangentBins(), std::move(*interTangentBins_); }
  FrameCoding takeInterFlags() { return interFlags(), std::move(*interFlags_); }
  FrameCoding takeInterField() { return interField(), std::move(*interField_); }
  FrameCoding takeInterFieldFlags() { return interFieldFlags(), std::move(*interFieldFlags_); }
  // With smooth and refinedReferences: interField's field, the referenced
  // vertices' contexts refined (format 3.3; refined_candidate.cpp).
  const FrameCoding& interFieldRefined();
  FrameCoding takeInterFieldRefined() { return interFieldRefined(), std::move(*interFieldRefined_); }
  // Codes the frame as `name` and `how` say (no memo).
  FrameCoding code(const char* name, const TrialOptions& how) const;

  // Codes ahead, two at once where the options allow two threads, the
  // trials that `list`'s candidates code whatever they find (their
  // Candidate::ahead; trials_ahead.cpp): the inter trial and, where
  // fieldApplies, its field's codings, beside the frame alone and the
  // tangent bins, where the list weighs "inter-tangent-bins" (an inter
  // frame whose geometry takes reference tangents; elsewhere it codes
  // nothing). Each trial is the same as coded on demand (nothing it reads is
  // written by another), so the choice and the bytes are the same; it only
  // lets the field's fit, which runs on one thread, overlap the other
  // codings.
  void codeAhead(const std::vector<Candidate>& list);
  // Trial bits: those codeAhead coded, and those asked for since (by the
  // choice: the accessors called, memo or not).
  unsigned codedAhead() const { return codedAhead_; }
  unsigned asked() const { return asked_; }

 private:
  // The field fitted to `pairs`, and the frame coded with it as `how` says.
  FrameCoding withField(const char* name, const SmoothMotionPairs& pairs, TrialOptions how) const;

  Frame frame_;
  unsigned coded_ = 0, codedAhead_ = 0, asked_ = 0;  // Trial bits
  std::unique_ptr<SmoothMotionPairs> flaggedPairs_;  // with smooth: filled by interFlags' coding
  std::optional<FrameCoding> inter_, intra_, intraOctree_, interTangentBins_, interFlags_, interField_,
      interFieldFlags_, interFieldRefined_;
};

struct Candidate {
  const char* name;
  // The frame's bytes coded this way (stream and motion), or none where the
  // candidate does not apply.
  std::function<std::optional<std::size_t>(FrameTrials&)> bytes;
  // Its coding (may reuse a trial's stream).
  std::function<FrameCoding(FrameTrials&)> code;
  // The distortion of its decoded vertices (may be a trial's), or none
  // (unknown: the candidate is compared by its bytes and never refused).
  std::function<std::optional<Distortion>(FrameTrials&)> distortion = {};
  // The trials (Trial bits) its bytes code whatever they find, and those
  // they code where fieldApplies: what codeAhead codes ahead for it.
  unsigned ahead = 0, aheadWhereFieldApplies = 0;
};

// Whether "inter-field" and "inter-field-refined" apply: the inter trial's
// vertices keep the bound and the slide rule (a field's coding has its
// trial's vertices: where those do not, it would be refused alike, and the
// fit, the costliest part on a large frame, is not run) and gave the field
// pairs to fit. Codes the inter trial. With frame().smooth only.
bool fieldApplies(FrameTrials& t);

// A field's coding's bytes: its stream, the block motion, the field and its
// length (the "inter-field" candidates and "inter-field-refined").
std::size_t withFieldBytes(FrameTrials& t, const FrameCoding& c);

// The candidates for a frame, in order of preference on ties: a key frame
// has one ("intra"); an inter frame "intra" (when keepCheaper), "inter",
// "inter-flags" (with tangent flags, where "inter" places a vertex beyond the
// bound or the slide rule), "inter-field" (with a smooth motion field, format
// 3.2), "inter-field-flags" (both, where "inter-flags" applies),
// "inter-tangent-bins" (with reference tangents: the inter frame without
// them) and "inter-octree" (the inter octree with the geometry as a key
// frame's, when keepCheaper and the geometry may refer to the previous
// vertices).
std::vector<Candidate> frameCandidates(const FrameTrials::Frame& frame, bool keepCheaper);
// "inter-field-refined" (format 3.3), where it applies (refined_candidate.cpp).
void addRefinedCandidate(const FrameTrials::Frame& frame, std::vector<Candidate>& list);

// What the choice saw of one candidate.
struct CandidateReport {
  const char* name = "";
  std::size_t bytes = 0;
  std::optional<Distortion> distortion;
  double cost = 0;       // FrameCost::of
  bool refused = false;  // a vertex beyond the bound (or slide), or a zero-area face, where the best has none
};

// The first candidate of least cost that is not refused, coded: refused is
// one that places a vertex beyond the cost's bound and beyond the largest
// distance of the candidate that places its vertices best, or slides one
// beyond the cost's slide rule and beyond the least largest slide, or
// decodes to more zero-area faces than the fewest of those kept (so one is
// always kept); std::logic_error when none applies. `report`, when given,
// receives every applicable candidate.
FrameCoding chooseCoding(const std::vector<Candidate>& candidates, FrameTrials& trials,
                         std::vector<CandidateReport>* report = nullptr);

}  // namespace isoz
