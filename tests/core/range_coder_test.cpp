#include <catch2/catch.hpp>

#include <random>
#include <stdexcept>

#include "isoz/core/entropy/bit_model.h"
#include "isoz/core/entropy/range_coder.h"

using namespace isoz;

namespace {

// Encodes `bits` with `contexts` models chosen by index % contexts, decodes them back.
std::vector<int> roundTrip(const std::vector<int>& bits, int contexts, std::vector<std::uint8_t>* bytesOut = nullptr) {
  std::vector<BitModel> em(contexts), dm(contexts);
  RangeEncoder enc;
  for (std::size_t i = 0; i < bits.size(); ++i) enc.code(em[i % contexts], [&] { return bits[i]; });
  std::vector<std::uint8_t> bytes = enc.finish();
  RangeDecoder dec(bytes.data(), bytes.size());
  std::vector<int> out;
  for (std::size_t i = 0; i < bits.size(); ++i) out.push_back(dec.code(dm[i % contexts], [] { return 0; }));
  if (bytesOut) *bytesOut = bytes;
  return out;
}

}  // namespace

TEST_CASE("range coder round-trips random bits of any skew", "[entropy]") {
  for (double p : {0.0, 0.001, 0.05, 0.3, 0.5, 0.9, 1.0}) {
    for (std::size_t n : {0, 1, 2, 7, 100, 5000}) {
      std::mt19937 rng(unsigned(n * 31 + p * 1000));
      std::bernoulli_distribution coin(p);
      std::vector<int> bits(n);
      for (auto& b : bits) b = coin(rng);
      CAPTURE(p, n);
      REQUIRE(roundTrip(bits, 3) == bits);
    }
  }
}

TEST_CASE("range coder approaches the entropy of a skewed source", "[entropy]") {
  const double p = 0.05;
  const std::size_t n = 200000;
  std::mt19937 rng(7);
  std::bernoulli_distribution coin(p);
  std::vector<int> bits(n);
  for (auto& b : bits) b = coin(rng);
  std::vector<std::uint8_t> bytes;
  REQUIRE(roundTrip(bits, 1, &bytes) == bits);
  const double entropyBits = n * -(p * std::log2(p) + (1 - p) * std::log2(1 - p));
  // Adaptive estimation costs O(log n) bits; the coder itself well under 1%.
  CHECK(bytes.size() * 8.0 < entropyBits * 1.01 + 64);
  CHECK(bytes.size() * 8.0 > entropyBits * 0.97);
}

TEST_CASE("range coder stream is short for an empty or constant source", "[entropy]") {
  std::vector<std::uint8_t> bytes;
  REQUIRE(roundTrip({}, 1, &bytes).empty());
  CHECK(bytes.empty());
  std::vector<int> zeros(10000, 0);
  REQUIRE(roundTrip(zeros, 1, &bytes) == zeros);
  CHECK(bytes.size() < 16);
}

TEST_CASE("a decoder of a truncated stream flags the first unreliable bit", "[entropy]") {
  std::mt19937 rng(3);
  std::bernoulli_distribution coin(0.5);
  std::vector<int> bits(4000);
  for (auto& b : bits) b = coin(rng);
  std::vector<BitModel> em(1);
  RangeEncoder enc;
  for (int b : bits) enc.code(em[0], [&] { return b; });
  std::vector<std::uint8_t> bytes = enc.finish();
  for (std::size_t cut : {std::size_t(0), std::size_t(1), bytes.size() / 3, bytes.size() - 1}) {
    std::vector<BitModel> dm(1);
    RangeDecoder dec(bytes.data(), cut, true);
    std::size_t good = 0;
    for (std::size_t i = 0; i < bits.size(); ++i) {
      int b = dec.decode(dm[0]);
      if (dec.unreliable()) break;
      REQUIRE(b == bits[i]);  // every bit before the flag is right
      ++good;
    }
    CAPTURE(cut, good);
    CHECK(good < bits.size());
    // Random bits cost one bit each: nearly all bits of the prefix are usable.
    CHECK(good + 40 >= cut * 8);
  }
}

