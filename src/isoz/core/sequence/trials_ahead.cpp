// FrameTrials::codeAhead: the trials every candidate list of an inter frame
// with reference tangents codes, two at once. The field's fit
// (fitSmoothMotion) is serial and, with the inter trial before it and the
// field's two codings after, as long as the other trials together; coded
// one after another, the second core idled through most of the frame.
#include "isoz/core/sequence/frame_candidates.h"
#include "isoz/core/util/parallel_for.h"

namespace isoz {

void FrameTrials::codeAhead(const std::vector<Candidate>& list) {
  // What the list's candidates code whatever they find, and where the field applies.
  unsigned always = 0, field = 0;
  for (const Candidate& c : list) always |= c.ahead, field |= c.aheadWhereFieldApplies;
  // Where the list weighs the tangent bins (the geometry takes reference
  // tangents): elsewhere the trials are few and short.
  if ((always & kTrialTangentBins) == 0) return;
  // Two chains that share nothing they write: the inter trial fills the
  // field's pairs, which only the field's codings after it on the same
  // chain read; the other chain reads the frame alone. Each memo is set by
  // one chain, and chooseCoding reads them after both end.
  parallelFor(2, frame_.options.threads, [&](std::size_t chain) {
    if (chain == 0) {
      if (always & kTrialInter) inter();
      if (field != 0 && fieldApplies(*this)) {
        if (field & kTrialField) interField();
        if (field & kTrialFieldRefined) interFieldRefined();
      }
    } else {
      if (always & kTrialIntra) intra();
      if (always & kTrialIntraOctree) intraOctree();
      interTangentBins();
    }
  });
  codedAhead_ = coded_;
  asked_ = 0;
}

}  // namespace isoz
