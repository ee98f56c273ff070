#include "isoz/input/winding_sign.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <unordered_set>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace isoz::input {
namespace {

using Leaf = openvdb::FloatTree::LeafNodeType;
using openvdb::Coord;

constexpr double kNoSurfaceBetween = 1.01;  // voxels: d(p) + d(q) above this, no surface between p and q
constexpr double kClearBand = 0.25;         // band pieces: | |w| - 0.5 | above this at both samples
constexpr double kClearRegion = 0.1;        // regions away from the band: at all nine samples
constexpr double kRefine = 0.02;            // | |w| - 0.5 | below this: evaluated again, more accurately
constexpr int kIsland = 8;                  // lattice points: an island of one sign smaller than this near 0.5 is noise
constexpr std::size_t kBudgetPerVoxel = 100;          // winding-number terms a band voxel may cost
constexpr std::size_t kMinBudget = std::size_t(1e8);  // ... and at least this many (a few seconds)
constexpr int kRegion = 128;                          // the top regions: OpenVDB's level-2 tiles

inline int voxelIndex(int x, int y, int z) { return (x << 6) | (y << 3) | z; }  // OpenVDB leaves: z fastest

struct Counts {
  std::atomic<std::size_t> queries{0}, insideVoxels{0}, insideTiles{0}, capVoxels{0}, work{0};
  std::atomic<bool> overBudget{false};
};

// W: WindingNumber (triangles) or PointWinding (oriented points); both
// answer w(q, beta, &work).
template <class W>
class Signer {
 public:
  Signer(const openvdb::FloatGrid& band, const W& w, Counts& counts, std::size_t budget)
      : band_(band),
        w_(w),
        counts_(counts),
        voxel_(band.voxelSize()[0]),
        background_(band.background()),
        backgroundVoxels_(background_ / voxel_),
        budget_(budget) {}

  // |w| at a lattice point; near 0.5, where the sign depends on it, again
  // with the far field opened four times as far (about 1e-5 off instead of 1e-3).
  // Past the work budget every answer is 0 and the caller falls back.
  double winding(const Coord& c) const {
    if (counts_.overBudget.load(std::memory_order_relaxed)) return 0;
    counts_.queries.fetch_add(1, std::memory_order_relaxed);
    const WindingNumber::Vec3 q{double(c.x()), double(c.y()), double(c.z())};
    std::size_t work = 0;
    double w = std::abs(w_(q, beta_, &work));
    if (std::abs(w - 0.5) < kRefine) w = std::abs(w_(q, 8.0, &work));
    if (counts_.work.fetch_add(work, std::memory_order_relaxed) + work > budget_)
      counts_.overBudget.store(true, std::memory_order_relaxed);
    return w;
  }

  // Moves |value| so that the linear crossing to each evaluated neighbour of
  // the other side with no surface between falls where |w| crosses 0.5.
  // `w` < 0: not evaluated. Returns whether any value moved.
  bool placeCaps(const double* d, const double* w, double* value) const {
    bool moved = false;
    for (int x = 0; x < 8; ++x)
      for (int y = 0; y < 8; ++y)
        for (int z = 0; z < 8; ++z) {
          const int p = voxelIndex(x, y, z);
          if (w[p] < 0) continue;
          const int nb[6] = {x > 0 ? p - 64 : -1, x < 7 ? p + 64 : -1, y > 0 ? p - 8 : -1,
                             y < 7 ? p + 8 : -1,  z > 0 ? p - 1 : -1,  z < 7 ? p + 1 : -1};
          for (int q : nb) {
            if (q < 0 || w[q] < 0 || (w[p] >= 0.5) == (w[q] >= 0.5) || d[p] + d[q] <= kNoSurfaceBetween) continue;
            const double t = (w[p] - 0.5) / (w[p] - w[q]);  // from p towards q, in voxels
            const double limit = std::max(std::abs(t), 1e-3);
            if (std::abs(value[p]) > limit) value[p] = value[p] < 0 ? -limit : limit, moved = true;
          }
        }
    return moved;
  }

