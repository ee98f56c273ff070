// A grid's continuous iso level (trilinear interpolation between samples, what
// isoz's encoder and OpenVDB's volumeToMesh both approximate) sampled K times
// finer, so that volumeToMesh of the result is a reference surface whose own
// chord error is about 1/K² of volumeToMesh's at the grid's resolution.
//
// Only the cells the iso level crosses are resampled: a cell whose eight
// corners lie on one side holds no crossing, since trilinear interpolation
// is a convex combination of its corners. The other fine values are set by a
// signed flood fill (a sign change between two fine points puts both in a
// crossing cell, so the fill's scan never crosses the surface).
#pragma once

#include <openvdb/openvdb.h>

namespace isoz::bench {

struct Supersampled {
  openvdb::FloatGrid::Ptr grid;  // values minus iso: mesh it at iso 0 (shifted the same way)
  std::size_t crossingCells = 0;
};

// K >= 2. The fine grid's index i lies at the input's index i / K in world
// space (the input's transform, scaled first). Throws on active tiles (a
// narrow-band level set has none).
Supersampled supersampledNearIso(const openvdb::FloatGrid& grid, double iso, int k);

}  // namespace isoz::bench
