#include "isoz/core/sequence/frame_candidates.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <utility>

#include "isoz/core/sequence/sequence_format.h"

namespace isoz {

FrameCoding FrameTrials::code(const char* name, bool againstSigns, bool againstVertices, bool withGeometry,
                              bool referenceTangents, bool tangentFlags, const SmoothMotionPrediction* smooth) const {
  FrameCoding c;
  c.name = name;
  c.key = !againstSigns;
  c.geometryReference = againstVertices;
  EncodeOptions o = frame_.options;
  o.inter.signs = againstSigns ? frame_.signs : nullptr;
  o.inter.vertices = againstVertices ? frame_.vertices : nullptr;
  o.inter.referenceTangents = againstVertices && frame_.referenceTangents && referenceTangents;
  o.inter.inputNormals = o.inter.referenceTangents ? frame_.normals : nullptr;
  o.inter.tangentFlags = o.inter.referenceTangents && tangentFlags;
  o.inter.tangentFlagBound = frame_.cost.bound;
  o.inter.smooth = o.inter.referenceTangents ? smooth : nullptr;
  // The pairs come from the plain inter trial only (not the flagged one: its
  // flagged vertices code no reference's tangents).
  o.inter.smoothPairs =
      o.inter.referenceTangents && !tangentFlags && !smooth && frame_.smooth ? frame_.smooth->pairs : nullptr;
  const std::vector<Vec3>* positions = withGeometry ? frame_.positions : nullptr;
  const bool measure = positions && frame_.normals;
  c.stream = encodeStream(frame_.octree, frame_.header, o, &c.stats, positions,
                          positions && (frame_.wantDecoded || measure) ? &c.decoded : nullptr);
  if (measure) c.distortion = measureDistortion(*frame_.normals, *positions, c.decoded, frame_.cost.bound);
  return c;
}

const FrameCoding& FrameTrials::inter() {
  if (!inter_) inter_ = code("inter", true, frame_.vertices != nullptr, true);
  return *inter_;
}

const FrameCoding& FrameTrials::intra() {
  if (!intra_) intra_ = code("intra", false, false, true);
  return *intra_;
}

const FrameCoding& FrameTrials::interTangentBins() {
  if (!interTangentBins_) interTangentBins_ = code("inter-tangent-bins", true, true, true, false);
  return *interTangentBins_;
}

const FrameCoding& FrameTrials::interFlags() {
  if (!interFlags_) interFlags_ = code("inter-flags", true, true, true, true, true);
  return *interFlags_;
}

const FrameCoding& FrameTrials::interField() {
  if (!interField_) {
    inter();  // its coding gave the pairs
    const SmoothMotionFrame& s = *frame_.smooth;
    CodedSmoothMotion f = codeSmoothMotion(*s.pairs, *s.blocks, s.domain, s.previous);
    const SmoothMotionPrediction prediction{&f.field, s.planes};
    interField_ = code("inter-field", true, true, true, true, false, &prediction);
    interField_->field = std::move(f.field);
    interField_->fieldBytes = std::move(f.bytes);
  }
  return *interField_;
}

const FrameCoding& FrameTrials::intraOctree() {
  if (!intraOctree_) intraOctree_ = code("intra", false, false, false);
  return *intraOctree_;
}

std::vector<Candidate> frameCandidates(const FrameTrials::Frame& frame, bool keepCheaper) {
  std::vector<Candidate> list;
  if (!frame.signs) {
    // A key frame: coded alone.
    list.push_back({"intra", [](FrameTrials& t) { return std::optional<std::size_t>(t.intra().stream.size()); },
                    [](FrameTrials& t) { return t.takeIntra(); }, [](FrameTrials& t) { return t.intra().distortion; }});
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
                    [trial](FrameTrials& t) { return trial ? t.inter().distortion : t.intra().distortion; }});
  }
  list.push_back(
      {"inter",
       [](FrameTrials& t) { return std::optional<std::size_t>(t.inter().stream.size() + t.frame().motionBytes); },
       [](FrameTrials& t) { return t.takeInter(); }, [](FrameTrials& t) { return t.inter().distortion; }});
  if (whole && frame.referenceTangents && frame.tangentFlags) {
    // Only where reference tangents misplace a vertex (else the flags would
    // all be 0, and cost bytes): those vertices opt out, the others keep them.
    list.push_back({"inter-flags",
                    [](FrameTrials& t) -> std::optional<std::size_t> {
                      const std::optional<Distortion>& d = t.inter().distortion;
                      if (!d || d->beyond == 0) return std::nullopt;
                      return t.interFlags().stream.size() + t.frame().motionBytes;
                    },
                    [](FrameTrials& t) { return t.takeInterFlags(); },
                    [](FrameTrials& t) { return t.interFlags().distortion; }});
  }
  if (whole && frame.referenceTangents && frame.smooth) {
    // The smooth motion field: the same vertices (but for rate-distortion
    // optimised bins), their normal bins in sharper contexts, the field's
    // bytes (and its length's) added. Where no vertex has a plane to move,
    // or the inter trial places a vertex beyond the bound, it does not apply.
    list.push_back({"inter-field",
                    [](FrameTrials& t) -> std::optional<std::size_t> {
                      // Its vertices are the inter trial's: where those go
                      // beyond the bound, it would be refused alike, and the
                      // fit (the costliest part on a large frame) is not run.
                      const FrameCoding& inter = t.inter();
                      if (inter.distortion && inter.distortion->largest > t.frame().cost.bound) return std::nullopt;
                      if (t.frame().smooth->pairs->read().empty()) return std::nullopt;
                      const FrameCoding& c = t.interField();
                      return c.stream.size() + t.frame().motionBytes + joinFrameMotion({}, c.fieldBytes).size();
                    },
                    [](FrameTrials& t) { return t.takeInterField(); },
                    [](FrameTrials& t) { return t.interField().distortion; }});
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
                    [](FrameTrials& t) { return t.interTangentBins().distortion; }});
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
                    [](FrameTrials& t) { return t.code("inter-octree", true, false, true); },
                    // The key frame's geometry on the same octree: the intra coding's vertices.
                    [](FrameTrials& t) { return t.intra().distortion; }});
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
  std::size_t chosen = seen.size();
  for (std::size_t k = 0; k < seen.size(); ++k) {
    CandidateReport& r = seen[k];
    r.refused = r.distortion && r.distortion->largest > bound;
    if (!r.refused && (chosen == seen.size() || r.cost < seen[chosen].cost)) chosen = k;
  }
  if (report) report->insert(report->end(), seen.begin(), seen.end());
  return which[chosen]->code(trials);
}

}  // namespace isoz
