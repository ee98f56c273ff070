// A mesh banded a few faces at a time, for a band signed by the octree
// (BandGrid::Signs::Octree): it needs no pseudo-normals, so the mesh may go
// in as pieces of any faces (the distance to a union of triangle sets is
// the least of the distances to each; band_grid.h). A prefix's mesh, which
// decodeSurface makes whole, goes in so (levelSetGrid with inside points),
// and memory holds one piece's triangles and distances beside the leaves,
// not the whole mesh's: the dragon's 50% prefix at 1024^3 peaked at
// 1446 MiB with its band in one piece.
#pragma once

#include <cstddef>

#include "isoz/core/mesh/polygon_mesh.h"
#include "isoz/levelset/band_grid.h"

namespace isoz::levelset {

// What levelSetGrid bands at a time.
constexpr std::size_t kBandPieceFaces = std::size_t(1) << 19;

// band.add of faces [k n, (k + 1) n) of `mesh` for every k, each piece with
// its own vertices (ids local to the piece), one piece at a time: the band
// is the whole mesh's.
void addInPieces(BandGrid& band, const PolygonMesh& mesh, std::size_t facesPerPiece = kBandPieceFaces);

}  // namespace isoz::levelset
