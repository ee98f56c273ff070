// buildOctree: inside mask -> domain -> surface cells -> sign octree.
//
// Nothing here is proportional to the volume: the mask keeps the input's
// tiles, the surface cells come from blocks near the surface, and corner
// signs are looked up only for the cells the octree actually has.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "isoz/core/codec/surface_vertices.h"
#include "isoz/core/mesh/dual_contour.h"
#include "isoz/core/octree/octree_build.h"
#include "isoz/core/util/radix_sort.h"
#include "isoz/input.h"
#include "isoz/input/grid_transform.h"
#include "isoz/input/inside_mask.h"
#include "isoz/input/surface_cells.h"
#include "isoz/input/vertex_placement.h"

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
        if (shift == 0 && unitCellInOneLeaf(c0)) {
          out[i] = unitCellSigns(acc, c0);
          continue;
        }
        const std::int32_t s = std::int32_t(1) << shift;
        std::uint8_t m = 0;
        for (int c = 0; c < 8; ++c)
          m |= std::uint8_t(acc.isValueOn(c0 + Coord(cornerDx(c) * s, cornerDy(c) * s, cornerDz(c) * s))) << c;
        out[i] = m;
      }
    });
  }

 private:
  // The unit cells (the finest level: most cells) whose 2^3 corners lie in
  // one 8^3 leaf, 343 of 512, take their signs from the leaf's mask words:
  // one probe instead of 8 look-ups, which were 6% of a 2048^3 encode.
  static bool unitCellInOneLeaf(const Coord& c0) { return (c0.x() & 7) != 7 && (c0.y() & 7) != 7 && (c0.z() & 7) != 7; }
  static std::uint8_t unitCellSigns(Accessor& acc, const Coord& c0) {
    const MaskTree::LeafNodeType* leaf = acc.probeConstLeaf(c0);
    if (!leaf) return acc.isValueOn(c0) ? 0xFF : 0;  // a tile (or the background) holds all 8
    // LeafNode offsets are x * 64 + y * 8 + z: word x, bit 8 y + z; the +x
    // corners are the next word's same bits.
    const auto& mask = leaf->getValueMask();
    const openvdb::Index n = MaskTree::LeafNodeType::coordToOffset(c0), b = n & 63;
    const std::uint64_t w0 = mask.getWord<std::uint64_t>(n >> 6) >> b;
    const std::uint64_t w1 = mask.getWord<std::uint64_t>((n >> 6) + 1) >> b;
    std::uint8_t m = 0;
    for (int c = 0; c < 8; ++c) {
      const std::uint64_t w = cornerDx(c) ? w1 : w0;
      m |= std::uint8_t(((w >> (8 * cornerDy(c) + cornerDz(c))) & 1) << c);
    }
    return m;
  }

  const MaskTree& inside_;
  Coord origin_;
};

std::string isoText(const InputGrid& in) {
  std::ostringstream s;
  s << "iso " << in.iso << " (inside " << (in.inside == Inside::Above ? "above" : "below") << ")";
  return s.str();
}

std::string gridLabel(const InputGrid& in) {
  return in.name.empty() ? std::string("the grid") : "grid '" + in.name + "'";
}

