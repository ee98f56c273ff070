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
    r.flags = r.boundOnly = true;
  }
  return r;
}

// The refined coding (format 3.3) with tangent flags, and interField's
// field (fitted to the inter trial's referenced vertices: where that trial
// breaks the rules, by the few vertices to be flagged, whose pairs change
// the fit by little, and costs no flagged trial and second fit). Where the
// inter trial keeps the rules, the refined references (a neighbouring
// cell's reference takes its tangents too) are what may break them, by a
// vertex or two (the liquid's frames 5-6 at --error 0.025: one vertex
// 0.26-0.30 voxel off, the refined coding refused for 12% more bytes).
namespace {

bool breaksRules(const std::optional<Distortion>& d) { return d && (d->beyond > 0 || d->slid > 0); }
bool keepsBound(const std::optional<Distortion>& d, const FrameCost& cost) { return !d || d->largest <= cost.bound; }

}  // namespace

const FrameCoding& FrameTrials::interFieldRefinedFlags() {
  if (!interFieldRefinedFlags_) {
    const FrameCoding& field = interField();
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
  // The bound's flags only: --tangent-flags (the slide rule) keeps its 3.2 codings.
  if (!frame.tangentFlags || !frame.boundFlags || !frame.refinedReferences || !frame.smooth ||
      !frame.referenceTangents || !frame.vertices)
    return;
  list.push_back({"inter-field-refined-flags",
                  [](FrameTrials& t) -> std::optional<std::size_t> {
                    // Only where a vertex is to be flagged: the inter trial
                    // breaks the rules, or else the refined coding does.
                    if (t.inter(), t.frame().smooth->pairs->read().empty()) return std::nullopt;
                    if (!breaksRules(t.inter().distortion) && !breaksRules(t.interFieldRefined().distortion))
                      return std::nullopt;
                    // And only where the bound is in force: the fallback
                    // (every tangent bin) keeps it. At coarse errors (0.1)
                    // no coding keeps it, the bound becomes the best
                    // coding's largest distance (chooseCoding), and a
                    // flagged coding would only tighten that, refusing
                    // cheaper codings for no gain the bound asked for (the
                    // liquid at 0.1: +6% bytes).
                    if (!keepsBound(t.interTangentBins().distortion, t.frame().cost)) return std::nullopt;
                    const FrameCoding& c = t.interFieldRefinedFlags();
                    return c.stream.size() + t.frame().motionBytes + joinFrameMotion({}, c.fieldBytes).size();
                  },
                  [](FrameTrials& t) { return t.takeInterFieldRefinedFlags(); },
                  [](FrameTrials& t) { return t.interFieldRefinedFlags().distortion; }});
}

}  // namespace isoz
