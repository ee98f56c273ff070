// Mesh files as exporters write them: every format (PLY ascii and binary,
// OBJ, OFF, STL ascii and binary, .gz), every line ending (LF, CRLF, CR), and
// what a bad file gets (one InputError line). The files are written here, from
// one shape, so that each reading can be compared with the others: the same
// shape must give the same stream, byte for byte, whatever file it came in.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "input/input_test_support.h"
#include "isoz/input.h"
#include "isoz/input/mesh_input.h"

namespace {

using isoz::test::ScratchDir;

struct Shape {
  std::vector<std::array<float, 3>> points;
  std::vector<std::array<int, 3>> triangles;
};

// A closed, consistently oriented octahedron with three different extents
// (so no symmetry hides a swapped axis), on coordinates that text writes and
// reads back exactly (multiples of 1/8).
Shape octahedron() {
  Shape s;
  s.points = {{1, 0, 0}, {-1, 0, 0}, {0, 0.75f, 0}, {0, -0.75f, 0}, {0, 0, 0.5f}, {0, 0, -0.375f}};
  s.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  return s;
}

std::string num(float v) {
  std::ostringstream o;
  o.precision(9);
  o << v;
  return o.str();
}

std::string joinLines(const std::vector<std::string>& lines, const std::string& eol) {
  std::string out;
  for (const std::string& l : lines) out += l + eol;
  return out;
}

std::vector<std::string> plyHeader(const Shape& s, const std::string& format) {
  return {"ply",
          "format " + format + " 1.0",
          "comment written by mesh_formats_test",
          "element vertex " + std::to_string(s.points.size()),
          "property float x",
          "property float y",
          "property float z",
          "element face " + std::to_string(s.triangles.size()),
          "property list uchar int vertex_indices",
          "end_header"};
}

std::string asciiPly(const Shape& s, const std::string& eol) {
  std::vector<std::string> lines = plyHeader(s, "ascii");
  for (const auto& p : s.points) lines.push_back(num(p[0]) + " " + num(p[1]) + " " + num(p[2]));
  for (const auto& t : s.triangles)
    lines.push_back("3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]));
  return joinLines(lines, eol);
}

template <class T>
void put(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));  // little endian, as the test machines are
  out.append(b, sizeof(T));
}

std::string binaryPly(const Shape& s, const std::string& eol) {
  std::string out = joinLines(plyHeader(s, "binary_little_endian"), eol);
  for (const auto& p : s.points)
    for (float c : p) put(out, c);
  for (const auto& t : s.triangles) {
    put(out, std::uint8_t(3));
    for (int i : t) put(out, std::int32_t(i));
  }
  return out;
}