// Refuses a tree that stores a NaN or an infinite value anywhere: background,
// tiles (active or not) and leaf voxels (active or not) all decide signs, and
// a comparison with NaN would silently make a point outside.
void requireFiniteValues(const InputGrid& in) {
  const openvdb::FloatTree& tree = in.grid->tree();
  auto fail = [&](float v, const Coord* at) {
    std::ostringstream s;
    s << gridLabel(in) << " holds the value " << v;
    if (at)
      s << " at voxel (" << at->x() << ", " << at->y() << ", " << at->z() << ")";
    else
      s << " as its background";
    s << "; isoz needs finite samples (replace NaN and infinite values, e.g. by the background)";
    throw InputError(s.str());
  };
  if (!std::isfinite(tree.background())) fail(tree.background(), nullptr);
  // Tiles: every value above the leaf level. (The iterator is kept out of
  // the leaves: stepping over their voxels one by one took 0.7 s of a
  // 2048^3 level set's encode.)
  openvdb::FloatTree::ValueAllCIter it = tree.cbeginValueAll();
  it.setMaxDepth(openvdb::FloatTree::ValueAllCIter::LEAF_DEPTH - 1);
  for (; it; ++it) {
    if (!std::isfinite(*it)) {
      const Coord c = it.getCoord();
      fail(*it, &c);
    }
  }
  // Leaf voxels, in parallel; the first bad leaf in tree order is reported.
  std::vector<const openvdb::FloatTree::LeafNodeType*> leaves;
  tree.getNodes(leaves);
  std::vector<std::uint8_t> bad(leaves.size(), 0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, leaves.size(), 64),
                    [&](const tbb::blocked_range<std::size_t>& r) {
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

// Unit cell keys in Morton order (the octree's finest level order), once each.
void sortByMorton(std::vector<Key>& cells, int levels) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, cells.size(), 1 << 16),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) cells[i] = mortonCode(cells[i]);
                    });
  radixSort(cells, 3 * levels);
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, cells.size(), 1 << 16),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) cells[i] = keyFromMorton(cells[i]);
                    });
}

// Called once the surface cells are known (in Morton order, with their
// corner signs), before the octree is built.
using BeforeOctree =
    std::function<void(const Domain& domain, const std::vector<Key>& cells, const std::vector<std::uint8_t>& corners)>;

// buildOctree; with `before`, which may release the input's grid: nothing
// after it reads the samples (the octree's signs come from the inside mask).
// With `bricks`, the octree is built as its top and bricks, into `split`
// (built.octree stays empty).
BuiltOctree buildUnhinted(const InputGrid& input, const BeforeOctree* before, const BrickChoice* bricks,
                          BrickSplit* split) {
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
    s << "the background value " << tree.background() << " of " << gridLabel(input) << " is inside at "
      << isoText(input)
      << ", so the inside would be unbounded; pick another iso value or the other inside side (--inside "
      << (input.inside == Inside::Above ? "below" : "above") << ")";
    throw InputError(s.str());
  }
  MaskTree::Ptr mask = input::buildInsideMask(tree, inside);

  openvdb::CoordBBox box;
  Domain& d = h.domain;
  if (!mask->evalActiveVoxelBoundingBox(box)) {
    // An empty surface (a simulation's frame before the liquid is emitted, or
    // after it drained) is data, not an error: the smallest domain (L = 1,
    // 3^3 points, every one outside) codes it as one homogeneous root, a leaf.
    // The domain sits where the grid's values are, if it has any, else at 0.
    std::ostringstream s;
    if (tree.empty()) {
      s << gridLabel(input) << " is empty (no active voxels or tiles)";
    } else {
      s << "no point of " << gridLabel(input) << " is inside at " << isoText(input);
      float lo, hi;
      if (input::valueRange(tree, lo, hi)) s << " (its values span [" << lo << ", " << hi << "])";
    }
    built.stats.emptyReason = s.str();
    openvdb::CoordBBox active;
    const Coord at = tree.evalActiveVoxelBoundingBox(active) ? active.min() : Coord(0);
    d.origin = {at.x(), at.y(), at.z()};
    d.levels = 1;
    const Coord origin(d.origin[0], d.origin[1], d.origin[2]);
    const MaskSignSource signs(*mask, origin);
    std::vector<Key> none;
    if (before) (*before)(d, none, {});
    if (bricks)
      *split = buildSignOctreeBricks(d, std::move(none), signs, *bricks);
    else
      built.octree = buildSignOctree(d, std::move(none), signs);
    built.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return built;
  }
  // One outside point of margin on every side, so the domain boundary is outside.
  d.origin = {box.min().x() - 1, box.min().y() - 1, box.min().z() - 1};
  const std::int64_t span =
      std::max({std::int64_t(box.max().x()) - box.min().x(), std::int64_t(box.max().y()) - box.min().y(),
                std::int64_t(box.max().z()) - box.min().z()}) +
      2;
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
  const MaskSignSource signs(*mask, origin);
  if (before) {
    sortByMorton(cells, d.levels);
    std::vector<std::uint8_t> corners(cells.size());
    signs.cornerSigns(d, d.levels, cells.data(), cells.size(), corners.data());
    (*before)(d, cells, corners);  // `tree` may be gone from here on
  }
  if (bricks)
    *split = buildSignOctreeBricks(d, std::move(cells), signs, *bricks);
  else
    built.octree = buildSignOctree(d, std::move(cells), signs);
  built.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return built;
}

