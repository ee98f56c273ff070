// The orchestration of a stream's octree and geometry that the encoder
// (encode_stream.cpp) and the decoder (decode_stream.cpp) share, so that the
// two directions cannot set up a traversal differently:
//
// - StreamCoding: what the coding reads besides the bytes, derived once from
//   the header and the caller's inter reference: the features, the sign
//   reference, the top's context models (frozen once the top is coded, then
//   forked by each brick), each traversal's set-up, each brick's start and
//   its geometry reference.
// - BrickSchedule: the order the bricks are worked in (largest first) and
//   the threads each may use inside itself.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include "isoz/codec.h"
#include "isoz/core/codec/geometry_coding.h"
#include "isoz/core/codec/octree_traversal.h"
#include "isoz/core/octree/bricks.h"
#include "isoz/core/util/parallel_for.h"

namespace isoz {

class StreamCoding {
 public:
  // `inter`: the previous frame when the header says an inter frame; a
  // stand-alone stream ignores it (no reference, no motion).
  StreamCoding(const StreamHeader& header, const InterReference& inter)
      : features_(header.features),
        whole_(header.domain),
        brickLevel_(header.brickLevel),
        inter_(features_.interFrame ? inter : InterReference{}),
        models_(features_.scheme, inter_.signs != nullptr) {}

  const FormatFeatures& features() const { return features_; }
  ContextScheme scheme() const { return features_.scheme; }
  const SignReference* signReference() const { return inter_.signs; }

  // The top's traversal (levels 0..B-1, then level B's leaf bits), over the
  // top's models. `octrees`: the traversal's octree arguments (the octree
  // to decode into or the encoder's mirror, and the truth; or the truth alone).
  template <class Coder, class... Octrees>
  OctreeTraversal<Coder> topTraversal(Octrees&&... octrees) {
    OctreeTraversal<Coder> t(std::forward<Octrees>(octrees)..., features_.scheme, models_);
    t.setReference(inter_.signs, whole_);
    return t;
  }

  // Once the top is coded: every brick starts from the top's models, shared
  // (copy-on-write, bit_model.h) until a brick writes to them.
  void freezeTop() { models_.freeze(); }
  OctreeModels brickModels() const { return models_.fork(); }

  // Brick `key`'s traversal below the top's level-B cell, over `models`
  // (brickModels(), which must outlive it).
  template <class Coder, class... Octrees>
  OctreeTraversal<Coder> brickTraversal(OctreeModels& models, const SignOctree& top, Key key,
                                        Octrees&&... octrees) const {
    OctreeTraversal<Coder> t(std::forward<Octrees>(octrees)..., features_.scheme, models);
    t.setBrick(&top, brickLevel_, key);
    t.setReference(inter_.signs, whole_);
    return t;
  }
  // What a brick's traversal starts from: its own cell, refined (a brick
  // cell is by definition), with the corner signs the top gave it. The
  // decoder decodes into it, the encoder's mirror is made from it.
  SignOctree brickStart(const SignOctree& top, Key key) const {
    SignOctree brick(brickDomain(whole_, brickLevel_, key));
    brick.level(0).add(OctreeCell{packKey(0, 0, 0), top.find(brickLevel_, key)->corners, CellState::Refined});
    return brick;
  }

  // The previous frame's vertices for the brick's geometry, by the one rule
  // of brickGeometryReference (geometry_coding.h).
  GeometryReference geometryReference(const Domain& brick) const {
    return brickGeometryReference(inter_, features_, whole_, brick);
  }

 private:
  FormatFeatures features_;
  Domain whole_;
  int brickLevel_;
  InterReference inter_;
  OctreeModels models_;
};

// The bricks by decreasing `weights` (what tracks their work: the encoder
// counts cells, the decoder bytes), so that the threads do not end on one
// large brick while the others idle; and the threads to spare beyond one a
// brick (a one-brick stream on two cores), which a brick's geometry uses.
class BrickSchedule {
 public:
  BrickSchedule(const std::vector<std::size_t>& weights, int threads)
      : order_(heaviestFirst(weights)), threads_(threads), threadsPerBrick_(threadsPerItem(threads, weights.size())) {}

  int threadsPerBrick() const { return threadsPerBrick_; }
  // work(b) for every brick b, in parallel, largest first.
  template <class Work>
  void run(Work&& work) const {
    parallelFor(order_.size(), threads_, [&](std::size_t k) { work(order_[k]); });
  }

 private:
  std::vector<std::size_t> order_;
  int threads_;
  int threadsPerBrick_;
};

}  // namespace isoz
