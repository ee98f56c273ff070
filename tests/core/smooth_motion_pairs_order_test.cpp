// SmoothMotionPairs::sortedPairs (smooth_motion.h) against the std::sort of
// the pairs by (reference, t, m) it replaces: the same pairs in the same
// places, to the bit (the fit's sums depend on the order), whatever order
// the bricks added them in. As in a frame, the pairs of one reference share
// its point p and plane normal m (geometry_coding.cpp), except where a case
// varies m to reach the last key.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "isoz/core/reference/smooth_motion.h"

using namespace isoz;

namespace {

using Pair = SmoothMotionPairs::Pair;

std::vector<MotionPair> oracle(std::vector<Pair> pairs) {
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
    if (a.reference != b.reference) return a.reference < b.reference;
    if (a.pair.t != b.pair.t) return a.pair.t < b.pair.t;
    return a.pair.m < b.pair.m;
  });
  std::vector<MotionPair> out;
  for (const Pair& q : pairs) out.push_back(q.pair);
  return out;
}

// The bits of every double, in order.
bool sameBits(const std::vector<MotionPair>& a, const std::vector<MotionPair>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double x[7] = {a[i].p[0], a[i].p[1], a[i].p[2], a[i].m[0], a[i].m[1], a[i].m[2], a[i].t};
    const double y[7] = {b[i].p[0], b[i].p[1], b[i].p[2], b[i].m[0], b[i].m[1], b[i].m[2], b[i].t};
    if (std::memcmp(x, y, sizeof x) != 0) return false;
  }
  return true;
}

// The reference's point and normal, as a frame's planes would give them.
Pair pairOf(std::size_t reference, double t, int normalVariant = 0) {
  const double r = double(reference % 1000003);
  const Vec3 p{r * 0.5, r * 0.25 + 1, 3 - r * 0.125};
  Vec3 m{0.6, 0.8, 0};
  if (normalVariant == 1) m = {0.6, 0, 0.8};
  if (normalVariant == 2) m = {-0.6, 0.8, 0};
  return {reference, MotionPair{p, m, t}};
}

// Adds the pairs in `chunks` brick-sized pieces, as the bricks do, and sorts.
std::vector<MotionPair> sorted(const std::vector<Pair>& pairs, std::size_t chunk = 97) {
  SmoothMotionPairs s;
  for (std::size_t i = 0; i < pairs.size(); i += chunk) {
    const std::size_t end = std::min(pairs.size(), i + chunk);
    s.add(std::vector<Pair>(pairs.begin() + std::ptrdiff_t(i), pairs.begin() + std::ptrdiff_t(end)), {});
  }
  return s.sortedPairs();
}

}  // namespace

TEST_CASE("sortedPairs is std::sort's order on random pairs: shared references, tied t, any add order", "[smooth]") {
  std::mt19937_64 rng(33);
  for (std::size_t n : {2, 3, 10, 100, 1000, 25000}) {
    for (int round = 0; round < 4; ++round) {
      // About 1.2 pairs a reference, as in a frame, or many (runs of tens).
      const std::size_t references = round < 2 ? n + n / 5 : n / 16 + 1;
      std::uniform_int_distribution<std::size_t> ref(0, references - 1);
      const double ts[] = {-1.5, -0.25, 0.0, 0.125, 0.125, 2.0, 1e-300, -1e300};
      std::vector<Pair> pairs;
      for (std::size_t i = 0; i < n; ++i) {
        const double t = round % 2 == 0 ? ts[rng() % 8] : std::ldexp(double(rng() % 2001) - 1000, -7);
        pairs.push_back(pairOf(ref(rng), t, round == 3 ? int(rng() % 3) : 0));
      }
      const std::vector<MotionPair> expected = oracle(pairs);
      REQUIRE(sameBits(sorted(pairs), expected));
      std::shuffle(pairs.begin(), pairs.end(), rng);  // another brick order: the same pairs out
      REQUIRE(sameBits(sorted(pairs, 1 + rng() % 500), expected));
    }
  }
}

TEST_CASE("sortedPairs is std::sort's order on adversarial pairs: one reference, reversed, sorted, sparse",
          "[smooth]") {
  REQUIRE(sorted({}).empty());
  REQUIRE(sameBits(sorted({pairOf(7, 1)}), oracle({pairOf(7, 1)})));
  std::mt19937_64 rng(34);
  std::vector<std::vector<Pair>> cases;
  std::vector<Pair> one, reversed, ascending, sparse, huge, allTied;
  for (std::size_t i = 0; i < 3000; ++i) {
    one.push_back(pairOf(5, double(rng() % 7) - 3, int(rng() % 3)));  // one run of 3000: t and m decide
    reversed.push_back(pairOf(2999 - i, -double(i)));
    ascending.push_back(pairOf(i / 3, double(2 - i % 3)));              // runs of three, t descending in each
    sparse.push_back(pairOf((rng() % 3000) << 40, double(rng() % 3)));  // far beyond any frame's vertices
    huge.push_back(pairOf(std::numeric_limits<std::size_t>::max() - rng() % 5, double(rng() % 3)));
    allTied.push_back(pairOf(11, 0.5));
  }
  cases = {one, reversed, ascending, sparse, huge, allTied};
  // A frame with a reference as large as its pair count allows (the dense
  // path's most buckets) and one just beyond (the whole std::sort).
  for (std::size_t top : {std::size_t(4 * 3000 + 3), std::size_t(4 * 3000 + 4)}) {
    std::vector<Pair> edge = ascending;
    edge[1234] = pairOf(top, 0.25);
    cases.push_back(edge);
  }
  for (const std::vector<Pair>& c : cases) {
    REQUIRE(sameBits(sorted(c), oracle(c)));
    std::vector<Pair> shuffled = c;
    std::shuffle(shuffled.begin(), shuffled.end(), rng);
    REQUIRE(sameBits(sorted(shuffled, 1 + rng() % 300), oracle(c)));
  }
}
