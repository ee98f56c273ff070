// roundToInteger against std::nearbyint (exact_round.h): the planes of the
// smooth motion field round with it, and must get nearbyint's integers.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <random>

#include "isoz/core/util/exact_round.h"

using namespace isoz;

namespace {
std::int64_t nearby(double d) { return std::int64_t(std::nearbyint(d)); }
}  // namespace

TEST_CASE("roundToInteger is std::nearbyint: ties to even, both signs, up to 2^51", "[util]") {
  // Ties: x.5 goes to the even neighbour, on either side of zero.
  for (std::int64_t k = -3000; k <= 3000; ++k) {
    const double tie = double(k) + 0.5;
    REQUIRE(roundToInteger(tie) == nearby(tie));
    REQUIRE(roundToInteger(double(k)) == k);
    // The doubles next to a tie and to a whole number.
    for (double d : {std::nextafter(tie, -INFINITY), std::nextafter(tie, INFINITY),
                     std::nextafter(double(k), -INFINITY), std::nextafter(double(k), INFINITY)})
      REQUIRE(roundToInteger(d) == nearby(d));
  }
  REQUIRE(roundToInteger(0.0) == 0);
  REQUIRE(roundToInteger(-0.0) == 0);
  REQUIRE(roundToInteger(kRoundToIntegerLimit) == nearby(kRoundToIntegerLimit));
  REQUIRE(roundToInteger(-kRoundToIntegerLimit) == nearby(-kRoundToIntegerLimit));
  REQUIRE(roundToInteger(kRoundToIntegerLimit - 0.5) == nearby(kRoundToIntegerLimit - 0.5));
  // Random offsets of the planes' range (|d| <= 2.5 * 1024), on the 1/1024
  // steps a difference of decoded positions scales to, and over all scales.
  std::mt19937_64 rng(33);
  std::uniform_real_distribution<double> planes(-2560.0, 2560.0);
  std::uniform_int_distribution<std::int64_t> steps(-2560 * 1024, 2560 * 1024);
  std::uniform_real_distribution<double> exponent(-30.0, 51.0);
  for (int i = 0; i < 200000; ++i) {
    const double a = planes(rng), b = double(steps(rng)) / 1024.0;
    const double c = std::copysign(std::exp2(exponent(rng)), planes(rng));
    REQUIRE(roundToInteger(a) == nearby(a));
    REQUIRE(roundToInteger(b) == nearby(b));
    REQUIRE(roundToInteger(c) == nearby(c));
  }
}
