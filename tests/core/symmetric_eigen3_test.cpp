// symmetricEigen3, the codec's one 3x3 eigen solver: A v = lambda v for every
// pair, orthonormal vectors, the trace kept, and smallest() the least value.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "isoz/core/util/symmetric_eigen3.h"

using namespace isoz;

namespace {

void requireDecomposes(const double m[3][3]) {
  const SymmetricEigen3 e = symmetricEigen3(m);
  double norm = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) norm = std::max(norm, std::fabs(m[i][j]));
  const double tol = 1e-12 * std::max(norm, 1.0);
  for (int i = 0; i < 3; ++i) {
    const auto v = e.vector(i);
    for (int r = 0; r < 3; ++r) {
      const double av = m[r][0] * v[0] + m[r][1] * v[1] + m[r][2] * v[2];
      REQUIRE(std::fabs(av - e.values[i] * v[r]) <= tol);
    }
    for (int j = 0; j < 3; ++j) {
      const auto w = e.vector(j);
      REQUIRE(std::fabs(v[0] * w[0] + v[1] * w[1] + v[2] * w[2] - (i == j ? 1.0 : 0.0)) <= 1e-12);
    }
  }
  REQUIRE(std::fabs(e.values[0] + e.values[1] + e.values[2] - (m[0][0] + m[1][1] + m[2][2])) <= tol);
  const int s = e.smallest();
  for (int i = 0; i < 3; ++i) REQUIRE(e.values[s] <= e.values[i] + 1e-12);
}

}  // namespace

TEST_CASE("symmetricEigen3 decomposes random symmetric matrices", "[util]") {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int n = 0; n < 2000; ++n) {
    double m[3][3];
    const double scale = std::pow(10.0, int(n % 7) - 3);  // 1e-3 .. 1e3
    for (int i = 0; i < 3; ++i)
      for (int j = i; j < 3; ++j) m[i][j] = m[j][i] = scale * u(rng);
    requireDecomposes(m);
  }
}

TEST_CASE("symmetricEigen3 on degenerate matrices: diagonal, repeated and zero eigenvalues", "[util]") {
  const double diagonal[3][3] = {{3, 0, 0}, {0, 1, 0}, {0, 0, 2}};
  const double repeated[3][3] = {{2, 1, 1}, {1, 2, 1}, {1, 1, 2}};  // 4, 1, 1
  const double rankOne[3][3] = {{1, 1, 1}, {1, 1, 1}, {1, 1, 1}};   // 3, 0, 0
  const double zero[3][3] = {};
  for (const auto* m : {diagonal, repeated, rankOne, zero}) requireDecomposes(m);
  const SymmetricEigen3 d = symmetricEigen3(diagonal);
  REQUIRE(d.smallest() == 1);
  REQUIRE(d.vector(1)[1] == 1.0);
  // Ties: the first of equal values wins.
  const SymmetricEigen3 z = symmetricEigen3(zero);
  REQUIRE(z.smallest() == 0);
}
