#include "isoz/input/winding_number.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

namespace isoz::input {
namespace {

using Vec3 = WindingNumber::Vec3;
constexpr double kInv4Pi = 0.07957747154594767;  // 1 / (4 pi)
constexpr std::uint32_t kLeafTriangles = 8;
constexpr std::uint32_t kParallelBelow = 1u << 14;  // ranges smaller than this build serially

inline Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }

// Nodes of the subtree over `count` triangles: the layout is fixed by the
// counts alone (median splits), so both halves can be built in parallel into
// slots known in advance.
std::uint32_t subtreeNodes(std::uint32_t count) {
  if (count <= kLeafTriangles) return 1;
  return 1 + subtreeNodes(count / 2) + subtreeNodes(count - count / 2);
}

}  // namespace

double solidAngle(const Vec3& pa, const Vec3& pb, const Vec3& pc, const Vec3& q) {
  const Vec3 a = sub(pa, q), b = sub(pb, q), c = sub(pc, q);
  const double la = norm(a), lb = norm(b), lc = norm(c);
  const double det = dot(a, cross(b, c));
  // q in the triangle's plane (or a degenerate triangle): no solid angle;
  // atan2(0, negative) would say 2 pi.
  if (det == 0) return 0;
  const double den = la * lb * lc + dot(a, b) * lc + dot(b, c) * la + dot(c, a) * lb;
  return 2.0 * std::atan2(det, den);
}

WindingNumber::WindingNumber(const std::vector<std::array<float, 3>>& points,
                             const std::vector<std::array<std::uint32_t, 3>>& triangles, double beta)
    : beta2_(beta * beta) {
  if (triangles.size() >= std::numeric_limits<std::uint32_t>::max() / 2)
    throw std::length_error("too many triangles for the winding-number tree");
  tris_.resize(triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t)
    for (int k = 0; k < 3; ++k)
      if (triangles[t][k] >= points.size())
        throw std::out_of_range("a triangle refers to a vertex that does not exist");
  std::vector<std::uint32_t> order(triangles.size());
  for (std::size_t t = 0; t < order.size(); ++t) order[t] = std::uint32_t(t);
  // Unsorted copies first; build() sorts `order`, and tris_ follows it below.
  std::vector<Tri> input(triangles.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, triangles.size(), 4096),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t t = r.begin(); t != r.end(); ++t) {
                        auto v = [&](int k) {
                          const std::array<float, 3>& p = points[triangles[t][k]];
                          return Vec3{p[0], p[1], p[2]};
                        };
                        input[t] = {v(0), v(1), v(2)};
                      }
                    });
  tris_ = input;  // build() partitions tris_ in place through `order`
  if (tris_.empty()) return;
  nodes_.resize(subtreeNodes(std::uint32_t(tris_.size())));
  build(order);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tris_.size(), 4096),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t t = r.begin(); t != r.end(); ++t) tris_[t] = input[order[t]];
                    });
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nodes_.size(), 64),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t n = r.begin(); n != r.end(); ++n) computeExpansion(nodes_[n]);
                    });
}

// Median splits along the longest side of the centroids' box. The node of
// a range of `order` goes to the slot given by the preorder layout of
// subtreeNodes(): the root of a subtree first, then its left subtree.
void WindingNumber::build(std::vector<std::uint32_t>& order) {
  struct Job {
    std::uint32_t slot, first, count;
  };
  auto centroid = [&](std::uint32_t t, int axis) {
    const Tri& tr = tris_[t];
    return tr.a[axis] + tr.b[axis] + tr.c[axis];
  };
  std::function<void(Job)> run = [&](Job j) {
    Node& node = nodes_[j.slot];
    node.first = j.first, node.count = j.count;
    if (j.count <= kLeafTriangles) return;
    double lo[3], hi[3];
    for (int a = 0; a < 3; ++a) lo[a] = std::numeric_limits<double>::infinity(), hi[a] = -lo[a];
    for (std::uint32_t i = j.first; i < j.first + j.count; ++i)
      for (int a = 0; a < 3; ++a) {
        const double c = centroid(order[i], a);
        lo[a] = std::min(lo[a], c), hi[a] = std::max(hi[a], c);
      }
    int axis = 0;
    for (int a = 1; a < 3; ++a)
      if (hi[a] - lo[a] > hi[axis] - lo[axis]) axis = a;
    const std::uint32_t half = j.count / 2;
    std::nth_element(order.begin() + j.first, order.begin() + j.first + half, order.begin() + j.first + j.count,
                     [&](std::uint32_t x, std::uint32_t y) { return centroid(x, axis) < centroid(y, axis); });
    const Job left{j.slot + 1, j.first, half};
    const Job right{j.slot + 1 + subtreeNodes(half), j.first + half, j.count - half};
    node.left = left.slot, node.right = right.slot;
    if (j.count >= kParallelBelow)
      tbb::parallel_invoke([&] { run(left); }, [&] { run(right); });
    else
      run(left), run(right);
  };
  run(Job{0, 0, std::uint32_t(order.size())});
}

