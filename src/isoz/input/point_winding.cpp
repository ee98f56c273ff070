#include "isoz/input/point_winding.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace isoz::input {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::uint32_t kLeafSize = 8;
constexpr int kCellCap = 32;  // k-NN: points looked at in one grid cell, in multiples of k

}  // namespace

std::vector<double> pointAreas(const std::vector<std::array<float, 3>>& points, int k) {
  const std::size_t n = points.size();
  std::vector<double> areas(n, 0.0);
  if (n < 2) return areas;
  std::array<double, 3> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (const auto& p : points)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], double(p[a])), hi[a] = std::max(hi[a], double(p[a]));
  const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 1e-30});
  // A sampled surface of extent L holds about n c^2 / L^2 points in a cell of side c: about 8.
  const double cell = std::max(extent * std::sqrt(8.0 / double(n)), extent / 4096.0);
  const int cellsPerSide = int(extent / cell) + 1;
  auto cellOf = [&](const std::array<float, 3>& p) {
    std::array<int, 3> c;
    for (int a = 0; a < 3; ++a) c[a] = std::min(cellsPerSide - 1, int((double(p[a]) - lo[a]) / cell));
    return c;
  };
  auto key = [](int x, int y, int z) {
    return (std::uint64_t(std::uint32_t(x)) << 42) | (std::uint64_t(std::uint32_t(y)) << 21) |
           std::uint64_t(std::uint32_t(z));
  };
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid;
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = cellOf(points[i]);
    grid[key(c[0], c[1], c[2])].push_back(std::uint32_t(i));
  }
  const std::size_t want = std::min<std::size_t>(std::size_t(std::max(k, 1)), n - 1);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1024), [&](const tbb::blocked_range<std::size_t>& r) {
    std::vector<double> d2;
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      const auto c = cellOf(points[i]);
      d2.clear();
      double kth2 = 0;
      // Rings of cells around the point's own until the k-th distance found
      // lies within the rings searched (ring s covers distance s * cell).
      for (int s = 0; s <= cellsPerSide; ++s) {
        for (int x = c[0] - s; x <= c[0] + s; ++x)
          for (int y = c[1] - s; y <= c[1] + s; ++y)
            for (int z = c[2] - s; z <= c[2] + s; ++z) {
              if (std::max({std::abs(x - c[0]), std::abs(y - c[1]), std::abs(z - c[2])}) != s) continue;
              if (x < 0 || y < 0 || z < 0 || x >= cellsPerSide || y >= cellsPerSide || z >= cellsPerSide) continue;
              const auto it = grid.find(key(x, y, z));
              if (it == grid.end()) continue;
              // A cell crowded with repeated points: its first few suffice
              // (the k-th distance is about 0 there), and time stays bounded.
              const std::size_t cap = std::min(it->second.size(), std::size_t(kCellCap) * want);
              for (std::size_t m = 0; m < cap; ++m) {
                const std::uint32_t j = it->second[m];
                if (j == i) continue;
                double e = 0;
                for (int a = 0; a < 3; ++a)
                  e += (double(points[j][a]) - points[i][a]) * (double(points[j][a]) - points[i][a]);
                d2.push_back(e);
              }
            }
        if (d2.size() >= want) {
          std::nth_element(d2.begin(), d2.begin() + std::ptrdiff_t(want - 1), d2.end());
          kth2 = d2[want - 1];
          if (kth2 <= double(s) * cell * double(s) * cell) break;
        }
      }
      areas[i] = kPi * kth2 / double(want);
    }
  });
  return areas;
}

PointWinding::PointWinding(const std::vector<std::array<float, 3>>& points,
                           const std::vector<std::array<float, 3>>& normals, const std::vector<double>& areas,
                           double beta)
    : beta_(beta) {
  const std::size_t n = std::min({points.size(), normals.size(), areas.size()});
  pts_.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double len = std::sqrt(double(normals[i][0]) * normals[i][0] + double(normals[i][1]) * normals[i][1] +
                                 double(normals[i][2]) * normals[i][2]);
    if (!(len > 0) || !std::isfinite(len) || !(areas[i] > 0)) continue;
    Dipole d;
    for (int a = 0; a < 3; ++a) d.p[a] = points[i][a], d.an[a] = areas[i] * normals[i][a] / len;
    d.r2 = areas[i] / kPi;
    pts_.push_back(d);
  }
  if (!pts_.empty()) {
    nodes_.reserve(2 * (pts_.size() / kLeafSize + 1));
    build(0, std::uint32_t(pts_.size()));
  }
}

