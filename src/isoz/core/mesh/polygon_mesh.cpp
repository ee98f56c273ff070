#include "isoz/core/mesh/polygon_mesh.h"

#include "isoz/core/format/stream_format.h"

namespace isoz {
namespace {

double distance2(const Vec3& a, const Vec3& b) {
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return dx * dx + dy * dy + dz * dz;
}

}  // namespace

PolygonMesh triangulated(const PolygonMesh& mesh) {
  PolygonMesh out;
  out.positions = mesh.positions;
  out.faceVertices.reserve(mesh.faceVertices.size() * 3 / 2);
  for (std::size_t f = 0; f < mesh.faceCount(); ++f) {
    const std::uint32_t* v = mesh.face(f);
    const std::size_t n = mesh.faceSize(f);
    if (n < 3) continue;
    // Fan from the vertex whose diagonals are shortest in total; for a quad
    // that is the shorter diagonal.
    std::size_t best = 0;
    double bestLen = -1;
    for (std::size_t s = 0; s < n && n > 3; ++s) {
      double len = 0;
      for (std::size_t k = 2; k + 1 < n; ++k) len += distance2(mesh.positions[v[s]], mesh.positions[v[(s + k) % n]]);
      if (bestLen < 0 || len < bestLen) bestLen = len, best = s;
    }
    for (std::size_t k = 1; k + 1 < n; ++k)
      out.addFace({v[best], v[(best + k) % n], v[(best + k + 1) % n]});
  }
  return out;
}

void latticeToWorld(PolygonMesh& mesh, const StreamHeader& header) {
  const auto& o = header.domain.origin;
  for (Vec3& p : mesh.positions) p = header.transform.apply(p[0] + o[0], p[1] + o[1], p[2] + o[2]);
}

}  // namespace isoz
