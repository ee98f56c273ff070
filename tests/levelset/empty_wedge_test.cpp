// empty_wedge.h: the proof that an edge's wedge holds no lattice point,
// against brute force over every lattice point of the edge's box, on random
// edges between two triangles: nearly flat (thin wedges, as on a fine mesh),
// bent either way (convex: a real wedge; concave: only the slack's sliver),
// and edges near lattice lines, where the walls graze lattice points.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

#include "isoz/levelset/empty_wedge.h"

using namespace isoz::levelset;

namespace {

struct Edge {
  double A[3], u[3], len;
  HalfSpace h[4];  // along the edge twice, then the two triangles' (as narrow_band.cpp's scanEdge)
  std::int64_t lo[3], hi[3];
};

void normalise(double v[3]) {
  const double l = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  for (int k = 0; k < 3; ++k) v[k] /= l;
}

// Triangle 0 lies across the edge along t0, triangle 1 along t1 = -t0
// turned by `bend` about the edge (0: flat). onLattice: A near a lattice point
// and u a lattice axis, so that the walls pass near lattice points.
Edge randomEdge(std::mt19937& rng, double maxBend, double reach, bool onLattice) {
  std::uniform_real_distribution<double> unit(0, 1), sym(-1, 1);
  Edge e;
  double a[3] = {sym(rng), sym(rng), sym(rng)};
  if (onLattice) {
    const int axis = int(rng() % 3);
    for (int k = 0; k < 3; ++k) a[k] = k == axis ? 1 : 0;
  }
  normalise(a);
  // On a lattice line: A within 3e-4 of a lattice point, so walls pass about as near to points.
  for (int k = 0; k < 3; ++k) e.A[k] = 100 * (k + 1) + (onLattice ? 3e-4 * sym(rng) : unit(rng)), e.u[k] = a[k];
  e.len = onLattice ? 1 + int(rng() % 2) : 0.2 + 2.3 * unit(rng);
  // A frame across the edge; with onLattice, t0 along a lattice axis half the time.
  double t0[3] = {sym(rng), sym(rng), sym(rng)};
  if (onLattice && unit(rng) < 0.5)
    for (int k = 0; k < 3; ++k) t0[k] = a[(k + 1) % 3];
  const double along = t0[0] * a[0] + t0[1] * a[1] + t0[2] * a[2];
  for (int k = 0; k < 3; ++k) t0[k] -= along * a[k];
  normalise(t0);
  const double s[3] = {a[1] * t0[2] - a[2] * t0[1], a[2] * t0[0] - a[0] * t0[2], a[0] * t0[1] - a[1] * t0[0]};
  const double bend = maxBend * sym(rng);
  double t1[3];
  for (int k = 0; k < 3; ++k) t1[k] = -(std::cos(bend) * t0[k] + std::sin(bend) * s[k]);
  e.h[0] = {{-a[0], -a[1], -a[2]}, 0.0};
  e.h[1] = {{a[0], a[1], a[2]}, e.len};
  e.h[2] = {{t0[0], t0[1], t0[2]}, 0.0};  // not into triangle 0
  e.h[3] = {{t1[0], t1[1], t1[2]}, 0.0};
  for (int k = 0; k < 3; ++k) {  // the cylinder's box
    const double b = e.A[k] + e.len * a[k];
    e.lo[k] = std::int64_t(std::ceil(std::min(e.A[k], b) - reach));
    e.hi[k] = std::int64_t(std::floor(std::max(e.A[k], b) + reach));
  }
  return e;
}

// Whether some lattice point of the box within `reach` of the edge's line is
// within `slack` of every half-space.
bool bruteForceHoldsPoint(const Edge& e, double reach, double slack) {
  for (std::int64_t z = e.lo[2]; z <= e.hi[2]; ++z)
    for (std::int64_t y = e.lo[1]; y <= e.hi[1]; ++y)
      for (std::int64_t x = e.lo[0]; x <= e.hi[0]; ++x) {
        const double o[3] = {double(x) - e.A[0], double(y) - e.A[1], double(z) - e.A[2]};
        const double along = o[0] * e.u[0] + o[1] * e.u[1] + o[2] * e.u[2];
        if (o[0] * o[0] + o[1] * o[1] + o[2] * o[2] - along * along > reach * reach) continue;
        bool inside = true;
        for (const HalfSpace& h : e.h) inside = inside && h.g[0] * o[0] + h.g[1] * o[1] + h.g[2] * o[2] <= h.c + slack;
        if (inside) return true;
      }
  return false;
}

bool proved(const Edge& e, double reach, double slack) {
  return wedgeHoldsNoLatticePoint(e.A, e.h, 4, 2, 3, e.u, e.len, reach, slack, e.lo, e.hi);
}

}  // namespace

TEST_CASE("a wedge proved empty holds no lattice point, and most empty thin wedges are proved", "[levelset]") {
  std::mt19937 rng(35);
  const double reach = 3.001, slack = kRegionSlack;
  // maxBend: the largest turn between the two triangles (radians).
  for (const double maxBend : {0.02, 0.1, 0.3, 1.0}) {
    for (const bool onLattice : {false, true}) {
      int empty = 0, provedEmpty = 0;
      for (int k = 0; k < 2000; ++k) {
        const Edge e = randomEdge(rng, maxBend, reach, onLattice);
        const bool holds = bruteForceHoldsPoint(e, reach, slack);
        const bool proof = proved(e, reach, slack);
        if (proof && holds)
          FAIL_CHECK("a wedge with a lattice point was proved empty (bend " << maxBend << ", on lattice " << onLattice
                                                                            << ")");
        empty += !holds, provedEmpty += proof;
      }
      INFO("bend " << maxBend << ", on lattice " << onLattice << ": " << empty << " empty wedges of 2000, "
                   << provedEmpty << " proved");
      // The proof is for fine meshes: nearly flat edges' empty wedges are nearly all proved.
      if (maxBend <= 0.1 && !onLattice) CHECK(provedEmpty > 0.9 * empty);
      CHECK(provedEmpty <= empty);
    }
  }
}
