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

namespace isoz::levelset {
namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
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

// distanceSquared, and where on the triangle the closest point is: bit k
// set for each vertex k of the closest feature (1 vertex, 2 an edge's two,
// 0 the interior).
inline double distanceSquaredFeature(const V3& p, const V3& a, const V3& b, const V3& c, unsigned& feature) {
  const V3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return feature = 1, dot(ap, ap);
  const V3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return feature = 2, dot(bp, bp);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return feature = 3, edgeDistanceSquared(ap, ab, d1, d1 - d3);
  const V3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return feature = 4, dot(cp, cp);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return feature = 5, edgeDistanceSquared(ap, ac, d2, d2 - d6);
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
    return feature = 6, edgeDistanceSquared(bp, c - b, d4 - d3, (d4 - d3) + (d5 - d6));
  const double sum = va + vb + vc;
  if (!(sum > 0)) return feature = 7, std::min({dot(ap, ap), dot(bp, bp), dot(cp, cp)});
  const double v = vb / sum, w = vc / sum;
  const V3 q = ap - ab * v - ac * w;
  return feature = 0, dot(q, q);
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

// 48 bytes, kept in bucket order: step 2 reads the triangles of a block's
// neighbourhood, and with the mesh's order and 144 bytes a triangle its
// loads were a third of the time.
struct Triangle {
  std::array<float, 3> a, b, c;
  std::array<float, 3> n;  // unit normal (zero when degenerate): |n . (p - a)| bounds the distance from below
  V3 A() const { return {a[0], a[1], a[2]}; }
  V3 B() const { return {b[0], b[1], b[2]}; }
  V3 C() const { return {c[0], c[1], c[2]}; }
  V3 lo() const { return {std::min({a[0], b[0], c[0]}), std::min({a[1], b[1], c[1]}), std::min({a[2], b[2], c[2]})}; }
  V3 hi() const { return {std::max({a[0], b[0], c[0]}), std::max({a[1], b[1], c[1]}), std::max({a[2], b[2], c[2]})}; }
};

class BandBuilder {
 public:
  BandBuilder(const std::vector<std::array<float, 3>>& points, const std::vector<std::array<std::uint32_t, 3>>& tris,
              float halfWidth)
      : points_(points), tris_(tris), halfWidth_(halfWidth) {}

  // Checks the triangles and finds each one's centre block. False when a
  // triangle is too large or too far out for this method.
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
      const Triangle T = triangleOf(t);
      const V3 lo = T.lo(), hi = T.hi();
      const V3 e = hi - lo;
      if (std::max({e.x, e.y, e.z}) > maxExtent) return false;
      if (std::max({std::fabs(lo.x), std::fabs(lo.y), std::fabs(lo.z), std::fabs(hi.x), std::fabs(hi.y),
                    std::fabs(hi.z)}) > kMaxCoordinate)
        return false;
      centre_[t] = centreKey(T);
    }
    return true;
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
    nearest_.resize(n * NarrowBand::kBlockPoints);
    layer_.resize(n * NarrowBand::kBlockPoints);
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, dist_.size(), 1 << 16), [&](const tbb::blocked_range<std::size_t>& r) {
          std::fill(dist_.begin() + std::ptrdiff_t(r.begin()), dist_.begin() + std::ptrdiff_t(r.end()), kInf);
          std::fill(nearest_.begin() + std::ptrdiff_t(r.begin()), nearest_.begin() + std::ptrdiff_t(r.end()), kNone);
        });
    exactPasses();
    // Step 2, layer by layer: a point closer than one voxel is settled by
    // step 1 (layer 0); pass r settles the points not yet settled that have
    // a settled neighbour, from those neighbours' nearest triangles. A pass
    // reads only points settled before it and writes only points that were
    // not, so the blocks of a pass run in parallel, in place, with a fixed
    // result, and each point is worked on once.
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, layer_.size(), 1 << 16),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t i = r.begin(); i != r.end(); ++i)
                          layer_[i] = dist_[i] <= 1.0f ? 0 : kUnsettled;
                      });
    const int rounds = int(std::ceil(halfWidth_));
    for (int round = 1; round <= rounds; ++round)
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 8), [&](const tbb::blocked_range<std::size_t>& r) {
        Padded padded;
        for (std::size_t b = r.begin(); b != r.end(); ++b) layerPass(b, padded, std::uint8_t(round));
      });
    NarrowBand out;
    out.blockOrigins.resize(n);
    for (std::size_t b = 0; b < n; ++b) {
      std::int64_t o[3];
      blockOrigin(b, o);
      out.blockOrigins[b] = {std::int32_t(o[0]), std::int32_t(o[1]), std::int32_t(o[2])};
    }
    out.distance = std::move(dist_);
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
  std::uint64_t centreKey(const Triangle& T) const {
    const V3 L = T.lo(), H = T.hi();
    return blockKey(std::int64_t(std::floor(0.5 * (L.x + H.x))) >> 3, std::int64_t(std::floor(0.5 * (L.y + H.y))) >> 3,
                    std::int64_t(std::floor(0.5 * (L.z + H.z))) >> 3);
  }

  // keys_: the blocks where points closer than halfWidth lie, sorted;
  // bucketStart_: the triangles centred in each; neighbours_: each
  // block's 27 neighbours' indices (-1: none).
  void bucket() {
    const std::size_t nt = tris_.size();
    const std::vector<std::uint64_t>& centre = centre_;
    keys_ = centre;
    radixSort(keys_, 63);
    keys_.erase(std::unique(keys_.begin(), keys_.end()), keys_.end());
    // Counting sort of the triangles by centre block.
    std::vector<std::uint32_t> block(nt);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nt, 65536), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t t = r.begin(); t != r.end(); ++t) block[t] = std::uint32_t(blockIndex(centre[t]));
    });
    std::vector<std::size_t> start(keys_.size() + 1, 0);
    for (std::uint32_t b : block) ++start[b + 1];
    for (std::size_t b = 0; b < keys_.size(); ++b) start[b + 1] += start[b];
    std::vector<std::uint32_t> sorted(nt);
    {
      std::vector<std::size_t> fill(start.begin(), start.end() - 1);
      for (std::size_t t = 0; t < nt; ++t) sorted[fill[block[t]]++] = std::uint32_t(t);
    }
    // Every block a point closer than halfWidth can lie in: those that the
    // centre blocks' triangles, boxes grown by halfWidth, meet.
    const std::vector<std::uint64_t> centres = std::move(keys_);
    std::vector<std::uint64_t> all;
    all.reserve(centres.size() * 3);
    for (std::size_t c = 0; c < centres.size(); ++c) {
      std::int64_t lo[3] = {INT64_MAX, INT64_MAX, INT64_MAX}, hi[3] = {INT64_MIN, INT64_MIN, INT64_MIN};
      for (std::size_t i = start[c]; i < start[c + 1]; ++i) {
        std::int64_t l[3], h[3];
        blockRange(triangleOf(sorted[i]), l, h);
        for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], l[a]), hi[a] = std::max(hi[a], h[a]);
      }
      for (std::int64_t z = lo[2]; z <= hi[2]; ++z)
        for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
          for (std::int64_t x = lo[0]; x <= hi[0]; ++x) all.push_back(blockKey(x, y, z));
    }
    radixSort(all, 63);
    all.erase(std::unique(all.begin(), all.end()), all.end());
    keys_ = std::move(all);
    // The buckets, re-indexed to keys_ (which holds every centre block).
    bucketStart_.assign(keys_.size() + 1, 0);
    for (std::size_t c = 0; c < centres.size(); ++c)
      bucketStart_[std::size_t(blockIndex(centres[c])) + 1] = start[c + 1] - start[c];
    for (std::size_t b = 0; b < keys_.size(); ++b) bucketStart_[b + 1] += bucketStart_[b];
    // The triangles in bucket order (centres and keys_ are both sorted, so
    // the buckets follow each other); from here on a triangle's id is its place.
    tri_.resize(nt);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nt, 65536), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) tri_[i] = triangleOf(sorted[i]);
    });
    // Each vertex's triangles (bucket ids), for step 2's walk to the triangles around a closest feature.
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
    centre_ = std::vector<std::uint64_t>();
    const std::size_t n = keys_.size();
    neighbours_.resize(n * 27);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1024), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t b = r.begin(); b != r.end(); ++b) {
        const std::array<std::int64_t, 3> c = blockCoords(keys_[b]);
        int i = 0;
        for (int dz = -1; dz <= 1; ++dz)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx)
              neighbours_[b * 27 + std::size_t(i++)] =
                  std::int32_t(blockIndex(blockKey(c[0] + dx, c[1] + dy, c[2] + dz)));
      }
    });
  }

  // The index of the block with this key, or -1 (keys of blocks that wrap
  // past a coordinate's 21 bits are never in the list).
  std::int64_t blockIndex(std::uint64_t key) const {
    const auto it = std::lower_bound(keys_.begin(), keys_.end(), key);
    return it != keys_.end() && *it == key ? std::int64_t(it - keys_.begin()) : -1;
  }

  void blockOrigin(std::size_t b, std::int64_t o[3]) const {
    const std::uint64_t k = keys_[b];
    const std::array<std::int64_t, 3> c = blockCoords(k);
    o[0] = c[0] * 8, o[1] = c[1] * 8, o[2] = c[2] * 8;
  }

  // Step 1: every triangle at the points of its box grown by one voxel
  // that lie within one voxel of its plane. A triangle centred in block b
  // writes only b and its neighbours, so the blocks are taken in 27 phases
  // by (x, y, z) mod 3 and blocks of one phase are filled in parallel.
  void exactPasses() {
    for (const std::vector<std::uint32_t>& blocks : blockPhases(true))
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks.size(), 8),
                        [&](const tbb::blocked_range<std::size_t>& r) {
                          for (std::size_t i = r.begin(); i != r.end(); ++i) exactFrom(blocks[i]);
                        });
  }

  // The blocks by (x, y, z) mod 3 of their block coordinates (only those
  // with triangles, for step 1).
  std::vector<std::vector<std::uint32_t>> blockPhases(bool withTriangles) const {
    std::vector<std::vector<std::uint32_t>> phase(27);
    for (std::size_t b = 0; b < keys_.size(); ++b) {
      if (withTriangles && bucketStart_[b] == bucketStart_[b + 1]) continue;
      const std::uint64_t k = keys_[b];
      const std::array<std::int64_t, 3> c = blockCoords(k);
      const std::uint64_t x = std::uint64_t(c[0] + kBias), y = std::uint64_t(c[1] + kBias),
                          z = std::uint64_t(c[2] + kBias);
      phase[std::size_t(x % 3 + 3 * (y % 3) + 9 * (z % 3))].push_back(std::uint32_t(b));
    }
    return phase;
  }

  void exactFrom(std::size_t b) {
    const double w = halfWidth_;
    const std::int32_t* nbs = &neighbours_[b * 27];
    std::int64_t o[3];
    blockOrigin(b, o);
    for (std::size_t i = bucketStart_[b]; i < bucketStart_[b + 1]; ++i) {
      const std::uint32_t t = std::uint32_t(i);
      const Triangle& T = tri_[t];
      const V3 A = T.A(), Bv = T.B(), Cv = T.C(), N{T.n[0], T.n[1], T.n[2]};
      std::int64_t lo[3], hi[3];
      pointRange(T, 1.0, lo, hi);
      for (std::int64_t z = lo[2]; z <= hi[2]; ++z)
        for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
          for (std::int64_t x = lo[0]; x <= hi[0]; ++x) {
            const V3 p{double(x), double(y), double(z)};
            const double h = dot(N, p - A);
            if (std::fabs(h) >= 1.0) continue;  // no nearer than one voxel: left to step 2
            // The block of (x, y, z) among b's neighbours (-1, 0 or +1 on each axis).
            const int jx = int((x >> 3) - (o[0] >> 3)) + 1, jy = int((y >> 3) - (o[1] >> 3)) + 1,
                      jz = int((z >> 3) - (o[2] >> 3)) + 1;
            const std::int32_t nb = nbs[jx + 3 * jy + 9 * jz];
            const std::size_t k =
                std::size_t(nb) * NarrowBand::kBlockPoints + std::size_t((x & 7) + 8 * (y & 7) + 64 * (z & 7));
            // The plane's distance bounds the triangle's from below: no better than what the point has.
            const double have = dist_[k];
            if (h * h > have * have) continue;
            const double d = std::sqrt(distanceSquared(p, A, Bv, Cv));
            if (d < w) improve(dist_[k], nearest_[k], float(d), t);
          }
    }
  }

  // Keeps the nearer triangle (the lower index on a tie, so the result does
  // not depend on the order the triangles are tried in).
  static void improve(float& dist, std::uint32_t& near, float d, std::uint32_t t) {
    if (d < dist || (d == dist && t < near)) dist = d, near = t;
  }

  // A block's settled points' nearest triangles and distances with a
  // one-point border from its neighbours: 10^3 points.
  struct Padded {
    std::uint32_t nearest[1000];
    float dist[1000];
  };

  static constexpr std::uint8_t kUnsettled = 255;
  static constexpr unsigned kUnknownFeature = 8;

  // From the nearest triangle found, while the closest point on it is on
  // an edge or a vertex, the triangles around that feature: the point's
  // foot may lie on one of them (its neighbours' nearest triangles are
  // those of their own feet, up to a voxel and a half away along the
  // surface). Improves best (squared) and t; a few steps at most.
  // feature: t's closest feature at p, kUnknownFeature when not computed yet.
  // Triangle u against the nearest so far (best, t, feature): skipped when its
  // plane is already farther; ties go to the lower index, so the result does
  // not depend on the order the candidates come in.
  inline __attribute__((always_inline)) void tryTriangle(const V3& p, std::uint32_t u, double& best, std::uint32_t& t,
                                                         unsigned& feature) const {
    const Triangle& U = tri_[u];
    const V3 A = U.A();
    const double h = U.n[0] * (p.x - A.x) + U.n[1] * (p.y - A.y) + U.n[2] * (p.z - A.z);
    if (h * h > best) return;
    unsigned f;
    const double d2 = distanceSquaredFeature(p, A, U.B(), U.C(), f);
    if (d2 < best || (d2 == best && u < t)) best = d2, t = u, feature = f;
  }

  void walk(const V3& p, std::uint32_t& t, double& best, unsigned feature) const {
    for (int step = 0; step < 4; ++step) {
      if (feature == kUnknownFeature) {
        const Triangle& T = tri_[t];
        distanceSquaredFeature(p, T.A(), T.B(), T.C(), feature);
      }
      if (feature == 0) return;
      const std::uint32_t from = t;
      const unsigned at = feature;  // feature follows the best triangle as it changes
      for (int k = 0; k < 3; ++k) {
        if (!(at & (1u << k))) continue;
        const std::uint32_t v = triVerts_[from][std::size_t(k)];
        for (std::uint32_t i = ringStart_[v]; i < ringStart_[v + 1]; ++i) {
          const std::uint32_t u = ring_[i];
          if (u == from) continue;
          tryTriangle(p, u, best, t, feature);
        }
      }
      if (t == from) return;
    }
  }

  // A point's layer, read while other blocks' threads set theirs (relaxed:
  // a point being settled in this pass reads as unsettled or as this pass,
  // both of which the reader skips).
  std::uint8_t layerOf(std::size_t k) const { return __atomic_load_n(&layer_[k], __ATOMIC_RELAXED); }

  // Step 2's pass `round` in block b: each point not yet settled that has a
  // neighbour settled in the pass before (round - 1; 0 is step 1) tries
  // those neighbours' nearest triangles, nearest bound first. Neighbours
  // settled earlier are left out: they were this point's candidates in an
  // earlier pass already, and none came within halfWidth (or the point
  // would be settled), so they cannot now (same result; on the dragon at
  // 1024, 145 M candidates tried instead of 157 M, for no CPU time that
  // paired runs could tell apart). A neighbour n's triangle is no nearer
  // to the point p than d(n) - |p - n|, so the search stops once that
  // cannot beat the best so far (or halfWidth).
  void layerPass(std::size_t b, Padded& pad, std::uint8_t round) {
    const std::size_t base = b * NarrowBand::kBlockPoints;
    bool open = false;  // any point of the block not settled yet
    for (int k = 0; k < NarrowBand::kBlockPoints && !open; ++k) open = layerOf(base + std::size_t(k)) >= round;
    if (!open) return;
    std::fill(std::begin(pad.nearest), std::end(pad.nearest), kNone);
    std::fill(std::begin(pad.dist), std::end(pad.dist), kInf);
    bool any = false;
    int j = 0;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx, ++j) {
          const std::int32_t nb = neighbours_[b * 27 + std::size_t(j)];
          if (nb < 0) continue;
          const std::size_t src0 = std::size_t(nb) * NarrowBand::kBlockPoints;
          // The neighbour's points inside the padded box (padded = local + 1 + 8 d).
          const int x0 = dx < 0 ? 7 : 0, x1 = dx > 0 ? 0 : 7;
          const int y0 = dy < 0 ? 7 : 0, y1 = dy > 0 ? 0 : 7;
          const int z0 = dz < 0 ? 7 : 0, z1 = dz > 0 ? 0 : 7;
          for (int z = z0; z <= z1; ++z)
            for (int y = y0; y <= y1; ++y)
              for (int x = x0; x <= x1; ++x) {
                const std::size_t src = src0 + std::size_t(x + 8 * y + 64 * z);
                if (layerOf(src) != round - 1) continue;  // only the last pass's points bring new candidates
                const std::size_t dst = std::size_t((x + 1 + 8 * dx) + 10 * (y + 1 + 8 * dy) + 100 * (z + 1 + 8 * dz));
                pad.nearest[dst] = nearest_[src];
                pad.dist[dst] = dist_[src];
                any = true;
              }
        }
    if (!any) return;
    // m: the least settled distance in each point's 3^3 (separable), so a
    // point none of whose neighbours can bring a triangle within halfWidth
    // is skipped after one read (most of a block's points are beyond the band).
    float m[1000];
    {
      float t1[1000], t2[1000];
      for (int i = 0; i < 1000; ++i) {
        const int x = i % 10;
        t1[i] = std::min({pad.dist[i], x > 0 ? pad.dist[i - 1] : kInf, x < 9 ? pad.dist[i + 1] : kInf});
      }
      for (int i = 0; i < 1000; ++i) {
        const int y = (i / 10) % 10;
        t2[i] = std::min({t1[i], y > 0 ? t1[i - 10] : kInf, y < 9 ? t1[i + 10] : kInf});
      }
      for (int i = 0; i < 1000; ++i) {
        const int z = i / 100;
        m[i] = std::min({t2[i], z > 0 ? t2[i - 100] : kInf, z < 9 ? t2[i + 100] : kInf});
      }
    }
    std::int64_t o[3];
    blockOrigin(b, o);
    float* dist = &dist_[base];
    std::uint32_t* out = &nearest_[base];
    static const float kStep[4] = {0.0f, 1.0f, 1.41421356f, 1.73205081f};
    const float w = halfWidth_;
    std::uint32_t cand[27];
    float lower[27];
    for (int z = 0; z < 8; ++z)
      for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) {
          const std::size_t k = std::size_t(x + 8 * y + 64 * z);
          if (layer_[base + k] != kUnsettled) continue;
          if (m[(x + 1) + 10 * (y + 1) + 100 * (z + 1)] - 1.0f >= w) continue;  // no neighbour's triangle within reach
          // Candidates with their lower bounds, sorted by insertion (at most 26).
          int nc = 0;
          for (int c = 0; c < 3; ++c)
            for (int bb = 0; bb < 3; ++bb)
              for (int a = 0; a < 3; ++a) {
                const std::size_t q = std::size_t((x + a) + 10 * (y + bb) + 100 * (z + c));
                const std::uint32_t t = pad.nearest[q];
                if (t == kNone) continue;
                const float lo = pad.dist[q] - kStep[(a != 1) + (bb != 1) + (c != 1)];
                if (lo >= w) continue;
                int i = 0;
                while (i < nc && cand[i] != t) ++i;
                if (i < nc) {
                  if (lo >= lower[i]) continue;
                  // The same triangle with a better bound: move it up.
                  while (i > 0 && lower[i - 1] > lo) cand[i] = cand[i - 1], lower[i] = lower[i - 1], --i;
                } else {
                  i = nc++;
                  while (i > 0 && lower[i - 1] > lo) cand[i] = cand[i - 1], lower[i] = lower[i - 1], --i;
                }
                cand[i] = t, lower[i] = lo;
              }
          if (nc == 0) continue;
          const V3 p{double(o[0] + x), double(o[1] + y), double(o[2] + z)};
          // Step 1 may have left a nearer-than-halfWidth seed beyond one voxel: it is a candidate too.
          const float bound = std::min(dist[k], w);
          double best = double(bound) * double(bound);  // squared: the root only for a better one
          std::uint32_t bestT = out[k];
          unsigned bestFeature = kUnknownFeature;  // the seed's (step 1's) is not known
          for (int i = 0; i < nc; ++i) {
            if (lower[i] > 0 && double(lower[i]) * double(lower[i]) >= best) break;
            const std::uint32_t t = cand[i];
            if (t == out[k]) continue;
            tryTriangle(p, t, best, bestT, bestFeature);
          }
          if (bestT != kNone) walk(p, bestT, best, bestFeature);
          if (bestT != out[k]) {
            const float d = float(std::sqrt(best));
            if (d < w) dist[k] = d, out[k] = bestT;
          }
          if (out[k] != kNone) __atomic_store_n(&layer_[base + k], round, __ATOMIC_RELAXED);
        }
  }

  const std::vector<std::array<float, 3>>& points_;
  const std::vector<std::array<std::uint32_t, 3>>& tris_;
  const float halfWidth_;
  std::vector<std::uint64_t> centre_;                   // per input triangle: its centre block's key (until bucketed)
  NoInitVector<Triangle> tri_;                          // in bucket order
  std::vector<std::array<std::uint32_t, 3>> triVerts_;  // in bucket order: each triangle's vertices
  std::vector<std::uint32_t> ringStart_,
      ring_;  // per vertex: its triangles are ring_[ringStart_[v], ringStart_[v + 1])
  std::vector<std::uint64_t> keys_;
  std::vector<std::int32_t> neighbours_;
  std::vector<std::size_t> bucketStart_;  // per block: its triangles are tri_[bucketStart_[b], bucketStart_[b + 1])
  NoInitVector<float> dist_;
  NoInitVector<std::uint32_t> nearest_;
  NoInitVector<std::uint8_t> layer_;  // per point: the pass of step 2 that settled it (0: step 1), or kUnsettled
};

}  // namespace

std::optional<NarrowBand> narrowBandDistances(const std::vector<std::array<float, 3>>& points,
                                              const std::vector<std::array<std::uint32_t, 3>>& triangles,
                                              float halfWidth, float maxTriangleExtent) {
  if (!(halfWidth > 0)) throw std::invalid_argument("the band half width must be positive");
  if (halfWidth + 0.5f * maxTriangleExtent > 8.0f)
    throw std::invalid_argument("narrowBandDistances: halfWidth + maxTriangleExtent / 2 must be at most 8 voxels");
  BandBuilder builder(points, triangles, halfWidth);
  if (!builder.prepare(maxTriangleExtent)) return std::nullopt;
  return builder.build();
}

}  // namespace isoz::levelset