std::string obj(const Shape& s, const std::string& eol) {
  std::vector<std::string> lines = {"# written by mesh_formats_test"};
  for (const auto& p : s.points) lines.push_back("v " + num(p[0]) + " " + num(p[1]) + " " + num(p[2]));
  for (const auto& t : s.triangles)
    lines.push_back("f " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " + std::to_string(t[2] + 1));
  return joinLines(lines, eol);
}

std::string off(const Shape& s, const std::string& eol) {
  std::vector<std::string> lines = {"OFF",
                                    std::to_string(s.points.size()) + " " + std::to_string(s.triangles.size()) + " 0"};
  for (const auto& p : s.points) lines.push_back(num(p[0]) + " " + num(p[1]) + " " + num(p[2]));
  for (const auto& t : s.triangles)
    lines.push_back("3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]));
  return joinLines(lines, eol);
}

std::string asciiStl(const Shape& s, const std::string& eol) {
  std::vector<std::string> lines = {"solid octahedron"};
  for (const auto& t : s.triangles) {
    lines.push_back("  facet normal 0 0 0");
    lines.push_back("    outer loop");
    for (int i : t) {
      const auto& p = s.points[std::size_t(i)];
      lines.push_back("      vertex " + num(p[0]) + " " + num(p[1]) + " " + num(p[2]));
    }
    lines.push_back("    endloop");
    lines.push_back("  endfacet");
  }
  lines.push_back("endsolid octahedron");
  return joinLines(lines, eol);
}

// Every triangle with its own three corners, as binary STL stores them.
std::string binaryStl(const Shape& s, const std::string& header80) {
  std::string out = header80;
  out.resize(80, ' ');
  put(out, std::uint32_t(s.triangles.size()));
  for (const auto& t : s.triangles) {
    for (int k = 0; k < 3; ++k) put(out, 0.0f);  // the normal, which readers ignore
    for (int i : t)
      for (float c : s.points[std::size_t(i)]) put(out, c);
    put(out, std::uint16_t(0));
  }
  return out;
}

std::vector<std::uint8_t> bytesOf(const std::string& s) { return {s.begin(), s.end()}; }

// What `isoz encode --resolution 32` writes for the file.
std::vector<std::uint8_t> encodeFile(const std::string& path) {
  isoz::InputOptions o;
  o.resolution = 32;
  const isoz::InputGrid in = isoz::loadInput(path, o);
  isoz::BuiltOctree built = isoz::buildOctree(in);
  return isoz::encodeStream(built.octree, built.header);
}

struct Variant {
  std::string label, file, text;
};

// The shape in every format and line ending; each in its own folder under the
// same stem, so that the stream's grid name (the stem) is the same.
std::vector<Variant> variants(const Shape& s) {
  std::vector<Variant> v;
  const std::pair<const char*, const char*> eols[] = {{"lf", "\n"}, {"crlf", "\r\n"}, {"cr", "\r"}};
  for (const auto& [tag, eol] : eols) {
    const std::string t = tag;
    v.push_back({"ascii PLY, " + t, t + "-ascii/shape.ply", asciiPly(s, eol)});
    v.push_back({"binary PLY, header " + t, t + "-binary/shape.ply", binaryPly(s, eol)});
    v.push_back({"OBJ, " + t, t + "/shape.obj", obj(s, eol)});
    v.push_back({"OFF, " + t, t + "/shape.off", off(s, eol)});
    v.push_back({"ASCII STL, " + t, t + "/shape.stl", asciiStl(s, eol)});
  }
  v.push_back({"binary STL", "binary/shape.stl", binaryStl(s, "binary STL from mesh_formats_test")});
  // Many exporters start a binary STL's header with "solid": its size decides.
  v.push_back({"binary STL whose header starts with 'solid'", "solid-header/shape.stl",
               binaryStl(s, "solid octahedron, exported as binary")});
  return v;
}

void writeFile(const std::string& path, const std::string& text) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  isoz::test::writeText(path, text);
}

}  // namespace

TEST_CASE("every mesh format and line ending gives the same stream as the LF ascii PLY", "[input][mesh][formats]") {
  ScratchDir dir;
  const Shape shape = octahedron();
  const std::vector<Variant> all = variants(shape);
  writeFile(dir.file(all[0].file), all[0].text);
  const std::vector<std::uint8_t> reference = encodeFile(dir.file(all[0].file));
  REQUIRE(reference.size() > 20);
  for (const Variant& v : all) {
    CAPTURE(v.label);
    const std::string path = dir.file(v.file);
    writeFile(path, v.text);
    CHECK(encodeFile(path) == reference);
    // The same file gzip-compressed.
    const std::string gz = dir.file("gz/" + v.file + ".gz");
    std::filesystem::create_directories(std::filesystem::path(gz).parent_path());
    isoz::test::writeGz(gz, bytesOf(v.text));
    CHECK(encodeFile(gz) == reference);
  }
}

TEST_CASE("STL triangles arrive with shared vertices, and degenerate ones are counted", "[input][mesh][formats]") {
  ScratchDir dir;
  Shape shape = octahedron();
  for (const char* header : {"binary", "solid named like ASCII"}) {
    CAPTURE(header);
    const std::string path = dir.file(std::string(header) == "binary" ? "a.stl" : "b.stl");
    isoz::test::writeText(path, binaryStl(shape, header));
    const isoz::input::TriangleSoup soup = isoz::input::readMeshFile(path);
    // 24 corners in the file, 6 points of the shape: welded by OpenMesh's reader.
    CHECK(soup.points.size() == shape.points.size());
    CHECK(soup.triangles.size() == shape.triangles.size());
    CHECK(soup.rejectedFaces == 0);
  }
  {
    const std::string path = dir.file("ascii.stl");
    isoz::test::writeText(path, asciiStl(shape, "\r"));
    const isoz::input::TriangleSoup soup = isoz::input::readMeshFile(path);
    CHECK(soup.points.size() == shape.points.size());
    CHECK(soup.triangles.size() == shape.triangles.size());
  }

  // A triangle with two equal corners: OpenMesh leaves it out (it has no
  // area: the stream is the same), and the reading says so.
  Shape withDegenerate = shape;
  withDegenerate.triangles.push_back({0, 0, 2});
  const std::string clean = dir.file("clean/shape.stl"), degenerate = dir.file("degenerate/shape.stl");
  writeFile(clean, binaryStl(shape, "clean"));
  writeFile(degenerate, binaryStl(withDegenerate, "with a degenerate triangle"));
  const isoz::input::TriangleSoup soup = isoz::input::readMeshFile(degenerate);
  CHECK(soup.fileFaces == withDegenerate.triangles.size());
  CHECK(soup.rejectedFaces == 1);
  CHECK(soup.triangles.size() == shape.triangles.size());
  isoz::InputOptions o;
  o.resolution = 32;
  CHECK(isoz::loadInput(degenerate, o).description.find("1 faces rejected") != std::string::npos);
  CHECK(encodeFile(degenerate) == encodeFile(clean));
}

