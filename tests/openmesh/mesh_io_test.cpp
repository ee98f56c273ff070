#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>
#include <zlib.h>

#include "isoz/mesh_io.h"
#include "isoz/topology.h"
#include "openmesh/test_meshes.h"

using namespace isoz;
using namespace isoz::test;

namespace {

// A fresh folder for one test's files, removed afterwards.
struct TempDir {
  std::filesystem::path path;
  TempDir() {
    static int counter = 0;
    path = std::filesystem::temp_directory_path() /
           ("isoz_openmesh_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::string file(const std::string& name) const { return (path / name).string(); }
};

void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string readHead(const std::string& path, std::size_t n) {
  std::ifstream in(path, std::ios::binary);
  std::string s(n, '\0');
  in.read(&s[0], std::streamsize(n));
  s.resize(std::size_t(in.gcount()));
  return s;
}

// Quads, triangles, a pentagon, an edge used four times, a bowtie vertex and an
// unreferenced vertex, with positions that are not exactly representable.
PolygonMesh mixedMesh() {
  PolygonMesh m = torusGrid(12, 6, 3.1, 0.7);
  append(m, triangulated(cube(0.3, {-5, 1.0 / 3, 2.0 / 7})));
  append(m, fourFacesOnAnEdge());
  append(m, bowtie());
  const std::uint32_t base = std::uint32_t(m.vertexCount());
  for (int k = 0; k < 5; ++k)
    m.addVertex({10 + std::cos(k * 1.2566370614359172), std::sin(k * 1.2566370614359172), -1e-3});
  m.addFace({base, base + 1, base + 2, base + 3, base + 4});
  m.addVertex({123.456, -7.0e-5, 1e4});  // unreferenced
  return m;
}

void checkSameTopology(const MeshTopology& a, const MeshTopology& b) {
  CHECK(a.vertices == b.vertices);
  CHECK(a.unreferencedVertices == b.unreferencedVertices);
  CHECK(a.edges == b.edges);
  CHECK(a.faces == b.faces);
  CHECK(a.triangles == b.triangles);
  CHECK(a.quads == b.quads);
  CHECK(a.degenerateFaces == b.degenerateFaces);
  CHECK(a.components == b.components);
  CHECK(a.eulerCharacteristic == b.eulerCharacteristic);
  CHECK(a.genus == b.genus);
  CHECK(a.boundaryEdges == b.boundaryEdges);
  CHECK(a.nonmanifoldEdges == b.nonmanifoldEdges);
  CHECK(a.nonmanifoldVertices == b.nonmanifoldVertices);
  CHECK(a.manifold == b.manifold);
  CHECK(a.watertight == b.watertight);
  CHECK(a.oriented == b.oriented);
  CHECK(a.orientable == b.orientable);
}

// Same faces in the same order, positions equal at float precision: binary
// PLY gives back exactly float(x); a 9-digit decimal reads back (as double) to
// a value that rounds to the same float.
void checkSameMesh(const PolygonMesh& a, const PolygonMesh& b, bool binaryFloat) {
  REQUIRE(a.vertexCount() == b.vertexCount());
  REQUIRE(a.faceStart == b.faceStart);
  REQUIRE(a.faceVertices == b.faceVertices);
  std::size_t bad = 0;
  for (std::size_t i = 0; i < a.vertexCount(); ++i)
    for (int c = 0; c < 3; ++c) {
      const double x = a.positions[i][c], y = b.positions[i][c];
      if (binaryFloat ? y != double(float(x)) : float(y) != float(x)) ++bad;
    }
  CHECK(bad == 0);
}

}  // namespace

TEST_CASE("write then read keeps topology, faces and positions", "[mesh_io]") {
  const PolygonMesh mesh = mixedMesh();
  const MeshTopology before = computeTopology(mesh);
  REQUIRE(before.nonmanifoldEdges == 1);  // the mesh really is one OpenMesh cannot hold
  REQUIRE(before.nonmanifoldVertices == 3);
  TempDir dir;

  struct Case {
    const char* name;
    bool ascii;
    bool binaryFloat;
    const char* magic;  // expected start of the file
  };
  for (const Case& c : {Case{"m.ply", false, true, "ply\nformat binary_little_endian 1.0\n"},
                        Case{"m_ascii.ply", true, false, "ply\nformat ascii 1.0\n"}, Case{"m.obj", false, false, "#"},
                        Case{"m.off", false, false, "OFF"}, Case{"m.ply.gz", false, true, "\x1f\x8b"},
                        Case{"m.off.gz", false, false, "\x1f\x8b"}, Case{"m.obj.gz", false, false, "\x1f\x8b"}}) {
    CAPTURE(c.name);
    const std::string path = dir.file(c.name);
    WriteOptions options;
    options.ascii = c.ascii;
    writeMesh(mesh, path, options);
    const std::string magic = c.magic;
    CHECK(readHead(path, magic.size()) == magic);
    MeshReadInfo info;
    const PolygonMesh back = readMesh(path, &info);
    CHECK(info.skippedFaces == 0);
    CHECK(info.gzip ==
          (std::string(c.name).size() > 3 && std::string(c.name).substr(std::string(c.name).size() - 3) == ".gz"));
    checkSameMesh(mesh, back, c.binaryFloat);
    checkSameTopology(before, computeTopology(back));
  }
}

TEST_CASE("binary PLY is smaller than ascii PLY and both read the same", "[mesh_io]") {
  const PolygonMesh mesh = torusGrid(40, 20);
  TempDir dir;
  writeMesh(mesh, dir.file("b.ply"), {});
  WriteOptions ascii;
  ascii.ascii = true;
  writeMesh(mesh, dir.file("a.ply"), ascii);
  CHECK(std::filesystem::file_size(dir.file("b.ply")) < std::filesystem::file_size(dir.file("a.ply")));
  const PolygonMesh a = readMesh(dir.file("a.ply")), b = readMesh(dir.file("b.ply"));
  CHECK(a.faceVertices == b.faceVertices);
  CHECK(a.positions == b.positions);
}

TEST_CASE("a mesh in pieces writes the file of the joined mesh", "[mesh_io]") {
  const PolygonMesh mesh = mixedMesh();
  // Cut it into three pieces: vertices in three runs, faces in three runs,
  // vertex ids left global (a face may use another piece's vertices).
  std::vector<PolygonMesh> pieces(3);
  const std::size_t nv = mesh.vertexCount(), nf = mesh.faceCount();
  for (std::size_t v = 0; v < nv; ++v) pieces[v * 3 / nv].positions.push_back(mesh.positions[v]);
  for (std::size_t f = 0; f < nf; ++f) pieces[f * 3 / nf].addFace(mesh.face(f), mesh.faceSize(f));
  REQUIRE(pieces[1].faceCount() > 0);
  TempDir dir;
  for (const char* name : {"m.ply", "m.ply.gz", "m.obj", "m.off"})
    for (bool ascii : {false, true}) {
      CAPTURE(name, ascii);
      WriteOptions w;
      w.ascii = ascii;
      writeMesh(mesh, dir.file(std::string("joined_") + name), w);
      writeMesh(pieces, dir.file(std::string("pieces_") + name), w);
      const PolygonMesh a = readMesh(dir.file(std::string("joined_") + name));
      const PolygonMesh b = readMesh(dir.file(std::string("pieces_") + name));
      CHECK(a.positions == b.positions);
      CHECK(a.faceVertices == b.faceVertices);
      CHECK(a.faceStart == b.faceStart);
    }
  std::vector<PolygonMesh> copy = pieces;
  const PolygonMesh joined = joinPieces(std::move(copy));
  CHECK(joined.positions == mesh.positions);
  CHECK(joined.faceVertices == mesh.faceVertices);
  CHECK(joined.faceStart == mesh.faceStart);
  // A face that refers past the last piece's vertices is refused, as for one mesh.
  pieces[2].addFace({0, 1, std::uint32_t(nv)});
  CHECK_THROWS_AS(writeMesh(pieces, dir.file("bad.ply")), MeshIOError);
}

TEST_CASE("writeMesh triangulate option", "[mesh_io]") {
  const PolygonMesh mesh = cube(2);
  TempDir dir;
  WriteOptions options;
  options.triangulate = true;
  for (const char* name : {"t.ply", "t.obj", "t.off"}) {
    CAPTURE(name);
    writeMesh(mesh, dir.file(name), options);
    const PolygonMesh back = readMesh(dir.file(name));
    const MeshTopology t = computeTopology(back);
    CHECK(t.faces == 12);
    CHECK(t.triangles == 12);
    CHECK(t.edges == 18);
    CHECK(t.watertight);
    CHECK(t.oriented);
    CHECK(signedVolume(back) == Approx(8.0));
    CHECK(back.faceVertices == triangulated(mesh).faceVertices);
  }
}

TEST_CASE("reading a hand-written OFF with a non-manifold edge keeps every face", "[mesh_io]") {
  TempDir dir;
  // Four triangles on the edge 0-1 (OpenMesh's own importer would drop two or
  // duplicate their vertices), an unreferenced vertex 6, a comment.
  writeText(dir.file("fan.off"),
            "OFF\n# four faces on one edge\n7 4 0\n0 0 0\n0 0 1\n1 0 0.5\n0 1 0.5\n-1 0 0.5\n0 -1 0.5\n9 9 9\n"
            "3 0 1 2\n3 0 1 3\n3 0 1 4\n3 0 1 5\n");
  const PolygonMesh m = readMesh(dir.file("fan.off"));
  CHECK(m.vertexCount() == 7);
  CHECK(m.faceCount() == 4);
  const MeshTopology t = computeTopology(m);
  CHECK(t.nonmanifoldEdges == 1);
  CHECK(t.unreferencedVertices == 1);
  CHECK(t.edges == 9);
}

TEST_CASE("ascii OFF variants: counts on the keyword line, colours, short faces", "[mesh_io]") {
  TempDir dir;
  // COFF: a colour after each vertex; the counts on the keyword line; a face
  // colour; a 2-vertex face (skipped and counted); blank lines and comments.
  writeText(dir.file("c.off"),
            "COFF 5 3 0  # counts here\n\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n  # comment line\n"
            "1 1 0 0 0 255 255\n0 1 0 9 9 9 9\n2 2 2 1 1 1 1\n4 0 1 2 3 0.5 0.5 0.5\n2 3 4\n3 1 4 2\n");
  MeshReadInfo info;
  const PolygonMesh m = readMesh(dir.file("c.off"), &info);
  CHECK(info.format == "off");
  CHECK(info.skippedFaces == 1);
  REQUIRE(m.vertexCount() == 5);
  REQUIRE(m.faceCount() == 2);
  CHECK(m.faceSize(0) == 4);
  CHECK(m.positions[4] == Vec3{2, 2, 2});
  CHECK(std::vector<std::uint32_t>(m.face(1), m.face(1) + 3) == std::vector<std::uint32_t>{1, 4, 2});

  auto fails = [&](const std::string& text, const std::string& expected) {
    writeText(dir.file("bad.off"), text);
    try {
      readMesh(dir.file("bad.off"));
    } catch (const MeshIOError& e) {
      CHECK_THAT(e.what(), Catch::Contains("bad.off") && Catch::Contains(expected));
      return;
    }
    FAIL("no MeshIOError for: " << text);
  };
  fails("OFF\n3 1 0\n0 0 0\n1 0 0\n", "file ends after 2 of 3 vertices");
  fails("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "file ends after 1 of 2 faces");
  fails("OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n", "line 4");
  fails("PLY\n3 1 0\n", "expected the OFF keyword");
  fails("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 -1\n", "vertex -1");
  fails("", "empty OFF file");
}

TEST_CASE("reading OBJ with texture/normal indices and negative indices", "[mesh_io]") {
  TempDir dir;
  writeText(dir.file("q.obj"),
            "# a square and a triangle\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n"
            "f 1/1/1 2/2/1 3/3/1 4/4/1\nv 2 0 0\nf -4 -1 -3\n");
  const PolygonMesh m = readMesh(dir.file("q.obj"));
  REQUIRE(m.vertexCount() == 5);
  REQUIRE(m.faceCount() == 2);
  CHECK(m.faceSize(0) == 4);
  CHECK(std::vector<std::uint32_t>(m.face(1), m.face(1) + 3) == std::vector<std::uint32_t>{1, 4, 2});
  CHECK(m.positions[4] == Vec3{2, 0, 0});
}

TEST_CASE("reading ascii STL merges corners into shared vertices", "[mesh_io]") {
  TempDir dir;
  std::string stl = "solid t\n";
  const PolygonMesh tri = triangulated(cube());
  for (std::size_t f = 0; f < tri.faceCount(); ++f) {
    stl += " facet normal 0 0 0\n  outer loop\n";
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = tri.positions[tri.face(f)[k]];
      stl += "   vertex " + std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) + "\n";
    }
    stl += "  endloop\n endfacet\n";
  }
  stl += "endsolid t\n";
  writeText(dir.file("c.stl"), stl);
  MeshReadInfo info;
  const PolygonMesh m = readMesh(dir.file("c.stl"), &info);
  CHECK(info.format == "stl");
  const MeshTopology t = computeTopology(m);
  CHECK(t.vertices == 8);
  CHECK(t.faces == 12);
  CHECK(t.watertight);
  CHECK(t.oriented);
  CHECK(signedVolume(m) == Approx(1.0));
}

TEST_CASE("mesh I/O errors are MeshIOError with the file name", "[mesh_io]") {
  TempDir dir;
  const PolygonMesh mesh = cube();
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const MeshIOError& e) { return std::string(e.what()); }
    return std::string("no MeshIOError");
  };
  const std::string unknown = dir.file("x.xyz");
  writeText(unknown, "hello");
  CHECK_THAT(message([&] { readMesh(unknown); }),
             Catch::Contains("x.xyz") && Catch::Contains("unknown mesh file extension"));
  CHECK_THAT(message([&] { writeMesh(mesh, dir.file("x.vtk")); }), Catch::Contains("unknown mesh file extension"));
  CHECK_THAT(message([&] { writeMesh(mesh, dir.file("x.stl")); }), Catch::Contains("unknown mesh file extension"));
  CHECK_THAT(message([&] { readMesh(dir.file("missing.ply")); }),
             Catch::Contains("missing.ply") && Catch::Contains("cannot open"));
  CHECK_THAT(message([&] { readMesh(dir.path.string() + "/"); }), Catch::Contains("no mesh file extension"));
  CHECK_THAT(message([&] { readMesh(dir.file("x.gz")); }), Catch::Contains("no mesh file extension"));
  CHECK_THAT(message([&] { writeMesh(mesh, dir.file("no/such/folder/x.ply")); }), Catch::Contains("x.ply"));

  writeText(dir.file("garbage.ply"), "this is not a ply file\n");
  CHECK_THAT(message([&] { readMesh(dir.file("garbage.ply")); }), Catch::Contains("garbage.ply"));

  writeText(dir.file("bad_index.off"), "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
  CHECK_THAT(message([&] { readMesh(dir.file("bad_index.off")); }),
             Catch::Contains("bad_index.off") && Catch::Contains("vertex 7"));

  // A gzip stream cut in half.
  writeMesh(torusGrid(30, 30), dir.file("whole.off.gz"));
  const std::string whole = readHead(dir.file("whole.off.gz"), 1 << 20);
  writeText(dir.file("cut.off.gz"), whole.substr(0, whole.size() / 2));
  CHECK_THAT(message([&] { readMesh(dir.file("cut.off.gz")); }), Catch::Contains("cut.off.gz"));

  PolygonMesh broken = cube();
  broken.addFace({0, 1, 99});
  CHECK_THAT(message([&] { writeMesh(broken, dir.file("broken.ply")); }), Catch::Contains("vertex 99"));
  CHECK(!std::filesystem::exists(dir.file("broken.ply")));
}

