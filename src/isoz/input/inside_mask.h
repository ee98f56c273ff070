// The inside points of a FloatGrid as a MaskTree (active = inside).
//
// Every value counts, active or not, voxel or tile: a level set's interior is
// mostly inactive negative tiles, and those points are inside too.
#pragma once

#include <openvdb/openvdb.h>

#include "isoz/core/format/stream_format.h"

namespace isoz::input {

// "value <= iso" (Below) or "value >= iso" (Above), evaluated on floats: the
// bound is the float nearest iso on the inside side, so the test is exact for
// every float value without a per-voxel double conversion. NaN is outside.
class InsideTest {
 public:
  InsideTest(double iso, Inside inside);
  bool operator()(float v) const { return above_ ? v >= bound_ : v <= bound_; }
  float bound() const { return bound_; }
  bool above() const { return above_; }

 private:
  float bound_;
  bool above_;
};

// Throws InputError when the background is inside (the inside would be
// unbounded). TBB-parallel over the leaves; tiles become active mask tiles.
openvdb::MaskTree::Ptr buildInsideMask(const openvdb::FloatTree& tree, const InsideTest& inside);

// Smallest and largest finite value stored anywhere in the tree (for error
// messages); false when the tree holds no finite value.
bool valueRange(const openvdb::FloatTree& tree, float& lo, float& hi);

}  // namespace isoz::input
