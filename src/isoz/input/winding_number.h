// Generalized winding number of a triangle mesh of any quality (open, non-
// manifold, a soup): Jacobson, Kavan & Sorkine-Hornung, "Robust Inside-Outside
// Segmentation using Generalized Winding Numbers" (2013), evaluated fast with
// the hierarchy of Barill, Dickson, Schmidt, Levin & Jacobson, "Fast Winding
// Numbers for Soups and Clouds" (2018).
//
// w(q) = 1/(4 pi) * sum over the triangles of their signed solid angle seen
// from q (Van Oosterom & Strackee 1983). It is 1 inside and 0 outside a
// closed, outward-oriented surface, and varies smoothly through holes, so
// w >= 0.5 is a robust inside test for scans with holes and for soups.
//
// The fast evaluation: a bounding-volume tree over the triangles; each node
// keeps its order-0, 1 and 2 Taylor coefficients of the dipole field about
// its area-weighted centre. A node whose centre is farther than beta times its
// radius from q is summed with the expansion, a nearer leaf exactly. beta = 2
// (the paper's choice) keeps the error far below 0.01 in practice.
//
// Standard C++ and TBB only: nothing here depends on OpenVDB.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace isoz::input {

class WindingNumber {
 public:
  using Vec3 = std::array<double, 3>;

  // Builds the tree (TBB-parallel). Triangles index `points`; an index out of
  // range throws std::out_of_range.
  WindingNumber(const std::vector<std::array<float, 3>>& points,
                const std::vector<std::array<std::uint32_t, 3>>& triangles, double beta = 2.0);

  // Fast (hierarchical) winding number at q.
  double operator()(const Vec3& q) const;
  // The same with another accuracy (a larger beta opens more nodes: slower,
  // closer to exact). With `work`, adds the number of terms summed (far-field
  // nodes and exact triangles) to it: what the query cost.
  double operator()(const Vec3& q, double beta, std::size_t* work = nullptr) const;

  // The exact sum of solid angles over every triangle (O(triangles); for tests
  // and benchmarks).
  double exact(const Vec3& q) const;

  // w at every query (TBB-parallel).
  void evaluate(const std::vector<Vec3>& queries, std::vector<double>& out) const;

  std::size_t nodeCount() const { return nodes_.size(); }
  std::size_t triangleCount() const { return tris_.size(); }

 private:
  struct Tri {
    Vec3 a, b, c;
  };
  // The far field of a node, f(r + y) = r/|r|^3 + J y + H[y, y] / 2 with J
  // and H the derivatives of x/|x|^3 at r (from q to the centre), integrated
  // against n dA over the node's triangles, reduces to
  //   (r.n)/|r|^3 + tr(M1)/|r|^3 - 3 (r.M1.r)/|r|^5
  //   - 3/2 (u.r)/|r|^5 + 15/2 sum_i r_i (r.M2_i.r)/|r|^7
  // with M1_ji = integral of y_j n_i, M2_i,jk = integral of y_j y_k n_i and
  // u_i = 2 sum_k M2_k,ik + sum_j M2_i,jj (the trace terms of H).
  struct Node {
    Vec3 centre{};                       // area-weighted centroid of the node's triangles
    double radius2 = 0;                  // squared distance from centre to its farthest vertex
    Vec3 n{};                            // order 0: sum of area * normal
    double trace1 = 0;                   // order 1: tr(M1)
    std::array<double, 6> m1{};          // order 1: symmetric part of M1 (xx yy zz xy xz yz)
    Vec3 u{};                            // order 2: the trace terms
    std::array<double, 18> m2{};         // order 2: M2_i for i = 0, 1, 2, each as xx yy zz xy xz yz
    std::uint32_t first = 0, count = 0;  // leaf: triangles [first, first + count)
    std::uint32_t left = 0, right = 0;   // inner: children (0 for a leaf)
  };

  void build(std::vector<std::uint32_t>& order);  // the nodes' topology; sorts `order` into tree order
  void computeExpansion(Node& node) const;
  double evaluateWith(const Vec3& q, double beta2, std::size_t* work = nullptr) const;
  double solidAngles(std::uint32_t first, std::uint32_t count, const Vec3& q) const;

  std::vector<Tri> tris_;  // in tree order
  std::vector<Node> nodes_;
  double beta2_;
};

// Van Oosterom & Strackee (1983): the signed solid angle of triangle abc seen
// from q, in steradians: positive when q lies behind the triangle's
// right-hand normal (inside, for an outward-oriented closed mesh).
double solidAngle(const WindingNumber::Vec3& a, const WindingNumber::Vec3& b, const WindingNumber::Vec3& c,
                  const WindingNumber::Vec3& q);

}  // namespace isoz::input
