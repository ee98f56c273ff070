#include "isoz/core/codec/local_frame.h"

#include <cmath>

#include "isoz/core/octree/cell_sheets.h"
#include "isoz/core/util/symmetric_eigen3.h"

namespace isoz {
namespace {

using V3 = std::array<double, 3>;

double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V3 cross(const V3& a, const V3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
// Midpoint of edge e in cell-local coordinates [0, 1]^3.
V3 edgeMidpoint(int e) {
  V3 p{};
  const int c = edgeCorner0(e);
  for (int a = 0; a < 3; ++a) p[a] = (c >> a) & 1;
  p[edgeAxis(e)] = 0.5;
  return p;
}

V3 normalized(V3 v) {
  const double n = std::sqrt(dot(v, v));
  return {v[0] / n, v[1] / n, v[2] / n};
}

}  // namespace

LocalFrame computeSheetFrame(std::uint8_t corners, std::uint16_t edges) {
  LocalFrame f;
  int n = 0;
  for (int e = 0; e < 12; ++e)
    if (edges >> e & 1) {
      const V3 m = edgeMidpoint(e);
      for (int a = 0; a < 3; ++a) f.origin[a] += m[a];
      ++n;
    }
  if (n == 0) {  // not a sheet: an identity frame keeps callers safe
    f.axis = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
    f.origin = {0.5, 0.5, 0.5};
    return f;
  }
  for (double& c : f.origin) c /= n;
  double cov[3][3] = {};
  for (int e = 0; e < 12; ++e)
    if (edges >> e & 1) {
      const V3 m = edgeMidpoint(e);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) cov[i][j] += (m[i] - f.origin[i]) * (m[j] - f.origin[j]);
    }
  // The normal: the direction of least spread of the crossed edges' midpoints.
  const SymmetricEigen3 eigen = symmetricEigen3(cov);
  V3 z = normalized(eigen.vector(eigen.smallest()));
  // Orient from inside to outside: the mean outside corner minus the mean inside one.
  V3 outward{0, 0, 0};
  for (int c = 0; c < 8; ++c) {
    const double s = (corners >> c & 1) ? -1.0 : 1.0;
    for (int a = 0; a < 3; ++a) outward[a] += s * ((c >> a) & 1);
  }
  double side = dot(z, outward);
  if (std::fabs(side) < 1e-9) side = z[0] != 0 ? z[0] : (z[1] != 0 ? z[1] : z[2]);
  if (side < 0) z = {-z[0], -z[1], -z[2]};
  V3 x{1, 0, 0};
  V3 px{x[0] - dot(x, z) * z[0], x[1] - dot(x, z) * z[1], x[2] - dot(x, z) * z[2]};
  if (dot(px, px) < 1e-6) {
    const V3 y{0, 1, 0};
    px = {y[0] - dot(y, z) * z[0], y[1] - dot(y, z) * z[1], y[2] - dot(y, z) * z[2]};
  }
  f.axis[0] = normalized(px);
  f.axis[2] = z;
  f.axis[1] = cross(z, f.axis[0]);
  return f;
}

}  // namespace isoz