namespace {

// loadInput (and the octree build) of the file fail with one InputError line
// that contains `words`.
void requireOneLineError(const std::string& path, const std::string& words) {
  CAPTURE(path);
  std::string message;
  try {
    encodeFile(path);
  } catch (const isoz::InputError& e) { message = e.what(); }
  CAPTURE(message);
  REQUIRE(!message.empty());
  CHECK(message.find('\n') == std::string::npos);
  CHECK(message.find('\r') == std::string::npos);
  CHECK(message.find(words) != std::string::npos);
}

}  // namespace

TEST_CASE("a bad mesh file of any format is one InputError line", "[input][mesh][formats][bad]") {
  ScratchDir dir;
  const Shape shape = octahedron();
  for (const char* ext : {".ply", ".obj", ".off", ".stl"}) {
    CAPTURE(ext);
    const std::string e = ext;
    const std::string empty = dir.file(std::string("empty") + ext);
    isoz::test::writeText(empty, "");
    requireOneLineError(empty, "empty file");

    // A NaN and an infinite coordinate.
    for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
      Shape s = shape;
      s.points[2][1] = bad;
      const std::string path = dir.file((std::isnan(bad) ? "nan" : "inf") + e);
      std::string text;
      if (e == ".ply") text = binaryPly(s, "\n");  // text writers would print "nan", which the readers do not all parse
      if (e == ".obj") text = obj(s, "\n");
      if (e == ".off") text = off(s, "\n");
      if (e == ".stl") text = binaryStl(s, "binary");
      isoz::test::writeText(path, text);
      requireOneLineError(path, "finite");
      if (e == ".stl") {  // and as ASCII STL prints it
        isoz::test::writeText(path, asciiStl(s, "\n"));
        requireOneLineError(path, "finite");
      }
    }

    // No face of positive area: every triangle's corners on one line.
    Shape flat;
    flat.points = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}, {0, 2, 0}};
    flat.triangles = {{0, 1, 2}, {0, 3, 4}};
    const std::string path = dir.file("flat" + e);
    if (e == ".ply") isoz::test::writeText(path, asciiPly(flat, "\n"));
    if (e == ".obj") isoz::test::writeText(path, obj(flat, "\n"));
    if (e == ".off") isoz::test::writeText(path, off(flat, "\n"));
    if (e == ".stl") isoz::test::writeText(path, binaryStl(flat, "binary"));
    requireOneLineError(path, "positive area");

    // A face index out of range (STL has no indices).
    if (e != ".stl") {
      Shape s = shape;
      s.triangles[3][1] = 6;
      const std::string out = dir.file("range" + e);
      if (e == ".ply") isoz::test::writeText(out, asciiPly(s, "\n"));
      if (e == ".obj") isoz::test::writeText(out, obj(s, "\n"));
      if (e == ".off") isoz::test::writeText(out, off(s, "\n"));
      requireOneLineError(out, "refers to vertex 6");
    }
  }
  // A PLY version that is not 1.0 (a number OpenMesh cannot read made its
  // reader loop for ever), with either line ending.
  for (const char* eol : {"\n", "\r"}) {
    std::string ply = binaryPly(shape, eol);
    ply.replace(ply.find("1.0"), 3, "\xa2.0");
    const std::string path = dir.file("version.ply");
    isoz::test::writeText(path, ply);
    requireOneLineError(path, "malformed PLY header, line 2");
  }
  // Neither binary STL by its size nor ASCII STL by its first word.
  const std::string cut = dir.file("cut.stl");
  std::string bytes = binaryStl(shape, "binary");
  bytes.resize(bytes.size() - 7);
  isoz::test::writeText(cut, bytes);
  requireOneLineError(cut, "not an STL file");
}