// buildUnhinted, whose errors about the grid end with the other grids of its
// file and how to choose one (InputGrid::gridHint).
BuiltOctree build(const InputGrid& input, const BeforeOctree* before, const BrickChoice* bricks = nullptr,
                  BrickSplit* split = nullptr) {
  try {
    BuiltOctree built = buildUnhinted(input, before, bricks, split);
    // An empty surface from a file of several grids may be the wrong grid: say which others there are.
    if (!built.stats.emptyReason.empty() && !input.gridHint.empty()) built.stats.emptyReason += "; " + input.gridHint;
    return built;
  } catch (const InputError& e) {
    if (input.gridHint.empty()) throw;
    throw InputError(std::string(e.what()) + "; " + input.gridHint);
  }
}

}  // namespace

BuiltOctree buildOctree(const InputGrid& input) { return build(input, nullptr); }

namespace {

// The `before` of buildOctreeAndPlace and buildBricksAndPlace: places the
// vertices from the surface cells, then releases the samples.
BeforeOctree placeThenRelease(InputGrid& input, Placement placement, std::vector<Vec3>& positions, double& seconds) {
  return [&input, placement, &positions, &seconds](const Domain& domain, const std::vector<Key>& cells,
                                                   const std::vector<std::uint8_t>& corners) {
    const auto start = std::chrono::steady_clock::now();
    positions = placeCellVertices(input, domain, cells, corners, placement);
    input.grid.reset();
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
}

// One position per surface vertex of the octree (or of its bricks).
void requireOnePositionPerVertex(const char* who, std::size_t sheets, const std::vector<Vec3>& positions) {
  if (sheets != positions.size())
    throw std::logic_error(std::string(who) + ": " + std::to_string(positions.size()) + " positions for " +
                           std::to_string(sheets) + " surface vertices");
}

}  // namespace

BuiltBricks buildBricksAndPlace(InputGrid& input, Placement placement, const BrickChoice& choice,
                                std::vector<Vec3>& positions) {
  BuiltBricks out;
  double placeSeconds = 0;
  const BeforeOctree placeOnly = placeThenRelease(input, placement, positions, placeSeconds);
  const BeforeOctree place = [&](const Domain& domain, const std::vector<Key>& cells,
                                 const std::vector<std::uint8_t>& corners) {
    placeOnly(domain, cells, corners);
    const auto counting = std::chrono::steady_clock::now();
    out.meshVertices = meshVertexCount(domain.levels, cells, corners);
    out.countSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - counting).count();
  };
  BuiltOctree built = build(input, &place, &choice, &out.split);
  out.header = built.header;
  out.stats = built.stats;
  out.stats.placeSeconds = placeSeconds;
  std::size_t sheets = 0;
  for (const SignOctree& brick : out.split.bricks) sheets += surfaceVertexCount(brick);
  requireOnePositionPerVertex("buildBricksAndPlace", sheets, positions);
  return out;
}

BuiltOctree buildOctreeAndPlace(InputGrid& input, Placement placement, std::vector<Vec3>& positions) {
  double placeSeconds = 0;
  const BeforeOctree place = placeThenRelease(input, placement, positions, placeSeconds);
  BuiltOctree built = build(input, &place);
  built.stats.placeSeconds = placeSeconds;
  requireOnePositionPerVertex("buildOctreeAndPlace", surfaceVertexCount(built.octree), positions);
  return built;
}

}  // namespace isoz