void WindingNumber::computeExpansion(Node& node) const {
  // Centre: area-weighted centroid (the vertex mean when all areas are 0).
  Vec3 centre{0, 0, 0};
  double area = 0;
  for (std::uint32_t t = node.first; t < node.first + node.count; ++t) {
    const Tri& tr = tris_[t];
    const double a = 0.5 * norm(cross(sub(tr.b, tr.a), sub(tr.c, tr.a)));
    for (int k = 0; k < 3; ++k) centre[k] += a * (tr.a[k] + tr.b[k] + tr.c[k]) / 3.0;
    area += a;
  }
  if (area > 0) {
    for (double& c : centre) c /= area;
  } else {
    centre = {0, 0, 0};
    for (std::uint32_t t = node.first; t < node.first + node.count; ++t)
      for (int k = 0; k < 3; ++k) centre[k] += (tris_[t].a[k] + tris_[t].b[k] + tris_[t].c[k]) / (3.0 * node.count);
  }
  node.centre = centre;
  node.radius2 = 0;
  double m1[3][3] = {}, m2[3][3][3] = {};  // m1[j][i], m2[i][j][k]
  Vec3 n{0, 0, 0};
  for (std::uint32_t t = node.first; t < node.first + node.count; ++t) {
    const Tri& tr = tris_[t];
    const Vec3 y[3] = {sub(tr.a, centre), sub(tr.b, centre), sub(tr.c, centre)};
    for (const Vec3& v : y) node.radius2 = std::max(node.radius2, dot(v, v));
    const Vec3 c2 = cross(sub(tr.b, tr.a), sub(tr.c, tr.a));
    const Vec3 an{0.5 * c2[0], 0.5 * c2[1], 0.5 * c2[2]};  // area times unit normal
    const Vec3 s{y[0][0] + y[1][0] + y[2][0], y[0][1] + y[1][1] + y[2][1], y[0][2] + y[1][2] + y[2][2]};
    for (int i = 0; i < 3; ++i) {
      n[i] += an[i];
      for (int j = 0; j < 3; ++j) {
        m1[j][i] += an[i] * s[j] / 3.0;  // integral of y_j over the triangle: area * centroid_j
        for (int k = 0; k < 3; ++k)      // integral of y_j y_k: area / 12 * (sum over vertices of y_j y_k + s_j s_k)
          m2[i][j][k] += an[i] * (y[0][j] * y[0][k] + y[1][j] * y[1][k] + y[2][j] * y[2][k] + s[j] * s[k]) / 12.0;
      }
    }
  }
  node.n = n;
  node.trace1 = m1[0][0] + m1[1][1] + m1[2][2];
  auto sym = [](const double(&m)[3][3], double* out) {
    out[0] = m[0][0], out[1] = m[1][1], out[2] = m[2][2];
    out[3] = 0.5 * (m[0][1] + m[1][0]), out[4] = 0.5 * (m[0][2] + m[2][0]), out[5] = 0.5 * (m[1][2] + m[2][1]);
  };
  sym(m1, node.m1.data());
  for (int i = 0; i < 3; ++i) {
    sym(m2[i], node.m2.data() + 6 * i);
    node.u[i] = 2.0 * (m2[0][i][0] + m2[1][i][1] + m2[2][i][2]) + (m2[i][0][0] + m2[i][1][1] + m2[i][2][2]);
  }
}

double WindingNumber::solidAngles(std::uint32_t first, std::uint32_t count, const Vec3& q) const {
  double sum = 0;
  for (std::uint32_t t = first; t < first + count; ++t) sum += solidAngle(tris_[t].a, tris_[t].b, tris_[t].c, q);
  return sum;
}

double WindingNumber::operator()(const Vec3& q) const { return evaluateWith(q, beta2_); }

double WindingNumber::operator()(const Vec3& q, double beta, std::size_t* work) const {
  return evaluateWith(q, beta * beta, work);
}

double WindingNumber::evaluateWith(const Vec3& q, double beta2, std::size_t* work) const {
  if (nodes_.empty()) return 0;
  std::size_t terms = 0;
  std::uint32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  double sum = 0;  // 4 pi w
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    const Vec3 r = sub(node.centre, q);  // from q to the expansion centre
    const double r2 = dot(r, r);
    if (r2 > beta2 * node.radius2) {
      const double inv = 1.0 / std::sqrt(r2), inv2 = inv * inv, inv3 = inv2 * inv, inv5 = inv3 * inv2,
                   inv7 = inv5 * inv2;
      auto quad = [&](const double* m) {  // r.M.r for a symmetric M stored as xx yy zz xy xz yz
        return m[0] * r[0] * r[0] + m[1] * r[1] * r[1] + m[2] * r[2] * r[2] +
               2.0 * (m[3] * r[0] * r[1] + m[4] * r[0] * r[2] + m[5] * r[1] * r[2]);
      };
      const double order0 = dot(r, node.n) * inv3;
      const double order1 = node.trace1 * inv3 - 3.0 * quad(node.m1.data()) * inv5;
      const double cubic =
          r[0] * quad(node.m2.data()) + r[1] * quad(node.m2.data() + 6) + r[2] * quad(node.m2.data() + 12);
      const double order2 = -1.5 * dot(node.u, r) * inv5 + 7.5 * cubic * inv7;
      sum += order0 + order1 + order2;
      ++terms;
    } else if (node.left == 0) {
      sum += solidAngles(node.first, node.count, q);
      terms += node.count;
    } else {
      stack[top++] = node.right;
      stack[top++] = node.left;
    }
  }
  if (work) *work += terms;
  return sum * kInv4Pi;
}

double WindingNumber::exact(const Vec3& q) const { return solidAngles(0, std::uint32_t(tris_.size()), q) * kInv4Pi; }

void WindingNumber::evaluate(const std::vector<Vec3>& queries, std::vector<double>& out) const {
  out.resize(queries.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, queries.size(), 256),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) out[i] = (*this)(queries[i]);
                    });
}

}  // namespace isoz::input
