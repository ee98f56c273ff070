// Mesh file I/O: reading through OpenMesh's reader modules, with an importer
// that talks to a PolygonMesh directly; writing from the arrays by
// core/mesh/mesh_writer.h (see mesh_io.h).
#include "isoz/mesh_io.h"
#include "isoz/core/mesh/mesh_writer.h"
#include "isoz/openmesh/gzip_file.h"
#include "isoz/openmesh/line_endings.h"
#include "isoz/openmesh/ply_header.h"
#include "isoz/openmesh/stl_file.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <istream>
#include <memory>
#include <optional>
#include <sstream>
#include <vector>

#include <unistd.h>  // mkstemps, close

#include <zlib.h>
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/IO/importer/BaseImporter.hh>

namespace isoz {
namespace {

namespace OMIO = OpenMesh::IO;
using OpenMesh::EdgeHandle;
using OpenMesh::FaceHandle;
using OpenMesh::HalfedgeHandle;
using OpenMesh::VertexHandle;

// ---------------------------------------------------------------- file names

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

std::string upper(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::toupper(c)); });
  return s;
}

struct MeshFileName {
  std::string format;  // ply, obj, off, stl; empty if unknown
  bool gzip = false;
  std::string shownExtension;  // as written, for messages
};

MeshFileName parseFileName(const std::string& path) {
  MeshFileName out;
  std::filesystem::path p(path);
  std::string ext = lower(p.extension().string());
  if (ext == ".gz") {
    out.gzip = true;
    ext = lower(p.stem().extension().string());
    out.shownExtension = ext + ".gz";
  } else {
    out.shownExtension = ext;
  }
  if (ext == ".ply" || ext == ".obj" || ext == ".off" || ext == ".stl") out.format = ext.substr(1);
  return out;
}

[[noreturn]] void unknownExtension(const std::string& path, const MeshFileName& name, bool writing) {
  const std::string got = name.shownExtension.empty() || name.shownExtension == ".gz"
                              ? "no mesh file extension"
                              : "unknown mesh file extension '" + name.shownExtension + "'";
  throw MeshIOError(path + ": " + got + " (expected " + (writing ? ".ply, .obj or .off" : ".ply, .obj, .off or .stl") +
                    ", optionally followed by .gz)");
}

// ---------------------------------------------------------------- temporary files and gzip

void gzipTo(const std::string& from, const std::string& to) {
  std::ifstream in(from, std::ios::binary);
  if (!in) throw MeshIOError("cannot read the temporary file " + from);
  gzFile out = gzopen(to.c_str(), "wb6");
  if (!out) throw MeshIOError(to + ": cannot create: " + std::strerror(errno));
  std::vector<char> buf(1 << 16);
  bool ok = true;
  while (ok && in) {
    in.read(buf.data(), std::streamsize(buf.size()));
    const std::streamsize n = in.gcount();
    if (n > 0 && gzwrite(out, buf.data(), unsigned(n)) != int(n)) ok = false;
  }
  if (gzclose(out) != Z_OK) ok = false;
  if (!ok) throw MeshIOError(to + ": write failed");
}

// ---------------------------------------------------------------- importer

// Stores what a reader module delivers, verbatim; builds no connectivity.
class RawImporter : public OMIO::BaseImporter {
 public:
  explicit RawImporter(PolygonMesh& mesh) : mesh_(mesh) { mesh_.clear(); }

  std::size_t skippedFaces = 0;
  std::optional<std::string> error;  // the first bad face

  VertexHandle add_vertex(const OpenMesh::Vec3f& p) override {
    return VertexHandle(int(mesh_.addVertex({double(p[0]), double(p[1]), double(p[2])})));
  }
  VertexHandle add_vertex(const OpenMesh::Vec3d& p) override {
    return VertexHandle(int(mesh_.addVertex({p[0], p[1], p[2]})));
  }
  VertexHandle add_vertex() override { return VertexHandle(int(mesh_.addVertex({0, 0, 0}))); }
  void set_point(VertexHandle vh, const OpenMesh::Vec3f& p) override {
    if (vh.is_valid() && std::size_t(vh.idx()) < mesh_.vertexCount())
      mesh_.positions[vh.idx()] = {double(p[0]), double(p[1]), double(p[2])};
  }

