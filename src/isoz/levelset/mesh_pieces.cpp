#include "isoz/levelset/mesh_pieces.h"

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace isoz::levelset {
namespace {

constexpr std::uint32_t kNoVertex = ~std::uint32_t(0);

// Faces [first, last) of `mesh` with their own vertices. `local` is scratch,
// one entry a vertex of `mesh`, all kNoVertex before and after the call.
PolygonMesh facesPiece(const PolygonMesh& mesh, std::size_t first, std::size_t last,
                       std::vector<std::uint32_t>& local) {
  PolygonMesh piece;
  std::vector<std::uint32_t> global;  // the piece's vertices in `mesh`, to reset `local`
  piece.faceStart.reserve(last - first + 1);
  piece.faceVertices.reserve(mesh.faceStart[last] - mesh.faceStart[first]);
  for (std::size_t f = first; f < last; ++f) {
    const std::uint32_t* v = mesh.face(f);
    for (std::size_t k = 0; k < mesh.faceSize(f); ++k) {
      std::uint32_t& id = local[v[k]];
      if (id == kNoVertex) id = piece.addVertex(mesh.positions[v[k]]), global.push_back(v[k]);
      piece.faceVertices.push_back(id);
    }
    piece.faceStart.push_back(std::uint32_t(piece.faceVertices.size()));
  }
  for (const std::uint32_t g : global) local[g] = kNoVertex;
  return piece;
}

}  // namespace

void addInPieces(BandGrid& band, const PolygonMesh& mesh, std::size_t facesPerPiece) {
  if (facesPerPiece == 0) throw std::invalid_argument("addInPieces: a piece needs at least one face");
  const std::size_t faces = mesh.faceCount();
  if (faces <= facesPerPiece) return band.add(mesh);  // one piece: no copy
  std::vector<std::uint32_t> local(mesh.vertexCount(), kNoVertex);
  for (std::size_t first = 0; first < faces; first += facesPerPiece)
    band.add(facesPiece(mesh, first, std::min(faces, first + facesPerPiece), local));
}

}  // namespace isoz::levelset