std::uint32_t PointWinding::build(std::uint32_t first, std::uint32_t count) {
  const std::uint32_t index = std::uint32_t(nodes_.size());
  nodes_.emplace_back();
  Node node;
  node.first = first, node.count = count;
  double area = 0;
  std::array<double, 3> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (std::uint32_t i = first; i < first + count; ++i) {
    const Dipole& d = pts_[i];
    const double a = std::sqrt(d.an[0] * d.an[0] + d.an[1] * d.an[1] + d.an[2] * d.an[2]);
    area += a;
    for (int k = 0; k < 3; ++k) {
      node.centre[k] += a * d.p[k];
      node.n[k] += d.an[k];
      lo[k] = std::min(lo[k], d.p[k]), hi[k] = std::max(hi[k], d.p[k]);
    }
  }
  for (int k = 0; k < 3; ++k) node.centre[k] = area > 0 ? node.centre[k] / area : 0.5 * (lo[k] + hi[k]);
  for (std::uint32_t i = first; i < first + count; ++i) {
    const Dipole& d = pts_[i];
    double e = 0;
    for (int j = 0; j < 3; ++j) {
      const double y = d.p[j] - node.centre[j];
      e += y * y;
      for (int k = 0; k < 3; ++k) node.m1[std::size_t(j * 3 + k)] += y * d.an[k];
    }
    node.radius2 = std::max(node.radius2, e);
  }
  if (count > kLeafSize) {
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (hi[k] - lo[k] > hi[axis] - lo[axis]) axis = k;
    const std::uint32_t half = count / 2;
    std::nth_element(
        pts_.begin() + first, pts_.begin() + first + half, pts_.begin() + first + count,
        [axis](const Dipole& a, const Dipole& b) { return a.p[std::size_t(axis)] < b.p[std::size_t(axis)]; });
    node.left = build(first, half);
    node.right = build(first + half, count - half);
  }
  nodes_[index] = node;
  return index;
}

// One dipole seen from q; within the point's own disc the distance is held
// at the disc's radius (the dipole's 1/r^2 would otherwise blow up next to a
// sample, where the disc it stands for subtends at most a half sphere).
double PointWinding::term(const Dipole& d, const Vec3& q) {
  const Vec3 r{d.p[0] - q[0], d.p[1] - q[1], d.p[2] - q[2]};
  const double r2 = std::max(r[0] * r[0] + r[1] * r[1] + r[2] * r[2], d.r2);
  return (d.an[0] * r[0] + d.an[1] * r[1] + d.an[2] * r[2]) / (r2 * std::sqrt(r2));
}

double PointWinding::operator()(const Vec3& q, double beta, std::size_t* work) const {
  if (nodes_.empty()) return 0;
  const double beta2 = beta * beta;
  double sum = 0;
  std::size_t terms = 0;
  std::uint32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    const Vec3 r{node.centre[0] - q[0], node.centre[1] - q[1], node.centre[2] - q[2]};
    const double d2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    if (d2 > beta2 * node.radius2 && d2 > 0) {
      // f(r + y) = r/|r|^3 + (I/|r|^3 - 3 r r^T/|r|^5) y, against a n.
      const double inv = 1.0 / std::sqrt(d2), inv3 = inv * inv * inv, inv5 = inv3 * inv * inv;
      double rMr = 0;
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k) rMr += r[j] * node.m1[std::size_t(j * 3 + k)] * r[k];
      const double trace = node.m1[0] + node.m1[4] + node.m1[8];
      sum += (node.n[0] * r[0] + node.n[1] * r[1] + node.n[2] * r[2]) * inv3 + trace * inv3 - 3.0 * rMr * inv5;
      ++terms;
    } else if (node.left == 0) {
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i) sum += term(pts_[i], q);
      terms += node.count;
    } else {
      stack[top++] = node.left;
      stack[top++] = node.right;
    }
  }
  if (work) *work += terms;
  return sum / (4.0 * kPi);
}

double PointWinding::exact(const Vec3& q) const {
  double sum = 0;
  for (const Dipole& d : pts_) sum += term(d, q);
  return sum / (4.0 * kPi);
}

}  // namespace isoz::input
