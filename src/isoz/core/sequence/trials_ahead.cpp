// FrameTrials::codeAhead: the trials every candidate list of an inter frame
// with reference tangents codes, two at once. The field's fit
// (fitSmoothMotion) is serial and, with the inter trial before it and the
// field's two codings after, as long as the other trials together; coded
// one after another, the second core idled through most of the frame.
#include "isoz/core/sequence/frame_candidates.h"
#include "isoz/core/util/parallel_for.h"

namespace isoz {

void FrameTrials::codeAhead(bool alone) {
  if (!frame_.vertices || !frame_.referenceTangents) return;
  // Two chains that share nothing they write: the inter trial fills the
  // field's pairs, which only the field's codings after it on the same
  // chain read; the other chain reads the frame alone. Each memo is set by
  // one chain, and chooseCoding reads them after both end.
  parallelFor(2, frame_.options.threads, [&](std::size_t chain) {
    if (chain == 0) {
      inter();
      if (frame_.smooth && fieldApplies(*this)) {
        interField();
        if (frame_.refinedReferences) interFieldRefined();
      }
    } else {
      if (alone) intra();
      interTangentBins();
    }
  });
}

}  // namespace isoz
