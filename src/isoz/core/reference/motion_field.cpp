#include "isoz/core/reference/motion_field.h"

#include <algorithm>
#include <cstdlib>
#include <string>

#include "isoz/core/entropy/bit_model.h"
#include "isoz/core/entropy/range_coder.h"
#include "isoz/core/format/byte_io.h"
#include "isoz/core/reference/sign_reference.h"
#include "isoz/core/util/parallel_for.h"

namespace isoz {
namespace {

constexpr int kMaxBlocksPerAxis = 33;

int blocksFor(const Domain& d, int blockLog2) { return int(((std::int64_t(1) << d.levels) >> blockLog2) + 1); }

int median3(int a, int b, int c) { return std::max(std::min(a, b), std::min(std::max(a, b), c)); }

// The prediction of block (bx, by, bz)'s vector: per component, the median of
// its three causal neighbours (x-1, y-1, z-1; missing ones are zero).
std::array<int, 3> predicted(const MotionField& f, int bx, int by, int bz) {
  const int n = f.blocksPerAxis;
  auto get = [&](int x, int y, int z, int a) {
    if (x < 0 || y < 0 || z < 0) return 0;
    return int(f.vectors[(std::size_t(z) * n + y) * n + x][a]);
  };
  std::array<int, 3> p;
  for (int a = 0; a < 3; ++a) p[a] = median3(get(bx - 1, by, bz, a), get(bx, by - 1, bz, a), get(bx, by, bz - 1, a));
  return p;
}

// The displacements, written once for both directions: per block in raster
// order, per component, the difference to the prediction as a zero flag, a
// sign, and an Elias-gamma magnitude with adaptive bits.
template <class Coder>
class MotionTraversal {
 public:
  explicit MotionTraversal(Coder& coder) : coder_(coder) {}

  void run(MotionField& f) {
    const int n = f.blocksPerAxis;
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
          auto& v = f.vectors[(std::size_t(z) * n + y) * n + x];
          const std::array<int, 3> p = predicted(f, x, y, z);
          for (int a = 0; a < 3; ++a) {
            const int d = codeDifference(a, int(v[a]) - p[a]);
            const int value = p[a] + d;
            if (std::abs(value) > MotionField::kMaxDisplacement)
              throw FormatError("corrupted sequence: a block displacement of " + std::to_string(value) +
                                " index units (at most " + std::to_string(MotionField::kMaxDisplacement) + ")");
            v[a] = std::int8_t(value);
          }
        }
  }

 private:
  int codeDifference(int axis, int d) {
    const int nonzero = coder_.code(zero_[axis], [&] { return d != 0; });
    if (!nonzero) return 0;
    const int negative = coder_.code(sign_[axis], [&] { return d < 0; });
    // Elias gamma of m = |d| >= 1: the bit length in unary, then the bits below the top one.
    const unsigned m = unsigned(std::abs(d));
    int bits = 0;
    if (Coder::kEncoding)
      while ((m >> (bits + 1)) != 0) ++bits;
    int length = 0;
    while (length < kMaxLength && coder_.code(prefix_[axis][length], [&] { return length < bits; })) ++length;
    unsigned value = 1;
    for (int b = length - 1; b >= 0; --b)
      value = (value << 1) | unsigned(coder_.code(suffix_[axis][b], [&] { return (m >> b) & 1; }));
    return negative ? -int(value) : int(value);
  }

