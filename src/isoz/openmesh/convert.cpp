#include "isoz/openmesh/convert.h"

#include <stdexcept>
#include <string>

namespace isoz {

OpenMeshConversion toOpenMesh(const PolygonMesh& mesh) {
  OpenMeshConversion out;
  OpenMeshPoly& om = out.mesh;
  const std::size_t nv = mesh.vertexCount();
  om.reserve(nv, mesh.faceVertices.size() / 2 + 1, mesh.faceCount());
  for (const Vec3& p : mesh.positions) om.add_vertex(OpenMeshPoly::Point(float(p[0]), float(p[1]), float(p[2])));
  std::vector<OpenMesh::VertexHandle> handles;
  for (std::size_t f = 0; f < mesh.faceCount(); ++f) {
    const std::uint32_t* v = mesh.face(f);
    handles.clear();
    for (std::size_t k = 0; k < mesh.faceSize(f); ++k) {
      if (v[k] >= nv)
        throw std::invalid_argument("face " + std::to_string(f) + " refers to vertex " + std::to_string(v[k]) +
                                    " of a mesh with " + std::to_string(nv) + " vertices");
      handles.emplace_back(int(v[k]));
    }
    // add_face asserts on fewer than 3 vertices, and a repeated vertex can leave
    // its connectivity inconsistent: such faces are rejected without asking it.
    bool degenerate = handles.size() < 3;
    for (std::size_t i = 0; i < handles.size() && !degenerate; ++i)
      for (std::size_t j = i + 1; j < handles.size(); ++j)
        if (handles[i] == handles[j]) degenerate = true;
    if (degenerate || !om.add_face(handles).is_valid()) {
      ++out.rejectedFaces;
      out.rejected.push_back(f);
    }
  }
  return out;
}

PolygonMesh fromOpenMesh(const OpenMeshPoly& om) {
  PolygonMesh out;
  std::vector<std::uint32_t> index(om.n_vertices(), 0);
  out.positions.reserve(om.n_vertices());
  for (auto vh : om.vertices()) {
    const auto& p = om.point(vh);
    index[vh.idx()] = out.addVertex({double(p[0]), double(p[1]), double(p[2])});
  }
  out.faceStart.reserve(om.n_faces() + 1);
  for (auto fh : om.faces()) {
    for (auto vh : om.fv_range(fh)) out.faceVertices.push_back(index[vh.idx()]);
    out.faceStart.push_back(std::uint32_t(out.faceVertices.size()));
  }
  return out;
}

}  // namespace isoz
