// Winding number of a point cloud with normals: Barill, Dickson, Schmidt,
// Levin & Jacobson, "Fast Winding Numbers for Soups and Clouds" (2018), §4.
//
// Each point p_i with unit normal n_i stands for a piece of surface of area
// a_i, a dipole: w(q) = sum a_i n_i . (p_i - q) / (4 pi |p_i - q|^3). It is
// about 1 inside and 0 outside a closed surface sampled with outward normals
// (about -1 inside with inward ones), and degrades gracefully where the
// samples have holes.
//
// Areas: a_i = pi r_i^2 with r_i the distance to the k-th nearest neighbour
// divided by sqrt(k) (the disc that k neighbours share), found with a uniform
// grid. Evaluation: a bounding-volume tree; a node whose centre is farther
// than beta times its radius from q is summed by its order-1 expansion
// (enough for points, the paper's section 4), a nearer leaf point by point.
//
// Standard C++ and TBB only: nothing here depends on OpenVDB.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace isoz::input {

// a_i for every point: pi (d_k / sqrt(k))^2 with d_k the distance to the k-th
// nearest other point (fewer than k + 1 points: all of them).
std::vector<double> pointAreas(const std::vector<std::array<float, 3>>& points, int k = 20);

class PointWinding {
 public:
  using Vec3 = std::array<double, 3>;

  // `normals` need not be unit length (they are normalised; a zero normal
  // contributes nothing); `areas` as pointAreas gives them.
  PointWinding(const std::vector<std::array<float, 3>>& points, const std::vector<std::array<float, 3>>& normals,
               const std::vector<double>& areas, double beta = 2.0);

  double operator()(const Vec3& q) const { return (*this)(q, beta_); }
  // With `work`, adds the terms summed (far-field nodes and points).
  double operator()(const Vec3& q, double beta, std::size_t* work = nullptr) const;
  // The exact dipole sum over every point (for tests).
  double exact(const Vec3& q) const;

  std::size_t pointCount() const { return pts_.size(); }

 private:
  struct Dipole {
    Vec3 p, an;  // position, area * unit normal
    double r2;   // squared disc radius (a / pi): closer than this, the term is softened
  };
  struct Node {
    Vec3 centre{};               // area-weighted centroid
    double radius2 = 0;          // squared distance from centre to its farthest point
    Vec3 n{};                    // order 0: sum of a n
    std::array<double, 9> m1{};  // order 1: sum of a (p - centre)_j n_k, as [j * 3 + k]
    std::uint32_t first = 0, count = 0, left = 0, right = 0;
  };
  std::uint32_t build(std::uint32_t first, std::uint32_t count);
  static double term(const Dipole& d, const Vec3& q);

  std::vector<Dipole> pts_;  // in tree order
  std::vector<Node> nodes_;
  double beta_;
};

}  // namespace isoz::input
