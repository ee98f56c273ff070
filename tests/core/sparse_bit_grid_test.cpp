// SparseBitGrid (and its two-set form) against plain arrays of bits, and
// insidePoints against the octree's own point signs.
#include <catch2/catch.hpp>

#include <array>
#include <random>
#include <vector>

#include "isoz/core/octree/point_signs.h"
#include "isoz/core/util/lattice_bits.h"
#include "isoz/core/util/sparse_bit_grid.h"
#include "support/shapes.h"

using namespace isoz;
using namespace isoz::test;

namespace {

// A dense set of the points of a 2^levels cube, the plainest possible.
struct DenseBits {
  explicit DenseBits(int levels) : n(std::uint32_t(1) << levels), bits(std::size_t(n) * n * n, 0) {}
  std::uint8_t& at(std::uint32_t x, std::uint32_t y, std::uint32_t z) { return bits[(std::size_t(z) * n + y) * n + x]; }
  // The points of the cube of side size at corner o, as SparseBitGrid::fill sets them.
  void fill(const std::uint32_t o[3], std::uint32_t size) {
    for (std::uint32_t z = o[2]; z < o[2] + size; ++z)
      for (std::uint32_t y = o[1]; y < o[1] + size; ++y)
        for (std::uint32_t x = o[0]; x < o[0] + size; ++x) at(x, y, z) = 1;
  }
  std::uint32_t n;
  std::vector<std::uint8_t> bits;
};

// A random aligned cube in a cube of side n: its side (returned), a power
// of two below 2^sizeLevels, and its corner o, a multiple of the side.
std::uint32_t randomAlignedCube(std::mt19937& rng, std::uint32_t n, int sizeLevels, std::uint32_t o[3]) {
  const std::uint32_t size = std::uint32_t(1) << (rng() % std::uint32_t(sizeLevels));
  for (int a = 0; a < 3; ++a) o[a] = std::uint32_t(rng() % (n / size)) * size;
  return size;
}

// A random aligned cube (randomAlignedCube) filled in dense and in each of
// bits (SparseBitGrid, LatticeBits).
template <class... Bits>
void fillRandomCube(std::mt19937& rng, int sizeLevels, DenseBits& dense, Bits&... bits) {
  std::uint32_t o[3];
  const std::uint32_t size = randomAlignedCube(rng, dense.n, sizeLevels, o);
  (bits.fill(o, size), ...);
  dense.fill(o, size);
}

// A grid27 question in a 2^levels cube of side n: the box's corner p and
// step h (1, 2, 4 or 8, the box inside the cube; boxes at step 1 cross
// leaves as often as not) and the point mask, all points on odd trials.
std::uint32_t randomGrid27(std::mt19937& rng, std::uint32_t n, int trial, std::uint32_t p[3], std::uint32_t& h) {
  h = std::uint32_t(1) << (rng() % 4);
  while (2 * h >= n) h /= 2;
  for (int a = 0; a < 3; ++a) p[a] = std::uint32_t(rng() % (n - 2 * h));
  return trial % 2 ? (1u << 27) - 1 : std::uint32_t(rng()) & ((1u << 27) - 1);
}

// Every look-up of `grid` agrees with `dense`: test() everywhere, grid27 at
// random boxes of every step, with random point masks.
// After finishRanks(): the set holds exactly dense's points, and rank()
// numbers them 0..count-1, each point one rank (-1 off the set). Bits is a
// SparseBitGrid or a LatticeBits of either layout.
template <class Bits>
void requireRanksNumberThePoints(const Bits& bits, DenseBits& dense) {
  const std::uint32_t n = dense.n;
  std::size_t count = 0;
  for (std::uint8_t b : dense.bits) count += b;
  std::vector<int> seen(count, 0);
  for (std::uint32_t z = 0; z < n; ++z)
    for (std::uint32_t y = 0; y < n; ++y)
      for (std::uint32_t x = 0; x < n; ++x) {
        const std::int64_t r = bits.rank(x, y, z);
        REQUIRE(bits.test(x, y, z) == (dense.at(x, y, z) != 0));
        if (!dense.at(x, y, z)) {
          REQUIRE(r == -1);
          continue;
        }
        REQUIRE(r >= 0);
        REQUIRE(std::size_t(r) < count);
        seen[std::size_t(r)]++;
      }
  for (int s : seen) REQUIRE(s == 1);
}

void requireSame(const SparseBitGrid& grid, DenseBits& dense, std::mt19937& rng) {
  const std::uint32_t n = dense.n;
  for (std::uint32_t z = 0; z < n; ++z)
    for (std::uint32_t y = 0; y < n; ++y)
      for (std::uint32_t x = 0; x < n; ++x) REQUIRE(grid.test(x, y, z) == (dense.at(x, y, z) != 0));
  for (int trial = 0; trial < 4000; ++trial) {
    std::uint32_t p[3], h;
    const std::uint32_t points = randomGrid27(rng, n, trial, p, h);
    const std::uint32_t got = grid.grid27(p, h, points);
    for (int i = 0; i < 27; ++i) {
      const bool want =
          (points >> i & 1) && dense.at(p[0] + std::uint32_t(i % 3) * h, p[1] + std::uint32_t(i / 3 % 3) * h,
                                        p[2] + std::uint32_t(i / 9) * h);
      CAPTURE(trial, p[0], p[1], p[2], h, i);
      REQUIRE(bool(got >> i & 1) == want);
    }
  }
}

}  // namespace

