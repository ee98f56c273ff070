#include "isoz/core/reference/reference_planes.h"

#include <climits>
#include <cmath>

#include "isoz/core/util/exact_round.h"

namespace isoz {
namespace {

using Fixed = std::array<std::int64_t, 3>;

Fixed cross(const Fixed& a, const Fixed& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
std::int64_t dot(const Fixed& a, const Fixed& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

}  // namespace

ReferencePlanes::ReferencePlanes(const std::vector<Vec3>& positions, const std::vector<std::uint32_t>& earlier) {
  const std::size_t n = positions.size();
  normals_.assign(n, Fixed{0, 0, 0});
  if (earlier.size() != 3 * n) return;
  std::vector<std::uint32_t> later(3 * n, kNone);  // the vertex across the +x, +y, +z faces
  for (std::size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) {
      const std::uint32_t j = earlier[3 * i + std::size_t(a)];
      if (j != kNone && j < n) later[3 * std::size_t(j) + std::size_t(a)] = std::uint32_t(i);
    }
  const std::int64_t reach = std::int64_t(kNeighbourReach * double(kOne));
  // The offset from vertex i to face neighbour j in fixed point: a correctly
  // rounded difference, scaled by a power of two (exact), rounded to an
  // integer (exact). Beyond kNeighbourReach (or not finite): no neighbour.
  auto offset = [&](std::size_t i, std::uint32_t j, Fixed& out) {
    if (j == kNone || j >= n) return false;
    for (int a = 0; a < 3; ++a) {
      // kOne = 2^10: a product by a power of two is exact (std::ldexp, the same, is a library call);
      // |d| <= reach, so roundToInteger is std::nearbyint (exact_round.h).
      const double d = (positions[j][std::size_t(a)] - positions[i][std::size_t(a)]) * double(kOne);
      if (!(std::fabs(d) <= double(reach))) return false;
      out[std::size_t(a)] = roundToInteger(d);
    }
    return dot(out, out) <= reach * reach;
  };
  // Each face is two vertices' neighbour, and its offset from the far side
  // is the negated one: p_i - p_j is -(p_j - p_i) exactly, and rounding to
  // even is symmetric. So each edge is rounded once, from the vertex across
  // the +a face (edges[3 i + a]: i to its -a neighbour; |components| <=
  // reach, in 16 bits; kNoEdge: none there, or not near).
  constexpr std::int16_t kNoEdge = INT16_MIN;
  std::vector<std::array<std::int16_t, 3>> edges(3 * n, {kNoEdge, 0, 0});
  for (std::size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) {
      Fixed o;
      if (!offset(i, earlier[3 * i + std::size_t(a)], o)) continue;
      edges[3 * i + std::size_t(a)] = {std::int16_t(o[0]), std::int16_t(o[1]), std::int16_t(o[2])};
    }
  // Edge e as the offset from its vertex (sign 1) or to it (-1).
  auto edgeOffset = [&](std::size_t e, std::int64_t sign, Fixed& out) {
    const std::array<std::int16_t, 3>& o = edges[e];
    if (o[0] == kNoEdge) return false;
    for (int k = 0; k < 3; ++k) out[std::size_t(k)] = sign * o[std::size_t(k)];
    return true;
  };
  for (std::size_t i = 0; i < n; ++i) {
    // The tangent along each axis: neighbour to neighbour across the vertex
    // where both are near, else the one near to the vertex (or back).
    Fixed tangent[3];
    bool has[3] = {false, false, false};
    for (int a = 0; a < 3; ++a) {
      Fixed lo{0, 0, 0}, hi{0, 0, 0};
      const bool l = edgeOffset(3 * i + std::size_t(a), 1, lo);
      const std::uint32_t j = later[3 * i + std::size_t(a)];
      const bool h = j != kNone && edgeOffset(3 * std::size_t(j) + std::size_t(a), -1, hi);
      if (!l && !h) continue;
      for (int k = 0; k < 3; ++k)
        tangent[a][std::size_t(k)] = (h ? hi[std::size_t(k)] : 0) - (l ? lo[std::size_t(k)] : 0);
      has[a] = true;
    }
    // The normals of the three axis pairs' tangents (|tangent| < 2^13, so
    // each product < 2^26 and a dot of two normals < 2^55), each turned to
    // agree with the largest of them (a plane's normal has no sign), summed.
    Fixed term[3];
    int count = 0;
    for (int a = 0; a < 3; ++a) {
      const int b = (a + 1) % 3;
      if (has[a] && has[b]) term[count++] = cross(tangent[a], tangent[b]);
    }
    if (count == 0) continue;
    int largest = 0;
    for (int k = 1; k < count; ++k)
      if (dot(term[k], term[k]) > dot(term[largest], term[largest])) largest = k;
    Fixed m{0, 0, 0};
    for (int k = 0; k < count; ++k) {
      const int sign = dot(term[k], term[largest]) < 0 ? -1 : 1;
      for (int c = 0; c < 3; ++c) m[std::size_t(c)] += sign * term[k][std::size_t(c)];
    }
    normals_[i] = m;
  }
}

}  // namespace isoz