  FaceHandle add_face(const VHandles& vs) override {
    if (vs.size() < 3) {
      ++skippedFaces;
      return FaceHandle();
    }
    face_.clear();
    for (VertexHandle vh : vs) {
      if (!vh.is_valid() || std::size_t(vh.idx()) >= mesh_.vertexCount()) {
        if (!error)
          error = "a face refers to vertex index " + std::to_string(vh.idx()) + " (counting from 0) but the file has " +
                  std::to_string(mesh_.vertexCount()) + " vertices";
        return FaceHandle();
      }
      face_.push_back(std::uint32_t(vh.idx()));
    }
    mesh_.addFace(face_.data(), face_.size());
    return FaceHandle(int(mesh_.faceCount() - 1));
  }

  void reserve(unsigned int nv, unsigned int, unsigned int nf) override {
    mesh_.positions.reserve(nv);
    mesh_.faceStart.reserve(std::size_t(nf) + 1);
    mesh_.faceVertices.reserve(std::size_t(nf) * 3);
  }
  size_t n_vertices() const override { return mesh_.vertexCount(); }
  size_t n_faces() const override { return mesh_.faceCount(); }
  size_t n_edges() const override { return 0; }
  // Readers reach for the kernel only for custom properties (Options::Custom,
  // never requested here); an empty kernel rather than a null pointer all the same.
  OpenMesh::BaseKernel* kernel() override { return &noProperties_; }

  // Only the OM format builds halfedges directly; it is not offered here.
  HalfedgeHandle add_edge(VertexHandle, VertexHandle) override { return HalfedgeHandle(); }
  FaceHandle add_face(HalfedgeHandle) override { return FaceHandle(); }

  // Attributes are not kept.
  void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<OpenMesh::Vec2f>&) override {}
  void add_face_texcoords(FaceHandle, VertexHandle, const std::vector<OpenMesh::Vec3f>&) override {}
  void set_face_texindex(FaceHandle, int) override {}
  void set_halfedge(VertexHandle, HalfedgeHandle) override {}
  void set_normal(VertexHandle, const OpenMesh::Vec3f&) override {}
  void set_normal(VertexHandle, const OpenMesh::Vec3d&) override {}
  void set_color(VertexHandle, const OpenMesh::Vec3uc&) override {}
  void set_color(VertexHandle, const OpenMesh::Vec4uc&) override {}
  void set_color(VertexHandle, const OpenMesh::Vec3f&) override {}
  void set_color(VertexHandle, const OpenMesh::Vec4f&) override {}
  void set_texcoord(VertexHandle, const OpenMesh::Vec2f&) override {}
  void set_status(VertexHandle, const OpenMesh::Attributes::StatusInfo&) override {}
  void set_next(HalfedgeHandle, HalfedgeHandle) override {}
  void set_face(HalfedgeHandle, FaceHandle) override {}
  void request_face_texcoords2D() override {}
  void set_texcoord(HalfedgeHandle, const OpenMesh::Vec2f&) override {}
  void set_texcoord(VertexHandle, const OpenMesh::Vec3f&) override {}
  void set_texcoord(HalfedgeHandle, const OpenMesh::Vec3f&) override {}
  void set_status(HalfedgeHandle, const OpenMesh::Attributes::StatusInfo&) override {}
  void set_color(EdgeHandle, const OpenMesh::Vec3uc&) override {}
  void set_color(EdgeHandle, const OpenMesh::Vec4uc&) override {}
  void set_color(EdgeHandle, const OpenMesh::Vec3f&) override {}
  void set_color(EdgeHandle, const OpenMesh::Vec4f&) override {}
  void set_status(EdgeHandle, const OpenMesh::Attributes::StatusInfo&) override {}
  void set_normal(FaceHandle, const OpenMesh::Vec3f&) override {}
  void set_normal(FaceHandle, const OpenMesh::Vec3d&) override {}
  void set_color(FaceHandle, const OpenMesh::Vec3uc&) override {}
  void set_color(FaceHandle, const OpenMesh::Vec4uc&) override {}
  void set_color(FaceHandle, const OpenMesh::Vec3f&) override {}
  void set_color(FaceHandle, const OpenMesh::Vec4f&) override {}
  void set_status(FaceHandle, const OpenMesh::Attributes::StatusInfo&) override {}
  void add_texture_information(int, std::string) override {}

 private:
  PolygonMesh& mesh_;
  std::vector<std::uint32_t> face_;
  OpenMesh::BaseKernel noProperties_;
};

