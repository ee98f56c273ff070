#include "isoz/core/reference/smooth_fit_system.h"

#include <algorithm>

#include "isoz/core/reference/smooth_motion.h"

namespace isoz {
namespace {

// The neighbour slot of node d seen from node c, both corners of one grid
// cell (corner bits: x 1, y 2, z 4).
int slot(int c, int d) {
  const int dx = (d & 1) - (c & 1), dy = (d >> 1 & 1) - (c >> 1 & 1), dz = (d >> 2) - (c >> 2);
  return (dz + 1) * 9 + (dy + 1) * 3 + (dx + 1);
}

// The inverse of a symmetric positive definite 3x3 block (row major), by
// cofactors; the identity where it is singular (no preconditioning there).
void invert(const double* a, double* out) {
  const double c00 = a[4] * a[8] - a[5] * a[7], c01 = a[5] * a[6] - a[3] * a[8], c02 = a[3] * a[7] - a[4] * a[6];
  const double det = a[0] * c00 + a[1] * c01 + a[2] * c02;
  if (!(det > 0)) {
    for (int k = 0; k < 9; ++k) out[k] = k % 4 == 0 ? 1 : 0;
    return;
  }
  const double s = 1 / det;
  out[0] = c00 * s, out[1] = (a[2] * a[7] - a[1] * a[8]) * s, out[2] = (a[1] * a[5] - a[2] * a[4]) * s;
  out[3] = c01 * s, out[4] = (a[0] * a[8] - a[2] * a[6]) * s, out[5] = (a[2] * a[3] - a[0] * a[5]) * s;
  out[6] = c02 * s, out[7] = (a[1] * a[6] - a[0] * a[7]) * s, out[8] = (a[0] * a[4] - a[1] * a[3]) * s;
}

double dot(const std::vector<Vec3>& u, const std::vector<Vec3>& v) {
  double s = 0;
  for (std::size_t i = 0; i < u.size(); ++i) s += u[i][0] * v[i][0] + u[i][1] * v[i][1] + u[i][2] * v[i][2];
  return s;
}

}  // namespace

SmoothFitSystem::SmoothFitSystem(const SmoothMotion& grid, const std::vector<Vec3>& anchorAt, double smooth,
                                 double anchor)
    : grid_(grid), n_(grid.nodes.size()), blocks_(n_ * 27 * 9, 0.0), present_(n_, 0), b_(n_, Vec3{0, 0, 0}) {
  const int K = grid.nodesPerAxis;
  const int centre = 13, step[3] = {14, 16, 22};  // slots of the +x, +y, +z neighbour
  for (int z = 0; z < K; ++z)
    for (int y = 0; y < K; ++y)
      for (int x = 0; x < K; ++x) {
        const std::size_t i = grid.node(x, y, z);
        double* d = block(i, centre);
        for (int a = 0; a < 3; ++a) d[a * 4] += anchor, b_[i][a] += anchor * anchorAt[i][a];
        present_[i] |= 1u << centre;
        const int c[3] = {x, y, z};
        for (int e = 0; e < 3; ++e) {
          if (c[e] + 1 >= K) continue;
          // (D_i - D_j)^2 smooth: +smooth on both diagonals, -smooth between.
          const std::size_t j = grid.node(x + (e == 0), y + (e == 1), z + (e == 2));
          double* dj = block(j, centre);
          double* ij = block(i, step[e]);
          double* ji = block(j, 26 - step[e]);
          for (int a = 0; a < 3; ++a) d[a * 4] += smooth, dj[a * 4] += smooth, ij[a * 4] -= smooth, ji[a * 4] -= smooth;
          present_[i] |= 1u << step[e];
          present_[j] |= 1u << (26 - step[e]);
        }
      }
}

void SmoothFitSystem::add(const std::vector<MotionPair>& pairs, double sign) {
  // Consecutive pairs mostly share a cell (they come in the previous frame's
  // vertex order): a run's terms are summed per corner pair in a local
  // table (36 corner pairs x 6 entries of m m^T, both symmetric) and written
  // to the blocks once a run.
  double local[8][8][6];
  double rhs[8][3];
  std::size_t cell[8];
  bool open = false;
  auto flush = [&] {
    if (!open) return;
    for (int c = 0; c < 8; ++c) {
      for (int a = 0; a < 3; ++a) b_[cell[c]][a] += sign * rhs[c][a];
      for (int d = c; d < 8; ++d) {
        const double* s = local[c][d];
        const double m[9] = {s[0], s[1], s[2], s[1], s[3], s[4], s[2], s[4], s[5]};  // m m^T is symmetric
        double* cd = block(cell[c], slot(c, d));
        for (int k = 0; k < 9; ++k) cd[k] += sign * m[k];
        present_[cell[c]] |= 1u << slot(c, d);
        if (d == c) continue;
        double* dc = block(cell[d], slot(d, c));  // the transpose: the same symmetric block
        for (int k = 0; k < 9; ++k) dc[k] += sign * m[k];
        present_[cell[d]] |= 1u << slot(d, c);
      }
    }
    open = false;
  };
  for (const MotionPair& q : pairs) {
    std::size_t n[8];
    double w[8];
    grid_.weights(q.p, n, w);
    if (!open || n[0] != cell[0]) {  // n[0] names the cell, and so all 8
      flush();
      std::copy(n, n + 8, cell);
      std::fill(&local[0][0][0], &local[0][0][0] + 8 * 8 * 6, 0.0);
      std::fill(&rhs[0][0], &rhs[0][0] + 8 * 3, 0.0);
      open = true;
    }
    const double mm[6] = {q.m[0] * q.m[0], q.m[0] * q.m[1], q.m[0] * q.m[2],
                          q.m[1] * q.m[1], q.m[1] * q.m[2], q.m[2] * q.m[2]};
    for (int c = 0; c < 8; ++c) {
      for (int a = 0; a < 3; ++a) rhs[c][a] += w[c] * q.m[a] * q.t;
      for (int d = c; d < 8; ++d) {
        const double wcd = w[c] * w[d];
        for (int k = 0; k < 6; ++k) local[c][d][k] += wcd * mm[k];
      }
    }
  }
  flush();
}

void SmoothFitSystem::multiply(const std::vector<Vec3>& v, std::vector<Vec3>& y) const {
  const int K = grid_.nodesPerAxis;
  const std::ptrdiff_t sy = K, sz = std::ptrdiff_t(K) * K;
  y.assign(n_, Vec3{0, 0, 0});
  for (std::size_t i = 0; i < n_; ++i) {
    double s0 = 0, s1 = 0, s2 = 0;
    for (std::uint32_t bits = present_[i]; bits; bits &= bits - 1) {
      const int k = __builtin_ctz(bits);
      const std::ptrdiff_t j = std::ptrdiff_t(i) + (k % 3 - 1) + (k / 3 % 3 - 1) * sy + (k / 9 - 1) * sz;
      const double* a = block(i, k);
      const Vec3& u = v[std::size_t(j)];
      s0 += a[0] * u[0] + a[1] * u[1] + a[2] * u[2];
      s1 += a[3] * u[0] + a[4] * u[1] + a[5] * u[2];
      s2 += a[6] * u[0] + a[7] * u[1] + a[8] * u[2];
    }
    y[i] = {s0, s1, s2};
  }
}

int SmoothFitSystem::solve(std::vector<Vec3>& x, double tolerance) const {
  std::vector<double> inverse(n_ * 9);
  for (std::size_t i = 0; i < n_; ++i) invert(block(i, 13), &inverse[i * 9]);
  auto precondition = [&](const std::vector<Vec3>& r, std::vector<Vec3>& z) {
    for (std::size_t i = 0; i < n_; ++i) {
      const double* m = &inverse[i * 9];
      z[i] = {m[0] * r[i][0] + m[1] * r[i][1] + m[2] * r[i][2], m[3] * r[i][0] + m[4] * r[i][1] + m[5] * r[i][2],
              m[6] * r[i][0] + m[7] * r[i][1] + m[8] * r[i][2]};
    }
  };
  std::vector<Vec3> r(n_), z(n_), Ap;
  multiply(x, Ap);
  for (std::size_t i = 0; i < n_; ++i)
    for (int a = 0; a < 3; ++a) r[i][a] = b_[i][a] - Ap[i][a];
  precondition(r, z);
  std::vector<Vec3> p = z;
  double rz = dot(r, z), rr = dot(r, r);
  // On the residual itself, not the preconditioned one: the stop of the
  // unpreconditioned solver this replaced.
  const double stop = tolerance * tolerance * std::max(1.0, dot(b_, b_));
  int it = 0;
  for (; it < 2000 && rr > stop; ++it) {
    multiply(p, Ap);
    const double pAp = dot(p, Ap);
    if (!(pAp > 0)) break;
    const double alpha = rz / pAp;
    for (std::size_t i = 0; i < n_; ++i)
      for (int a = 0; a < 3; ++a) x[i][a] += alpha * p[i][a], r[i][a] -= alpha * Ap[i][a];
    precondition(r, z);
    const double next = dot(r, z);
    for (std::size_t i = 0; i < n_; ++i)
      for (int a = 0; a < 3; ++a) p[i][a] = z[i][a] + next / rz * p[i][a];
    rz = next;
    rr = dot(r, r);
  }
  return it;
}

}  // namespace isoz
