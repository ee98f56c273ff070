// Where the encoder puts each surface vertex, from the input grid's samples.
//
//   Barycenter: the mean of the sheet's edge crossings (linear interpolation
//               of the samples along each sign-changing edge) — for scalar
//               volumes, as the paper does.
//   Qef:        Dual Contouring's point: it minimises the squared distances to
//               the tangent planes at the crossings (normals from the grid's
//               gradient), regularised toward the mass point and kept in its
//               cell, so sharp edges and corners survive — for level sets and
//               other data whose gradient is trustworthy (Hermite data).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "isoz/core/octree/octree_build.h"
#include "isoz/core/octree/surface_vertex.h"
#include "isoz/core/util/vec3.h"
#include "isoz/input.h"

namespace isoz {

enum class Placement { Barycenter, Qef };

// The default for an input: Qef for level sets and scan-converted meshes, Barycenter otherwise.
Placement defaultPlacement(const InputGrid& input);
Placement parsePlacement(const std::string& name);  // "barycenter" | "qef"; throws InputError
const char* placementName(Placement placement);

// Positions (lattice coordinates of the octree's domain) of `vertices`, in order.
std::vector<Vec3> placeVertices(const InputGrid& input, const SignOctree& octree,
                                const std::vector<SurfaceVertex>& vertices, Placement placement);

// The same positions from the surface cells alone, before there is an
// octree: `cells` (unit cell keys of `domain`) in Morton order, as the
// octree's finest level holds them, with their corner signs; each cell's
// sheets in order. The result is placeVertices(input, octree,
// surfaceVertices(octree), placement) of the octree built from these cells.
std::vector<Vec3> placeCellVertices(const InputGrid& input, const Domain& domain, const std::vector<Key>& cells,
                                    const std::vector<std::uint8_t>& corners, Placement placement);

// buildOctree and placeVertices together, in the order that holds the least
// at once: the vertices are placed from the surface cells, then the grid is
// released (input.grid is reset: the caller's other references keep it), then
// the octree is built. The samples and the octree are never held together,
// which at 2048^3 is the encoder's peak (docs/notes/2026-12-benchmark-rounds.md, "Encoder
// memory"). The octree and positions are buildOctree's and placeVertices'.
BuiltOctree buildOctreeAndPlace(InputGrid& input, Placement placement, std::vector<Vec3>& positions);

// What the encoder needs at scale, made without ever holding the whole
// octree: its top and bricks as encodeStream(BrickSplit&&, ...) takes them
// (cut as `choice` says: EncodeOptions' brickLevel and brickSurfaceCells),
// the header, and the final mesh's vertex count (meshVertexCount).
struct BuiltBricks {
  BrickSplit split;
  StreamHeader header;
  BuildStats stats;
  std::size_t meshVertices = 0;
  double countSeconds = 0;  // of stats.seconds, counting meshVertices
};
// buildOctreeAndPlace's order, building bricks (buildSignOctreeBricks).
BuiltBricks buildBricksAndPlace(InputGrid& input, Placement placement, const BrickChoice& choice,
                                std::vector<Vec3>& positions);

}  // namespace isoz
