#include "isoz/core/reference/smooth_motion.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "isoz/core/entropy/bit_model.h"
#include "isoz/core/entropy/range_coder.h"
#include "isoz/core/format/byte_io.h"
#include "isoz/core/reference/motion_field.h"
#include "isoz/core/reference/smooth_fit_system.h"

namespace isoz {
namespace {

// 2^k, exactly: std::ldexp's answer without its library call (atFixed and
// shift run once a referenced vertex).
double powerOfTwo(int k) {
  if (k >= 0 && k < 63) return double(std::int64_t(1) << k);
  if (k < 0 && k > -63) return 1.0 / double(std::int64_t(1) << -k);  // a power of two's reciprocal is exact
  return std::ldexp(1.0, k);
}

}  // namespace

SmoothMotion SmoothMotion::forDomain(const Domain& domain, int spacingLog2, int stepsLog2) {
  if (spacingLog2 < 0 || spacingLog2 > 30 || stepsLog2 < 0 || stepsLog2 > 8)
    throw std::invalid_argument("SmoothMotion: spacing 2^" + std::to_string(spacingLog2) + ", steps 2^-" +
                                std::to_string(stepsLog2) + " out of range");
  const std::int64_t n = std::max<std::int64_t>(2, ((std::int64_t(1) << domain.levels) >> spacingLog2) + 1);
  if (n > kMaxNodesPerAxis)
    throw std::invalid_argument("SmoothMotion: " + std::to_string(n) + " nodes a side (at most " +
                                std::to_string(kMaxNodesPerAxis) + ")");
  SmoothMotion f;
  f.spacingLog2 = spacingLog2;
  f.stepsLog2 = stepsLog2;
  f.origin = domain.origin;
  f.nodesPerAxis = int(n);
  f.nodes.assign(std::size_t(n * n * n), {0, 0, 0});
  return f;
}

void SmoothMotion::weights(const Vec3& p, std::size_t (&at)[8], double (&w)[8]) const {
  const double spacing = double(std::int64_t(1) << spacingLog2);
  int i0[3];
  double f[3];
  for (int a = 0; a < 3; ++a) {
    const double u = (p[a] - double(origin[std::size_t(a)])) / spacing;  // a power of two: exact
    const double fl = std::floor(u);
    // NaN and far points: the boundary cells.
    i0[a] = !(fl >= 0) ? 0 : (fl > nodesPerAxis - 2 ? nodesPerAxis - 2 : int(fl));
    const double t = u - i0[a];
    f[a] = !(t >= 0) ? 0 : (t > 1 ? 1 : t);
  }
  for (int c = 0; c < 8; ++c) {
    const int dx = c & 1, dy = c >> 1 & 1, dz = c >> 2;
    at[c] = node(i0[0] + dx, i0[1] + dy, i0[2] + dz);
    w[c] = (dx ? f[0] : 1 - f[0]) * (dy ? f[1] : 1 - f[1]) * (dz ? f[2] : 1 - f[2]);
  }
}

Vec3 SmoothMotion::at(const Vec3& p) const {
  std::size_t n[8];
  double w[8];
  weights(p, n, w);
  const double step = 1.0 / double(1 << stepsLog2);
  Vec3 out{0, 0, 0};
  for (int a = 0; a < 3; ++a) {
    double s = 0;
    for (int c = 0; c < 8; ++c) s += w[c] * double(nodes[n[c]][std::size_t(a)]);
    out[a] = s * step;
  }
  return out;
}

std::array<std::int64_t, 3> SmoothMotion::atFixed(const Vec3& p) const {
  std::int64_t i0[3], f[3];
  const double scale = powerOfTwo(10 - spacingLog2);  // kWeightOne / spacing
  for (int a = 0; a < 3; ++a) {
    // Exact: a difference of index-space values, scaled by a power of two,
    // floored, clamped to the grid (NaN and far points: its boundary cells).
    // The floor is the truncation of a u in [0, top], and a u in (top,
    // top + 1) floors to top, as one above clamps to it: so no std::floor,
    // a library call where x86-64's baseline has no rounding instruction.
    const double u = (p[a] - double(origin[std::size_t(a)])) * scale;
    const double top = double(nodesPerAxis - 1) * double(kWeightOne);
    const std::int64_t c = !(u >= 0) ? 0 : (u > top ? std::int64_t(top) : std::int64_t(u));
    i0[a] = std::min<std::int64_t>(c / kWeightOne, nodesPerAxis - 2);
    f[a] = c - i0[a] * kWeightOne;  // 0..kWeightOne
  }
  // The 8 corners from one index and the grid's strides, their weights
  // from 4 products of the y and z weights: the same integers as a weight
  // and a node() a corner (products below 2^30, node components below 2^15,
  // sums below 2^48: no sum overflows, so its order does not matter).
  const std::size_t stride = std::size_t(nodesPerAxis);
  const std::array<std::int32_t, 3>* n = &nodes[node(int(i0[0]), int(i0[1]), int(i0[2]))];
  const std::size_t corner[4] = {0, stride, stride * stride, stride * stride + stride};  // (y, z): 00, 10, 01, 11
  const std::int64_t wx[2] = {kWeightOne - f[0], f[0]};
  const std::int64_t wy[2] = {kWeightOne - f[1], f[1]}, wz[2] = {kWeightOne - f[2], f[2]};
  std::int64_t out0 = 0, out1 = 0, out2 = 0;
  for (int c = 0; c < 4; ++c) {
    const std::int64_t wyz = wy[c & 1] * wz[c >> 1];
    const std::array<std::int32_t, 3>& lo = n[corner[c]];
    const std::array<std::int32_t, 3>& hi = n[corner[c] + 1];
    const std::int64_t w0 = wx[0] * wyz, w1 = wx[1] * wyz;
    out0 += w0 * lo[0] + w1 * hi[0];
    out1 += w0 * lo[1] + w1 * hi[1];
    out2 += w0 * lo[2] + w1 * hi[2];
  }
  return {out0, out1, out2};
}

double SmoothMotionPrediction::shift(std::size_t reference, const Vec3& p, const std::array<int, 3>& mv,
                                     const std::array<double, 3>& z) const {
  const std::array<std::int64_t, 3>& mi = planes->normal(reference);
  if (mi[0] == 0 && mi[1] == 0 && mi[2] == 0) return 0;
  // Bit-exact in both directions on every platform: m is an integer vector
  // (exact in a double: |m| < 2^30), the field's displacement an integer
  // sum scaled by a power of two (exact: < 2^47), and what remains are
  // IEEE-754 operations, each rounded correctly, one a statement, in a fixed
  // order, so that no compiler fuses a multiply and an add (clang's default
  // contracts within one expression only; GCC's in ISO mode not at all).
  const std::array<std::int64_t, 3> d = field->atFixed(p);
  const double scale = powerOfTwo(-(30 + field->stepsLog2));  // kWeightOne^3 = 2^30
  double m[3], c[3];
  for (int a = 0; a < 3; ++a) {
    m[a] = double(mi[std::size_t(a)]);
    const double da = double(d[std::size_t(a)]) * scale;
    c[a] = da + double(mv[std::size_t(a)]);
  }
  double mc = m[0] * c[0];
  const double mc1 = m[1] * c[1];
  mc = mc + mc1;
  const double mc2 = m[2] * c[2];
  mc = mc + mc2;
  double mz = m[0] * z[0];
  const double mz1 = m[1] * z[1];
  mz = mz + mz1;
  const double mz2 = m[2] * z[2];
  mz = mz + mz2;
  double mm = m[0] * m[0];
  const double mm1 = m[1] * m[1];
  mm = mm + mm1;
  const double mm2 = m[2] * m[2];
  mm = mm + mm2;
  const double mz2sq = mz * mz;
  const double quarter = 0.25 * mm;
  if (mz2sq < quarter) return 0;  // more than 60 degrees from z: the shift would be large and unreliable
  return mc / mz;
}

std::optional<MotionPair> SmoothMotionPairs::pairFor(std::size_t reference, const Vec3& p, const std::array<int, 3>& mv,
                                                     const std::array<double, 3>& z, double normalOffset) const {
  const std::array<std::int64_t, 3>& mi = planes->normal(reference);
  const double length =
      std::sqrt(double(mi[0]) * double(mi[0]) + double(mi[1]) * double(mi[1]) + double(mi[2]) * double(mi[2]));
  if (!(length > 0)) return std::nullopt;
  const Vec3 m{double(mi[0]) / length, double(mi[1]) / length, double(mi[2]) / length};
  const double mz = m[0] * z[0] + m[1] * z[1] + m[2] * z[2];
  if (std::fabs(mz) < 0.5) return std::nullopt;  // no shift there (SmoothMotionPrediction::shift)
  return MotionPair{p, m, normalOffset * mz - (m[0] * mv[0] + m[1] * mv[1] + m[2] * mv[2])};
}

void SmoothMotionPairs::add(std::vector<Pair>&& pairs, std::vector<Vec3>&& read) {
  const std::lock_guard<std::mutex> lock(mutex_);
  pairs_.insert(pairs_.end(), pairs.begin(), pairs.end());
  read_.insert(read_.end(), read.begin(), read.end());
}

// Why sort: bricks add their pairs as they finish (threads), and the fit's
// floating-point sums depend on the order of the pairs, so the fit orders
// them by (reference, t, m) to be the same every run. A counting sort by the
// reference (the previous frame's vertex: an index below its vertex count,
// about 1.1-1.5x the pairs) and std::sort of each run of one reference (1-5
// pairs: vertices that took the same reference) give std::sort's order of the
// whole in O(pairs + references): std::sort of the 64-byte pairs cost more
// than the fit's solve (docs/notes/2026-12-25-smooth-fit-solve.md). The
// pairs of one reference share its point p and plane normal m, so pairs the
// order ties are equal, and any sort puts the same pairs in the same places.
std::vector<MotionPair> SmoothMotionPairs::sortedPairs() const {
  const auto before = [](const Pair& a, const Pair& b) {
    if (a.reference != b.reference) return a.reference < b.reference;
    if (a.pair.t != b.pair.t) return a.pair.t < b.pair.t;
    return a.pair.m < b.pair.m;
  };
  std::vector<MotionPair> out;
  out.reserve(pairs_.size());
  std::size_t top = 0;
  for (const Pair& q : pairs_) top = std::max(top, q.reference);
  if (top / 4 > pairs_.size()) {  // sparse references (no frame's: a test's), too many buckets
    std::vector<Pair> sorted = pairs_;
    std::sort(sorted.begin(), sorted.end(), before);
    for (const Pair& q : sorted) out.push_back(q.pair);
    return out;
  }
  std::vector<std::size_t> next(top + 1, 0);  // per reference, where its next pair goes
  for (const Pair& q : pairs_) ++next[q.reference];
  std::size_t sum = 0;
  for (std::size_t& c : next) {
    const std::size_t count = c;
    c = sum;
    sum += count;
  }
  std::vector<const Pair*> order(pairs_.size());
  for (const Pair& q : pairs_) order[next[q.reference]++] = &q;
  for (std::size_t i = 0; i < order.size();) {
    std::size_t end = i + 1;
    while (end < order.size() && order[end]->reference == order[i]->reference) ++end;
    if (end - i > 1)
      std::sort(order.begin() + std::ptrdiff_t(i), order.begin() + std::ptrdiff_t(end),
                [&](const Pair* a, const Pair* b) { return before(*a, *b); });
    i = end;
  }
  for (const Pair* q : order) out.push_back(q->pair);
  return out;
}

SmoothMotion blockPrediction(const MotionField& blocks, const Domain& domain, int spacingLog2, int stepsLog2) {
  SmoothMotion f = SmoothMotion::forDomain(domain, spacingLog2, stepsLog2);
  const std::int64_t spacing = std::int64_t(1) << spacingLog2;
  for (int z = 0; z < f.nodesPerAxis; ++z)
    for (int y = 0; y < f.nodesPerAxis; ++y)
      for (int x = 0; x < f.nodesPerAxis; ++x) {
        const std::array<int, 3> v =
            blocks.at(f.origin[0] + x * spacing, f.origin[1] + y * spacing, f.origin[2] + z * spacing);
        for (int a = 0; a < 3; ++a) f.nodes[f.node(x, y, z)][std::size_t(a)] = -v[std::size_t(a)] * (1 << stepsLog2);
      }
  return f;
}

namespace {

double misfit(const SmoothMotion& grid, const std::vector<Vec3>& x, const MotionPair& q) {
  std::size_t n[8];
  double w[8];
  grid.weights(q.p, n, w);
  double s = 0;
  for (int c = 0; c < 8; ++c) s += w[c] * (q.m[0] * x[n[c]][0] + q.m[1] * x[n[c]][1] + q.m[2] * x[n[c]][2]);
  return s - q.t;
}

// The residuals, written once for both directions: per node in raster
// order, per component, a zero flag (in the context of the previous
// component's), a sign and an Elias-gamma magnitude with adaptive bits.
template <class Coder>
class SmoothMotionTraversal {
 public:
  explicit SmoothMotionTraversal(Coder& coder) : coder_(coder) {}