TEST_CASE("a model table reads fresh models until written, and forks do not see each other's writes", "[entropy]") {
  const BitModel fresh;
  BitModelTable t(5000);  // 5 blocks, the last one short
  const BitModelTable& ct = t;
  for (std::size_t i : {std::size_t(0), std::size_t(1023), std::size_t(1024), std::size_t(4999)})
    CHECK(ct[i].p1() == fresh.p1());
  for (int k = 0; k < 20; ++k) t[1500].update(1);
  const std::uint32_t learnt = ct[1500].p1();
  CHECK(learnt > fresh.p1());
  CHECK(ct[1501].p1() == fresh.p1());  // same block, not written

  t.freeze();
  BitModelTable a = t.fork(), b = t.fork();
  for (int k = 0; k < 20; ++k) a[1500].update(0), b[4999].update(1);
  const BitModelTable &ca = a, &cb = b;
  CHECK(ca[1500].p1() < learnt);      // a's own copy of the block
  CHECK(cb[1500].p1() == learnt);     // b still shares the frozen block
  CHECK(ct[1500].p1() == learnt);     // and so does the original
  CHECK(cb[4999].p1() > fresh.p1());  // a block first written in a fork
  CHECK(ca[4999].p1() == fresh.p1());
  CHECK(ct[4999].p1() == fresh.p1());

  // Contiguous groups of a context's models, for the geometry's bin trees.
  BitModel* g = t.group(2048, 256);
  CHECK(g == &t[2048]);
  CHECK(g + 255 == &t[2048 + 255]);
  CHECK_THROWS_AS(t.group(2048 + 128, 256), std::logic_error);  // not aligned: could straddle two blocks
  CHECK_THROWS_AS(t.group(4992, 16), std::logic_error);         // past the end
  CHECK_THROWS_AS(t.group(0, 2048), std::logic_error);          // larger than a block
}

TEST_CASE("a vast model table costs the blocks written, and its far blocks behave as the near ones", "[entropy]") {
  // 2^42 models: an array of its 4 G blocks would take 100 GB; the blocks
  // past the first kIndexedBlocks are kept only once written.
  const std::size_t n = std::size_t(1) << 42, firstFar = BitModelTable::kIndexedBlocks * BitModelTable::kBlock;
  const BitModel fresh;
  for (int copy = 0; copy < 100; ++copy) BitModelTable vast(n);  // cheap to make, many times
  BitModelTable t(n);
  const BitModelTable& ct = t;
  const std::size_t near = firstFar - 1, far = firstFar + 5, last = n - 1;
  for (std::size_t i : {near, far, last}) CHECK(ct[i].p1() == fresh.p1());
  for (int k = 0; k < 20; ++k) t[near].update(1), t[far].update(1), t[last].update(0);
  const std::uint32_t learnt = ct[far].p1();
  CHECK(ct[near].p1() == learnt);  // the same symbols learn the same, near or far
  CHECK(learnt > fresh.p1());
  CHECK(ct[last].p1() < fresh.p1());
  CHECK(ct[far + 1].p1() == fresh.p1());  // same block, not written
  CHECK(ct[far + BitModelTable::kBlock].p1() == fresh.p1());

  CHECK_THROWS_AS(t.fork(), std::logic_error);  // written since the last freeze(): far blocks count too
  t.freeze();
  BitModelTable a = t.fork(), b = t.fork();
  for (int k = 0; k < 20; ++k) a[far].update(0), b[last - 3000].update(1);
  const BitModelTable &ca = a, &cb = b;
  CHECK(ca[far].p1() < learnt);   // a's own copy of the far block
  CHECK(cb[far].p1() == learnt);  // b and the original still share it
  CHECK(ct[far].p1() == learnt);
  CHECK(cb[last - 3000].p1() > fresh.p1());  // a far block first written in a fork
  CHECK(ca[last - 3000].p1() == fresh.p1());
  CHECK(ct[last - 3000].p1() == fresh.p1());
  CHECK(ca[last].p1() == ct[last].p1());  // written before the fork: shared
  BitModel* g = t.group(firstFar + 4096, 256);
  CHECK(g == &t[firstFar + 4096]);
  CHECK(g + 255 == &t[firstFar + 4096 + 255]);
}
