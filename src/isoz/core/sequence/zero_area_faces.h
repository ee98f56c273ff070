// Faces of a candidate's decoded mesh that have no area, for the frame
// choice (frame_candidates.h) to refuse.
//
// Reference tangents (format 3.1) place a vertex at its reference's tangent
// coordinates and its own normal bin; four cells around one edge can so put
// their four vertices on one line (liquid frame 19 at --error 0.2: each
// reference's tangents put its vertex on the cells' shared face, the normal
// bin on the input surface, and the two meet in a line along the edge's
// neighbours; docs/notes/2026-12-24-zero-area-quad.md). The decoder reads
// the stream as it must; the encoder, which has the decoded vertices, counts
// such faces and weighs the candidate's neighbours instead. Encoder only.
#pragma once

#include <cstddef>
#include <vector>

#include "isoz/core/mesh/polygon_mesh.h"
#include "isoz/core/util/vec3.h"

namespace isoz {

// Whether points p[0..n) lie on one line (or at one point), up to rounding:
// every one's distance from the line through p[0] and the point farthest from
// it is below ~4 ulps of that distance (the test isoz::surfaceDistance
// applies to a triangle, so a face counted here is one it calls zero area).
bool onOneLine(const Vec3* p, std::size_t n);

// The faces of `faces` (the frame's Dual Contouring mesh: inputNormals' with
// the unit cells' vertices first, in surfaceVertices' order) whose vertices
// lie on one line once the first decoded.size() vertices are at `decoded`
// (the others, the face vertices, keep their positions in `faces`).
std::size_t zeroAreaFaces(const PolygonMesh& faces, const std::vector<Vec3>& decoded);

}  // namespace isoz
