#include "isoz/core/sequence/frame_candidates.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <utility>

#include "isoz/core/sequence/sequence_format.h"
#include "isoz/core/sequence/zero_area_faces.h"

namespace isoz {

FrameTrials::FrameTrials(const Frame& frame) : frame_(frame) {
  if (frame_.smooth) {
    flaggedPairs_ = std::make_unique<SmoothMotionPairs>();
    flaggedPairs_->planes = frame_.smooth->planes;
  }
}

FrameCoding FrameTrials::code(const char* name, const TrialOptions& how) const {
  FrameCoding c;
  c.name = name;
  c.key = !how.againstSigns;
  c.geometryReference = how.againstVertices;
  EncodeOptions o = frame_.options;
  o.inter.signs = how.againstSigns ? frame_.signs : nullptr;
  o.inter.vertices = how.againstVertices ? frame_.vertices : nullptr;
  o.inter.referenceTangents = how.againstVertices && frame_.referenceTangents && how.referenceTangents;
  o.inter.inputNormals = o.inter.referenceTangents ? frame_.normals : nullptr;
  o.inter.tangentFlags = o.inter.referenceTangents && how.tangentFlags;
  o.inter.tangentFlagBound = frame_.cost.bound;
  o.inter.tangentFlagSlide = frame_.cost.slide;
  o.inter.smooth = o.inter.referenceTangents ? how.smooth : nullptr;
  o.inter.smoothPairs = o.inter.referenceTangents && !how.smooth ? how.pairs : nullptr;
  o.inter.refinedReferences = o.inter.referenceTangents && how.refinedReferences;
  o.inter.clampedTangents = o.inter.referenceTangents && frame_.clampedTangents;
  const std::vector<Vec3>* positions = how.withGeometry ? frame_.positions : nullptr;
  const bool measure = positions && frame_.normals;
  c.stream = encodeStream(frame_.octree, frame_.header, o, &c.stats, positions,
                          positions && (frame_.wantDecoded || measure) ? &c.decoded : nullptr);
  if (measure)
    c.distortion = measureDistortion(*frame_.normals, *positions, c.decoded, frame_.cost.bound, frame_.cost.slide);
  if (measure && frame_.faces) c.distortion->zeroAreaFaces = zeroAreaFaces(*frame_.faces, c.decoded);
  return c;
}

const FrameCoding& FrameTrials::inter() {
  asked_ |= kTrialInter;
  if (!inter_) {
    coded_ |= kTrialInter;
    TrialOptions how;
    how.againstVertices = frame_.vertices != nullptr;
    how.pairs = frame_.smooth ? frame_.smooth->pairs : nullptr;  // the field's fit
    inter_ = code("inter", how);
  }
  return *inter_;
}

const FrameCoding& FrameTrials::intra() {
  asked_ |= kTrialIntra;
  if (!intra_) {
    coded_ |= kTrialIntra;
    TrialOptions how;
    how.againstSigns = how.againstVertices = false;
    intra_ = code("intra", how);
  }
  return *intra_;
}

const FrameCoding& FrameTrials::interTangentBins() {
  asked_ |= kTrialTangentBins;
  if (!interTangentBins_) {
    coded_ |= kTrialTangentBins;
    TrialOptions how;
    how.referenceTangents = false;
    interTangentBins_ = code("inter-tangent-bins", how);
  }
  return *interTangentBins_;
}

const FrameCoding& FrameTrials::interFlags() {
  asked_ |= kTrialFlags;
  if (!interFlags_) {
    coded_ |= kTrialFlags;
    TrialOptions how;
    how.tangentFlags = true;
    // Its unflagged vertices' pairs, for inter-field-flags' fit (the flagged
    // ones code no reference's tangents and give none).
    how.pairs = flaggedPairs_.get();
    interFlags_ = code("inter-flags", how);
  }
  return *interFlags_;
}

FrameCoding FrameTrials::withField(const char* name, const SmoothMotionPairs& pairs, TrialOptions how) const {
  const SmoothMotionFrame& s = *frame_.smooth;
  CodedSmoothMotion f = codeSmoothMotion(pairs, *s.blocks, s.domain, s.previous);
  const SmoothMotionPrediction prediction{&f.field, s.planes};
  how.smooth = &prediction;
  FrameCoding c = code(name, how);
  c.field = std::move(f.field);
  c.fieldBytes = std::move(f.bytes);
  return c;
}

const FrameCoding& FrameTrials::interField() {
  asked_ |= kTrialField;
  if (!interField_) {
    coded_ |= kTrialField;
    inter();  // its coding gave the pairs
    interField_ = withField("inter-field", *frame_.smooth->pairs, TrialOptions{});
  }
  return *interField_;
}

const FrameCoding& FrameTrials::interFieldFlags() {
  asked_ |= kTrialFieldFlags;
  if (!interFieldFlags_) {
    coded_ |= kTrialFieldFlags;
    interFlags();  // its coding gave the pairs (and chose the flags this coding chooses alike)
    TrialOptions how;
    how.tangentFlags = true;
    interFieldFlags_ = withField("inter-field-flags", *flaggedPairs_, how);
  }
  return *interFieldFlags_;
}

const FrameCoding& FrameTrials::intraOctree() {
  asked_ |= kTrialIntraOctree;
  if (!intraOctree_) {
    coded_ |= kTrialIntraOctree;
    TrialOptions how;
    how.againstSigns = how.againstVertices = how.withGeometry = false;
    intraOctree_ = code("intra", how);
  }
  return *intraOctree_;
}

namespace {

// "inter-flags" applies where the inter trial places a vertex beyond the
// bound or slides one beyond the slide rule.
bool flagsApply(FrameTrials& t) {
  const std::optional<Distortion>& d = t.inter().distortion;
  return d && (d->beyond > 0 || d->slid > 0);
}

// Whether a coding's vertices keep the bound and the slide rule (unknown:
// yes). A field's candidate has its trial's vertices: where those do not,
// it would be refused alike, and the fit (the costliest part on a large
// frame) is not run.
bool keepsRules(const std::optional<Distortion>& d, const FrameCost& cost) {
  return !d || (d->largest <= cost.bound && d->largestSlide <= cost.slide);
}

}  // namespace

bool fieldApplies(FrameTrials& t) {
  return keepsRules(t.inter().distortion, t.frame().cost) && !t.frame().smooth->pairs->read().empty();
}

std::size_t withFieldBytes(FrameTrials& t, const FrameCoding& c) {
  return c.stream.size() + t.frame().motionBytes + joinFrameMotion({}, c.fieldBytes).size();
}

std::vector<Candidate> frameCandidates(const FrameTrials::Frame& frame, bool keepCheaper) {
  std::vector<Candidate> list;
  if (!frame.signs) {
    // A key frame: coded alone.
    list.push_back({"intra", [](FrameTrials& t) { return std::optional<std::size_t>(t.intra().stream.size()); },
                    [](FrameTrials& t) { return t.takeIntra(); }, [](FrameTrials& t) { return t.intra().distortion; },
                    kTrialIntra});
    return list;
  }
  // The decoded positions may differ between the ways: the bins are the
  // same, but the rate-distortion optimised ones are chosen by the models,
  // which differ. So each candidate gives its own decoded positions, which
  // the next frame refers to.
  const bool whole = frame.vertices != nullptr;  // the geometry is coded differently inter and alone
  if (keepCheaper) {
    // Alone. With the geometry coded alike both ways, the trial is the octree
    // alone, and the inter geometry's size (which the geometry alone would
    // have) is added to it: the geometry is coded only when the frame goes
    // alone.
    const bool trial = !whole && frame.positions;
    list.push_back({"intra",
                    [trial](FrameTrials& t) {
                      return std::optional<std::size_t>(trial ? t.intraOctree().stream.size() +
                                                                    t.inter().stats.geometryChunkBytes
                                                              : t.intra().stream.size());
                    },
                    [](FrameTrials& t) { return t.takeIntra(); },
                    // The trial's geometry is the inter one's (coded alike).
                    [trial](FrameTrials& t) { return trial ? t.inter().distortion : t.intra().distortion; },
                    trial ? kTrialIntraOctree | kTrialInter : kTrialIntra});
  }
  list.push_back(
      {"inter",
       [](FrameTrials& t) { return std::optional<std::size_t>(t.inter().stream.size() + t.frame().motionBytes); },
       [](FrameTrials& t) { return t.takeInter(); }, [](FrameTrials& t) { return t.inter().distortion; }, kTrialInter});
  const bool flags = whole && frame.referenceTangents && frame.tangentFlags;
  if (flags) {
    // Only where reference tangents misplace a vertex, across the surface or
    // along it (else the flags would all be 0, and cost bytes): those
    // vertices opt out, the others keep them.
    list.push_back({"inter-flags",
                    [](FrameTrials& t) -> std::optional<std::size_t> {
                      if (!flagsApply(t)) return std::nullopt;
                      return t.interFlags().stream.size() + t.frame().motionBytes;
                    },
                    [](FrameTrials& t) { return t.takeInterFlags(); },
                    [](FrameTrials& t) { return t.interFlags().distortion; }, kTrialInter});  // flagsApply
  }
  if (whole && frame.referenceTangents && frame.smooth) {
    // The smooth motion field: the same vertices (but for rate-distortion
    // optimised bins), their normal bins in sharper contexts, the field's
    // bytes (and its length's) added. Where no vertex has a plane to move,
    // or the inter trial places a vertex beyond the bound, it does not apply.
    list.push_back({"inter-field",
                    [](FrameTrials& t) -> std::optional<std::size_t> {
                      if (!fieldApplies(t)) return std::nullopt;
                      return withFieldBytes(t, t.interField());
                    },
                    [](FrameTrials& t) { return t.takeInterField(); },
                    [](FrameTrials& t) { return t.interField().distortion; }, kTrialInter,
                    kTrialField});  // fieldApplies codes the inter trial
    addRefinedCandidate(frame, list);
  }
  if (flags && frame.smooth) {
    // Both (contexts bits 2 and 4): the flagged frame, its unflagged
    // referenced vertices' normal bins in the field's contexts, the field
    // fitted to them. Where "inter-flags" applies, and as "inter-field"
    // where its vertices keep the rules.
    list.push_back({"inter-field-flags",
                    [](FrameTrials& t) -> std::optional<std::size_t> {
                      if (!flagsApply(t)) return std::nullopt;
                      if (!keepsRules(t.interFlags().distortion, t.frame().cost)) return std::nullopt;
                      if (t.flaggedPairs().read().empty()) return std::nullopt;
                      return withFieldBytes(t, t.interFieldFlags());
                    },
                    [](FrameTrials& t) { return t.takeInterFieldFlags(); },
                    [](FrameTrials& t) { return t.interFieldFlags().distortion; }, kTrialInter});  // flagsApply
  }
  if (whole && frame.referenceTangents) {
    // Reference tangents can misplace vertices where the encoder's plane
    // through a vertex's neighbours is poor (a thin sheet, a splash): the
    // same frame with every tangent bin sent is the fallback the bound and
    // the distortion choose.
    list.push_back({"inter-tangent-bins",
                    [](FrameTrials& t) {
                      return std::optional<std::size_t>(t.interTangentBins().stream.size() + t.frame().motionBytes);
                    },
                    [](FrameTrials& t) { return t.takeInterTangentBins(); },
                    [](FrameTrials& t) { return t.interTangentBins().distortion; }, kTrialTangentBins});
  }
  if (keepCheaper && whole) {
    // The inter octree, the geometry as a key frame's. Its stream is the
    // inter one with the intra one's geometry chunks (the same octree,
    // bricks and models; the header differs in one bit), so its size is
    // known from the two; it is coded only when chosen.
    list.push_back({"inter-octree",
                    [](FrameTrials& t) {
                      return std::optional<std::size_t>(t.inter().stream.size() - t.inter().stats.geometryChunkBytes +
                                                        t.intra().stats.geometryChunkBytes + t.frame().motionBytes);
                    },
                    [](FrameTrials& t) {
                      TrialOptions how;
                      how.againstVertices = false;
                      return t.code("inter-octree", how);
                    },
                    // The key frame's geometry on the same octree: the intra coding's vertices.
                    [](FrameTrials& t) { return t.intra().distortion; }, kTrialInter | kTrialIntra});
  }
  return list;
}

FrameCoding chooseCoding(const std::vector<Candidate>& candidates, FrameTrials& trials,
                         std::vector<CandidateReport>* report) {
  const FrameCost& cost = trials.frame().cost;
  std::vector<CandidateReport> seen;
  std::vector<const Candidate*> which;
  for (const Candidate& c : candidates) {
    const std::optional<std::size_t> bytes = c.bytes(trials);
    if (!bytes) continue;
    CandidateReport r;
    r.name = c.name;
    r.bytes = *bytes;
    if (c.distortion) r.distortion = c.distortion(trials);
    r.cost = r.distortion ? cost.of(*bytes, *r.distortion) : double(*bytes);
    seen.push_back(r);
    which.push_back(&c);
  }
  if (seen.empty()) throw std::logic_error("no way to code the frame");
  // The bound, or the best any candidate does where none keeps it (the
  // tangent bins' error, seen along a normal tilted against the sheet's
  // frame, can pass a coarse bound): a candidate is refused for placing a
  // vertex farther than the others must.
  double best = std::numeric_limits<double>::infinity();
  for (const CandidateReport& r : seen)
    if (r.distortion) best = std::min(best, r.distortion->largest);
  const double bound = std::max(cost.bound, best);
  for (CandidateReport& r : seen) r.refused = r.distortion && r.distortion->largest > bound;
  // The slide rule alike, among the candidates the bound kept (so one stays).
  double bestSlide = std::numeric_limits<double>::infinity();
  for (const CandidateReport& r : seen)
    if (r.distortion && !r.refused) bestSlide = std::min(bestSlide, r.distortion->largestSlide);
  const double slide = std::max(cost.slide, bestSlide);
  for (CandidateReport& r : seen) r.refused = r.refused || (r.distortion && r.distortion->largestSlide > slide);
  // A decoded face with no area (zero_area_faces.h), among the ones kept so
  // far: refused where another has fewer.
  std::size_t fewest = std::numeric_limits<std::size_t>::max();
  for (const CandidateReport& r : seen)
    if (r.distortion && !r.refused) fewest = std::min(fewest, r.distortion->zeroAreaFaces);
  std::size_t chosen = seen.size();
  for (std::size_t k = 0; k < seen.size(); ++k) {
    CandidateReport& r = seen[k];
    r.refused = r.refused || (r.distortion && r.distortion->zeroAreaFaces > fewest);
    if (!r.refused && (chosen == seen.size() || r.cost < seen[chosen].cost)) chosen = k;
  }
  if (report) report->insert(report->end(), seen.begin(), seen.end());
  return which[chosen]->code(trials);
}

}  // namespace isoz
