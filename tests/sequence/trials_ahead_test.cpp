// FrameTrials::codeAhead (trials_ahead.cpp): the trials coded two at once
// before the choice are the ones the candidates code one after another on
// demand, so the sequence's bytes, the choice and every candidate's report
// are the same with and without it.
#include <catch2/catch.hpp>

#include <string>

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

}  // namespace isoz::test
