#include "isoz/core/sequence/frame_candidates.h"

#include <stdexcept>
#include <utility>

namespace isoz {

FrameCoding FrameTrials::code(const char* name, bool againstSigns, bool againstVertices, bool withGeometry) const {
  FrameCoding c;
  c.name = name;
  c.key = !againstSigns;
  c.geometryReference = againstVertices;
  EncodeOptions o = frame_.options;
  o.inter.signs = againstSigns ? frame_.signs : nullptr;
  o.inter.vertices = againstVertices ? frame_.vertices : nullptr;
  o.inter.referenceTangents = againstVertices && frame_.referenceTangents;
  const std::vector<Vec3>* positions = withGeometry ? frame_.positions : nullptr;
  c.stream = encodeStream(frame_.octree, frame_.header, o, &c.stats, positions,
                          positions && frame_.wantDecoded ? &c.decoded : nullptr);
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

const FrameCoding& FrameTrials::intraOctree() {
  if (!intraOctree_) intraOctree_ = code("intra", false, false, false);
  return *intraOctree_;
}

std::vector<Candidate> frameCandidates(const FrameTrials::Frame& frame, bool keepCheaper) {
  std::vector<Candidate> list;
  if (!frame.signs) {
    // A key frame: coded alone.
    list.push_back({"intra", [](FrameTrials& t) { return std::optional<std::size_t>(t.intra().stream.size()); },
                    [](FrameTrials& t) { return t.takeIntra(); }});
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
                    [](FrameTrials& t) { return t.takeIntra(); }});
  }
  list.push_back(
      {"inter",
       [](FrameTrials& t) { return std::optional<std::size_t>(t.inter().stream.size() + t.frame().motionBytes); },
       [](FrameTrials& t) { return t.takeInter(); }});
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
                    [](FrameTrials& t) { return t.code("inter-octree", true, false, true); }});
  }
  return list;
}

FrameCoding chooseCoding(const std::vector<Candidate>& candidates, FrameTrials& trials) {
  const Candidate* best = nullptr;
  std::size_t bestBytes = 0;
  for (const Candidate& c : candidates) {
    const std::optional<std::size_t> bytes = c.bytes(trials);
    if (bytes && (!best || *bytes < bestBytes)) best = &c, bestBytes = *bytes;
  }
  if (!best) throw std::logic_error("no way to code the frame");
  return best->code(trials);
}

}  // namespace isoz