  std::unique_ptr<Leaf> signBandLeaf(const Leaf& in, bool nearRim) const {
    double d[512], w[512], value[512];
    for (int i = 0; i < 512; ++i) {
      d[i] = in.isValueOn(openvdb::Index(i)) ? double(in.getValue(openvdb::Index(i))) / voxel_ : backgroundVoxels_;
      w[i] = -1;
    }
    // Pieces of one side: neighbours with no surface between them.
    std::uint16_t parent[512];
    for (int i = 0; i < 512; ++i) parent[i] = std::uint16_t(i);
    auto find = [&](int x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    auto unite = [&](int a, int b) {
      if (d[a] + d[b] > kNoSurfaceBetween) parent[find(a)] = std::uint16_t(find(b));
    };
    for (int x = 0; x < 8; ++x)
      for (int y = 0; y < 8; ++y)
        for (int z = 0; z < 8; ++z) {
          const int p = voxelIndex(x, y, z);
          if (x < 7) unite(p, p + 64);
          if (y < 7) unite(p, p + 8);
          if (z < 7) unite(p, p + 1);
        }
    // Per piece: the voxel farthest from the surface, then the voxel farthest from it.
    int root[512], best[512], far[512];
    double farDist[512];
    for (int i = 0; i < 512; ++i) best[i] = -1, far[i] = -1, farDist[i] = -1;
    for (int i = 0; i < 512; ++i) {
      root[i] = find(i);
      int& b = best[root[i]];
      if (b < 0 || d[i] > d[b]) b = i;
    }
    auto coordOf = [&](int i) { return in.origin() + Coord(i >> 6, (i >> 3) & 7, i & 7); };
    for (int i = 0; i < 512; ++i) {
      const Coord e = coordOf(i) - coordOf(best[root[i]]);
      const double dist2 = double(e.x()) * e.x() + double(e.y()) * e.y() + double(e.z()) * e.z();
      if (dist2 > farDist[root[i]]) farDist[root[i]] = dist2, far[root[i]] = i;
    }
    // Piece sign: 1 inside, 0 outside, -1 unclear (every voxel evaluated).
    signed char pieceSign[512];
    for (int r = 0; r < 512; ++r) {
      if (root[r] != r) continue;
      const int a = best[r], b = far[r];
      w[a] = winding(coordOf(a));
      if (b != a) w[b] = winding(coordOf(b));
      const bool clear = !nearRim && std::abs(w[a] - 0.5) > kClearBand && std::abs(w[b] - 0.5) > kClearBand &&
                         (w[a] >= 0.5) == (w[b] >= 0.5);
      pieceSign[r] = static_cast<signed char>(clear ? (w[a] >= 0.5 ? 1 : 0) : -1);
    }
    std::size_t inside = 0;
    for (int i = 0; i < 512; ++i) {
      bool in;
      if (pieceSign[root[i]] >= 0) {
        in = pieceSign[root[i]] == 1;
      } else {
        if (w[i] < 0) w[i] = winding(coordOf(i));
        in = w[i] >= 0.5;
      }
      value[i] = in ? -d[i] : d[i];
      inside += in;
    }
    // Unclear pieces keep their evaluated w: where it crosses 0.5 without
    // the surface, that is a cap.
    bool active[512];
    for (int i = 0; i < 512; ++i) active[i] = in.isValueOn(openvdb::Index(i));
    double before[512];
    std::copy(value, value + 512, before);
    if (placeCaps(d, w, value)) {
      std::size_t moved = 0;
      for (int i = 0; i < 512; ++i)
        if (value[i] != before[i]) active[i] = true, ++moved;
      counts_.capVoxels.fetch_add(moved, std::memory_order_relaxed);
    }
    counts_.insideVoxels.fetch_add(inside, std::memory_order_relaxed);
    auto out = std::make_unique<Leaf>(in.origin(), background_);
    for (int i = 0; i < 512; ++i) {
      const float v = float(value[i] * voxel_);
      if (active[i])
        out->setValueOn(openvdb::Index(i), v);
      else
        out->setValueOff(openvdb::Index(i), v);
    }
    return out;
  }

  struct RegionOutput {
    std::vector<std::unique_ptr<Leaf>> leaves;
    std::vector<std::pair<Coord, int>> tiles;  // inside tiles: origin, level (1: 8^3, 2: 128^3)
  };

  // A block of 8^3 voxels away from the band where w may cross 0.5: every
  // voxel evaluated, the crossing placed.
  void capBlock(const Coord& o, RegionOutput& out) const {
    double d[512], w[512], value[512];
    std::size_t inside = 0;
    for (int i = 0; i < 512; ++i) {
      d[i] = backgroundVoxels_;
      w[i] = winding(o + Coord(i >> 6, (i >> 3) & 7, i & 7));
      value[i] = w[i] >= 0.5 ? -d[i] : d[i];
      inside += w[i] >= 0.5;
    }
    double before[512];
    std::copy(value, value + 512, before);
    const bool moved = placeCaps(d, w, value);
    if (!moved && inside == 0) return;
    if (!moved && inside == 512) {
      out.tiles.emplace_back(o, 1);
      return;
    }
    auto leaf = std::make_unique<Leaf>(o, background_);
    std::size_t caps = 0;
    for (int i = 0; i < 512; ++i) {
      const float v = float(value[i] * voxel_);
      if (value[i] != before[i])
        leaf->setValueOn(openvdb::Index(i), v), ++caps;
      else
        leaf->setValueOff(openvdb::Index(i), v);
    }
    counts_.capVoxels.fetch_add(caps, std::memory_order_relaxed);
    counts_.insideVoxels.fetch_add(inside, std::memory_order_relaxed);
    out.leaves.push_back(std::move(leaf));
  }

  bool hasBand(const Coord& o, int s) const {
    if (s == kRegion)
      return band_.tree().probeConstNode<openvdb::FloatTree::RootNodeType::ChildNodeType::ChildNodeType>(o) != nullptr;
    for (int x = 0; x < s; x += 8)
      for (int y = 0; y < s; y += 8)
        for (int z = 0; z < s; z += 8)
          if (band_.tree().probeConstLeaf(o + Coord(x, y, z))) return true;
    return false;
  }

  void fillInside(const Coord& o, int s, RegionOutput& out) const {
    if (s == kRegion) {
      out.tiles.emplace_back(o, 2);
      return;
    }
    for (int x = 0; x < s; x += 8)
      for (int y = 0; y < s; y += 8)
        for (int z = 0; z < s; z += 8) out.tiles.emplace_back(o + Coord(x, y, z), 1);
  }

  // Regions of side s (a power of two, 8..128) at o.
  void region(const Coord& o, int s, RegionOutput& out) const {
    if (!hasBand(o, s)) {
      const Coord samples[9] = {o,
                                o + Coord(s - 1, 0, 0),
                                o + Coord(0, s - 1, 0),
                                o + Coord(0, 0, s - 1),
                                o + Coord(s - 1, s - 1, 0),
                                o + Coord(s - 1, 0, s - 1),
                                o + Coord(0, s - 1, s - 1),
                                o + Coord(s - 1, s - 1, s - 1),
                                o + Coord(s / 2, s / 2, s / 2)};
      bool clear = true, anyIn = false, anyOut = false;
      for (const Coord& c : samples) {
        const double w = winding(c);
        clear = clear && std::abs(w - 0.5) > kClearRegion;
        (w >= 0.5 ? anyIn : anyOut) = true;
      }
      if (clear && !(anyIn && anyOut)) {
        if (anyIn) fillInside(o, s, out);
        return;
      }
      if (s == 8) {
        capBlock(o, out);
        return;
      }
    } else if (s == 8) {
      return;  // a band leaf: signed on its own
    }
    const int h = s / 2;
    for (int k = 0; k < 8; ++k) region(o + Coord((k & 4) ? h : 0, (k & 2) ? h : 0, (k & 1) ? h : 0), h, out);
  }

  // Islands: where the cap meets the rim of a hole, |w| takes every value
  // within a voxel of the rim, and a lattice point or two can land on the
  // far side of 0.5 from all their neighbours: a speck in the decoded mesh.
  // A component of one sign smaller than kIsland points whose |w| are all
  // near 0.5 takes its neighbours' sign (a genuine thin feature has w far
  // from 0.5 and stays). Returns the points to flip.
  std::vector<Coord> islands(const openvdb::FloatGrid& grid) const {
    std::vector<const Leaf*> leaves;
    grid.tree().getNodes(leaves);
    std::vector<std::vector<Coord>> found(leaves.size());
    const Coord step[6] = {Coord(1, 0, 0),  Coord(-1, 0, 0), Coord(0, 1, 0),
                           Coord(0, -1, 0), Coord(0, 0, 1),  Coord(0, 0, -1)};
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, leaves.size(), 16),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        openvdb::FloatGrid::ConstAccessor acc = grid.getConstAccessor();
                        std::vector<Coord> component;
                        for (std::size_t l = r.begin(); l != r.end(); ++l)
                          for (openvdb::Index i = 0; i < Leaf::SIZE; ++i) {
                            const Coord v = leaves[l]->offsetToGlobalCoord(i);
                            const bool in = leaves[l]->getValue(i) < 0;
                            int same = 0;
                            for (const Coord& d : step) same += (acc.getValue(v + d) < 0) == in;
                            if (same > 1) continue;  // islands start at a point with at most one neighbour of its sign
                            component.assign(1, v);
                            bool closed = true;
                            for (std::size_t k = 0; k < component.size() && closed; ++k)
                              for (const Coord& d : step) {
                                const Coord n = component[k] + d;
                                if ((acc.getValue(n) < 0) != in ||
                                    std::find(component.begin(), component.end(), n) != component.end())
                                  continue;
                                if (component.size() + 1 >= std::size_t(kIsland)) {
                                  closed = false;
                                  break;
                                }
                                component.push_back(n);
                              }
                            if (!closed) continue;
                            // Found once: from its smallest point.
                            if (*std::min_element(component.begin(), component.end()) != v) continue;
                            bool noise = true;
                            for (const Coord& c : component) noise = noise && std::abs(winding(c) - 0.5) < kClearBand;
                            if (noise) found[l].insert(found[l].end(), component.begin(), component.end());
                          }
                      });
    std::vector<Coord> all;
    for (auto& f : found) all.insert(all.end(), f.begin(), f.end());
    return all;
  }

 private:
  const openvdb::FloatGrid& band_;
  const W& w_;
  Counts& counts_;
  double voxel_;
  float background_;
  double backgroundVoxels_;
  std::size_t budget_;
  double beta_ = 2.0;
};

