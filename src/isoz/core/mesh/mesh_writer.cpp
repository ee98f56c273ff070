#include "isoz/core/mesh/mesh_writer.h"

#include <array>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

namespace isoz {
namespace {

// Buffered output to a FILE that reports failure once, at the end.
class Output {
 public:
  Output(const std::string& file, const std::string& shownPath)
      : shownPath_(shownPath), file_(std::fopen(file.c_str(), "wb"), std::fclose) {
    if (!file_) throw MeshWriteError(shownPath + ": cannot create: " + std::strerror(errno));
    buffer_.reserve(kFlush + 256);
  }
  void put(const void* p, std::size_t n) {
    const auto* b = static_cast<const std::uint8_t*>(p);
    buffer_.insert(buffer_.end(), b, b + n);
    if (buffer_.size() >= kFlush) flush();
  }
  void text(const char* s) { put(s, std::strlen(s)); }
  template <class... Args>
  void printf(const char* format, Args... args) {
    char line[512];  // a PLY header at most, a number line usually
    const int n = std::snprintf(line, sizeof line, format, args...);
    if (n < 0 || std::size_t(n) >= sizeof line)
      throw std::logic_error("mesh_writer.cpp: a line longer than its buffer");
    put(line, std::size_t(n));
  }
  void le32(std::uint32_t v) {  // little endian whatever the host
    const std::array<std::uint8_t, 4> b{std::uint8_t(v), std::uint8_t(v >> 8), std::uint8_t(v >> 16),
                                        std::uint8_t(v >> 24)};
    put(b.data(), 4);
  }
  void finish() {
    flush();
    const bool failed = std::ferror(file_.get()) != 0;
    if (std::fclose(file_.release()) != 0 || failed) throw MeshWriteError(shownPath_ + ": write failed");
  }

 private:
  static constexpr std::size_t kFlush = std::size_t(1) << 20;
  void flush() {
    std::fwrite(buffer_.data(), 1, buffer_.size(), file_.get());
    buffer_.clear();
  }
  std::string shownPath_;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file_;
  std::vector<std::uint8_t> buffer_;
};

template <class F>
void forEachVertex(const PolygonMesh* pieces, std::size_t count, F f) {
  for (std::size_t i = 0; i < count; ++i)
    for (const Vec3& p : pieces[i].positions) f(float(p[0]), float(p[1]), float(p[2]));
}

template <class F>
void forEachFace(const PolygonMesh* pieces, std::size_t count, F f) {
  for (std::size_t i = 0; i < count; ++i)
    for (std::size_t k = 0; k < pieces[i].faceCount(); ++k) f(pieces[i].face(k), pieces[i].faceSize(k));
}

void writePly(const PolygonMesh* pieces, std::size_t count, bool ascii, std::size_t vertices, std::size_t faces,
              Output& out) {
  out.printf(
      "ply\nformat %s 1.0\nelement vertex %zu\nproperty float x\nproperty float y\nproperty float z\n"
      "element face %zu\nproperty list uchar int vertex_indices\nend_header\n",
      ascii ? "ascii" : "binary_little_endian", vertices, faces);
  static_assert(sizeof(float) == 4, "PLY floats are 4 bytes");
  forEachVertex(pieces, count, [&](float x, float y, float z) {
    if (ascii) return out.printf("%.9g %.9g %.9g\n", double(x), double(y), double(z));
    for (const float c : {x, y, z}) {
      std::uint32_t bits;
      std::memcpy(&bits, &c, 4);
      out.le32(bits);
    }
  });
  forEachFace(pieces, count, [&](const std::uint32_t* v, std::size_t n) {
    if (ascii) {
      out.printf("%zu", n);
      for (std::size_t k = 0; k < n; ++k) out.printf(" %u", unsigned(v[k]));
      return out.text("\n");
    }
    const std::uint8_t size = std::uint8_t(n);
    out.put(&size, 1);
    for (std::size_t k = 0; k < n; ++k) out.le32(v[k]);
  });
}

// OBJ and OFF differ only in their header, line prefixes and index base.
void writeText(const PolygonMesh* pieces, std::size_t count, MeshFileFormat format, std::size_t vertices,
               std::size_t faces, Output& out) {
  const bool obj = format == MeshFileFormat::Obj;
  if (obj)
    out.printf("# isoz: %zu vertices, %zu faces\n", vertices, faces);
  else
    out.printf("OFF\n%zu %zu 0\n", vertices, faces);
  const char* vertexLine = obj ? "v %.9g %.9g %.9g\n" : "%.9g %.9g %.9g\n";
  forEachVertex(pieces, count,
                [&](float x, float y, float z) { out.printf(vertexLine, double(x), double(y), double(z)); });
  const unsigned base = obj ? 1 : 0;
  forEachFace(pieces, count, [&](const std::uint32_t* v, std::size_t n) {
    if (obj)
      out.text("f");
    else
      out.printf("%zu", n);
    for (std::size_t k = 0; k < n; ++k) out.printf(" %u", unsigned(v[k]) + base);
    out.text("\n");
  });
}

}  // namespace

void writeMeshPieces(const PolygonMesh* pieces, std::size_t count, MeshFileFormat format, bool asciiPly,
                     const std::string& file, const std::string& shownPath) {
  std::size_t vertices = 0, faces = 0;
  for (std::size_t i = 0; i < count; ++i) {
    vertices += pieces[i].vertexCount(), faces += pieces[i].faceCount();
    if (format == MeshFileFormat::Ply)
      for (std::size_t f = 0; f < pieces[i].faceCount(); ++f)
        if (pieces[i].faceSize(f) > 255)  // "property list uchar int vertex_indices"
          throw MeshWriteError(shownPath + ": a face has " + std::to_string(pieces[i].faceSize(f)) +
                               " vertices, PLY allows 255 (write .obj or .off)");
  }
  Output out(file, shownPath);
  if (format == MeshFileFormat::Ply)
    writePly(pieces, count, asciiPly, vertices, faces, out);
  else
    writeText(pieces, count, format, vertices, faces, out);
  out.finish();
}

}  // namespace isoz
