// Exact closest-point queries on a triangle soup: an Embree 3 BVH (built once,
// in float) finds the candidate triangles, a callback measures them exactly in
// double precision (closest_point.h). Queries are thread-safe once built.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "isoz/core/mesh/polygon_mesh.h"

namespace isoz::metrics {

using Triangle = std::array<std::uint32_t, 3>;

class TriangleIndex {
 public:
  // positions and triangles must outlive the index. Embree's float copy of the
  // vertices is taken relative to origin; extent bounds |x - origin| for every
  // vertex and every query point (it sets the float rounding margin).
  TriangleIndex(const std::vector<Vec3>& positions, const std::vector<Triangle>& triangles, const Vec3& origin,
                double extent);
  ~TriangleIndex();
  TriangleIndex(const TriangleIndex&) = delete;
  TriangleIndex& operator=(const TriangleIndex&) = delete;

  struct Hit {
    Vec3 point;
    double distance2;
    std::uint32_t triangle;
  };
  // The closest point to q on the triangles. hint, if not null, is a point on
  // the surface (typically the previous query's answer): its distance to q
  // bounds the search.
  Hit closest(const Vec3& q, const Vec3* hint = nullptr) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace isoz::metrics