TEST_CASE("SparseBitGrid holds exactly the points set, at every depth", "[core][sparse]") {
  std::mt19937 rng(7);
  for (int levels : {1, 3, 4, 6, 7}) {
    CAPTURE(levels);
    const std::uint32_t n = std::uint32_t(1) << levels;
    SparseBitGrid grid(levels);
    DenseBits dense(levels);
    // Clusters, as a surface's cells are, and a few lone points.
    for (int k = 0; k < 60; ++k) {
      const std::uint32_t c[3] = {std::uint32_t(rng() % n), std::uint32_t(rng() % n), std::uint32_t(rng() % n)};
      for (int j = 0; j < 20; ++j) {
        std::uint32_t q[3];
        for (int a = 0; a < 3; ++a) q[a] = std::min(n - 1, c[a] + std::uint32_t(rng() % 4));
        grid.set(q[0], q[1], q[2]);
        dense.at(q[0], q[1], q[2]) = 1;
      }
    }
    requireSame(grid, dense, rng);

    grid.finishRanks();
    requireRanksNumberThePoints(grid, dense);
  }
}

TEST_CASE("SparseBitGrid::fill sets aligned cubes of every size, small and whole-node", "[core][sparse]") {
  std::mt19937 rng(11);
  for (int levels : {4, 7}) {
    CAPTURE(levels);
    const std::uint32_t n = std::uint32_t(1) << levels;
    SparseBitGrid grid(levels);
    DenseBits dense(levels);
    for (int k = 0; k < 40; ++k) fillRandomCube(rng, levels - 1, dense, grid);
    requireSame(grid, dense, rng);
  }
}

TEST_CASE("SparseBitGrid::testBlock8 is test() at each point of an 8^3 block, at any corner", "[core][sparse]") {
  std::mt19937 rng(31);
  for (int levels : {2, 5, 6, 7}) {
    CAPTURE(levels);
    const std::uint32_t n = std::uint32_t(1) << levels;
    SparseBitGrid grid(levels);
    DenseBits dense(levels);
    // Cubes (uniform children and whole leaves) and lone points (leaves with some bits).
    for (int k = 0; k < 30; ++k) fillRandomCube(rng, levels, dense, grid);
    for (int k = 0; k < 400; ++k) {
      const std::uint32_t q[3] = {std::uint32_t(rng() % n), std::uint32_t(rng() % n), std::uint32_t(rng() % n)};
      grid.set(q[0], q[1], q[2]);
      dense.at(q[0], q[1], q[2]) = 1;
    }
    const auto in = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
      const std::int64_t m = n;
      return x >= 0 && y >= 0 && z >= 0 && x < m && y < m && z < m &&
             dense.at(std::uint32_t(x), std::uint32_t(y), std::uint32_t(z)) != 0;
    };
    // Every corner from beyond the low faces to beyond the high ones
    // (aligned or not) for the small grids, random ones for the largest.
    std::size_t blocks = 0, wrong = 0, inPoints = 0;
    const auto check = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
      std::uint64_t bits[8];
      grid.testBlock8(x, y, z, bits);
      ++blocks;
      for (int c = 0; c < 8; ++c)
        for (int b = 0; b < 8; ++b)
          for (int a = 0; a < 8; ++a) {
            const bool got = (bits[c] >> (8 * b + a)) & 1;
            const bool want = in(x + a, y + b, z + c);
            inPoints += want;
            if (got != want && wrong++ == 0) {
              CAPTURE(x, y, z, a, b, c, want);
              CHECK(got == want);
            }
          }
    };
    const std::int64_t lo = -9, hi = std::int64_t(n) + 1;
    if (levels < 7) {
      for (std::int64_t z = lo; z < hi; ++z)
        for (std::int64_t y = lo; y < hi; ++y)
          for (std::int64_t x = lo; x < hi; ++x) check(x, y, z);
    } else {
      for (int t = 0; t < 20000; ++t) {
        const auto r = [&] { return lo + std::int64_t(rng() % std::uint32_t(hi - lo)); };
        const std::int64_t x = r(), y = r(), z = r();
        check(x, y, z);
      }
    }
    INFO(blocks << " blocks, " << inPoints << " points in the set");
    CHECK(inPoints > blocks);  // the blocks met the set, not only empty space
    REQUIRE(wrong == 0);
  }
}

