#include "isoz/core/mesh/polygon_mesh.h"

#include "isoz/core/format/stream_format.h"
#include "isoz/core/util/flat_map.h"

namespace isoz {
namespace {

double distance2(const Vec3& a, const Vec3& b) {
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return dx * dx + dy * dy + dz * dz;
}

}  // namespace

Vec3 newellNormal(const PolygonMesh& mesh, std::size_t f) {
  const std::uint32_t* v = mesh.face(f);
  const std::size_t n = mesh.faceSize(f);
  Vec3 s{0, 0, 0};
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& a = mesh.positions[v[i]];
    const Vec3& b = mesh.positions[v[(i + 1) % n]];
    s[0] += (a[1] - b[1]) * (a[2] + b[2]);
    s[1] += (a[2] - b[2]) * (a[0] + b[0]);
    s[2] += (a[0] - b[0]) * (a[1] + b[1]);
  }
  return s;
}

double fanDiagonalLength(const PolygonMesh& mesh, std::size_t f, std::size_t s) {
  const std::uint32_t* v = mesh.face(f);
  const std::size_t n = mesh.faceSize(f);
  double len = 0;
  for (std::size_t k = 2; k + 1 < n; ++k) len += distance2(mesh.positions[v[s]], mesh.positions[v[(s + k) % n]]);
  return len;
}

PolygonMesh triangulated(const PolygonMesh& mesh) {
  // A diagonal must not coincide with an edge the mesh already has (or a
  // diagonal already chosen): two polygons that share two opposite vertices
  // would otherwise get an edge with four triangles.
  // (An open-addressing table: std::unordered_set's node per edge made this
  // function a third of a 2.7 M-vertex decode to .vdb.)
  FlatMap<std::uint8_t> edges;
  edges.reserve(mesh.faceVertices.size() / 2 + mesh.faceCount());  // each edge twice in faces, then a diagonal a quad
  auto edgeKey = [](std::uint32_t a, std::uint32_t b) {
    return a < b ? (std::uint64_t(a) << 32) | b : (std::uint64_t(b) << 32) | a;
  };
  for (std::size_t f = 0; f < mesh.faceCount(); ++f) {
    const std::uint32_t* v = mesh.face(f);
    const std::size_t n = mesh.faceSize(f);
    for (std::size_t k = 0; k < n; ++k) edges.insert(edgeKey(v[k], v[(k + 1) % n]), 1);
  }
  PolygonMesh out;
  out.positions = mesh.positions;
  out.faceVertices.reserve(mesh.faceVertices.size() * 3 / 2);
  for (std::size_t f = 0; f < mesh.faceCount(); ++f) {
    const std::uint32_t* v = mesh.face(f);
    const std::size_t n = mesh.faceSize(f);
    if (n < 3) continue;
    // Fan from the vertex whose diagonals are shortest in total (for a quad:
    // the shorter diagonal), among the fans whose diagonals are all new.
    std::size_t best = 0;
    double bestLen = -1;
    bool bestFree = false;
    for (std::size_t s = 0; s < n && n > 3; ++s) {
      const double len = fanDiagonalLength(mesh, f, s);
      bool free = true;
      for (std::size_t k = 2; k + 1 < n; ++k) free = free && !edges.contains(edgeKey(v[s], v[(s + k) % n]));
      if (bestLen < 0 || (free && !bestFree) || (free == bestFree && len < bestLen))
        bestLen = len, best = s, bestFree = free;
    }
    for (std::size_t k = 2; k + 1 < n; ++k) edges.insert(edgeKey(v[best], v[(best + k) % n]), 1);
    for (std::size_t k = 1; k + 1 < n; ++k) out.addFace({v[best], v[(best + k) % n], v[(best + k + 1) % n]});
  }
  return out;
}

PolygonMesh joinPieces(std::vector<PolygonMesh>&& pieces) {
  PolygonMesh m;
  std::size_t vertices = 0, faces = 0, corners = 0;
  for (const PolygonMesh& p : pieces)
    vertices += p.vertexCount(), faces += p.faceCount(), corners += p.faceVertices.size();
  m.positions.reserve(vertices);
  m.faceStart.reserve(faces + 1);
  m.faceVertices.reserve(corners);
  for (PolygonMesh& p : pieces) {
    m.positions.insert(m.positions.end(), p.positions.begin(), p.positions.end());
    const std::uint32_t offset = std::uint32_t(m.faceVertices.size());
    for (std::size_t f = 1; f < p.faceStart.size(); ++f) m.faceStart.push_back(p.faceStart[f] + offset);
    m.faceVertices.insert(m.faceVertices.end(), p.faceVertices.begin(), p.faceVertices.end());
    p = PolygonMesh();
  }
  pieces.clear();
  return m;
}

void latticeToWorld(PolygonMesh& mesh, const StreamHeader& header) {
  const auto& o = header.domain.origin;
  for (Vec3& p : mesh.positions) p = header.transform.apply(p[0] + o[0], p[1] + o[1], p[2] + o[2]);
}

}  // namespace isoz
