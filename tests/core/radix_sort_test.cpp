// radixSort against std::sort.
#include <catch2/catch.hpp>

#include <algorithm>
#include <random>
#include <vector>

#include "isoz/core/util/radix_sort.h"

using namespace isoz;

TEST_CASE("radixSort sorts like std::sort", "[util]") {
  std::mt19937_64 rng(17);
  for (int bits : {1, 5, 11, 12, 22, 33, 60, 64}) {
    for (std::size_t n : {std::size_t(0), std::size_t(1), std::size_t(2), std::size_t(1000), std::size_t(100000)}) {
      std::vector<std::uint64_t> v(n);
      const std::uint64_t mask = bits == 64 ? ~std::uint64_t(0) : (std::uint64_t(1) << bits) - 1;
      for (auto& x : v) x = rng() & mask & (rng() % 4 == 0 ? 0xFFF : mask);  // with many duplicates
      std::vector<std::uint64_t> expected = v;
      std::sort(expected.begin(), expected.end());
      radixSort(v, bits);
      REQUIRE(v == expected);
      radixSort(v, bits);  // sorted input stays sorted
      REQUIRE(v == expected);
    }
  }
}
