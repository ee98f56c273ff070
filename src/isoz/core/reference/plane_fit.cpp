#include "isoz/core/reference/plane_fit.h"

#include <cmath>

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
  // The smallest eigenvector by cyclic Jacobi rotations (3 x 3, well conditioned).
  double v[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int sweep = 0; sweep < 30; ++sweep) {
    if (m[0][1] * m[0][1] + m[0][2] * m[0][2] + m[1][2] * m[1][2] < 1e-24) break;
    for (int p = 0; p < 2; ++p)
      for (int q = p + 1; q < 3; ++q) {
        if (std::fabs(m[p][q]) < 1e-300) continue;
        const double theta = (m[q][q] - m[p][p]) / (2 * m[p][q]);
        const double t = (theta >= 0 ? 1 : -1) / (std::fabs(theta) + std::sqrt(theta * theta + 1));
        const double cs = 1 / std::sqrt(t * t + 1), sn = t * cs;
        for (int k = 0; k < 3; ++k) {  // m <- m J
          const double a = m[k][p], b = m[k][q];
          m[k][p] = cs * a - sn * b, m[k][q] = sn * a + cs * b;
        }
        for (int k = 0; k < 3; ++k) {  // m <- J^T m
          const double a = m[p][k], b = m[q][k];
          m[p][k] = cs * a - sn * b, m[q][k] = sn * a + cs * b;
        }
        for (int k = 0; k < 3; ++k) {
          const double a = v[k][p], b = v[k][q];
          v[k][p] = cs * a - sn * b, v[k][q] = sn * a + cs * b;
        }
      }
  }
  int s = 0;
  for (int a = 1; a < 3; ++a)
    if (m[a][a] < m[s][s]) s = a;
  // Collinear points: two eigenvalues near zero, no plane.
  int zeros = 0;
  const double scale = m[0][0] + m[1][1] + m[2][2];
  for (int a = 0; a < 3; ++a) zeros += m[a][a] <= 1e-6 * scale;
  if (!(scale > 0) || zeros > 1) return {0, 0, 0};
  return {v[0][s], v[1][s], v[2][s]};
}

}  // namespace isoz
