#include "isoz/input/inside_mask.h"

#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "isoz/input.h"

namespace isoz::input {

using openvdb::FloatTree;
using openvdb::MaskTree;
using FloatLeaf = FloatTree::LeafNodeType;
using MaskLeaf = MaskTree::LeafNodeType;

InsideTest::InsideTest(double iso, Inside inside) : above_(inside == Inside::Above) {
  constexpr float inf = std::numeric_limits<float>::infinity();
  bound_ = static_cast<float>(iso);  // round to nearest, then step to the inside side
  if (above_ && double(bound_) < iso) bound_ = std::nextafter(bound_, inf);
  if (!above_ && double(bound_) > iso) bound_ = std::nextafter(bound_, -inf);
}

MaskTree::Ptr buildInsideMask(const FloatTree& tree, const InsideTest& inside) {
  if (inside(tree.background()))
    throw InputError("the grid's background value is inside, so the inside would be unbounded");

  std::vector<const FloatLeaf*> leaves;
  leaves.reserve(tree.leafCount());
  tree.getNodes(leaves);

  // One mask leaf per float leaf that holds an inside value; built in
  // parallel, inserted serially (tree insertion is not thread-safe).
  std::vector<std::unique_ptr<MaskLeaf>> masks(leaves.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, leaves.size(), 64),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) {
                        const float* v = leaves[i]->buffer().data();
                        openvdb::util::NodeMask<3> bits;
                        bool any = false;
                        for (openvdb::Index w = 0; w < 8; ++w) {
                          openvdb::Index64 word = 0;
                          for (int b = 0; b < 64; ++b) word |= openvdb::Index64(inside(v[w * 64 + b])) << b;
                          bits.getWord<openvdb::Index64>(w) = word;
                          any |= word != 0;
                        }
                        if (!any) continue;
                        masks[i] = std::make_unique<MaskLeaf>(leaves[i]->origin(), false);
                        masks[i]->setValueMask(bits);
                      }
                    });

  auto mask = std::make_shared<MaskTree>(false);
  for (auto& m : masks)
    if (m) mask->addLeaf(m.release());

  // Tiles at every level above the leaves, active or not. Their number is
  // small (at most one per child slot of an internal node), so serial is fine.
  auto it = tree.cbeginValueAll();
  it.setMaxDepth(FloatTree::ValueAllCIter::LEAF_DEPTH - 1);
  for (; it; ++it)
    if (it.isTileValue() && inside(*it)) mask->addTile(it.getLevel(), it.getCoord(), true, true);
  return mask;
}

bool valueRange(const FloatTree& tree, float& lo, float& hi) {
  lo = std::numeric_limits<float>::infinity();
  hi = -lo;
  auto take = [&](float v) {
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  };
  for (auto leaf = tree.cbeginLeaf(); leaf; ++leaf) {
    const float* v = leaf->buffer().data();
    for (openvdb::Index i = 0; i < FloatLeaf::SIZE; ++i) take(v[i]);
  }
  auto it = tree.cbeginValueAll();
  it.setMaxDepth(FloatTree::ValueAllCIter::LEAF_DEPTH - 1);
  for (; it; ++it)
    if (it.isTileValue()) take(*it);
  take(tree.background());
  return lo <= hi;
}

}  // namespace isoz::input
