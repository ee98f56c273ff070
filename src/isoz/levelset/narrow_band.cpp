#include "isoz/levelset/narrow_band.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "isoz/core/octree/cell_key.h"
#include "isoz/core/util/radix_sort.h"
#include "isoz/levelset/empty_cone.h"
#include "isoz/levelset/region_scan.h"

namespace isoz::levelset {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
// Block coordinates are biased into 21 bits each for the block key.
constexpr std::int64_t kBias = std::int64_t(1) << 20;
// Index coordinates this far out would not fit the key; OpenVDB's path takes them.
constexpr double kMaxCoordinate = double(std::int64_t(1) << 22);

struct V3 {
  double x, y, z;
};
V3 operator-(const V3& a, const V3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 operator*(const V3& a, double s) { return {a.x * s, a.y * s, a.z * s}; }
double dot(const V3& a, const V3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

// Squared distance from p to the point `from` - t `along` of an edge, with
// t = num / den (0 when the edge is degenerate).
inline double edgeDistanceSquared(const V3& from, const V3& along, double num, double den) {
  const V3 q = from - along * (den > 0 ? num / den : 0);
  return dot(q, q);
}

// Squared distance from p to the triangle abc (Ericson, Real-Time Collision
// Detection 5.1.5: the Voronoi region of p's closest feature), with the
// divisions guarded for degenerate triangles.
inline __attribute__((always_inline)) double distanceSquared(const V3& p, const V3& a, const V3& b, const V3& c) {
  const V3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return dot(ap, ap);
  const V3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return dot(bp, bp);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return edgeDistanceSquared(ap, ab, d1, d1 - d3);
  const V3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return dot(cp, cp);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return edgeDistanceSquared(ap, ac, d2, d2 - d6);
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return edgeDistanceSquared(bp, c - b, d4 - d3, (d4 - d3) + (d5 - d6));
  const double sum = va + vb + vc;
  if (!(sum > 0)) return std::min({dot(ap, ap), dot(bp, bp), dot(cp, cp)});
  const double v = vb / sum, w = vc / sum;
  const V3 q = ap - ab * v - ac * w;
  return dot(q, q);
}

// Block keys are Morton codes of the biased block coordinates: sorted, the
// blocks follow the surface as the decoded mesh does (its vertices are in
// Morton order), so filling them reads the mesh nearly in order.
std::uint64_t blockKey(std::int64_t bx, std::int64_t by, std::int64_t bz) {
  return spreadBits3(std::uint64_t(bx + kBias)) | (spreadBits3(std::uint64_t(by + kBias)) << 1) |
         (spreadBits3(std::uint64_t(bz + kBias)) << 2);
}

std::uint64_t compactBits3(std::uint64_t v) {
  v &= 0x1249249249249249ull;
  v = (v | (v >> 2)) & 0x10c30c30c30c30c3ull;
  v = (v | (v >> 4)) & 0x100f00f00f00f00full;
  v = (v | (v >> 8)) & 0x1f0000ff0000ffull;
  v = (v | (v >> 16)) & 0x1f00000000ffffull;
  v = (v | (v >> 32)) & 0x1fffffull;
  return v;
}

// The block coordinates of a key.
std::array<std::int64_t, 3> blockCoords(std::uint64_t key) {
  return {std::int64_t(compactBits3(key)) - kBias, std::int64_t(compactBits3(key >> 1)) - kBias,
          std::int64_t(compactBits3(key >> 2)) - kBias};
}

// 48 bytes, kept in bucket order: a block's triangles are read one after
// the other.
struct Triangle {
  std::array<float, 3> a, b, c;
  std::array<float, 3> n;  // unit normal (zero when degenerate): |n . (p - a)| bounds the distance from below
  V3 A() const { return {a[0], a[1], a[2]}; }
  V3 B() const { return {b[0], b[1], b[2]}; }
  V3 C() const { return {c[0], c[1], c[2]}; }
  V3 lo() const { return {std::min({a[0], b[0], c[0]}), std::min({a[1], b[1], c[1]}), std::min({a[2], b[2], c[2]})}; }
  V3 hi() const { return {std::max({a[0], b[0], c[0]}), std::max({a[1], b[1], c[1]}), std::max({a[2], b[2], c[2]})}; }
};

// The place of each of a sorted list of distinct block keys, by hashing:
// the band's set-up looks up every triangle's centre block and every
// block's 27 neighbours (a binary search each was 2% of the process).
class KeyIndex {
 public:
  explicit KeyIndex(const std::vector<std::uint64_t>& keys) {
    std::size_t capacity = 16;
    while (capacity < 2 * keys.size()) capacity *= 2;
    shift_ = 64;
    for (std::size_t c = capacity; c > 1; c >>= 1) --shift_;
    slots_.assign(capacity, Slot{kEmpty, 0});
    for (std::size_t i = 0; i < keys.size(); ++i) {
      std::size_t s = slot(keys[i]);
      while (slots_[s].key != kEmpty) s = (s + 1) & (capacity - 1);
      slots_[s] = Slot{keys[i], std::int32_t(i)};
    }
  }
  // The key's place in the list, or -1.
  std::int32_t find(std::uint64_t key) const {
    for (std::size_t s = slot(key);; s = (s + 1) & (slots_.size() - 1)) {
      if (slots_[s].key == key) return slots_[s].index;
      if (slots_[s].key == kEmpty) return -1;
    }
  }

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t(0);  // no block key (they have 63 bits)
  struct Slot {
    std::uint64_t key;
    std::int32_t index;
  };
  std::size_t slot(std::uint64_t key) const { return std::size_t((key * 0x9E3779B97F4A7C15ull) >> shift_); }
  std::vector<Slot> slots_;
  int shift_ = 64;
};

class BandBuilder {
 public:
  BandBuilder(const std::vector<std::array<float, 3>>& points, const std::vector<std::array<std::uint32_t, 3>>& tris,
              float halfWidth, bool sides)
      : points_(points), tris_(tris), halfWidth_(halfWidth), sides_(sides) {}

  // Checks the triangles and finds each one's centre block. False when a
  // triangle is too large or too far out for this method. (Only the box:
  // the normal is made once, in bucket order, by triangleOf.)
  bool prepare(float maxExtent) {
    centre_.resize(tris_.size());
    for (std::size_t t = 0; t < tris_.size(); ++t) {
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t i = tris_[t][std::size_t(k)];
        if (i >= points_.size()) throw std::invalid_argument("a triangle refers to a vertex that does not exist");
        const std::array<float, 3>& p = points_[i];
        if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
          throw std::invalid_argument("a vertex has a non-finite coordinate");
      }
      V3 lo, hi;
      boxOf(t, lo, hi);
      const V3 e = hi - lo;
      if (std::max({e.x, e.y, e.z}) > maxExtent) return false;
      if (std::max({std::fabs(lo.x), std::fabs(lo.y), std::fabs(lo.z), std::fabs(hi.x), std::fabs(hi.y),
                    std::fabs(hi.z)}) > kMaxCoordinate)
        return false;
      centre_[t] = centreKey(lo, hi);
    }
    return true;
  }

  // Input triangle t's box, as Triangle::lo() and hi() give it.
  void boxOf(std::size_t t, V3& lo, V3& hi) const {
    const std::array<float, 3>&a = points_[tris_[t][0]], &b = points_[tris_[t][1]], &c = points_[tris_[t][2]];
    lo = {std::min({a[0], b[0], c[0]}), std::min({a[1], b[1], c[1]}), std::min({a[2], b[2], c[2]})};
    hi = {std::max({a[0], b[0], c[0]}), std::max({a[1], b[1], c[1]}), std::max({a[2], b[2], c[2]})};
  }

  Triangle triangleOf(std::size_t t) const {
    Triangle T;
    T.a = points_[tris_[t][0]], T.b = points_[tris_[t][1]], T.c = points_[tris_[t][2]];
    const V3 u = T.B() - T.A(), v = T.C() - T.A();
    const V3 cr{u.y * v.z - u.z * v.y, u.z * v.x - u.x * v.z, u.x * v.y - u.y * v.x};
    const double len = std::sqrt(dot(cr, cr));
    const V3 n = len > 1e-12 ? cr * (1.0 / len) : V3{0, 0, 0};
    T.n = {float(n.x), float(n.y), float(n.z)};
    return T;
  }

  NarrowBand build() {
    bucket();
    const std::size_t n = keys_.size();
    dist_.resize(n * NarrowBand::kBlockPoints);
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, dist_.size(), 1 << 16), [&](const tbb::blocked_range<std::size_t>& r) {
          std::fill(dist_.begin() + std::ptrdiff_t(r.begin()), dist_.begin() + std::ptrdiff_t(r.end()), kInf);
        });
    if (sides_) {
      behind_.resize(dist_.size());
      std::fill(behind_.begin(), behind_.end(), std::uint8_t(0));
    }
    scanPhases();
    NarrowBand out;
    out.blockOrigins.resize(n);
    for (std::size_t b = 0; b < n; ++b) {
      std::int64_t o[3];
      blockOrigin(b, o);
      out.blockOrigins[b] = {std::int32_t(o[0]), std::int32_t(o[1]), std::int32_t(o[2])};
    }
    out.distance = std::move(dist_);
    out.behind = std::move(behind_);
    return out;
  }