// ---------------------------------------------------------------- OFF (ascii), parsed here

// OpenMesh 9's OFF reader stops at a '#' comment and returns an empty mesh
// as success, so ascii OFF is parsed here: line by line, '#' starts a comment,
// each vertex line gives x y z first (colours, normals etc. after them are
// ignored), each face line "n i0 .. i(n-1)" (a colour after it is ignored).
// Binary OFF ("OFF BINARY") still goes to OpenMesh.
class OffLines {
 public:
  explicit OffLines(std::istream& in) : in_(in) {}
  // The next line with something on it, comments stripped; false at the end.
  bool next(std::vector<std::string>& tokens) {
    std::string line;
    while (std::getline(in_, line)) {
      ++number_;
      const std::size_t hash = line.find('#');
      if (hash != std::string::npos) line.resize(hash);
      tokens.clear();
      std::size_t i = 0;
      while (i < line.size()) {
        while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
        std::size_t j = i;
        while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
        if (j > i) tokens.emplace_back(line, i, j - i);
        i = j;
      }
      if (!tokens.empty()) return true;
    }
    return false;
  }
  std::size_t line() const { return number_; }

 private:
  std::istream& in_;
  std::size_t number_ = 0;
};

bool parseDouble(const std::string& s, double& out) {
  char* end = nullptr;
  errno = 0;
  out = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && errno != ERANGE;
}

bool parseIndex(const std::string& s, long long& out) {
  char* end = nullptr;
  errno = 0;
  out = std::strtoll(s.c_str(), &end, 10);
  return !s.empty() && end == s.c_str() + s.size() && errno != ERANGE;
}

bool isOffKeyword(const std::string& t) {
  // [ST][C][N]OFF; the 4D ("4OFF") and n-dimensional ("nOFF") variants are not meshes in 3D.
  std::size_t i = 0;
  if (t.compare(i, 2, "ST") == 0) i += 2;
  if (i < t.size() && t[i] == 'C') ++i;
  if (i < t.size() && t[i] == 'N') ++i;
  return t.compare(i, std::string::npos, "OFF") == 0;
}

// Returns false if the file is binary OFF (left to OpenMesh).
bool readOffAscii(const std::string& file, const std::string& shownPath, PolygonMesh& mesh, MeshReadInfo& info) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw MeshIOError(shownPath + ": cannot open: " + std::strerror(errno));
  OffLines lines(in);
  std::vector<std::string> tok;
  auto fail = [&](const std::string& what) -> MeshIOError {
    return MeshIOError(shownPath + ": malformed OFF file, line " + std::to_string(lines.line()) + ": " + what);
  };
  if (!lines.next(tok)) throw MeshIOError(shownPath + ": empty OFF file");
  if (!isOffKeyword(tok[0])) throw fail("expected the OFF keyword, found '" + tok[0] + "'");
  if (tok.size() > 1 && tok[1] == "BINARY") return false;
  tok.erase(tok.begin());  // the counts may follow on the same line
  if (tok.empty() && !lines.next(tok)) throw fail("missing vertex and face counts");
  long long nv = 0, nf = 0;
  if (tok.size() < 2 || !parseIndex(tok[0], nv) || !parseIndex(tok[1], nf) || nv < 0 || nf < 0)
    throw fail("expected the vertex and face counts");
  mesh.clear();
  mesh.positions.reserve(std::size_t(nv));
  mesh.faceStart.reserve(std::size_t(nf) + 1);
  for (long long i = 0; i < nv; ++i) {
    if (!lines.next(tok))
      throw fail("file ends after " + std::to_string(i) + " of " + std::to_string(nv) + " vertices");
    Vec3 p;
    if (tok.size() < 3 || !parseDouble(tok[0], p[0]) || !parseDouble(tok[1], p[1]) || !parseDouble(tok[2], p[2]))
      throw fail("expected a vertex 'x y z'");
    mesh.positions.push_back(p);
  }
  std::vector<std::uint32_t> face;
  for (long long f = 0; f < nf; ++f) {
    if (!lines.next(tok)) throw fail("file ends after " + std::to_string(f) + " of " + std::to_string(nf) + " faces");
    long long n = 0;
    if (!parseIndex(tok[0], n) || n < 0 || std::size_t(n) + 1 > tok.size()) throw fail("expected a face 'n i1 .. in'");
    face.clear();
    for (long long k = 0; k < n; ++k) {
      long long v = 0;
      if (!parseIndex(tok[std::size_t(k) + 1], v)) throw fail("bad vertex index '" + tok[std::size_t(k) + 1] + "'");
      if (v < 0 || v >= nv)
        throw fail("face " + std::to_string(f) + " refers to vertex " + std::to_string(v) + " but the file has " +
                   std::to_string(nv) + " vertices");
      face.push_back(std::uint32_t(v));
    }
    if (n < 3)
      ++info.skippedFaces;
    else
      mesh.addFace(face.data(), face.size());
  }
  return true;
}

