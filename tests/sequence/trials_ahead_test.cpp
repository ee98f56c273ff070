// FrameTrials::codeAhead (trials_ahead.cpp): the trials coded two at once
// before the choice are the ones the candidates code one after another on
// demand, so the sequence's bytes, the choice and every candidate's report
// are the same with and without it.
#include <catch2/catch.hpp>

#include <string>

#include "isoz/core/sequence/frame_candidates.h"
#include "isoz/sequence.h"
#include "support/sphere_frames.h"

namespace isoz::test {
namespace {

CodedFrames encodeDrifting(bool ahead, int threads) {
  EncodeOptions o;
  o.normalError = 0.025;
  o.threads = threads;
  SequenceOptions so;  // the defaults: every candidate weighed (intra, inter, the field's, tangent bins, inter octree)
  so.keyInterval = 100;
  so.codeAhead = ahead;
  return encodeFrames(6, o, so, DriftingSphere{{0.45, 0.3, -0.2}});
}

}  // namespace

TEST_CASE("sequence: the trials coded ahead, two at once, give the bytes and the choice of the trials coded on demand",
          "[sequence][candidates][ahead]") {
  const CodedFrames lazy = encodeDrifting(false, 2);
  int fieldWeighed = 0;
  for (int threads : {2, 1}) {
    INFO("threads " << threads);
    const CodedFrames ahead = encodeDrifting(true, threads);
    CHECK(ahead.bytes == lazy.bytes);
    REQUIRE(ahead.stats.size() == lazy.stats.size());
    for (std::size_t f = 0; f < lazy.stats.size(); ++f) {
      INFO("frame " << f);
      CHECK(ahead.decoded[f] == lazy.decoded[f]);
      CHECK(std::string(ahead.stats[f].coding) == lazy.stats[f].coding);
      const std::vector<SequenceCandidateStats>& a = ahead.stats[f].candidates;
      const std::vector<SequenceCandidateStats>& b = lazy.stats[f].candidates;
      REQUIRE(a.size() == b.size());
      for (std::size_t k = 0; k < a.size(); ++k) {
        INFO("candidate " << b[k].name);
        CHECK(std::string(a[k].name) == b[k].name);
        CHECK(a[k].bytes == b[k].bytes);
        CHECK(a[k].distortion == b[k].distortion);  // the same decoded vertices, to the bit
        CHECK(a[k].cost == b[k].cost);
        CHECK(a[k].refused == b[k].refused);
        fieldWeighed += std::string(b[k].name) == "inter-field-refined";
      }
    }
  }
  // The chain that codes the field ran: the test covers the fit beside the other codings.
  CHECK(fieldWeighed > 0);
}

TEST_CASE("sequence: codeAhead codes exactly the trials the candidate list then asks for, whatever the list",
          "[sequence][candidates][ahead]") {
  // What codeAhead may code (the flags' trials it leaves to the choice:
  // they apply only where the inter trial misplaces a vertex).
  const unsigned aheadable =
      kTrialInter | kTrialIntra | kTrialIntraOctree | kTrialTangentBins | kTrialField | kTrialFieldRefined;
  struct Case {
    const char* name;
    bool keepCheaper, refined, flags, smooth;
  };
  int fieldAhead = 0, intraAhead = 0, refinedAhead = 0;
  for (const Case& c : {Case{"defaults", true, true, false, true}, Case{"always inter", false, true, false, true},
                        Case{"no refined references", true, false, false, true},
                        Case{"tangent flags", true, true, true, true}, Case{"no field", true, true, false, false}}) {
    INFO(c.name);
    EncodeOptions o;
    o.normalError = 0.025;
    o.threads = 2;
    SequenceOptions so;
    so.keyInterval = 100;
    so.keepCheaper = c.keepCheaper;
    so.refinedReferences = c.refined;
    so.tangentFlags = c.flags;
    so.smoothMotion = c.smooth;
    const CodedFrames coded = encodeFrames(5, o, so, DriftingSphere{{0.45, 0.3, -0.2}});
    REQUIRE(coded.stats.size() == 5);
    CHECK(coded.stats[0].trialsAhead == 0);  // a key frame: nothing ahead
    for (std::size_t f = 1; f < coded.stats.size(); ++f) {
      INFO("frame " << f);
      const SequenceFrameStats& s = coded.stats[f];
      REQUIRE(s.trialsAhead != 0);
      CHECK((s.trialsAhead & kTrialTangentBins) != 0);
      CHECK(s.trialsAhead == (s.trialsAsked & aheadable));
      fieldAhead += (s.trialsAhead & kTrialField) != 0;
      intraAhead += (s.trialsAhead & kTrialIntra) != 0;
      refinedAhead += (s.trialsAhead & kTrialFieldRefined) != 0;
    }
  }
  // The lists covered a field, its refined coding and the frame alone.
  CHECK(fieldAhead > 0);
  CHECK(refinedAhead > 0);
  CHECK(intraAhead > 0);
}

}  // namespace isoz::test
