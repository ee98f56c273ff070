#include <stdexcept>

#include "isoz/core/mesh/vertex_split.h"
#include "isoz/decoder.h"

namespace isoz {

void applyVertexPositions(DualContourMesh& mesh, const std::vector<Vec3>& positions) {
  // Dual Contouring numbers the unit cells' sheets first, in the order of the
  // finest level and by sheet: the order of surfaceVertices().
  if (positions.size() > mesh.mesh.positions.size())
    throw std::invalid_argument("more vertex positions than mesh vertices");
  for (std::size_t i = 0; i < positions.size(); ++i) {
    if (mesh.origins[i].faceVertex) throw std::logic_error("surface vertices must precede face vertices");
    mesh.mesh.positions[i] = positions[i];
  }
}

DecodedSurface decodeSurface(const std::uint8_t* data, std::size_t size, const DecodeOptions& options) {
  return surfaceOf(decodeStream(data, size, options));
}

DecodedSurface surfaceOf(Decoded&& decoded) {
  DecodedSurface s;
  s.decoded = std::move(decoded);
  s.lattice = dualContour(s.decoded.octree, DualContourOptions{}, &s.meshing);
  if (s.decoded.hasGeometry) applyVertexPositions(s.lattice, s.decoded.vertexPositions);
  s.mesh = s.lattice.mesh;
  // A complete octree meshes to a manifold already; only prefixes and region
  // decodes (whose coarse bricks are refined cells without children) need this.
  if (!s.decoded.complete) s.splitVertices = splitNonManifoldVertices(s.mesh);
  latticeToWorld(s.mesh, s.decoded.header);
  return s;
}

}  // namespace isoz