TEST_CASE("SparseBitPlanes<2> holds two sets over one tree: cubes, points and grid27 sets in either or both",
          "[core][sparse]") {
  std::mt19937 rng(23);
  for (int levels : {3, 5, 7}) {
    CAPTURE(levels);
    const std::uint32_t n = std::uint32_t(1) << levels;
    SparseBitPlanes<2> grid(levels);
    DenseBits dense[2] = {DenseBits(levels), DenseBits(levels)};
    const auto mark = [&](std::uint32_t planes, std::uint32_t x, std::uint32_t y, std::uint32_t z) {
      for (int k = 0; k < 2; ++k)
        if ((planes >> k) & 1) dense[k].at(x, y, z) = 1;
    };
    for (int k = 0; k < 120; ++k) {
      const std::uint32_t planes = 1 + std::uint32_t(rng() % 3);  // set 0, set 1 or both
      switch (rng() % 3) {
        case 0: {  // a cube, up to whole nodes: uniform children of one set, then the other on top
          std::uint32_t o[3];
          const std::uint32_t size = randomAlignedCube(rng, n, levels, o);
          grid.fill(o, size, planes);
          for (int p = 0; p < 2; ++p)
            if ((planes >> p) & 1) dense[p].fill(o, size);
          break;
        }
        case 1: {
          const std::uint32_t q[3] = {std::uint32_t(rng() % n), std::uint32_t(rng() % n), std::uint32_t(rng() % n)};
          grid.set(q[0], q[1], q[2], planes);
          mark(planes, q[0], q[1], q[2]);
          break;
        }
        default: {  // set27 with a mask for each set
          std::uint32_t h = std::uint32_t(1) << (rng() % 3);
          while (2 * h >= n) h /= 2;
          std::uint32_t p[3];
          for (std::uint32_t& c : p) c = std::uint32_t(rng() % (n - 2 * h));
          const std::array<std::uint32_t, 2> m = {std::uint32_t(rng()) & ((1u << 27) - 1),
                                                  std::uint32_t(rng()) & ((1u << 27) - 1)};
          grid.set27(p, h, m);
          for (int i = 0; i < 27; ++i)
            mark(((m[0] >> i) & 1) | (((m[1] >> i) & 1) << 1), p[0] + std::uint32_t(i % 3) * h,
                 p[1] + std::uint32_t(i / 3 % 3) * h, p[2] + std::uint32_t(i / 9) * h);
        }
      }
    }
    for (std::uint32_t z = 0; z < n; ++z)
      for (std::uint32_t y = 0; y < n; ++y)
        for (std::uint32_t x = 0; x < n; ++x)
          REQUIRE(grid.sets(x, y, z) == std::uint32_t(dense[0].at(x, y, z) | (dense[1].at(x, y, z) << 1)));
    for (int trial = 0; trial < 4000; ++trial) {
      std::uint32_t p[3], h;
      const std::uint32_t points = randomGrid27(rng, n, trial, p, h);
      const std::array<std::uint32_t, 2> got = grid.grid27(p, h, points);
      for (int i = 0; i < 27; ++i)
        for (int k = 0; k < 2; ++k) {
          const bool want =
              (points >> i & 1) && dense[k].at(p[0] + std::uint32_t(i % 3) * h, p[1] + std::uint32_t(i / 3 % 3) * h,
                                               p[2] + std::uint32_t(i / 9) * h);
          CAPTURE(trial, p[0], p[1], p[2], h, i, k);
          REQUIRE(bool(got[std::size_t(k)] >> i & 1) == want);
        }
    }
  }
}