  static constexpr int kMaxLength = 7;  // |d| <= 2 * 63 < 2^7
  Coder& coder_;
  BitModel zero_[3], sign_[3], prefix_[3][kMaxLength], suffix_[3][kMaxLength];
};

// Sample points of the blocks: per block, corners of up to kSamples of its
// surface cells, one inside and one outside each (index coordinates).
struct Sample {
  std::int64_t p[3];
  int sign;
};
constexpr std::size_t kSamples = 24;

std::vector<std::vector<Sample>> blockSamples(const SignOctree& current, int blockLog2, int blocksPerAxis) {
  const Domain& d = current.domain();
  const int n = blocksPerAxis;
  std::vector<std::vector<Sample>> cells(std::size_t(n) * n * n);
  std::vector<std::size_t> seen(cells.size(), 0);
  const OctreeLevel& finest = current.level(d.levels);
  for (const OctreeCell& c : finest.cells()) {
    if (c.homogeneous()) continue;
    const std::int64_t x = keyX(c.key), y = keyY(c.key), z = keyZ(c.key);
    const std::size_t b =
        (std::size_t(z >> blockLog2) * n + std::size_t(y >> blockLog2)) * n + std::size_t(x >> blockLog2);
    // A spread of the block's cells: every cell until full, then one in
    // `seen / kSamples` (deterministic, no random numbers).
    const std::size_t k = seen[b]++;
    if (cells[b].size() >= 2 * kSamples && k % (k / kSamples + 1) != 0) continue;
    int in = -1, out = -1;
    for (int q = 0; q < 8; ++q) ((c.corners >> q) & 1 ? in : out) = q;
    for (int q : {in, out}) {
      Sample s;
      s.p[0] = d.origin[0] + x + cornerDx(q), s.p[1] = d.origin[1] + y + cornerDy(q),
      s.p[2] = d.origin[2] + z + cornerDz(q);
      s.sign = (c.corners >> q) & 1;
      if (cells[b].size() < 2 * kSamples)
        cells[b].push_back(s);
      else
        cells[b][(k * 2 + std::size_t(q == out)) % (2 * kSamples)] = s;
    }
  }
  return cells;
}

int mismatches(const std::vector<Sample>& samples, const SignReference& ref, const std::array<int, 3>& v, int bound) {
  int m = 0;
  for (const Sample& s : samples) {
    m += ref.sign(s.p[0] + v[0], s.p[1] + v[1], s.p[2] + v[2]) != s.sign;
    if (m >= bound) break;
  }
  return m;
}

// Steps of decreasing size around the best so far, from the first start
// candidate `anchor`: a vector costs its mismatches plus kPenalty per index
// unit away from the anchor, so that a block moves only for a clear gain
// (a noisy field costs more bytes than it saves).
constexpr int kPenalty = 2;

int distance(const std::array<int, 3>& a, const std::array<int, 3>& b) {
  return std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]);
}

std::array<int, 3> search(const std::vector<Sample>& samples, const SignReference& ref,
                          std::vector<std::array<int, 3>> start, std::initializer_list<int> steps) {
  const std::array<int, 3> anchor = start[0];
  auto costOf = [&](const std::array<int, 3>& v, int bound) {
    const int p = kPenalty * distance(v, anchor);
    return p >= bound ? bound : p + mismatches(samples, ref, v, bound - p);
  };
  std::array<int, 3> best = anchor;
  int cost = costOf(best, int(samples.size()) + 1);
  for (std::size_t i = 1; i < start.size() && cost > 0; ++i) {
    const int c = costOf(start[i], cost);
    if (c < cost) cost = c, best = start[i];
  }
  for (int step : steps) {
    for (int round = 0; round < 4 && cost > 0; ++round) {
      std::array<int, 3> next = best;
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            if (!dx && !dy && !dz) continue;
            const std::array<int, 3> v = {best[0] + dx * step, best[1] + dy * step, best[2] + dz * step};
            if (std::abs(v[0]) > MotionField::kMaxDisplacement || std::abs(v[1]) > MotionField::kMaxDisplacement ||
                std::abs(v[2]) > MotionField::kMaxDisplacement)
              continue;
            const int c = costOf(v, cost);
            if (c < cost) cost = c, next = v;
          }
      if (next == best) break;
      best = next;
    }
  }
  return best;
}

}  // namespace

MotionField MotionField::forDomain(const Domain& domain, int blockLog2) {
  MotionField f;
  f.blockLog2 = blockLog2;
  f.origin = domain.origin;
  f.blocksPerAxis = blocksFor(domain, blockLog2);
  f.vectors.assign(std::size_t(f.blocksPerAxis) * f.blocksPerAxis * f.blocksPerAxis, {0, 0, 0});
  return f;
}

