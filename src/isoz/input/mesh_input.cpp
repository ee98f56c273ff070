#include "isoz/input/mesh_input.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include "isoz/input/mesh_coverage.h"
#include "isoz/input/mesh_sign.h"
#include "isoz/input/path_util.h"
#include "isoz/input/point_cloud.h"
#include "isoz/mesh_io.h"
#include "isoz/openmesh/gzip_file.h"
#include "isoz/openmesh/line_endings.h"
#include "isoz/openmesh/ply_header.h"
#include "isoz/openmesh/stl_file.h"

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
    if (!fh.is_valid())
      ++rejected;
    else if (mesh_.n_vertices() != before)
      ++separated;
    return fh;
  }
  std::size_t faces = 0, rejected = 0, separated = 0;

 private:
  TriMesh& mesh_;
};

// OFF through isoz::readMesh (OpenMesh 9's ascii OFF reader stops at a '#'
// comment and reports an empty mesh; see mesh_io.h), its vertices and faces
// then handed to `importer` as OpenMesh's reader would hand them.
bool readOffInto(const std::string& path, CountingImporter& importer) {
  PolygonMesh mesh;
  try {
    mesh = readMesh(path);
  } catch (const MeshIOError& e) {
    std::string why = e.what();
    if (why.compare(0, path.size(), path) == 0) why = why.substr(path.size());  // the name of a temporary copy
    if (why.compare(0, 2, ": ") == 0) why = why.substr(2);
    throw InputError(why);  // readWithOpenMesh names the mesh
  }
  for (const Vec3& p : mesh.positions) importer.add_vertex(OpenMesh::Vec3f(float(p[0]), float(p[1]), float(p[2])));
  OpenMesh::IO::BaseImporter::VHandles face;
  for (std::size_t f = 0; f < mesh.faceCount(); ++f) {
    face.clear();
    for (std::size_t k = 0; k < mesh.faceSize(f); ++k) face.emplace_back(int(mesh.face(f)[k]));
    importer.add_face(face);
  }
  return true;
}

// OpenMesh's OBJ reader skips a vertex line it cannot parse ("v 1 nan 0"),
// so that a later face seems to refer past the end: name the real cause.
void requireEveryObjVertexRead(const std::string& path, const std::string& shownName, std::size_t read) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::size_t lines = 0;
  while (std::getline(in, line)) {
    const std::size_t i = line.find_first_not_of(" \t");
    if (i != std::string::npos && line.compare(i, 2, "v ") == 0) ++lines;
  }
  if (lines > read)
    throw InputError("the mesh " + shownName + " has " + std::to_string(lines) + " vertex lines ('v') but only " +
                     std::to_string(read) + " could be read: a coordinate that is not a finite number (nan, inf)?");
}

// OpenMesh's OBJ reader gives a vertex its normal through the faces
// ("f 1//1"); a point cloud has none, so its 'vn' lines are matched to its
// 'v' lines one to one. Empty unless there are as many as vertices.
std::vector<openvdb::Vec3s> objPointNormals(const std::string& path, std::size_t vertices) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::vector<openvdb::Vec3s> normals;
  while (std::getline(in, line)) {
    const std::size_t i = line.find_first_not_of(" \t");
    if (i == std::string::npos || line.compare(i, 3, "vn ") != 0) continue;
    std::istringstream s(line.substr(i + 3));
    float x = 0, y = 0, z = 0;
    if (!(s >> x >> y >> z) || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) return {};
    normals.emplace_back(x, y, z);
    if (normals.size() > vertices) return {};
  }
  if (normals.size() != vertices) return {};
  return normals;
}

