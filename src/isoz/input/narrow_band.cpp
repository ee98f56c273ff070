#include "isoz/input/narrow_band.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "isoz/core/util/radix_sort.h"

namespace isoz::input {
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

// Squared distance from p to the triangle abc (Ericson, Real-Time Collision
// Detection 5.1.5: the Voronoi region of p's closest feature), with the
// divisions guarded for degenerate triangles.
double distanceSquared(const V3& p, const V3& a, const V3& b, const V3& c) {
  const V3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return dot(ap, ap);
  const V3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return dot(bp, bp);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 - d3 > 0 ? d1 / (d1 - d3) : 0;
    const V3 q = ap - ab * v;
    return dot(q, q);
  }
  const V3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return dot(cp, cp);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 - d6 > 0 ? d2 / (d2 - d6) : 0;
    const V3 q = ap - ac * w;
    return dot(q, q);
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    const double den = (d4 - d3) + (d5 - d6);
    const double w = den > 0 ? (d4 - d3) / den : 0;
    const V3 q = bp - (c - b) * w;
    return dot(q, q);
  }
  const double sum = va + vb + vc;
  if (!(sum > 0)) return std::min({dot(ap, ap), dot(bp, bp), dot(cp, cp)});
  const double v = vb / sum, w = vc / sum;
  const V3 q = ap - ab * v - ac * w;
  return dot(q, q);
}

std::uint64_t blockKey(std::int64_t bx, std::int64_t by, std::int64_t bz) {
  return (std::uint64_t(bz + kBias) << 42) | (std::uint64_t(by + kBias) << 21) | std::uint64_t(bx + kBias);
}

