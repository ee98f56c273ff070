#include <catch2/catch.hpp>

#include <random>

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