TriangleSoup readWithOpenMesh(const std::string& given, const std::string& shownName) {
  const std::string format = innerExtension(given);
  {
    std::error_code ec;
    if (std::filesystem::file_size(given, ec) == 0 && !ec)
      throw InputError("the mesh " + shownName + " is an empty file");
  }
  std::unique_ptr<TempFile> lf;  // a CR-only file, copied with LF line endings
  StlLayout stl;
  try {
    if (format == ".stl") stl = stlLayout(given, "the mesh " + shownName);
    lf = copyWithLfLineEndings(given, format, "the mesh " + shownName);
    if (format == ".ply")
      checkPlyHeader(lf ? lf->path() : given, "the mesh " + shownName);  // OpenMesh's reader trusts the header
  } catch (const MeshIOError& e) { throw InputError(e.what()); }
  const std::string& path = lf ? lf->path() : given;
  TriMesh mesh;
  CountingImporter importer(mesh);
  OpenMesh::IO::Options opt = OpenMesh::IO::Options::VertexNormal;  // a point cloud's normals
  mesh.request_vertex_normals();
  // OpenMesh reports every refused face on its error stream; count them instead.
  const bool wasEnabled = ::omerr().is_enabled();
  ::omerr().disable();
  bool ok = false;
  try {
    ok = format == ".off" ? readOffInto(path, importer) : OpenMesh::IO::IOManager().read(path, importer, opt);
  } catch (const InputError& e) {
    if (wasEnabled) ::omerr().enable();
    if (format == ".obj") requireEveryObjVertexRead(path, shownName, mesh.n_vertices());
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
  if (format == ".stl" && stl.triangles > importer.faces) {
    // OpenMesh's STL reader passes on no triangle with two equal corners.
    soup.rejectedFaces += std::size_t(stl.triangles - importer.faces);
    soup.fileFaces = std::size_t(stl.triangles);
  }
  soup.separatedFaces = importer.separated;
  soup.points.reserve(mesh.n_vertices());
  for (auto v : mesh.vertices()) {
    const auto& p = mesh.point(v);
    soup.points.emplace_back(p[0], p[1], p[2]);
  }
  if (opt.check(OpenMesh::IO::Options::VertexNormal) && format == ".ply") {
    soup.normals.reserve(mesh.n_vertices());
    for (auto v : mesh.vertices()) {
      const auto& n = mesh.normal(v);
      soup.normals.emplace_back(n[0], n[1], n[2]);
    }
  }
  if (format == ".obj" && mesh.n_faces() == 0) soup.normals = objPointNormals(path, mesh.n_vertices());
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

// A mesh whose every face has no area (corners repeated or on one line) has
// no surface to encode: say so, rather than that no point is inside.
void requireSomeArea(const TriangleSoup& soup, const std::string& name) {
  for (const openvdb::Vec3I& t : soup.triangles) {
    const openvdb::Vec3d a(soup.points[t[0]]), b(soup.points[t[1]]), c(soup.points[t[2]]);
    if ((b - a).cross(c - a).lengthSqr() > 0) return;
  }
  throw InputError("the mesh " + name + " has no face of positive area (its " + std::to_string(soup.triangles.size()) +
                   " triangles are degenerate: repeated corners, or corners on one line)");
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

void finishMeshInput(InputGrid& in, const std::string& path, const InputOptions& options, const std::string& what) {
  in.iso = options.iso.value_or(0.0);
  in.inside = options.inside.value_or(Inside::Below);
  in.source = SourceKind::Mesh;
  in.name = fileStem(path);
  in.grid->setName(in.name);
  std::ostringstream s;
  s << what << ", iso " << in.iso << " (inside " << (in.inside == Inside::Above ? "above" : "below") << ")";
  in.description = s.str();
}

InputGrid loadMesh(const std::string& path, const InputOptions& options) {
  if (options.resolution < 4 || options.resolution > (1 << kMaxLevels))
    throw InputError("the mesh resolution must be between 4 and " + std::to_string(1 << kMaxLevels) + ", not " +
                     std::to_string(options.resolution));
  const TriangleSoup soup = readMeshFile(path);
  const std::string name = std::filesystem::path(path).filename().string();
  if (soup.triangles.empty() && soup.fileFaces == 0) return loadPointCloud(soup, path, options);
  if (soup.triangles.empty()) throw InputError("the mesh " + name + " has no usable faces");
  requireSomeArea(soup, name);

  InputGrid in;
  SignedMesh sign = signMesh(soup, options);  // mesh_sign.h: closed, winding number or shell
  in.grid = sign.grid;
  in.notes.push_back(sign.note);
  std::ostringstream s;
  s << "mesh " << name << ", " << soup.points.size() << " vertices, " << soup.triangles.size()
    << " triangles, scan-converted at resolution " << options.resolution << " (voxel size " << in.grid->voxelSize()[0]
    << ")";
  if (soup.rejectedFaces) s << ", " << soup.rejectedFaces << " faces rejected by OpenMesh";
  if (soup.separatedFaces) s << ", " << soup.separatedFaces << " non-manifold faces kept apart";
  finishMeshInput(in, path, options, s.str());
  reportCoverage(soup, in);
  return in;
}

}  // namespace isoz::input
