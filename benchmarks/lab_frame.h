// One frame of a sequence as isoz's intra encoder codes it and a decoder
// decodes it, for the labs that compare consecutive frames
// (sequence_predictors_lab.cpp, skip_potential_lab.cpp): the sign octree,
// the vertices' residuals and geometry parameters (of `options`: bins or
// --error), and the vertex positions, exact (the encoder's) and decoded
// (nearest bins, as `--nearest-bins` decodes), both in lattice coordinates
// of the frame's domain.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "isoz/core/codec/geometry_coding.h"
#include "isoz/core/codec/geometry_params.h"
#include "isoz/core/codec/local_frame.h"
#include "isoz/core/codec/surface_vertices.h"
#include "isoz/core/octree/cell_key.h"
#include "isoz/input.h"
#include "isoz/input/vertex_placement.h"

namespace isoz::bench {

struct LabFrame {
  SignOctree octree;
  GeometryResiduals residuals;
  GeometryParams params;
  std::vector<Vec3> exact;
  std::vector<Vec3> decoded;
};

inline LabFrame loadLabFrame(const std::string& path, const EncodeOptions& options) {
  const InputGrid grid = loadInput(path, {});
  LabFrame f{buildOctree(grid).octree, {}, {}, {}, {}};
  f.exact = placeVertices(grid, f.octree, surfaceVertices(f.octree), defaultPlacement(grid));
  f.residuals = geometryResiduals(f.octree, f.exact);
  f.params = chooseGeometryParams(options, {f.residuals});
  SheetFrameCache frames;
  const OctreeLevel& finest = f.octree.level(f.octree.depth());
  f.decoded.resize(f.exact.size());
  for (std::size_t i = 0; i < f.exact.size(); ++i) {
    const SurfaceVertex& v = f.residuals.vertices[i];
    Vec3 r;
    for (int a = 0; a < 3; ++a) r[a] = f.params.dequantize(a, f.params.quantize(a, f.residuals.residual[i][a]));
    const Vec3 p = frames.get(v.corners, v.edges).toCell(r);
    const Key k = finest[v.cell].key;
    f.decoded[i] = {double(keyX(k)) + p[0], double(keyY(k)) + p[1], double(keyZ(k)) + p[2]};
  }
  return f;
}

}  // namespace isoz::bench
