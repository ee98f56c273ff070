#include "isoz/core/util/symmetric_eigen3.h"

#include <cmath>

namespace isoz {

int SymmetricEigen3::smallest() const {
  int best = 0;
  for (int i = 1; i < 3; ++i)
    if (values[i] < values[best] - 1e-12) best = i;
  return best;
}

SymmetricEigen3 symmetricEigen3(const double in[3][3]) {
  // The decoder's frames depend on every operation below, in this order
  // (see the header): it was local_frame.cpp's smallestEigenvector.
  double m[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m[i][j] = in[i][j];
  double v[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int sweep = 0; sweep < 50; ++sweep) {
    const double off = m[0][1] * m[0][1] + m[0][2] * m[0][2] + m[1][2] * m[1][2];
    if (off < 1e-30) break;
    for (int p = 0; p < 2; ++p)
      for (int q = p + 1; q < 3; ++q) {
        if (std::fabs(m[p][q]) < 1e-300) continue;
        const double theta = (m[q][q] - m[p][p]) / (2 * m[p][q]);
        const double t = (theta >= 0 ? 1.0 : -1.0) / (std::fabs(theta) + std::sqrt(theta * theta + 1));
        const double c = 1 / std::sqrt(t * t + 1), s = t * c;
        for (int k = 0; k < 3; ++k) {  // m = J^T m J
          const double mkp = m[k][p], mkq = m[k][q];
          m[k][p] = c * mkp - s * mkq;
          m[k][q] = s * mkp + c * mkq;
        }
        for (int k = 0; k < 3; ++k) {
          const double mpk = m[p][k], mqk = m[q][k];
          m[p][k] = c * mpk - s * mqk;
          m[q][k] = s * mpk + c * mqk;
        }
        for (int k = 0; k < 3; ++k) {
          const double vkp = v[k][p], vkq = v[k][q];
          v[k][p] = c * vkp - s * vkq;
          v[k][q] = s * vkp + c * vkq;
        }
      }
  }
  SymmetricEigen3 r;
  for (int i = 0; i < 3; ++i) {
    r.values[i] = m[i][i];
    for (int j = 0; j < 3; ++j) r.vectors[i][j] = v[i][j];
  }
  return r;
}

}  // namespace isoz
