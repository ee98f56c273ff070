#include "isoz/input/mesh_input.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include "isoz/input/mesh_coverage.h"
#include "isoz/input/mesh_sign.h"
#include "isoz/input/path_util.h"
#include "isoz/mesh_io.h"
#include "isoz/openmesh/gzip_file.h"
#include "isoz/openmesh/ply_header.h"

namespace isoz::input {
namespace {

using TriMesh = OpenMesh::TriMesh_ArrayKernelT<>;

// OpenMesh's own importer, counting the faces it refuses or has to separate.
class CountingImporter : public OpenMesh::IO::ImporterT<TriMesh> {
 public:
  explicit CountingImporter(TriMesh& mesh) : ImporterT<TriMesh>(mesh), mesh_(mesh) {}
  using ImporterT<TriMesh>::add_face;
  OpenMesh::FaceHandle add_face(const VHandles& indices) override {
    ++faces;
    // Some readers pass an index from the file unchecked: refuse it here,
    // before OpenMesh uses it.
    for (const OpenMesh::VertexHandle& h : indices)
      if (!h.is_valid() || std::size_t(h.idx()) >= mesh_.n_vertices()) {
        std::ostringstream s;
        s << "face " << faces << " refers to vertex " << h.idx() << " (counting from 0), but there are only "
          << mesh_.n_vertices() << " vertices";
        throw InputError(s.str());
      }
    const std::size_t before = mesh_.n_vertices();
    OpenMesh::FaceHandle fh = ImporterT<TriMesh>::add_face(indices);
    if (!fh.is_valid()) ++rejected;
    else if (mesh_.n_vertices() != before) ++separated;
    return fh;
  }
  std::size_t faces = 0, rejected = 0, separated = 0;

 private:
  TriMesh& mesh_;
};

TriangleSoup readWithOpenMesh(const std::string& path, const std::string& shownName) {
  if (path.size() >= 4 && path.compare(path.size() - 4, 4, ".ply") == 0) {
    try {
      checkPlyHeader(path, "the mesh " + shownName);  // OpenMesh's reader trusts the header
    } catch (const MeshIOError& e) {
      throw InputError(e.what());
    }
  }
  TriMesh mesh;
  CountingImporter importer(mesh);
  OpenMesh::IO::Options opt;
  // OpenMesh reports every refused face on its error stream; count them instead.
  const bool wasEnabled = ::omerr().is_enabled();
  ::omerr().disable();
  bool ok = false;
  try {
    ok = OpenMesh::IO::IOManager().read(path, importer, opt);
  } catch (const InputError& e) {
    if (wasEnabled) ::omerr().enable();
    throw InputError("the mesh " + shownName + ": " + e.what());
  } catch (...) {
    if (wasEnabled) ::omerr().enable();
    throw;
  }
  if (wasEnabled) ::omerr().enable();
  if (!ok) throw InputError("cannot read the mesh " + shownName + " (OpenMesh could not parse it)");
  for (auto v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
      std::ostringstream s;
      s << "vertex " << v.idx() << " of the mesh " << shownName << " has the coordinates (" << p[0] << ", " << p[1]
        << ", " << p[2] << "); isoz needs finite coordinates";
      throw InputError(s.str());
    }
  }

  TriangleSoup soup;
  soup.fileFaces = importer.faces;
  soup.rejectedFaces = importer.rejected;
  soup.separatedFaces = importer.separated;
  soup.points.reserve(mesh.n_vertices());
  for (auto v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    soup.points.emplace_back(p[0], p[1], p[2]);
  }
  soup.triangles.reserve(mesh.n_faces());
  for (auto f : mesh.faces()) {
    openvdb::Vec3I t;
    int i = 0;
    for (auto v : mesh.fv_range(f))
      if (i < 3) t[i++] = openvdb::Index32(v.idx());
    if (i == 3) soup.triangles.push_back(t);
  }
  return soup;
}

}  // namespace

TriangleSoup readMeshFile(const std::string& path) {
  const std::string name = std::filesystem::path(path).filename().string();
  if (!hasGzSuffix(path)) return readWithOpenMesh(path, name);
  try {
    TempFile tmp(innerExtension(path));
    gunzipTo(path, tmp.path());
    return readWithOpenMesh(tmp.path(), name);
  } catch (const MeshIOError& e) {
    throw InputError(e.what());  // the input side reports InputError only
  }
}

InputGrid loadMesh(const std::string& path, const InputOptions& options) {
  if (options.resolution < 4 || options.resolution > (1 << kMaxLevels))
    throw InputError("the mesh resolution must be between 4 and " + std::to_string(1 << kMaxLevels) + ", not " +
                     std::to_string(options.resolution));
  const TriangleSoup soup = readMeshFile(path);
  const std::string name = std::filesystem::path(path).filename().string();
  if (soup.triangles.empty()) throw InputError("the mesh " + name + " has no usable faces");

  InputGrid in;
  SignedMesh sign = signMesh(soup, options);  // mesh_sign.h: closed, winding number or shell
  in.grid = sign.grid;
  in.notes.push_back(sign.note);
  in.iso = options.iso.value_or(0.0);
  in.inside = options.inside.value_or(Inside::Below);
  in.source = SourceKind::Mesh;
  in.name = fileStem(path);
  in.grid->setName(in.name);
  std::ostringstream s;
  s << "mesh " << name << ", " << soup.points.size() << " vertices, " << soup.triangles.size()
    << " triangles, scan-converted at resolution " << options.resolution << " (voxel size " << in.grid->voxelSize()[0]
    << ")";
  if (soup.rejectedFaces) s << ", " << soup.rejectedFaces << " faces rejected by OpenMesh";
  if (soup.separatedFaces) s << ", " << soup.separatedFaces << " non-manifold faces kept apart";
  s << ", iso " << in.iso << " (inside " << (in.inside == Inside::Above ? "above" : "below") << ")";
  in.description = s.str();
  reportCoverage(soup, in);
  return in;
}

}  // namespace isoz::input