TEST_CASE("what OpenMesh's readers would lose silently is reported", "[mesh_io]") {
  TempDir dir;
  auto message = [](const std::string& path) {
    try {
      readMesh(path);
    } catch (const MeshIOError& e) { return std::string(e.what()); }
    return std::string("no MeshIOError");
  };
  // An ascii PLY cut short: OpenMesh stops at the end and reports success.
  WriteOptions ascii;
  ascii.ascii = true;
  writeMesh(torusGrid(20, 10), dir.file("whole.ply"), ascii);
  const std::string whole = readHead(dir.file("whole.ply"), 1 << 20);
  writeText(dir.file("cut.ply"), whole.substr(0, whole.size() * 3 / 4));
  CHECK_THAT(message(dir.file("cut.ply")), Catch::Contains("cut.ply") && Catch::Contains("truncated") &&
                                               Catch::Contains("declares 200 vertices and 200 faces"));
  // A binary one cut short: OpenMesh itself fails.
  writeMesh(torusGrid(20, 10), dir.file("whole_b.ply"));
  const std::string wholeB = readHead(dir.file("whole_b.ply"), 1 << 20);
  writeText(dir.file("cut_b.ply"), wholeB.substr(0, wholeB.size() - 10));
  CHECK_THAT(message(dir.file("cut_b.ply")), Catch::Contains("cut_b.ply"));

  // OBJ: OpenMesh's reader drops a 2-vertex face before it reaches us.
  writeText(dir.file("short.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\nf 1 2 3\n");
  MeshReadInfo info;
  const PolygonMesh m = readMesh(dir.file("short.obj"), &info);
  CHECK(m.faceCount() == 1);
  CHECK(info.skippedFaces == 1);

  // ... and removes a repeated vertex (then drops the face if fewer than 3 remain).
  writeText(dir.file("rep.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 2 3\nf 1 2 1\nf 2 4 3\n");
  const PolygonMesh rep = readMesh(dir.file("rep.obj"), &info);
  REQUIRE(rep.faceCount() == 2);
  CHECK(info.skippedFaces == 1);
  CHECK(std::vector<std::uint32_t>(rep.face(0), rep.face(0) + rep.faceSize(0)) == std::vector<std::uint32_t>{0, 1, 2});

  // PLY: a face with a repeated vertex is kept as it is, a 2-vertex face counted.
  const std::string plyHeader =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 2\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n";
  writeText(dir.file("rep.ply"), plyHeader + "3 0 1 1\n2 0 1\n");
  const PolygonMesh repPly = readMesh(dir.file("rep.ply"), &info);
  REQUIRE(repPly.faceCount() == 1);
  CHECK(info.skippedFaces == 1);
  CHECK(computeTopology(repPly).degenerateFaces == 1);
  writeText(dir.file("bad_index.ply"), plyHeader + "3 0 1 5\n3 0 1 2\n");
  CHECK_THAT(message(dir.file("bad_index.ply")), Catch::Contains("bad_index.ply") && Catch::Contains("vertex index 5"));

  // Files with no vertex at all are errors, not empty meshes.
  writeText(dir.file("hello.obj"), "hello world\n");
  CHECK_THAT(message(dir.file("hello.obj")), Catch::Contains("hello.obj") && Catch::Contains("no vertices"));
  writeText(dir.file("empty.off"), "OFF\n0 0 0\n");
  CHECK_THAT(message(dir.file("empty.off")), Catch::Contains("no vertices"));
}

TEST_CASE("reading binary STL: the degenerate triangle OpenMesh drops is counted", "[mesh_io]") {
  TempDir dir;
  PolygonMesh tri = triangulated(cube());
  tri.addFace({0, 0, 1});  // degenerate: two equal corners
  std::string stl(80, ' ');
  const auto n = std::uint32_t(tri.faceCount());
  for (int b = 0; b < 4; ++b) stl += char((n >> (8 * b)) & 0xff);
  auto put = [&](float x) {
    char bytes[4];
    std::memcpy(bytes, &x, 4);
    stl.append(bytes, 4);
  };
  for (std::size_t f = 0; f < tri.faceCount(); ++f) {
    for (int k = 0; k < 3; ++k) put(0);  // normal
    for (int k = 0; k < 3; ++k)
      for (int a = 0; a < 3; ++a) put(float(tri.positions[tri.face(f)[k]][a]));
    stl += std::string(2, '\0');  // attribute byte count
  }
  writeText(dir.file("c.stl"), stl);
  MeshReadInfo info;
  const PolygonMesh m = readMesh(dir.file("c.stl"), &info);
  // OpenMesh's STL reader drops the degenerate triangle; it is counted.
  CHECK(m.faceCount() == 12);
  CHECK(info.skippedFaces == 1);
  const MeshTopology t = computeTopology(m);
  CHECK(t.vertices == 8);
  CHECK(t.degenerateFaces == 0);
  CHECK(t.watertight);
  CHECK(t.edges == 18);
  CHECK(signedVolume(m) == Approx(1.0));
}

TEST_CASE("isMeshFileName", "[mesh_io]") {
  CHECK(isMeshFileName("a.ply"));
  CHECK(isMeshFileName("dir.x/a.OFF"));
  CHECK(isMeshFileName("a.obj.gz"));
  CHECK(isMeshFileName("a.stl"));
  CHECK(!isMeshFileName("a.vdb"));
  CHECK(!isMeshFileName("a.raw.gz"));
  CHECK(!isMeshFileName("ply"));
}