int floorTo(int v, int step) { return int(std::floor(double(v) / step)) * step; }

template <class W>
openvdb::FloatGrid::Ptr signBy(const openvdb::FloatGrid& band, const W& winding,
                               const std::vector<std::array<WindingNumber::Vec3, 2>>& rims, bool everyVoxel,
                               WindingSignStats* stats, std::size_t givenBudget) {
  Counts counts;
  std::size_t bandVoxels = 0;
  for (auto leaf = band.tree().cbeginLeaf(); leaf; ++leaf) bandVoxels += leaf->onVoxelCount();
  // A hundred terms a band voxel at most (the bunny scan at 256 takes 41,
  // the dragon at 1024 24): large triangles that overlap everywhere (a soup
  // of big random faces) would otherwise cost hours.
  const std::size_t budget =
      givenBudget ? givenBudget : std::max<std::size_t>(kMinBudget, kBudgetPerVoxel * bandVoxels);
  // Leaves within the band's half width (and a voxel) of a rim.
  auto key = [](const Coord& c) {
    return (std::uint64_t(std::uint32_t(c.x() >> 3) & 0x1fffff) << 42) |
           (std::uint64_t(std::uint32_t(c.y() >> 3) & 0x1fffff) << 21) |
           std::uint64_t(std::uint32_t(c.z() >> 3) & 0x1fffff);
  };
  std::unordered_set<std::uint64_t> rimLeaves;
  const double reach = band.background() / band.voxelSize()[0] + 1.0;
  for (const auto& e : rims) {
    Coord lo, hi;
    for (int a = 0; a < 3; ++a) {
      lo[a] = int(std::floor(std::min(e[0][a], e[1][a]) - reach)) & ~7;
      hi[a] = int(std::ceil(std::max(e[0][a], e[1][a]) + reach));
    }
    for (int x = lo.x(); x <= hi.x(); x += 8)
      for (int y = lo.y(); y <= hi.y(); y += 8)
        for (int z = lo.z(); z <= hi.z(); z += 8) rimLeaves.insert(key(Coord(x, y, z)));
  }
  const Signer<W> signer(band, winding, counts, budget);
  std::vector<const Leaf*> leaves;
  leaves.reserve(band.tree().leafCount());
  band.tree().getNodes(leaves);
  std::vector<std::unique_ptr<Leaf>> signedLeaves(leaves.size());
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, leaves.size(), 16), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i)
          signedLeaves[i] =
              signer.signBandLeaf(*leaves[i], everyVoxel || rimLeaves.count(key(leaves[i]->origin())) > 0);
      });

  // Everything within one region of the band's box.
  const openvdb::CoordBBox box = band.evalActiveVoxelBoundingBox();
  std::vector<Coord> regions;
  if (!box.empty())
    for (int x = floorTo(box.min().x() - 1, kRegion); x <= box.max().x() + 1; x += kRegion)
      for (int y = floorTo(box.min().y() - 1, kRegion); y <= box.max().y() + 1; y += kRegion)
        for (int z = floorTo(box.min().z() - 1, kRegion); z <= box.max().z() + 1; z += kRegion)
          regions.emplace_back(x, y, z);
  std::vector<typename Signer<W>::RegionOutput> outputs(regions.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, regions.size(), 1),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) signer.region(regions[i], kRegion, outputs[i]);
                    });

  openvdb::FloatGrid::Ptr grid = openvdb::FloatGrid::create(band.background());
  grid->setTransform(band.transform().copy());
  for (auto& leaf : signedLeaves) grid->tree().addLeaf(leaf.release());
  std::size_t tiles = 0;
  for (auto& out : outputs) {
    for (auto& leaf : out.leaves) grid->tree().addLeaf(leaf.release());
    for (const auto& [origin, level] : out.tiles)
      grid->tree().addTile(openvdb::Index(level), origin, -band.background(), false), ++tiles;
  }
  if (counts.overBudget) {
    if (stats) stats->overBudget = true, stats->work = counts.work, stats->bandVoxels = bandVoxels;
    return nullptr;
  }
  const std::vector<Coord> flips = signer.islands(*grid);
  {
    openvdb::FloatGrid::Accessor acc = grid->getAccessor();
    for (const Coord& c : flips) {
      const float v = acc.getValue(c);
      acc.setValueOn(c, v == 0 ? std::nextafter(0.0f, 1.0f) : -v);
      if (v < 0)
        counts.insideVoxels.fetch_sub(1);
      else
        counts.insideVoxels.fetch_add(1);
    }
  }
  if (stats) {
    stats->islandVoxels = flips.size();
    stats->work = counts.work;
    stats->queries = counts.queries;
    stats->bandVoxels = bandVoxels;
    stats->insideVoxels = counts.insideVoxels;
    stats->insideTiles = tiles;
    stats->capVoxels = counts.capVoxels;
  }
  return grid;
}

}  // namespace

openvdb::FloatGrid::Ptr signByWindingNumber(const openvdb::FloatGrid& band, const WindingNumber& winding,
                                            const std::vector<std::array<WindingNumber::Vec3, 2>>& rims,
                                            WindingSignStats* stats, std::size_t budget) {
  return signBy(band, winding, rims, false, stats, budget);
}

openvdb::FloatGrid::Ptr signByPointWinding(const openvdb::FloatGrid& band, const PointWinding& winding,
                                           WindingSignStats* stats, std::size_t budget) {
  return signBy(band, winding, {}, true, stats, budget);
}

openvdb::FloatGrid::Ptr shellFromUnsigned(const openvdb::FloatGrid& band, double halfWidthVoxels) {
  openvdb::FloatGrid::Ptr grid = band.deepCopy();
  const float shift = float(halfWidthVoxels * band.voxelSize()[0]);
  for (auto leaf = grid->tree().beginLeaf(); leaf; ++leaf)
    for (auto v = leaf->beginValueOn(); v; ++v) v.setValue(*v - shift);
  return grid;
}

}  // namespace isoz::input
