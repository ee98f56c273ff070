#include "isoz/core/reference/plane_fit.h"

#include "isoz/core/util/symmetric_eigen3.h"

namespace isoz {

Vec3 fittedPlaneNormal(const Vec3* points, std::size_t count) {
  if (count < 3) return {0, 0, 0};
  double c[3] = {0, 0, 0};
  for (std::size_t i = 0; i < count; ++i)
    for (int a = 0; a < 3; ++a) c[a] += points[i][a] / double(count);
  double m[3][3] = {};
  for (std::size_t i = 0; i < count; ++i)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) m[a][b] += (points[i][a] - c[a]) * (points[i][b] - c[b]);
  const SymmetricEigen3 eigen = symmetricEigen3(m);
  const int s = eigen.smallest();
  // Collinear points: two eigenvalues near zero, no plane.
  int zeros = 0;
  const double scale = eigen.values[0] + eigen.values[1] + eigen.values[2];
  for (int a = 0; a < 3; ++a) zeros += eigen.values[a] <= 1e-6 * scale;
  if (!(scale > 0) || zeros > 1) return {0, 0, 0};
  return eigen.vector(s);
}

}  // namespace isoz
