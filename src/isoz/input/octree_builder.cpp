// buildOctree: inside mask -> domain -> surface cells -> sign octree.
//
// Nothing here is proportional to the volume: the mask keeps the input's
// tiles, the surface cells come from blocks near the surface, and corner
// signs are looked up only for the cells the octree actually has.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "isoz/core/octree/octree_build.h"
#include "isoz/input.h"
#include "isoz/input/grid_transform.h"
#include "isoz/input/inside_mask.h"
#include "isoz/input/surface_cells.h"

namespace isoz {
namespace {

using openvdb::Coord;
using openvdb::MaskTree;
using Accessor = openvdb::tree::ValueAccessor<const MaskTree, /*IsSafe=*/false>;

// Corner signs straight from the inside mask.
class MaskSignSource : public CornerSignSource {
 public:
  MaskSignSource(const MaskTree& inside, const Coord& origin) : inside_(inside), origin_(origin) {}

  void cornerSigns(const Domain& domain, int level, const Key* cells, std::size_t count,
                   std::uint8_t* out) const override {
    const int shift = domain.levels - level;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 1024), [&](const tbb::blocked_range<std::size_t>& r) {
      Accessor acc(inside_);
      for (std::size_t i = r.begin(); i != r.end(); ++i) {
        const Key k = cells[i];
        const Coord c0(origin_.x() + (std::int32_t(keyX(k)) << shift), origin_.y() + (std::int32_t(keyY(k)) << shift),
                       origin_.z() + (std::int32_t(keyZ(k)) << shift));
        const std::int32_t s = std::int32_t(1) << shift;
        std::uint8_t m = 0;
        for (int c = 0; c < 8; ++c)
          m |= std::uint8_t(acc.isValueOn(c0 + Coord(cornerDx(c) * s, cornerDy(c) * s, cornerDz(c) * s))) << c;
        out[i] = m;
      }
    });
  }

 private:
  const MaskTree& inside_;
  Coord origin_;
};

std::string isoText(const InputGrid& in) {
  std::ostringstream s;
  s << "iso " << in.iso << " (inside " << (in.inside == Inside::Above ? "above" : "below") << ")";
  return s.str();
}

std::string gridLabel(const InputGrid& in) { return in.name.empty() ? std::string("the grid") : "grid '" + in.name + "'"; }

// Refuses a tree that stores a NaN or an infinite value anywhere: background,
// tiles (active or not) and leaf voxels (active or not) all decide signs, and
// a comparison with NaN would silently make a point outside.
void requireFiniteValues(const InputGrid& in) {
  const openvdb::FloatTree& tree = in.grid->tree();
  auto fail = [&](float v, const Coord* at) {
    std::ostringstream s;
    s << gridLabel(in) << " holds the value " << v;
    if (at) s << " at voxel (" << at->x() << ", " << at->y() << ", " << at->z() << ")";
    else s << " as its background";
    s << "; isoz needs finite samples (replace NaN and infinite values, e.g. by the background)";
    throw InputError(s.str());
  };
  if (!std::isfinite(tree.background())) fail(tree.background(), nullptr);
  // Tiles: every value above the leaf level.
  for (openvdb::FloatTree::ValueAllCIter it = tree.cbeginValueAll(); it; ++it) {
    if (it.getDepth() == openvdb::FloatTree::ValueAllCIter::LEAF_DEPTH) continue;
    if (!std::isfinite(*it)) {
      const Coord c = it.getCoord();
      fail(*it, &c);
    }
  }
  // Leaf voxels, in parallel; the first bad leaf in tree order is reported.
  std::vector<const openvdb::FloatTree::LeafNodeType*> leaves;
  tree.getNodes(leaves);
  std::vector<std::uint8_t> bad(leaves.size(), 0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, leaves.size(), 64), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      const auto& buffer = leaves[i]->buffer();
      for (openvdb::Index j = 0; j < openvdb::FloatTree::LeafNodeType::SIZE; ++j)
        if (!std::isfinite(buffer[j])) {
          bad[i] = 1;
          break;
        }
    }
  });
  for (std::size_t i = 0; i < leaves.size(); ++i)
    if (bad[i])
      for (openvdb::Index j = 0; j < openvdb::FloatTree::LeafNodeType::SIZE; ++j)
        if (!std::isfinite(leaves[i]->buffer()[j])) {
          const Coord c = leaves[i]->offsetToGlobalCoord(j);
          fail(leaves[i]->buffer()[j], &c);
        }
}

}  // namespace

BuiltOctree buildOctree(const InputGrid& input) {
  const auto start = std::chrono::steady_clock::now();
  if (!input.grid) throw InputError("no grid to encode");
  if (!std::isfinite(input.iso)) throw InputError("the iso value must be a finite number");
  requireFiniteValues(input);
  const openvdb::FloatTree& tree = input.grid->tree();
  const input::InsideTest inside(input.iso, input.inside);

  BuiltOctree built;
  StreamHeader& h = built.header;
  h.transform = input::gridTransform(*input.grid);  // throws for a non-affine transform
  h.iso = input.iso;
  h.inside = input.inside;
  h.gridName = input.name;
  h.source = input.source;

  if (inside(tree.background())) {
    std::ostringstream s;
    s << "the background value " << tree.background() << " of " << gridLabel(input) << " is inside at " << isoText(input)
      << ", so the inside would be unbounded; pick another iso value or the other inside side (--inside "
      << (input.inside == Inside::Above ? "below" : "above") << ")";
    throw InputError(s.str());
  }
  MaskTree::Ptr mask = input::buildInsideMask(tree, inside);

  openvdb::CoordBBox box;
  if (!mask->evalActiveVoxelBoundingBox(box)) {
    std::ostringstream s;
    s << "no point of " << gridLabel(input) << " is inside at " << isoText(input);
    float lo, hi;
    if (input::valueRange(tree, lo, hi)) s << "; its values span [" << lo << ", " << hi << "]";
    throw InputError(s.str());
  }
  // One outside point of margin on every side, so the domain boundary is outside.
  Domain& d = h.domain;
  d.origin = {box.min().x() - 1, box.min().y() - 1, box.min().z() - 1};
  const std::int64_t span = std::max({std::int64_t(box.max().x()) - box.min().x(), std::int64_t(box.max().y()) - box.min().y(),
                                      std::int64_t(box.max().z()) - box.min().z()}) + 2;
  d.levels = 1;
  while (d.levels <= kMaxLevels && (std::int64_t(1) << d.levels) < span) ++d.levels;
  if (d.levels > kMaxLevels) {
    std::ostringstream s;
    s << "the inside region of " << gridLabel(input) << " spans " << span - 1 << " points, more than the "
      << ((1 << kMaxLevels) - 1) << " a stream supports";
    throw InputError(s.str());
  }
  built.stats.insideMin = {box.min().x(), box.min().y(), box.min().z()};
  built.stats.insideMax = {box.max().x(), box.max().y(), box.max().z()};

  const Coord origin(d.origin[0], d.origin[1], d.origin[2]);
  std::vector<Key> cells = input::findSurfaceCells(*mask, origin);
  built.stats.surfaceCells = cells.size();
  built.octree = buildSignOctree(d, std::move(cells), MaskSignSource(*mask, origin));
  built.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return built;
}

}  // namespace isoz