int motionBlockLog2(int levels) {
  int b = std::min(4, levels);
  while (((std::int64_t(1) << levels) >> b) + 1 > kMaxBlocksPerAxis) ++b;
  return b;
}

MotionField estimateMotion(const SignOctree& current, const SignReference& reference, int blockLog2, int threads) {
  const Domain& d = current.domain();
  MotionField f = MotionField::forDomain(d, blockLog2);
  const int n = f.blocksPerAxis;
  const std::vector<std::vector<Sample>> samples = blockSamples(current, blockLog2, n);

  // Coarse blocks (4 x 4 x 4 fine ones) with long steps from zero ...
  const int nc = (n + 3) / 4;
  std::vector<std::vector<Sample>> coarseSamples(std::size_t(nc) * nc * nc);
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        auto& dst = coarseSamples[(std::size_t(z / 4) * nc + y / 4) * nc + x / 4];
        const auto& src = samples[(std::size_t(z) * n + y) * n + x];
        for (std::size_t i = 0; i < src.size() && dst.size() < 8 * kSamples; i += 2)
          dst.push_back(src[i]), dst.push_back(src[i + 1]);
      }
  std::vector<std::array<int, 3>> coarse(coarseSamples.size(), {0, 0, 0});
  parallelFor(coarse.size(), threads, [&](std::size_t i) {
    if (!coarseSamples[i].empty()) coarse[i] = search(coarseSamples[i], reference, {{0, 0, 0}}, {16, 8, 4, 2, 1});
  });
  // ... then each fine block from its coarse block's vector, short steps.
  std::vector<std::array<int, 3>> fine(samples.size(), {0, 0, 0});
  std::vector<std::uint8_t> found(samples.size(), 0);
  parallelFor(samples.size(), threads, [&](std::size_t i) {
    if (samples[i].empty()) return;
    const int x = int(i % std::size_t(n)), y = int(i / std::size_t(n) % std::size_t(n)),
              z = int(i / (std::size_t(n) * n));
    const std::array<int, 3> c = coarse[(std::size_t(z / 4) * nc + y / 4) * nc + x / 4];
    fine[i] = search(samples[i], reference, {c, {0, 0, 0}}, {2, 1});
    found[i] = 1;
  });
  // In coding order: blocks without surface take the prediction (a zero difference).
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const std::size_t i = (std::size_t(z) * n + y) * n + x;
        const std::array<int, 3> v = found[i] ? fine[i] : predicted(f, x, y, z);
        for (int a = 0; a < 3; ++a) f.vectors[i][a] = std::int8_t(v[a]);
      }
  return f;
}

std::vector<std::uint8_t> encodeMotion(const MotionField& field) {
  ByteWriter w;
  w.u8(std::uint8_t(field.blockLog2));
  RangeEncoder coder;
  MotionField copy = field;
  MotionTraversal<RangeEncoder>(coder).run(copy);
  w.bytes(coder.finish());
  return std::move(w.bytes());
}

MotionField decodeMotion(const std::uint8_t* data, std::size_t size, const Domain& domain) {
  ByteReader r(data, size, "block motion");
  const int blockLog2 = r.u8();
  if (blockLog2 > domain.levels || blocksFor(domain, blockLog2) > kMaxBlocksPerAxis)
    throw FormatError("corrupted sequence: motion blocks of 2^" + std::to_string(blockLog2) + " for a depth-" +
                      std::to_string(domain.levels) + " frame");
  MotionField f = MotionField::forDomain(domain, blockLog2);
  RangeDecoder coder(r.cursor(), r.remaining());
  MotionTraversal<RangeDecoder>(coder).run(f);
  // A range coder reads at most a few bytes ahead of what it decoded.
  if (coder.overrun() > 4) throw FormatError("corrupted sequence: block motion ends early");
  return f;
}

}  // namespace isoz