// ---------------------------------------------------------------- writing

// Every format is written from the arrays by core/mesh/mesh_writer.h, the
// writer of the decoder-only build too: OpenMesh 9's OBJ writer prints fixed
// point (small coordinates lose their digits), and its exporter costs a
// virtual call per vertex, face and index.
void writePieces(const PolygonMesh* pieces, std::size_t count, const MeshFileName& name, bool ascii,
                 const std::string& file, const std::string& shownPath) {
  const MeshFileFormat format = name.format == "ply"   ? MeshFileFormat::Ply
                                : name.format == "obj" ? MeshFileFormat::Obj
                                                       : MeshFileFormat::Off;
  try {
    writeMeshPieces(pieces, count, format, ascii, file, shownPath);
  } catch (const MeshWriteError& e) { throw MeshIOError(e.what()); }
}

// What the file itself says it holds, to check what OpenMesh's reader
// delivered: OpenMesh 9 accepts an ascii PLY cut short (it stops at the end of
// the file and reports success), and its OBJ and STL readers drop some faces
// (OBJ faces with fewer than 3 vertices, degenerate STL triangles) without
// passing them on.
struct DeclaredCounts {
  std::optional<std::size_t> vertices;  // PLY only
  std::size_t faces = 0;
};

DeclaredCounts declaredCounts(const std::string& file, const std::string& format) {
  DeclaredCounts d;
  std::ifstream in(file, std::ios::binary);
  std::string line;
  if (format == "ply") {
    // The header is ascii for every PLY flavour: "element vertex N", "element face M".
    while (std::getline(in, line)) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line == "end_header") break;
      std::istringstream words(line);
      std::string keyword, element;
      unsigned long long n = 0;
      if (words >> keyword >> element >> n && keyword == "element") {
        if (element == "vertex") d.vertices = std::size_t(n);
        if (element == "face") d.faces = std::size_t(n);
      }
    }
  } else if (format == "obj") {
    while (std::getline(in, line)) {
      std::size_t i = line.find_first_not_of(" \t");
      if (i != std::string::npos && line[i] == 'f' && i + 1 < line.size() &&
          (line[i + 1] == ' ' || line[i + 1] == '\t'))
        ++d.faces;
    }
  } else if (format == "stl") {
    d.faces = std::size_t(stlLayout(file, file).triangles);
  }
  return d;
}

