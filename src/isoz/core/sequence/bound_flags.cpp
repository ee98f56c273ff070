#include "isoz/core/sequence/bound_flags.h"

#include <optional>
#include <utility>
#include <vector>

#include "isoz/core/sequence/frame_candidates.h"
#include "isoz/core/sequence/frame_cost.h"
#include "isoz/core/sequence/sequence_format.h"

namespace isoz {

FrameFlagRule frameFlagRule(const SequenceOptions& options, bool referenceTangents, bool clamped, double normalError,
                            double tangentError) {
  FrameFlagRule r;
  if (!referenceTangents) return r;
  if (options.tangentFlags) {  // the user's: the bound and the slide rule
    r.flags = true;
    r.slide = FrameCost::slideFor(normalError, tangentError);
  } else if (options.boundFlags && clamped) {  // the bound's few vertices: the slide is the cell's
    r.flags = true;
  }
  return r;
}

// The refined coding (format 3.3) with tangent flags: where the inter trial
// keeps the rules, the refined references (a neighbouring cell's reference
// takes its tangents too) are what may break them, by a vertex or two (the
// liquid's frames 5-6 at --error 0.025: one vertex 0.26-0.30 voxel off, the
// refined coding refused for 12% more bytes); where the inter trial breaks
// them, its flagged frame's field.
namespace {

bool breaksRules(const std::optional<Distortion>& d) { return d && (d->beyond > 0 || d->slid > 0); }

}  // namespace

const FrameCoding& FrameTrials::interFieldRefinedFlags() {
  if (!interFieldRefinedFlags_) {
    const FrameCoding& field = breaksRules(inter().distortion) ? interFieldFlags() : interField();
    const SmoothMotionPrediction prediction{&*field.field, frame_.smooth->planes};
    TrialOptions how;
    how.smooth = &prediction;
    how.refinedReferences = true;
    how.tangentFlags = true;
    FrameCoding c = code("inter-field-refined-flags", how);
    c.field = field.field;
    c.fieldBytes = field.fieldBytes;
    interFieldRefinedFlags_ = std::move(c);
  }
  return *interFieldRefinedFlags_;
}

void addRefinedFlagsCandidate(const FrameTrials::Frame& frame, std::vector<Candidate>& list) {
  if (!frame.tangentFlags || !frame.refinedReferences || !frame.smooth || !frame.referenceTangents || !frame.vertices)
    return;
  list.push_back({"inter-field-refined-flags",
                  [](FrameTrials& t) -> std::optional<std::size_t> {
                    // Only where a vertex is to be flagged: the inter trial
                    // breaks the rules (its flagged frame's field), or else
                    // the refined coding does (interField's).
                    if (breaksRules(t.inter().distortion)) {
                      if (t.interFlags(), t.flaggedPairs().read().empty()) return std::nullopt;
                    } else {
                      if (t.frame().smooth->pairs->read().empty()) return std::nullopt;
                      if (!breaksRules(t.interFieldRefined().distortion)) return std::nullopt;
                    }
                    const FrameCoding& c = t.interFieldRefinedFlags();
                    return c.stream.size() + t.frame().motionBytes + joinFrameMotion({}, c.fieldBytes).size();
                  },
                  [](FrameTrials& t) { return t.takeInterFieldRefinedFlags(); },
                  [](FrameTrials& t) { return t.interFieldRefinedFlags().distortion; }});
}

}  // namespace isoz