 private:
  // The lattice points of a triangle's box grown by `grow` voxels.
  static void pointRange(const Triangle& T, double grow, std::int64_t lo[3], std::int64_t hi[3]) {
    const V3 L = T.lo(), H = T.hi();
    const double l[3] = {L.x, L.y, L.z}, h[3] = {H.x, H.y, H.z};
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::int64_t(std::ceil(l[a] - grow));
      hi[a] = std::int64_t(std::floor(h[a] + grow));
    }
  }

  // The blocks a triangle's box grown by halfWidth meets.
  void blockRange(const Triangle& T, std::int64_t lo[3], std::int64_t hi[3]) const {
    pointRange(T, halfWidth_, lo, hi);
    for (int a = 0; a < 3; ++a) lo[a] >>= 3, hi[a] >>= 3;
  }

  // The block of each triangle's box centre (a triangle at most maxExtent
  // wide then reaches, within halfWidth, only that block's 26 neighbours:
  // halfWidth + maxExtent / 2 <= 8).
  static std::uint64_t centreKey(const V3& L, const V3& H) {
    return blockKey(std::int64_t(std::floor(0.5 * (L.x + H.x))) >> 3, std::int64_t(std::floor(0.5 * (L.y + H.y))) >> 3,
                    std::int64_t(std::floor(0.5 * (L.z + H.z))) >> 3);
  }

  // The bits x + 3 y + 9 z of the box [lo, hi] of {0, 1, 2}^3: each axis's
  // range as 3 bits, spread to the y and z strides and multiplied (the
  // products' bits are distinct, so nothing carries), not a bit a point.
  static std::uint32_t boxMask(const int lo[3], const int hi[3]) {
    if (lo[0] > hi[0] || lo[1] > hi[1] || lo[2] > hi[2]) return 0;
    std::uint32_t axis[3];
    for (int a = 0; a < 3; ++a) axis[a] = (std::uint32_t(2) << hi[a]) - (std::uint32_t(1) << lo[a]);
    const std::uint32_t ys = (axis[1] & 1) | (axis[1] & 2) << 2 | (axis[1] & 4) << 4;
    const std::uint32_t zs = (axis[2] & 1) | (axis[2] & 2) << 8 | (axis[2] & 4) << 16;
    return axis[0] * ys * zs;
  }

  // keys_: the blocks where points closer than halfWidth lie, sorted;
  // bucketStart_: the triangles centred in each; neighbours_: each
  // block's 27 neighbours' indices (-1: none).
  void bucket() {
    const std::size_t nt = tris_.size();
    std::vector<std::uint64_t> centres = centre_;
    radixSort(centres, 63);
    centres.erase(std::unique(centres.begin(), centres.end()), centres.end());
    // Counting sort of the triangles by centre block.
    std::vector<std::uint32_t> block(nt);
    {
      const KeyIndex centreIndex(centres);
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nt, 65536), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t t = r.begin(); t != r.end(); ++t) block[t] = std::uint32_t(centreIndex.find(centre_[t]));
      });
    }
    std::vector<std::size_t> start(centres.size() + 1, 0);
    for (std::uint32_t b : block) ++start[b + 1];
    for (std::size_t b = 0; b < centres.size(); ++b) start[b + 1] += start[b];
    std::vector<std::uint32_t> sorted(nt);
    {
      std::vector<std::size_t> fill(start.begin(), start.end() - 1);
      for (std::size_t t = 0; t < nt; ++t) sorted[fill[block[t]]++] = std::uint32_t(t);
    }
    block = std::vector<std::uint32_t>();
    centre_ = std::vector<std::uint64_t>();
    // The triangles in bucket order (each made once, its normal with it);
    // from here on a triangle's id is its place.
    tri_.resize(nt);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nt, 65536), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) tri_[i] = triangleOf(sorted[i]);
    });
    // Every block a point closer than halfWidth can lie in: those that a
    // triangle's box grown by halfWidth meets, all among its centre block's
    // 27 (halfWidth + maxExtent / 2 <= 8), gathered per centre block as a
    // 27-bit mask. (The union of the boxes, not the box of the union: a
    // third of the blocks that box held had no band point.)
    std::vector<std::uint64_t> all;
    all.reserve(centres.size() * 8);
    for (std::size_t c = 0; c < centres.size(); ++c) {
      const std::array<std::int64_t, 3> cc = blockCoords(centres[c]);
      std::uint32_t mask = 0;
      for (std::size_t i = start[c]; i < start[c + 1]; ++i) {
        std::int64_t l[3], h[3];
        blockRange(tri_[i], l, h);
        int lo[3], hi[3];
        for (int a = 0; a < 3; ++a) {
          lo[a] = int(std::max<std::int64_t>(l[a] - cc[std::size_t(a)], -1)) + 1;
          hi[a] = int(std::min<std::int64_t>(h[a] - cc[std::size_t(a)], 1)) + 1;
        }
        mask |= boxMask(lo, hi);
      }
      for (int j = 0; j < 27; ++j)
        if (mask >> j & 1) all.push_back(blockKey(cc[0] + j % 3 - 1, cc[1] + j / 3 % 3 - 1, cc[2] + j / 9 - 1));
    }
    radixSort(all, 63);
    all.erase(std::unique(all.begin(), all.end()), all.end());
    keys_ = std::move(all);
    // The buckets, re-indexed to keys_ (which holds every centre block; both are sorted).
    bucketStart_.assign(keys_.size() + 1, 0);
    for (std::size_t c = 0, b = 0; c < centres.size(); ++c) {
      while (keys_[b] != centres[c]) ++b;
      bucketStart_[b + 1] = start[c + 1] - start[c];
    }
    for (std::size_t b = 0; b < keys_.size(); ++b) bucketStart_[b + 1] += bucketStart_[b];
    // Each vertex's triangles (bucket ids, increasing): an edge's triangles and a vertex's edges, and the lowest
    // of them, which scans the edge's or vertex's region.
    ringStart_.assign(points_.size() + 1, 0);
    for (const std::array<std::uint32_t, 3>& t : tris_)
      for (std::uint32_t v : t) ++ringStart_[v + 1];
    for (std::size_t v = 0; v < points_.size(); ++v) ringStart_[v + 1] += ringStart_[v];
    ring_.resize(3 * nt);
    triVerts_.resize(nt);
    {
      std::vector<std::uint32_t> fill(ringStart_.begin(), ringStart_.end() - 1);
      for (std::size_t i = 0; i < nt; ++i) {
        triVerts_[i] = tris_[sorted[i]];
        for (std::uint32_t v : triVerts_[i]) ring_[fill[v]++] = std::uint32_t(i);
      }
    }
    const std::size_t n = keys_.size();
    const KeyIndex blockIndex(keys_);
    neighbours_.resize(n * 27);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1024), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t b = r.begin(); b != r.end(); ++b) {
        const std::array<std::int64_t, 3> c = blockCoords(keys_[b]);
        int i = 0;
        for (int dz = -1; dz <= 1; ++dz)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx)
              neighbours_[b * 27 + std::size_t(i++)] = blockIndex.find(blockKey(c[0] + dx, c[1] + dy, c[2] + dz));
      }
    });
  }

  void blockOrigin(std::size_t b, std::int64_t o[3]) const {
    const std::uint64_t k = keys_[b];
    const std::array<std::int64_t, 3> c = blockCoords(k);
    o[0] = c[0] * 8, o[1] = c[1] * 8, o[2] = c[2] * 8;
  }

  // Every feature's region, from the triangles centred in each block: a
  // triangle centred in block b writes only b and its neighbours. The blocks
  // are taken by super-blocks of 4^3 (a run of keys_, which are Morton
  // codes), one super-block's blocks in order on one thread, in 8 phases by
  // the super-block coordinates' parities: two super-blocks of one phase are
  // at least one super-block apart, farther than a block's neighbours reach.
  // Each value is a minimum, so the result does not depend on the order or
  // the thread count. (Phases of single blocks by coordinates mod 3 made 27
  // strided sweeps of the triangles and distances, and the ring look-ups of
  // the edges and vertices waited on memory.)
  void scanPhases() {
    for (const std::vector<std::pair<std::uint32_t, std::uint32_t>>& runs : superBlockPhases())
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, runs.size(), 1),
                        [&](const tbb::blocked_range<std::size_t>& r) {
                          for (std::size_t i = r.begin(); i != r.end(); ++i)
                            for (std::uint32_t b = runs[i].first; b < runs[i].second; ++b) scanFrom(b);
                        });
  }

  static constexpr int kSuperBits = 2;  // a super-block is 2^kSuperBits blocks a side
  static_assert(kSuperBits >= 1, "same-phase super-blocks must be a block's reach apart");

  // Each super-block's blocks [first, second) in keys_, by the phase of its
  // coordinates' parities.
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> superBlockPhases() const {
    std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> phase(8);
    for (std::size_t b = 0; b < keys_.size();) {
      const std::uint64_t super = keys_[b] >> (3 * kSuperBits);
      std::size_t e = b + 1;
      while (e < keys_.size() && (keys_[e] >> (3 * kSuperBits)) == super) ++e;
      // The biased block coordinates' super-block parities (kBias is a multiple of 2^(kSuperBits + 1)).
      const std::uint64_t p = compactBits3(super) & 1, q = compactBits3(super >> 1) & 1,
                          r = compactBits3(super >> 2) & 1;
      phase[std::size_t(p + 2 * q + 4 * r)].emplace_back(std::uint32_t(b), std::uint32_t(e));
      b = e;
    }
    return phase;
  }

  V3 vertex(std::uint32_t v) const { return {points_[v][0], points_[v][1], points_[v][2]}; }

  // Keeps d at the lattice point (x, y, z) when nearer than what it has and
  // than halfWidth; the point lies in block b or one of its neighbours.
  // With sides, `behind` takes the side of the feature whose distance the point keeps.
  struct Writer {
    float* dist;
    const std::int32_t* neighbours;  // block b's 27
    std::int64_t bx, by, bz;         // block b's block coordinates
    std::uint8_t* behind;            // null without sides
    void keep(std::int64_t x, std::int64_t y, std::int64_t z, float d, bool back = false) const {
      const int jx = int((x >> 3) - bx) + 1, jy = int((y >> 3) - by) + 1, jz = int((z >> 3) - bz) + 1;
      if (unsigned(jx) > 2u || unsigned(jy) > 2u || unsigned(jz) > 2u)
        return;  // beyond the neighbours: cannot be within halfWidth
      const std::int32_t nb = neighbours[jx + 3 * jy + 9 * jz];
      if (nb < 0) return;
      const std::size_t at =
          std::size_t(nb) * NarrowBand::kBlockPoints + std::size_t((x & 7) + 8 * (y & 7) + 64 * (z & 7));
      float& have = dist[at];
      if (!behind) {
        have = std::min(have, d);
      } else if (d < have) {
        have = d, behind[at] = back;
      }
    }
  };

  // The lattice points of the box [l, h] grown by `grow`, clipped to
  // [clipLo, clipHi] when given.
  static void latticeBox(const V3& l, const V3& h, double grow, std::int64_t lo[3], std::int64_t hi[3]) {
    const double L[3] = {l.x, l.y, l.z}, H[3] = {h.x, h.y, h.z};
    for (int a = 0; a < 3; ++a) {
      lo[a] = ceilToInt(L[a] - grow - 1e-6);
      hi[a] = floorToInt(H[a] + grow + 1e-6);
    }
  }
  static void clipBox(std::int64_t lo[3], std::int64_t hi[3], const std::int64_t clipLo[3],
                      const std::int64_t clipHi[3]) {
    for (int a = 0; a < 3; ++a) lo[a] = std::max(lo[a], clipLo[a]), hi[a] = std::min(hi[a], clipHi[a]);
  }
  static V3 cross(const V3& a, const V3& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
  }
  static V3 unit(const V3& a) {
    const double l = std::sqrt(dot(a, a));
    return l > 0 ? a * (1.0 / l) : V3{0, 0, 0};
  }
  static V3 add(const V3& a, const V3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
  static HalfSpace halfSpace(const V3& g, double c) { return {{g.x, g.y, g.z}, c}; }

  // A point's nearest point on the piece is inside a triangle, inside an
  // edge or at a vertex, and lies in that feature's region: the triangle's
  // prism (its projection inside the triangle), the edge's wedge (beyond
  // every triangle at the edge, between their normals) or the vertex's cone
  // (opposite every edge from it). Each triangle scans its own prism and
  // the edges and vertices it is the lowest-numbered triangle of, computing
  // the feature's distance at the points of its region within halfWidth:
  // the least of these is each point's exact distance. On a smooth surface
  // the wedges and cones are thin, so a band point is visited about once.
  void scanFrom(std::size_t b) {
    const std::array<std::int64_t, 3> bc = blockCoords(keys_[b]);
    const Writer out{dist_.data(), &neighbours_[b * 27], bc[0], bc[1], bc[2], sides_ ? behind_.data() : nullptr};
    for (std::size_t i = bucketStart_[b]; i < bucketStart_[b + 1]; ++i) {
      const std::uint32_t t = std::uint32_t(i);
      scanFace(t, out);
      for (int k = 0; k < 3; ++k) scanEdge(t, k, out);
      for (int k = 0; k < 3; ++k) scanVertex(t, k, out);
    }
  }

  void scanFace(std::uint32_t t, const Writer& out) const {
    const Triangle& T = tri_[t];
    const V3 A = T.A(), B = T.B(), C = T.C(), N{T.n[0], T.n[1], T.n[2]};
    if (dot(N, N) == 0) return;  // degenerate: its edges and vertices cover it
    const double w = halfWidth_;
    HalfSpace h[5];
    const V3 v[3] = {A, B, C};
    for (int k = 0; k < 3; ++k) {
      const V3 from = v[k], e = v[(k + 1) % 3] - from;
      V3 m = unit(cross(e, N));  // in the plane, across the edge
      if (dot(m, v[(k + 2) % 3] - from) > 0) m = m * -1.0;
      h[k] = halfSpace(m, dot(m, from - A));  // not beyond this edge
    }
    h[3] = halfSpace(N, w), h[4] = halfSpace(N * -1.0, w);
    const V3 reach{w * std::fabs(N.x), w * std::fabs(N.y), w * std::fabs(N.z)};
    std::int64_t lo[3], hi[3];
    latticeBox(T.lo() - reach, add(T.hi(), reach), 0.0, lo, hi);
    const double origin[3] = {A.x, A.y, A.z};
    const float wf = halfWidth_;
    scanRegion(origin, h, 5, lo, hi, [&](std::int64_t x, std::int64_t y, std::int64_t z) {
      const V3 p{double(x), double(y), double(z)};
      const float d = float(std::sqrt(distanceSquared(p, A, B, C)));
      if (d < wf) out.keep(x, y, z, d, out.behind && dot(N, p - A) < 0);
    });
  }

  // Edge k of triangle t (its vertices k and k + 1), when t is the lowest
  // of the edge's triangles.
  void scanEdge(std::uint32_t t, int k, const Writer& out) const {
    const std::uint32_t va = triVerts_[t][std::size_t(k)], vb = triVerts_[t][std::size_t((k + 1) % 3)];
    if (va == vb) return;
    const V3 A = vertex(va), B = vertex(vb);
    const V3 e = B - A;
    const double len = std::sqrt(dot(e, e));
    if (!(len > 1e-9)) return;  // a point: the vertices' regions cover it
    const V3 u = e * (1.0 / len);
    constexpr int kMaxFaces = 8;
    HalfSpace h[2 + kMaxFaces];
    int n = 0;
    h[n++] = halfSpace(u * -1.0, 0.0), h[n++] = halfSpace(u, len);
    V3 across[kMaxFaces];  // each triangle's direction away from it, across the edge
    int faces = 0;
    bool many = false;
    V3 pseudoNormal{0, 0, 0};  // the sum of the edge's triangles' normals (NarrowBand::behind)
    V3 normal[kMaxFaces];      // each triangle's unit normal
    for (std::uint32_t r = ringStart_[va]; r < ringStart_[va + 1]; ++r) {
      const std::uint32_t f = ring_[r];
      const std::array<std::uint32_t, 3>& fv = triVerts_[f];
      if (fv[0] != vb && fv[1] != vb && fv[2] != vb) continue;
      if (f < t) return;  // a lower triangle scans this edge
      pseudoNormal = add(pseudoNormal, V3{tri_[f].n[0], tri_[f].n[1], tri_[f].n[2]});
      // The direction into f across the edge is n_f x e, with e the edge's
      // direction in f's winding (va -> vb or vb -> va), for any triangle:
      // no third vertex and no normalisation (n_f and u are unit and
      // perpendicular).
      const std::array<float, 3>& nf = tri_[f].n;
      const V3 N{nf[0], nf[1], nf[2]};
      if (dot(N, N) == 0) continue;  // degenerate: no constraint (a larger region)
      if (faces == kMaxFaces) {
        many = true;
        continue;
      }
      const bool forward = (fv[0] == va && fv[1] == vb) || (fv[1] == va && fv[2] == vb) || (fv[2] == va && fv[0] == vb);
      const V3 into = cross(N, forward ? u : u * -1.0);
      normal[faces] = N;
      across[faces++] = into * -1.0;
      h[n++] = halfSpace(into, 0.0);  // not into f: m . (p - A) >= 0 with m = -into
    }
    const double w = halfWidth_;
    std::int64_t lo[3], hi[3], clipLo[3], clipHi[3];
    const V3 lA{std::min(A.x, B.x), std::min(A.y, B.y), std::min(A.z, B.z)};
    const V3 hA{std::max(A.x, B.x), std::max(A.y, B.y), std::max(A.z, B.z)};
    latticeBox(lA, hA, w, clipLo, clipHi);  // the cylinder's box
    std::copy(clipLo, clipLo + 3, lo), std::copy(clipHi, clipHi + 3, hi);
    if (faces == 2 && !many) {
      // Two triangles: the wedge between their normals, r1 and r2, on the
      // side where the surface bends away; within halfWidth it lies in the
      // kite of A, w r1, w r2 and the tangents' meeting point on the bisector.
      // (u x across = +-normal: the normals are the wedge's rays.)
      V3 r1 = normal[0], r2 = normal[1];
      if (dot(r1, across[1]) < 0) r1 = r1 * -1.0;
      if (dot(r2, across[0]) < 0) r2 = r2 * -1.0;
      const double cosAngle = dot(r1, r2);
      if (cosAngle > 0) {  // narrower than a right angle (else the cylinder's box)
        const V3 bis = unit(add(r1, r2));
        const double far = w / std::sqrt(0.5 * (1 + cosAngle));
        // The box of the kite swept along the edge: the edge's box plus the
        // kite's (a rounded sum is monotone in each term, so this is, to the
        // bit, the box of the eight sums end + corner).
        const V3 q1 = r1 * w, q2 = r2 * w, q3 = bis * far;
        const V3 qLo{std::min({0.0, q1.x, q2.x, q3.x}), std::min({0.0, q1.y, q2.y, q3.y}),
                     std::min({0.0, q1.z, q2.z, q3.z})};
        const V3 qHi{std::max({0.0, q1.x, q2.x, q3.x}), std::max({0.0, q1.y, q2.y, q3.y}),
                     std::max({0.0, q1.z, q2.z, q3.z})};
        latticeBox(add(lA, qLo), add(hA, qHi), 0.0, lo, hi);
        clipBox(lo, hi, clipLo, clipHi);
      }
    }
    const double origin[3] = {A.x, A.y, A.z};
    const float wf = halfWidth_;
    scanRegion(origin, h, n, lo, hi, [&](std::int64_t x, std::int64_t y, std::int64_t z) {
      const V3 ap = V3{double(x), double(y), double(z)} - A;
      const double along = std::min(std::max(dot(ap, u), 0.0), len);
      const V3 q = ap - u * along;
      const float d = float(std::sqrt(dot(q, q)));
      if (d < wf) out.keep(x, y, z, d, out.behind && dot(q, pseudoNormal) < 0);
    });
  }

  // Vertex k of triangle t, when t is the lowest of the vertex's triangles.
  void scanVertex(std::uint32_t t, int k, const Writer& out) const {
    const std::uint32_t v = triVerts_[t][std::size_t(k)];
    if (ring_[ringStart_[v]] != t) return;  // rings are in increasing order: a lower triangle scans it
    const V3 P = vertex(v);
    constexpr int kMaxEdges = 24;
    std::uint32_t other[kMaxEdges];
    HalfSpace h[kMaxEdges];
    V3 dir[kMaxEdges];
    int n = 0;
    bool many = false;
    // Each triangle's two edges at v in its winding (indices into dir; -1:
    // none), for the empty-cone test.
    std::array<int, 2> fan[kMaxEdges];
    int faces = 0;
    bool fanKnown = true;
    for (std::uint32_t r = ringStart_[v]; r < ringStart_[v + 1] && !many; ++r) {
      const std::array<std::uint32_t, 3>& fv = triVerts_[ring_[r]];
      int local[3] = {-1, -1, -1};
      for (int j = 0; j < 3; ++j) {
        const std::uint32_t q = fv[std::size_t(j)];
        if (q == v) continue;
        const int found = int(std::find(other, other + n, q) - other);
        if (found < n) {
          local[j] = found;
          continue;
        }
        const V3 d = vertex(q) - P;
        if (!(dot(d, d) > 1e-18)) continue;  // the same place: no constraint (a larger region)
        if (n == kMaxEdges) {
          many = true;
          break;
        }
        other[n] = q, dir[n] = unit(d), h[n] = halfSpace(dir[n], 0.0);  // not along any edge from v
        local[j] = n++;
      }
      const int at = fv[0] == v ? 0 : fv[1] == v ? 1 : 2;
      if (faces == kMaxEdges) {
        fanKnown = false;
        continue;
      }
      static constexpr int kNext[3] = {1, 2, 0}, kPrev[3] = {2, 0, 1};  // (at + 1) % 3, (at + 2) % 3
      fan[faces++] = {local[kNext[at]], local[kPrev[at]]};
    }
    const double w = halfWidth_;
    // Most cones hold no lattice point (a thin cone or the vertex alone):
    // proved in O(n) and a few points (empty_cone.h), twice the region
    // scan's slack and a little beyond the half width, so that nothing the
    // scan would keep is skipped.
    if (!many && fanKnown && coneHoldsNoLatticePoint(P, dir, n, fan, faces, w + 1e-3, 2 * kRegionSlack)) return;
    std::int64_t lo[3], hi[3], clipLo[3], clipHi[3];
    latticeBox(P, P, w, clipLo, clipHi);  // the ball's box
    std::copy(clipLo, clipLo + 3, lo), std::copy(clipHi, clipHi + 3, hi);
    if (many) n = 0;  // too many edges to bound the cone: the whole ball, every point a candidate
    if (n > 0) {
      // The cone's extreme rays lie where two edges' planes meet.
      V3 sum{0, 0, 0};
      V3 rays[2 * kMaxEdges * (kMaxEdges - 1) / 2];
      int nr = 0;
      bool rank3 = false;
      for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) {
          const V3 c = cross(dir[i], dir[j]);
          const double c2 = dot(c, c);
          if (!(c2 > 1e-18)) continue;
          // The tests of the unit ray r = c / |c|, scaled by |c|: a ray
          // with edges on both sides is no extreme ray, and most pairs of a
          // saddle's edges stop there, before normalising anything.
          const double cl = std::sqrt(c2), tol = 1e-6 * cl;
          double most = -kInf, least = kInf;
          for (int q = 0; q < n; ++q) {
            const double s = dot(dir[q], c);
            most = std::max(most, s), least = std::min(least, s);
            if (most > tol && least < -tol) break;  // neither r nor -r
          }
          rank3 = rank3 || std::max(most, -least) > 1e-9 * cl;
          if (most > tol && least < -tol) continue;
          const V3 r = c * (1.0 / cl);
          if (most <= tol) rays[nr++] = r, sum = add(sum, r);
          if (least >= -tol) rays[nr++] = r * -1.0, sum = sum - r;
        }
      if (nr == 0 && rank3) return;  // the cone is the vertex alone: its neighbours' regions cover it
      const double sl = std::sqrt(dot(sum, sum));
      double cosMax = -1;
      V3 axis{0, 0, 0};
      if (nr > 0 && sl > 1e-6) {
        axis = sum * (1.0 / sl);
        cosMax = 1;
        for (int i = 0; i < nr; ++i) cosMax = std::min(cosMax, dot(rays[i], axis));
      }
      if (cosMax >= 0.5) {
        // Within the circular cone about the axis through its widest ray,
        // cut at w along the axis: the box of P and that disc.
        const double radius = w * std::sqrt(1 - cosMax * cosMax) / cosMax;
        const V3 c = add(P, axis * w);
        const V3 ext{radius * std::sqrt(std::max(0.0, 1 - axis.x * axis.x)),
                     radius * std::sqrt(std::max(0.0, 1 - axis.y * axis.y)),
                     radius * std::sqrt(std::max(0.0, 1 - axis.z * axis.z))};
        const V3 l{std::min(P.x, c.x - ext.x), std::min(P.y, c.y - ext.y), std::min(P.z, c.z - ext.z)};
        const V3 hgh{std::max(P.x, c.x + ext.x), std::max(P.y, c.y + ext.y), std::max(P.z, c.z + ext.z)};
        latticeBox(l, hgh, 0.0, lo, hi);
        clipBox(lo, hi, clipLo, clipHi);
      }
    }
    const V3 pseudoNormal = out.behind ? vertexPseudoNormal(v) : V3{0, 0, 0};
    const double origin[3] = {P.x, P.y, P.z};
    const float wf = halfWidth_;
    scanRegion(origin, h, n, lo, hi, [&](std::int64_t x, std::int64_t y, std::int64_t z) {
      const V3 d = V3{double(x), double(y), double(z)} - P;
      const float dd = float(std::sqrt(dot(d, d)));
      if (dd < wf) out.keep(x, y, z, dd, out.behind && dot(d, pseudoNormal) < 0);
    });
  }

  // The angle-weighted sum of the normals of vertex v's triangles.
  V3 vertexPseudoNormal(std::uint32_t v) const {
    const V3 P = vertex(v);
    V3 sum{0, 0, 0};
    for (std::uint32_t r = ringStart_[v]; r < ringStart_[v + 1]; ++r) {
      const std::uint32_t f = ring_[r];
      const std::array<std::uint32_t, 3>& fv = triVerts_[f];
      const int k = fv[0] == v ? 0 : fv[1] == v ? 1 : 2;
      const V3 a = unit(vertex(fv[std::size_t((k + 1) % 3)]) - P), b = unit(vertex(fv[std::size_t((k + 2) % 3)]) - P);
      const double angle = std::acos(std::max(-1.0, std::min(1.0, dot(a, b))));
      sum = add(sum, V3{tri_[f].n[0], tri_[f].n[1], tri_[f].n[2]} * angle);
    }
    return sum;
  }

  const std::vector<std::array<float, 3>>& points_;
  const std::vector<std::array<std::uint32_t, 3>>& tris_;
  const float halfWidth_;
  const bool sides_;                                    // NarrowBand::behind asked for
  std::vector<std::uint64_t> centre_;                   // per input triangle: its centre block's key (until bucketed)
  NoInitVector<Triangle> tri_;                          // in bucket order
  std::vector<std::array<std::uint32_t, 3>> triVerts_;  // in bucket order: each triangle's vertices
  std::vector<std::uint32_t> ringStart_,
      ring_;  // per vertex: its triangles (bucket ids, increasing) are ring_[ringStart_[v], ringStart_[v + 1])
  std::vector<std::uint64_t> keys_;
  std::vector<std::int32_t> neighbours_;
  std::vector<std::size_t> bucketStart_;  // per block: its triangles are tri_[bucketStart_[b], bucketStart_[b + 1])
  NoInitVector<float> dist_;
  NoInitVector<std::uint8_t> behind_;  // with sides_
};

}  // namespace

std::optional<NarrowBand> narrowBandDistances(const std::vector<std::array<float, 3>>& points,
                                              const std::vector<std::array<std::uint32_t, 3>>& triangles,
                                              float halfWidth, float maxTriangleExtent, bool sides) {
  if (!(halfWidth > 0)) throw std::invalid_argument("the band half width must be positive");
  if (halfWidth + 0.5f * maxTriangleExtent > 8.0f)
    throw std::invalid_argument("narrowBandDistances: halfWidth + maxTriangleExtent / 2 must be at most 8 voxels");
  BandBuilder builder(points, triangles, halfWidth, sides);
  if (!builder.prepare(maxTriangleExtent)) return std::nullopt;
  return builder.build();
}

}  // namespace isoz::levelset
