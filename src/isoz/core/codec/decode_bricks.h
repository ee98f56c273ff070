// decodeStreamBricks: a whole stream decoded brick by brick, each brick
// handed over as soon as it is decoded and then dropped, so that no octree of
// the whole domain is ever held (decodeStream joins them; decodeSurfaceByBricks,
// decoder.h / core/mesh/brick_surface.cpp, meshes them one by one instead).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "isoz/codec.h"
#include "isoz/core/codec/geometry_coding.h"

namespace isoz {

struct DecodedBrick {
  std::size_t index = 0;               // in brick order (the breadth-first order of level B)
  Key key = 0;                         // its level-B cell
  const SignOctree* octree = nullptr;  // complete, in the brick's own coordinates
  // Its vertices, positions in the brick's lattice coordinates. The consumer
  // may take the arrays: the brick's geometry is dropped after the call.
  DecodedGeometry* geometry = nullptr;
  std::array<double, 3> offset{};               // brick lattice -> whole lattice (bricks.h, brickOffset)
  bool streamHasGeometry = false;               // the positions are decoded ones (else predictions)
  const StreamHeader* header = nullptr;         // the stream's (its domain origin and transform)
  const std::vector<Key>* brickKeys = nullptr;  // every brick's level-B cell, by index
};

// Called from the decoding threads, for several bricks at once.
using BrickConsumer = std::function<void(const DecodedBrick&)>;

// decodeStream for a whole stream (throws std::invalid_argument for a prefix
// or a region), with every brick passed to `consume` instead of joined. The
// result's octree holds the top only (levels 0..B), `vertices` and
// `vertexPositions` stay empty (`surfaceVertices` counts them). Unlike
// decodeStream it does not compare the signs on faces shared by two bricks:
// the consumer must (checkBrickSeams or brickSeamFailure on the bricks'
// faces, decode_checks.h).
Decoded decodeStreamBricks(const std::uint8_t* data, std::size_t size, const DecodeOptions& options,
                           const BrickConsumer& consume);

}  // namespace isoz
