// Signing an unsigned narrow band (OpenVDB's meshToVolume with
// UNSIGNED_DISTANCE_FIELD) by the generalized winding number, for meshes
// OpenVDB's own flood fill signs wrong: open scans, soups, non-manifold and
// inconsistently oriented meshes.
//
// A point is inside where |w| >= 0.5 (|w|: a closed component that is inside
// out counts as well as one that is not). Evaluating w at every band voxel
// would cost more than the band itself, so:
//  * band leaves: two neighbouring voxels whose distances add up to more
//    than one voxel have no surface between them (the balls of their
//    distances cover the segment), so within a leaf they are joined into
//    pieces of one side; w is evaluated at two voxels of each piece (the
//    farthest from the surface and the voxel farthest from that) and given
//    to the whole piece when both agree clearly (| |w| - 0.5 | > 0.25); else,
//    for the voxels right at the surface that join nothing, and in the
//    leaves near a hole's rim (where a piece can reach through the hole), at
//    every voxel;
//  * away from the band: 128^3 regions, halved down to 8^3 blocks while they
//    hold band leaves or their corner and centre values of w disagree or come
//    near 0.5, become inside tiles where w says inside;
//  * caps: where |w| crosses 0.5 with no surface in between (the cap that
//    closes a hole), the voxels on both sides are evaluated and made active
//    with values that put the crossing where w crosses 0.5, so the band holds
//    the cap and the hole is closed in the octree;
//  * specks: islands of a few lattice points whose |w| is near 0.5 (where a
//    cap meets its rim) take the sign around them.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include <openvdb/openvdb.h>

#include "isoz/input/point_winding.h"
#include "isoz/input/winding_number.h"

namespace isoz::input {

struct WindingSignStats {
  std::size_t queries = 0;       // winding-number evaluations
  std::size_t bandVoxels = 0;    // active voxels of the unsigned band
  std::size_t insideVoxels = 0;  // band and cap voxels made inside
  std::size_t insideTiles = 0;   // tiles made inside (any level)
  std::size_t capVoxels = 0;     // voxels added or moved where w crosses 0.5 away from the surface
  std::size_t work = 0;          // terms summed by the winding number (far-field nodes and triangles)
  bool overBudget = false;       // the pass gave up: more than a few hundred terms a band voxel
  std::size_t islandVoxels = 0;  // lattice points of specks near 0.5 given their neighbours' sign
  bool anyInside() const { return insideVoxels > 0 || insideTiles > 0; }
};

// Null when the pass would cost more than `budget` winding-number terms
// (stats->overBudget; 0: 100 per band voxel, at least 1e8): large triangles
// overlapping everywhere.
// `unsignedBand`: distances in world units, background = the band's half
// width. `winding`: built over the mesh in the grid's INDEX space. `rims`:
// the mesh's boundary edges, in index space; band leaves near them are signed
// voxel by voxel (a piece of one side may pass through the hole there).
openvdb::FloatGrid::Ptr signByWindingNumber(const openvdb::FloatGrid& unsignedBand, const WindingNumber& winding,
                                            const std::vector<std::array<WindingNumber::Vec3, 2>>& rims,
                                            WindingSignStats* stats = nullptr, std::size_t budget = 0);

// The same for a point cloud with normals: `unsignedBand` holds the distance
// to the nearest point, which overestimates the distance to the surface
// between samples, so every band voxel is evaluated (as near a rim).
openvdb::FloatGrid::Ptr signByPointWinding(const openvdb::FloatGrid& unsignedBand, const PointWinding& winding,
                                           WindingSignStats* stats = nullptr, std::size_t budget = 0);

// The thin shell |distance| <= halfWidth voxels around an open sheet, as a
// level set (negative inside the shell).
openvdb::FloatGrid::Ptr shellFromUnsigned(const openvdb::FloatGrid& unsignedBand, double halfWidthVoxels);

}  // namespace isoz::input
