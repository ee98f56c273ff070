// The "inter-field-refined" candidate: format 3.3's refined references
// (codec/refined_references.h) weighed against the 3.2 codings.
#include <optional>
#include <utility>

#include "isoz/core/sequence/frame_candidates.h"

namespace isoz {

// interField's field (fitted to the inter trial's pairs; refitting to this
// coding's vertices would cost another fit for little), coded with bit 3:
// the same field bytes, its own stream and vertices.
const FrameCoding& FrameTrials::interFieldRefined() {
  asked_ |= kTrialFieldRefined;
  if (!interFieldRefined_) {
    coded_ |= kTrialFieldRefined;
    const FrameCoding& field = interField();
    const SmoothMotionPrediction prediction{&*field.field, frame_.smooth->planes};
    TrialOptions how;
    how.smooth = &prediction;
    how.refinedReferences = true;
    FrameCoding c = code("inter-field-refined", how);
    c.field = field.field;
    c.fieldBytes = field.fieldBytes;
    interFieldRefined_ = std::move(c);
  }
  return *interFieldRefined_;
}

void addRefinedCandidate(const FrameTrials::Frame& frame, std::vector<Candidate>& list) {
  if (!frame.refinedReferences || !frame.smooth || !frame.referenceTangents || !frame.vertices) return;
  list.push_back({"inter-field-refined",
                  [](FrameTrials& t) -> std::optional<std::size_t> {
                    if (!fieldApplies(t)) return std::nullopt;  // as "inter-field" (the same field)
                    return withFieldBytes(t, t.interFieldRefined());
                  },
                  [](FrameTrials& t) { return t.takeInterFieldRefined(); },
                  [](FrameTrials& t) { return t.interFieldRefined().distortion; }, kTrialInter,
                  kTrialFieldRefined});  // fieldApplies codes the inter trial
}

}  // namespace isoz