  void run(SmoothMotion& f, const SmoothMotion& prediction) {
    const std::int32_t limit = SmoothMotion::kMaxVoxels * (1 << f.stepsLog2);
    int previousZero = 1;
    for (std::size_t i = 0; i < f.nodes.size(); ++i)
      for (int a = 0; a < 3; ++a) {
        const std::int32_t p = prediction.nodes[i][std::size_t(a)];
        const int d = codeDifference(previousZero, int(f.nodes[i][std::size_t(a)] - p));
        const std::int64_t value = std::int64_t(p) + d;
        if (value > limit || value < -limit)
          throw FormatError("corrupted sequence: a smooth motion node of " + std::to_string(value) +
                            " steps (at most " + std::to_string(limit) + ")");
        f.nodes[i][std::size_t(a)] = std::int32_t(value);
        previousZero = d == 0;
      }
  }

 private:
  int codeDifference(int context, int d) {
    const int nonzero = coder_.code(zero_[context], [&] { return d != 0; });
    if (!nonzero) return 0;
    const int negative = coder_.code(sign_, [&] { return d < 0; });
    const unsigned m = unsigned(std::abs(d));
    int bits = 0;
    if (Coder::kEncoding)
      while ((m >> (bits + 1)) != 0) ++bits;
    int length = 0;
    while (length < kMaxLength && coder_.code(prefix_[length], [&] { return length < bits; })) ++length;
    unsigned value = 1;
    for (int b = length - 1; b >= 0; --b)
      value = (value << 1) | unsigned(coder_.code(suffix_[b], [&] { return (m >> b) & 1; }));
    return negative ? -int(value) : int(value);
  }

