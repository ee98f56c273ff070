#include "draw_surface.h"

#include <cmath>

namespace isoz_web {

void Surface::set(const isoz::DecodedSurface& s, std::size_t bytes) {
  const isoz::PolygonMesh& mesh = s.mesh;
  const std::size_t nv = mesh.vertexCount();
  positions.resize(3 * nv);
  for (std::size_t v = 0; v < nv; ++v)
    for (int a = 0; a < 3; ++a) positions[3 * v + std::size_t(a)] = float(mesh.positions[v][std::size_t(a)]);
  // Triangles for drawing: quads along their shorter diagonal, larger
  // polygons as a fan. (isoz::triangulated() also keeps a triangulation
  // manifold, which drawing does not need and which cost a third of the
  // decode here.) Normals: each triangle's cross product, summed at its corners.
  indices.clear();
  indices.reserve(2 * (mesh.faceVertices.size() - mesh.faceCount()));
  std::vector<double> n(3 * nv, 0.0);
  auto triangle = [&](std::uint32_t i0, std::uint32_t i1, std::uint32_t i2) {
    indices.insert(indices.end(), {i0, i1, i2});
    const isoz::Vec3 &p0 = mesh.positions[i0], &p1 = mesh.positions[i1], &p2 = mesh.positions[i2];
    const double e1[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
    const double e2[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
    const double c[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    for (const std::uint32_t i : {i0, i1, i2})
      for (int a = 0; a < 3; ++a) n[3 * i + std::size_t(a)] += c[a];
  };
  auto dist2 = [&](std::uint32_t i, std::uint32_t j) {
    const isoz::Vec3 &p = mesh.positions[i], &q = mesh.positions[j];
    return (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]);
  };
  for (std::size_t f = 0; f < mesh.faceCount(); ++f) {
    const std::uint32_t* v = mesh.face(f);
    const std::size_t k = mesh.faceSize(f);
    if (k == 4 && dist2(v[1], v[3]) < dist2(v[0], v[2])) {
      triangle(v[0], v[1], v[3]);
      triangle(v[1], v[2], v[3]);
      continue;
    }
    for (std::size_t i = 1; i + 1 < k; ++i) triangle(v[0], v[i], v[i + 1]);
  }
  normals.resize(3 * nv);
  for (std::size_t v = 0; v < nv; ++v) {
    const double len = std::sqrt(n[3 * v] * n[3 * v] + n[3 * v + 1] * n[3 * v + 1] + n[3 * v + 2] * n[3 * v + 2]);
    for (int a = 0; a < 3; ++a)
      normals[3 * v + std::size_t(a)] = len > 0 ? float(n[3 * v + std::size_t(a)] / len) : 0.f;
  }
  const isoz::Decoded& d = s.decoded;
  info[kInfoBytes] = double(bytes);
  info[kInfoLevelsComplete] = d.levelsComplete;
  info[kInfoLevels] = d.header.domain.levels;
  info[kInfoNormalsDecoded] = double(d.normalsDecoded);
  info[kInfoComplete] = d.complete ? 1 : 0;
  info[kInfoVertices] = double(mesh.vertexCount());
  info[kInfoFaces] = double(mesh.faceCount());
  info[kInfoTriangles] = double(indices.size() / 3);
  info[kInfoHeaderReceived] = 1;
}

}  // namespace isoz_web
