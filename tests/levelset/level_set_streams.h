// Streams for the level set tests: OpenVDB level sets encoded with geometry
// (QEF placement, the default bins, as `isoz encode` does), in bricks.
#pragma once

#include <vector>

#include <openvdb/openvdb.h>

#include "isoz/codec.h"
#include "isoz/input.h"
#include "isoz/input/vertex_placement.h"

namespace isoz::test {

inline std::vector<std::uint8_t> encodeLevelSet(openvdb::FloatGrid::Ptr grid, int brickLevel,
                                                const std::string& name = "") {
  InputGrid in = inputFromGrid(grid);
  if (!name.empty()) in.name = name;
  std::vector<Vec3> positions;
  BuiltOctree built = buildOctreeAndPlace(in, defaultPlacement(in), positions);
  EncodeOptions opt;
  opt.brickLevel = brickLevel;
  return encodeStream(std::move(built.octree), built.header, opt, nullptr, &positions);
}

}  // namespace isoz::test