// What adding (dx, dy, dz) to a block's coordinates adds to its key
// (modulo 2^64; the bias keeps every field from wrapping).
std::uint64_t keyStep(int dx, int dy, int dz) {
  return std::uint64_t(std::int64_t(dz) * (std::int64_t(1) << 42) + std::int64_t(dy) * (std::int64_t(1) << 21) +
                       std::int64_t(dx));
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
    dist_.assign(n * NarrowBand::kBlockPoints, kInf);
    nearest_.assign(n * NarrowBand::kBlockPoints, kNone);
    exactPasses();
    changed_.resize(nearest_.size());
    for (std::size_t i = 0; i < nearest_.size(); ++i) changed_[i] = nearest_[i] != kNone;
    std::vector<std::uint8_t> changedNext(nearest_.size());
    // A round's new nearest triangles, valid where changedNext is set (not
    // initialised: only those entries are written and read).
    std::unique_ptr<std::uint32_t[]> next(new std::uint32_t[nearest_.size()]);
    std::unique_ptr<float[]> distNext(new float[nearest_.size()]);
    const int rounds = int(std::ceil(halfWidth_));
    for (int round = 0; round < rounds; ++round) {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 16), [&](const tbb::blocked_range<std::size_t>& r) {
        Padded padded;
        for (std::size_t b = r.begin(); b != r.end(); ++b) expandPass(b, padded, next.get(), distNext.get(), changedNext);
      });
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nearest_.size(), 1 << 16),
                        [&](const tbb::blocked_range<std::size_t>& r) {
                          for (std::size_t i = r.begin(); i != r.end(); ++i)
                            if (changedNext[i]) nearest_[i] = next[i], dist_[i] = distNext[i];
                        });
      changed_.swap(changedNext);
    }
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
  // The blocks a triangle's box grown by halfWidth meets.
  void blockRange(const Triangle& T, std::int64_t lo[3], std::int64_t hi[3]) const {
    const double w = halfWidth_;
    const V3 L = T.lo(), H = T.hi();
    const double l[3] = {L.x, L.y, L.z}, h[3] = {H.x, H.y, H.z};
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::int64_t(std::ceil(l[a] - w)) >> 3;
      hi[a] = std::int64_t(std::floor(h[a] + w)) >> 3;
    }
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
    centre_ = std::vector<std::uint64_t>();
    const std::size_t n = keys_.size();
    neighbours_.resize(n * 27);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1024), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t b = r.begin(); b != r.end(); ++b) {
        int i = 0;
        for (int dz = -1; dz <= 1; ++dz)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx)
              neighbours_[b * 27 + std::size_t(i++)] = std::int32_t(blockIndex(keys_[b] + keyStep(dx, dy, dz)));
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
    o[0] = (std::int64_t(k & 0x1fffff) - kBias) * 8;
    o[1] = (std::int64_t((k >> 21) & 0x1fffff) - kBias) * 8;
    o[2] = (std::int64_t(k >> 42) - kBias) * 8;
  }

  // Step 1: every triangle at the points of its box grown by one voxel
  // that lie within one voxel of its plane. A triangle centred in block b
  // writes only b and its neighbours, so the blocks are taken in 27 phases
  // by (x, y, z) mod 3 and blocks of one phase are filled in parallel.
  void exactPasses() {
    const std::size_t n = keys_.size();
    std::vector<std::vector<std::uint32_t>> phase(27);
    for (std::size_t b = 0; b < n; ++b) {
      if (bucketStart_[b] == bucketStart_[b + 1]) continue;
      const std::uint64_t k = keys_[b];
      const std::uint64_t x = k & 0x1fffff, y = (k >> 21) & 0x1fffff, z = k >> 42;
      phase[std::size_t(x % 3 + 3 * (y % 3) + 9 * (z % 3))].push_back(std::uint32_t(b));
    }
    for (const std::vector<std::uint32_t>& blocks : phase)
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks.size(), 8), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) exactFrom(blocks[i]);
      });
  }

  void exactFrom(std::size_t b) {
    const double w = halfWidth_;
    const std::int32_t* nbs = &neighbours_[b * 27];
    for (std::size_t i = bucketStart_[b]; i < bucketStart_[b + 1]; ++i) {
      const std::uint32_t t = std::uint32_t(i);
      const Triangle& T = tri_[t];
      const V3 L = T.lo(), H = T.hi(), A = T.A(), Bv = T.B(), Cv = T.C(), N{T.n[0], T.n[1], T.n[2]};
      const std::int64_t lo[3] = {std::int64_t(std::ceil(L.x - 1.0)), std::int64_t(std::ceil(L.y - 1.0)),
                                  std::int64_t(std::ceil(L.z - 1.0))};
      const std::int64_t hi[3] = {std::int64_t(std::floor(H.x + 1.0)), std::int64_t(std::floor(H.y + 1.0)),
                                  std::int64_t(std::floor(H.z + 1.0))};
      std::int64_t o[3];
      blockOrigin(b, o);
      for (std::int64_t z = lo[2]; z <= hi[2]; ++z)
        for (std::int64_t y = lo[1]; y <= hi[1]; ++y)
          for (std::int64_t x = lo[0]; x <= hi[0]; ++x) {
            const V3 p{double(x), double(y), double(z)};
            if (std::fabs(dot(N, p - A)) >= 1.0) continue;  // no nearer than one voxel: left to step 2
            // The block of (x, y, z) among b's neighbours (-1, 0 or +1 on each axis).
            const int jx = int((x >> 3) - (o[0] >> 3)) + 1, jy = int((y >> 3) - (o[1] >> 3)) + 1,
                      jz = int((z >> 3) - (o[2] >> 3)) + 1;
            const std::int32_t nb = nbs[jx + 3 * jy + 9 * jz];
            const std::size_t k = std::size_t(nb) * NarrowBand::kBlockPoints +
                                  std::size_t((x & 7) + 8 * (y & 7) + 64 * (z & 7));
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

  // A block's nearest triangles and distances with a one-point border from
  // its neighbours: 10^3 points.
  struct Padded {
    std::uint32_t nearest[1000];
    float dist[1000];
  };

  // Step 2 in block b, one round: each point farther than one voxel tries
  // its 26 neighbours' nearest triangles (as they were after the previous
  // round: read from nearest_ and dist_, written to `next` and `distNext`
  // where they change, which changedNext marks). A neighbour n's triangle
  // is no nearer to the point p than d(n) - |p - n|, so it is skipped when
  // that cannot beat what p has (or halfWidth).
  void expandPass(std::size_t b, Padded& pad, std::uint32_t* next, float* distNext,
                  std::vector<std::uint8_t>& changedNext) {
    std::uint8_t* changedOut = &changedNext[b * NarrowBand::kBlockPoints];
    std::fill(changedOut, changedOut + NarrowBand::kBlockPoints, std::uint8_t(0));
    std::int64_t o[3];
    blockOrigin(b, o);
    std::fill(std::begin(pad.nearest), std::end(pad.nearest), kNone);
    std::fill(std::begin(pad.dist), std::end(pad.dist), kInf);
    bool any = false;
    int j = 0;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx, ++j) {
          const std::int32_t nb = neighbours_[b * 27 + std::size_t(j)];
          if (nb < 0) continue;
          const std::uint32_t* srcNear = &nearest_[std::size_t(nb) * NarrowBand::kBlockPoints];
          const float* srcDist = &dist_[std::size_t(nb) * NarrowBand::kBlockPoints];
          const std::uint8_t* srcChanged = &changed_[std::size_t(nb) * NarrowBand::kBlockPoints];
          // The neighbour's points inside the padded box (padded = local + 1 + 8 d).
          const int x0 = dx < 0 ? 7 : 0, x1 = dx > 0 ? 0 : 7;
          const int y0 = dy < 0 ? 7 : 0, y1 = dy > 0 ? 0 : 7;
          const int z0 = dz < 0 ? 7 : 0, z1 = dz > 0 ? 0 : 7;
          for (int z = z0; z <= z1; ++z)
            for (int y = y0; y <= y1; ++y)
              for (int x = x0; x <= x1; ++x) {
                const int src = x + 8 * y + 64 * z;
                const std::size_t dst = std::size_t((x + 1 + 8 * dx) + 10 * (y + 1 + 8 * dy) + 100 * (z + 1 + 8 * dz));
                // Only triangles that arrived last round are new to the point.
                if (!srcChanged[src]) continue;
                pad.nearest[dst] = srcNear[src];
                pad.dist[dst] = srcDist[src];
                any = true;
              }
        }
    if (!any) return;
    // m: the least padded distance in each point's 3^3 (separable), so a
    // point none of whose neighbours can help is skipped after one read.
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
    float dist[NarrowBand::kBlockPoints];
    std::copy_n(&dist_[b * NarrowBand::kBlockPoints], NarrowBand::kBlockPoints, dist);
    std::uint32_t out[NarrowBand::kBlockPoints];
    std::copy_n(&nearest_[b * NarrowBand::kBlockPoints], NarrowBand::kBlockPoints, out);
    std::uint32_t* outNext = next + b * NarrowBand::kBlockPoints;
    static const float kStep[4] = {0.0f, 1.0f, 1.41421356f, 1.73205081f};
    const float w = halfWidth_;
    std::uint32_t cand[27];
    for (int z = 0; z < 8; ++z)
      for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) {
          const std::size_t k = std::size_t(x + 8 * y + 64 * z);
          if (dist[k] <= 1.0f) continue;  // exact since step 1
          const float bound = std::min(dist[k], w);
          if (m[(x + 1) + 10 * (y + 1) + 100 * (z + 1)] - kStep[3] >= bound) continue;
          int nc = 0;
          for (int c = 0; c < 3; ++c)
            for (int bb = 0; bb < 3; ++bb)
              for (int a = 0; a < 3; ++a) {
                const std::size_t q = std::size_t((x + a) + 10 * (y + bb) + 100 * (z + c));
                const std::uint32_t t = pad.nearest[q];
                if (t == kNone || t == out[k]) continue;
                if (pad.dist[q] - kStep[(a != 1) + (bb != 1) + (c != 1)] >= bound) continue;
                bool seen = false;
                for (int i = 0; i < nc && !seen; ++i) seen = cand[i] == t;
                if (!seen) cand[nc++] = t;
              }
          if (nc == 0) continue;
          const V3 p{double(o[0] + x), double(o[1] + y), double(o[2] + z)};
          double best = double(bound) * double(bound);  // squared: the root only for a better one
          for (int i = 0; i < nc; ++i) {
            const Triangle& T = tri_[cand[i]];
            const double d2 = distanceSquared(p, T.A(), T.B(), T.C());
            if (d2 > best) continue;
            best = d2;
            const float d = float(std::sqrt(d2));
            if (d < w) improve(dist[k], out[k], d, cand[i]);
          }
          if (out[k] != nearest_[b * NarrowBand::kBlockPoints + k])
            changedOut[k] = 1, outNext[k] = out[k], distNext[b * NarrowBand::kBlockPoints + k] = dist[k];
        }
  }

  const std::vector<std::array<float, 3>>& points_;
  const std::vector<std::array<std::uint32_t, 3>>& tris_;
  const float halfWidth_;
  std::vector<std::uint64_t> centre_;  // per input triangle: its centre block's key (until bucketed)
  std::vector<Triangle> tri_;          // in bucket order
  std::vector<std::uint64_t> keys_;
  std::vector<std::int32_t> neighbours_;
  std::vector<std::size_t> bucketStart_;  // per block: its triangles are tri_[bucketStart_[b], bucketStart_[b + 1])
  std::vector<float> dist_;
  std::vector<std::uint32_t> nearest_;
  std::vector<std::uint8_t> changed_;  // per point: its nearest triangle changed in the last step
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

}  // namespace isoz::input
