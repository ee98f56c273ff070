// Eigenvalues and eigenvectors of a symmetric 3x3 matrix by cyclic Jacobi
// rotations: the one solver of the codec (the decoder's local frames,
// local_frame.cpp, and the encoder's plane fit, reference/plane_fit.cpp).
//
// The decoder's frames are computed from it on both sides of the stream, so
// its arithmetic is part of the format: the sweep limit, the stopping
// threshold and the order of the rotations must not change, or the frames,
// and with them every coded residual, move.
#pragma once

#include <array>

namespace isoz {

struct SymmetricEigen3 {
  // values[i] belongs to the unit column vector {vectors[0][i], vectors[1][i], vectors[2][i]}.
  // Not sorted: the order is the one the rotations leave.
  std::array<double, 3> values{};
  std::array<std::array<double, 3>, 3> vectors{};

  // Column i as a vector.
  std::array<double, 3> vector(int i) const { return {vectors[0][i], vectors[1][i], vectors[2][i]}; }
  // The index of the smallest eigenvalue; among values within 1e-12 of each
  // other the first wins, so near ties resolve the same way on every machine.
  int smallest() const;
};

// m must be symmetric (only its upper triangle's pairs are assumed equal).
// Exact enough for the codec's small, well-conditioned matrices: it stops
// when the off-diagonal squares sum below 1e-30, after at most 50 sweeps.
SymmetricEigen3 symmetricEigen3(const double m[3][3]);

}  // namespace isoz