TEST_CASE("insidePoints gives every lattice point the octree's own sign", "[core][sparse]") {
  struct Shape {
    const char* name;
    int levels;
    InsideFn inside;
  };
  const Shape shapes[] = {
      {"sphere", 6, sphere(31.3, 32.1, 30.7, 20.2)},
      {"gyroid", 6, gyroid(32, 29, 16)},
      {"nested shells", 7, nestedShells(64.2, 12, 28, 48)},
      {"random signs", 4, randomSigns(11, 0.5, 16)},
  };
  for (const Shape& s : shapes) {
    CAPTURE(s.name);
    const SignOctree octree = implicitOctree(s.levels, s.inside);
    const SparseBitGrid inside = insidePoints(octree);
    const LatticeBits dense = insideLattice(octree), sparse = insideLattice(octree, LatticeBits::Layout::Sparse);
    const std::uint32_t n = std::uint32_t(1) << s.levels;
    std::size_t insideCount = 0;
    for (std::uint32_t z = 0; z < n; ++z)
      for (std::uint32_t y = 0; y < n; ++y)
        for (std::uint32_t x = 0; x < n; ++x) {
          const int want = octree.pointSign(x, y, z);
          REQUIRE(want >= 0);
          REQUIRE(inside.test(x, y, z) == (want == 1));
          REQUIRE(dense.test(x, y, z) == (want == 1));
          REQUIRE(sparse.test(x, y, z) == (want == 1));
          insideCount += want == 1;
        }
    REQUIRE(insideCount > 0);  // the shapes are not empty
  }
}

TEST_CASE("LatticeBits in dense bits answers as a SparseBitGrid of the same points does", "[core][sparse]") {
  // Cubes of every size (whole uniform nodes included) and clusters of
  // points, at depths below a leaf's 8 and past a 64-bit word's row.
  std::mt19937 rng(31);
  for (int levels : {1, 2, 3, 5, 7}) {
    CAPTURE(levels);
    const std::uint32_t n = std::uint32_t(1) << levels;
    SparseBitGrid grid(levels);
    LatticeBits lattice(levels);
    REQUIRE(lattice.dense());
    DenseBits dense(levels);
    for (int k = 0; k < 30; ++k) {
      fillRandomCube(rng, levels, dense, grid, lattice);
      const std::uint32_t q[3] = {std::uint32_t(rng() % n), std::uint32_t(rng() % n), std::uint32_t(rng() % n)};
      grid.set(q[0], q[1], q[2]);
      lattice.set(q[0], q[1], q[2]);
      dense.at(q[0], q[1], q[2]) = 1;
    }
    for (std::uint32_t z = 0; z < n; ++z)
      for (std::uint32_t y = 0; y < n; ++y)
        for (std::uint32_t x = 0; x < n; ++x) REQUIRE(lattice.test(x, y, z) == (dense.at(x, y, z) != 0));
    if (n < 4) continue;  // no 3 x 3 x 3 box of step 1 fits below
    for (int trial = 0; trial < 4000; ++trial) {
      std::uint32_t p[3], h;
      const std::uint32_t points = randomGrid27(rng, n, trial, p, h);
      if (trial % 4 == 0) p[0] = n - 1 - 2 * h;  // the box at the far x face (rows across words at 128)
      CAPTURE(trial, p[0], p[1], p[2], h);
      REQUIRE(lattice.grid27(p, h, points) == grid.grid27(p, h, points));
    }
  }
}

TEST_CASE("LatticeBits numbers its points 0..count-1 in either layout", "[core][sparse]") {
  std::mt19937 rng(41);
  for (LatticeBits::Layout layout : {LatticeBits::Layout::Auto, LatticeBits::Layout::Sparse}) {
    const int levels = 7;
    const std::uint32_t n = std::uint32_t(1) << levels;
    LatticeBits bits(levels, layout);
    REQUIRE(bits.dense() == (layout == LatticeBits::Layout::Auto));
    DenseBits dense(levels);
    for (int k = 0; k < 3000; ++k) {
      const std::uint32_t q[3] = {std::uint32_t(rng() % n), std::uint32_t(rng() % n), std::uint32_t(rng() % 8)};
      bits.set(q[0], q[1], q[2]);
      dense.at(q[0], q[1], q[2]) = 1;
    }
    bits.finishRanks();
    requireRanksNumberThePoints(bits, dense);
  }
}

TEST_CASE("LatticeBits takes dense bits only for a set of cells enough in a cube up to 512^3", "[core][sparse]") {
  // Clearing 2^(3 levels) bits must cost at most 128 bytes a cell.
  CHECK(LatticeBits(7, LatticeBits::Layout::Auto, 2048).dense());
  CHECK_FALSE(LatticeBits(7, LatticeBits::Layout::Auto, 2047).dense());
  CHECK_FALSE(LatticeBits(7, LatticeBits::Layout::Sparse, 1u << 21).dense());
  CHECK(LatticeBits(9).dense());
  CHECK_FALSE(LatticeBits(10).dense());
}