void readWithOpenMesh(const std::string& file, const std::string& shownPath, const std::string& format,
                      PolygonMesh& mesh, MeshReadInfo& info) {
  if (format == "ply") checkPlyHeader(file, shownPath);  // OpenMesh's reader trusts the header
  RawImporter importer(mesh);
  OMIO::Options options;  // positions and faces only
  if (!OMIO::IOManager().read(file, importer, options))
    throw MeshIOError(shownPath + ": OpenMesh could not read it as " + upper(format) +
                      " (malformed or truncated file?)");
  if (importer.error) throw MeshIOError(shownPath + ": malformed " + upper(format) + " file: " + *importer.error);
  const DeclaredCounts declared = declaredCounts(file, format);
  const std::size_t delivered = mesh.faceCount() + importer.skippedFaces;
  if (format == "ply" &&
      (delivered != declared.faces || (declared.vertices && mesh.vertexCount() != *declared.vertices)))
    throw MeshIOError(shownPath + ": truncated or malformed PLY file: its header declares " +
                      std::to_string(declared.vertices.value_or(0)) + " vertices and " +
                      std::to_string(declared.faces) + " faces, OpenMesh read " + std::to_string(mesh.vertexCount()) +
                      " and " + std::to_string(delivered));
  // Faces the reader dropped before they reached the importer.
  info.skippedFaces = importer.skippedFaces + (declared.faces > delivered ? declared.faces - delivered : 0);
}

}  // namespace

bool isMeshFileName(const std::string& path) { return !parseFileName(path).format.empty(); }

PolygonMesh readMesh(const std::string& path, MeshReadInfo* infoOut) {
  const MeshFileName name = parseFileName(path);
  if (name.format.empty()) unknownExtension(path, name, false);
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw MeshIOError(path + ": is a directory, not a mesh file");
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw MeshIOError(path + ": cannot open: " + std::strerror(errno));
  }
  MeshReadInfo info;
  info.format = name.format;
  info.gzip = name.gzip;
  PolygonMesh mesh;
  auto read = [&](const std::string& given) {
    if (name.format == "stl") stlLayout(given, path);  // one clear error for a file that is no STL
    const std::unique_ptr<TempFile> lf = copyWithLfLineEndings(given, "." + name.format, path);
    const std::string& file = lf ? lf->path() : given;
    if (name.format == "off" && readOffAscii(file, path, mesh, info)) return;
    readWithOpenMesh(file, path, name.format, mesh, info);
  };
  if (name.gzip) {
    TempFile temp("." + name.format);
    gunzipTo(path, temp.path());
    read(temp.path());
  } else {
    read(path);
  }
  if (mesh.vertexCount() == 0)
    throw MeshIOError(path + ": no vertices in it (empty, or not really " + upper(name.format) + "?)");
  if (infoOut) *infoOut = info;
  return mesh;
}

void writeMesh(const PolygonMesh& input, const std::string& path, const WriteOptions& options) {
  const MeshFileName name = parseFileName(path);
  if (name.format.empty() || name.format == "stl") unknownExtension(path, name, true);
  for (std::uint32_t v : input.faceVertices)
    if (v >= input.vertexCount())
      throw MeshIOError(path + ": not written: a face refers to vertex " + std::to_string(v) + " of a mesh with " +
                        std::to_string(input.vertexCount()) + " vertices");
  PolygonMesh triangles;
  if (options.triangulate) triangles = triangulated(input);
  const PolygonMesh& mesh = options.triangulate ? triangles : input;
  if (name.gzip) {
    TempFile temp("." + name.format);
    writePieces(&mesh, 1, name, options.ascii, temp.path(), path);
    gzipTo(temp.path(), path);
  } else {
    writePieces(&mesh, 1, name, options.ascii, path, path);
  }
}

void writeMesh(const std::vector<PolygonMesh>& pieces, const std::string& path, const WriteOptions& options) {
  const MeshFileName name = parseFileName(path);
  if (options.triangulate) {
    std::vector<PolygonMesh> copy(pieces);
    return writeMesh(joinPieces(std::move(copy)), path, options);
  }
  if (name.format.empty() || name.format == "stl") unknownExtension(path, name, true);
  std::size_t vertices = 0;
  for (const PolygonMesh& p : pieces) vertices += p.vertexCount();
  for (const PolygonMesh& p : pieces)
    for (std::uint32_t v : p.faceVertices)
      if (v >= vertices)
        throw MeshIOError(path + ": not written: a face refers to vertex " + std::to_string(v) + " of a mesh with " +
                          std::to_string(vertices) + " vertices");
  if (name.gzip) {
    TempFile temp("." + name.format);
    writePieces(pieces.data(), pieces.size(), name, options.ascii, temp.path(), path);
    gzipTo(temp.path(), path);
  } else {
    writePieces(pieces.data(), pieces.size(), name, options.ascii, path, path);
  }
}

}  // namespace isoz
