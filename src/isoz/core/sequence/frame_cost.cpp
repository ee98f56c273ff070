#include "isoz/core/sequence/frame_cost.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include "isoz/core/codec/geometry_params.h"
#include "isoz/core/mesh/dual_contour.h"
#include "isoz/core/mesh/polygon_mesh.h"

namespace isoz {

std::vector<Vec3> inputNormals(const SignOctree& octree, const std::vector<Vec3>& positions, PolygonMesh* faces) {
  const std::size_t n = positions.size();
  std::vector<Vec3> normal(n, Vec3{0, 0, 0});
  DualContourMesh dc = dualContour(octree);
  // The unit cells' sheets come first, in surfaceVertices' order; the face
  // vertices after them keep their predicted positions.
  if (dc.mesh.positions.size() < n) return normal;
  for (std::size_t i = 0; i < n; ++i) dc.mesh.positions[i] = positions[i];
  const PolygonMesh& m = dc.mesh;
  for (std::size_t f = 0; f < m.faceCount(); ++f) {
    const std::uint32_t* v = m.face(f);
    const std::size_t k = m.faceSize(f);
    const Vec3 a = newellNormal(m, f);  // twice the face's area vector: area-weighted normals
    for (std::size_t j = 0; j < k; ++j)
      if (v[j] < n)
        for (int c = 0; c < 3; ++c) normal[v[j]][c] += a[c];
  }
  for (Vec3& a : normal) {
    const double l = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    if (l > 0)
      for (double& c : a) c /= l;
  }
  if (faces) *faces = std::move(dc.mesh);
  return normal;
}

Distortion measureDistortion(const std::vector<Vec3>& normals, const std::vector<Vec3>& input,
                             const std::vector<Vec3>& decoded, double bound, double slide) {
  Distortion d;
  const std::size_t n = std::min({normals.size(), input.size(), decoded.size()});
  // Without a slide rule the slides are not measured: chooseCoding and
  // keepsRules compare them only with an infinite rule then, which none
  // passes (and std::max never keeps a NaN), so the choice is the same.
  const bool slides = slide < std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    const double along = distanceAlongNormal(decoded[i], input[i], normals[i]);
    d.squared += along * along;
    d.largest = std::max(d.largest, along);
    d.beyond += along > bound;
    if (!slides) continue;
    const double slid = distanceAlongPlane(decoded[i], input[i], normals[i]);
    d.largestSlide = std::max(d.largestSlide, slid);
    d.slid += slid > slide;
  }
  return d;
}

FrameCost FrameCost::forError(double normalError) {
  FrameCost c;
  if (normalError > 0) c.lambda = kLambdaTimesError2 / (normalError * normalError);
  c.bound = std::max(kQuarterVoxel, 2 * normalError);
  return c;
}

double FrameCost::slideFor(double normalError, double tangentError) {
  if (!(normalError > 0)) return std::numeric_limits<double>::infinity();
  const double t = tangentError > 0 ? tangentError : tangentErrorFor(normalError);
  return std::max(kQuarterVoxel, kSlideTimesTangentError * t);
}

}  // namespace isoz
