// Consistency checks of a decoded octree: properties every encoder's octree
// has and garbage may lack, each cheap beside the decode (one pass over the
// cells, or over the cells on brick faces). Together with the checks the
// traversal makes while decoding (an inside sign on the domain boundary, a
// sign contradicting a leaf under the paper's contexts) they make every
// octree the decoder accepts one that Dual Contouring meshes into a closed
// 2-manifold. Each throws FormatError naming the level, cell and brick.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "isoz/core/octree/sign_octree.h"

namespace isoz {

// Every refined cell holds surface below it (a unit cell whose corners
// disagree): the encoder refines no other cell. Levels 0..`deepest` of
// `octree` are checked; a Refined cell of level `deepest` counts as holding
// surface (the bricks below it are checked on their own). `firstLevel` and
// `what` name the place in the message: octree level firstLevel + l.
void checkRefinedCellsHoldSurface(const SignOctree& octree, int deepest, int firstLevel, const std::string& what);

// Points on a face shared by two decoded bricks have one sign in both. Each
// brick codes its own boundary points (bricks decode independently), so a
// corrupt substream can disagree with its neighbour and tear the surface
// there. `keys` are the bricks' cells at level `brickLevel`; `bricks[b]` is
// brick b's octree in its own coordinates, or null when it was not decoded.
void checkBrickSeams(int brickLevel, const std::vector<Key>& keys, const std::vector<const SignOctree*>& bricks);

// The same check from the bricks' faces alone, for a decoder that drops each
// brick once it is meshed: face(b, axis, high) is brickFace(brick b, axis,
// high), or null when brick b was not decoded.
using BrickFaceOf = std::function<const SignOctree*(std::size_t brick, int axis, bool high)>;
void checkBrickSeams(int brickLevel, const std::vector<Key>& keys, const BrickFaceOf& face);

// The check of one shared face: `lowBrick`'s face at the far end of `axis`
// (`high`, brickFace(.., axis, true)) against `highBrick`'s near face
// (`low`). The message checkBrickSeams throws, or empty when they agree. For
// a decoder that checks each pair as soon as both bricks are decoded.
std::string brickSeamFailure(int brickLevel, std::size_t lowBrick, std::size_t highBrick, int axis,
                             const SignOctree& high, const SignOctree& low);

// The cells of `brick` that touch one of its faces (high: the one at the far
// end of `axis`), at every level: all that pointSign needs for a point on
// that face, so it answers there exactly as the whole brick does.
SignOctree brickFace(const SignOctree& brick, int axis, bool high);
// All six, in one pass over the brick: faces[axis][high] = brickFace(brick, axis, high).
std::array<std::array<SignOctree, 2>, 3> brickFaces(const SignOctree& brick);

}  // namespace isoz