  static constexpr int kMaxLength = 16;  // |d| <= 2 x 64 x 256 < 2^16
  Coder& coder_;
  BitModel zero_[2], sign_, prefix_[kMaxLength], suffix_[kMaxLength];
};

}  // namespace

SmoothMotion fitSmoothMotion(const std::vector<MotionPair>& pairs, const SmoothMotion& prediction,
                             const SmoothFitOptions& options, std::vector<MotionPair>* kept,
                             std::vector<Vec3>* solution) {
  const double step = 1.0 / double(1 << prediction.stepsLog2);
  std::vector<Vec3> anchor(prediction.nodes.size());
  for (std::size_t i = 0; i < anchor.size(); ++i)
    for (int a = 0; a < 3; ++a) anchor[i][a] = prediction.nodes[i][std::size_t(a)] * step;
  std::vector<Vec3> x = anchor;
  std::vector<MotionPair> used = pairs;
  // The normal equations once; each round after the first subtracts the
  // pairs it drops (few) rather than assembling the kept ones again.
  SmoothFitSystem system(prediction, anchor, options.smooth, options.anchor);
  system.add(used);
  for (int round = 0; round < std::max(1, options.rounds); ++round) {
    system.solve(x, options.tolerance);
    if (round + 1 >= options.rounds) break;
    std::vector<MotionPair> next, dropped;
    for (const MotionPair& q : used)
      (std::fabs(misfit(prediction, x, q)) <= options.reject ? next : dropped).push_back(q);
    system.add(dropped, -1);
    used.swap(next);
  }
  SmoothMotion out = prediction;
  const double limit = double(SmoothMotion::kMaxVoxels * (1 << prediction.stepsLog2));
  for (std::size_t i = 0; i < x.size(); ++i)
    for (int a = 0; a < 3; ++a) {
      const double v = std::round(x[i][a] / step);
      out.nodes[i][std::size_t(a)] = std::int32_t(!(v >= -limit) ? -limit : (v > limit ? limit : v));
    }
  if (kept) *kept = std::move(used);
  if (solution) *solution = std::move(x);
  return out;
}

std::vector<std::uint8_t> encodeSmoothMotion(const SmoothMotion& field, const SmoothMotion& prediction,
                                             SmoothMotionBasis basis) {
  if (field.nodes.size() != prediction.nodes.size() || field.stepsLog2 != prediction.stepsLog2 ||
      field.spacingLog2 != prediction.spacingLog2)
    throw std::invalid_argument("encodeSmoothMotion: the field and its prediction differ in layout");
  ByteWriter w;
  w.u8(std::uint8_t(field.spacingLog2));
  w.u8(std::uint8_t(field.stepsLog2));
  w.u8(std::uint8_t(basis));
  RangeEncoder coder;
  SmoothMotion copy = field;
  SmoothMotionTraversal<RangeEncoder>(coder).run(copy, prediction);
  w.bytes(coder.finish());
  return std::move(w.bytes());
}

SmoothMotion decodeSmoothMotion(const std::uint8_t* data, std::size_t size, const Domain& domain,
                                const MotionField& blocks, const SmoothMotion* previous) {
  ByteReader r(data, size, "smooth motion");
  const int spacingLog2 = r.u8(), stepsLog2 = r.u8(), basis = r.u8();
  SmoothMotion prediction;
  try {
    prediction = blockPrediction(blocks, domain, spacingLog2, stepsLog2);
  } catch (const std::invalid_argument&) {
    throw FormatError("corrupted sequence: smooth motion nodes every 2^" + std::to_string(spacingLog2) +
                      " index units in steps of 2^-" + std::to_string(stepsLog2) + " voxel for a depth-" +
                      std::to_string(domain.levels) + " frame");
  }
  if (basis == int(SmoothMotionBasis::PreviousField)) {
    if (!previous)
      throw FormatError("corrupted sequence: smooth motion coded against the previous frame's field, which it lacks");
    if (previous->spacingLog2 != spacingLog2 || previous->stepsLog2 != stepsLog2 ||
        previous->nodesPerAxis != prediction.nodesPerAxis || previous->origin != prediction.origin)
      throw FormatError("corrupted sequence: smooth motion coded against a previous field of another layout");
    prediction.nodes = previous->nodes;
  } else if (basis != int(SmoothMotionBasis::Blocks)) {
    throw FormatError("corrupted sequence: unknown smooth motion basis " + std::to_string(basis));
  }
  SmoothMotion f = prediction;
  RangeDecoder coder(r.cursor(), r.remaining());
  SmoothMotionTraversal<RangeDecoder>(coder).run(f, prediction);
  // A range coder reads at most a few bytes ahead of what it decoded.
  if (coder.overrun() > 4) throw FormatError("corrupted sequence: smooth motion ends early");
  return f;
}

CodedSmoothMotion codeSmoothMotion(const SmoothMotionPairs& pairs, const MotionField& blocks, const Domain& domain,
                                   const SmoothMotion* previous, int spacingLog2, int stepsLog2,
                                   const SmoothFitOptions& options) {
  const SmoothMotion prediction = blockPrediction(blocks, domain, spacingLog2, stepsLog2);
  const SmoothMotion fitted = fitSmoothMotion(pairs.sortedPairs(), prediction, options);
  std::vector<bool> read(fitted.nodes.size(), false);
  for (const Vec3& p : pairs.read()) {
    std::size_t n[8];
    double w[8];
    fitted.weights(p, n, w);
    for (std::size_t c : n) read[c] = true;
  }
  auto against = [&](const SmoothMotion& basis, SmoothMotionBasis kind) {
    CodedSmoothMotion out{fitted, {}};
    for (std::size_t i = 0; i < read.size(); ++i)
      if (!read[i]) out.field.nodes[i] = basis.nodes[i];
    out.bytes = encodeSmoothMotion(out.field, basis, kind);
    return out;
  };
  CodedSmoothMotion best = against(prediction, SmoothMotionBasis::Blocks);
  if (previous && previous->spacingLog2 == spacingLog2 && previous->stepsLog2 == stepsLog2 &&
      previous->nodesPerAxis == prediction.nodesPerAxis && previous->origin == prediction.origin) {
    CodedSmoothMotion temporal = against(*previous, SmoothMotionBasis::PreviousField);
    if (temporal.bytes.size() < best.bytes.size()) best = std::move(temporal);
  }
  return best;
}

}  // namespace isoz
