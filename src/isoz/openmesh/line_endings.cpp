#include "isoz/openmesh/line_endings.h"

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "isoz/mesh_io.h"

namespace isoz {
namespace {

constexpr std::size_t kChunk = std::size_t(1) << 20;

// True if the bytes from `at` on hold a CR not followed by LF.
bool hasLoneCr(std::ifstream& in, std::uint64_t at) {
  in.clear();
  in.seekg(std::streamoff(at));
  std::vector<char> buf(kChunk);
  bool lastWasCr = false;
  while (in) {
    in.read(buf.data(), std::streamsize(buf.size()));
    const std::size_t n = std::size_t(in.gcount());
    for (std::size_t i = 0; i < n; ++i) {
      if (lastWasCr && buf[i] != '\n') return true;
      lastWasCr = buf[i] == '\r';
    }
  }
  return lastWasCr;
}

// Copies the bytes from `at` on, each CR or CRLF becoming one LF.
void copyConverted(std::ifstream& in, std::uint64_t at, std::ofstream& out) {
  in.clear();
  in.seekg(std::streamoff(at));
  std::vector<char> buf(kChunk);
  bool afterCr = false;
  while (in) {
    in.read(buf.data(), std::streamsize(buf.size()));
    const std::size_t n = std::size_t(in.gcount());
    for (std::size_t i = 0; i < n; ++i) {
      const char c = buf[i];
      if (afterCr) {
        out.put('\n');
        afterCr = false;
        if (c == '\n') continue;
      }
      if (c == '\r')
        afterCr = true;
      else
        out.put(c);
    }
  }
  if (afterCr) out.put('\n');
}

// The first bytes of the file (at most `n`).
std::string head(std::ifstream& in, std::size_t n) {
  in.clear();
  in.seekg(0);
  std::string s(n, '\0');
  in.read(&s[0], std::streamsize(n));
  s.resize(std::size_t(in.gcount()));
  return s;
}

bool isBinaryStl(std::ifstream& in, std::uint64_t size) {
  const std::string h = head(in, 84);
  if (h.size() < 84) return false;
  std::uint64_t n = 0;
  for (int k = 3; k >= 0; --k) n = n << 8 | static_cast<unsigned char>(h[std::size_t(80 + k)]);
  return size == 84 + 50 * n;
}

}  // namespace

std::unique_ptr<TempFile> copyWithLfLineEndings(const std::string& file, const std::string& format,
                                                const std::string& shownName) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw MeshIOError(shownName + ": cannot open it");
  std::error_code ec;
  const std::uint64_t size = std::filesystem::file_size(file, ec);
  if (ec) return nullptr;

  // Where the text ends: a binary PLY's header, or the whole file.
  std::uint64_t textEnd = size;
  if (format == ".stl" && isBinaryStl(in, size)) return nullptr;
  if (format == ".off") {
    const std::string h = head(in, 256);
    const std::size_t eol = h.find_first_of("\r\n");
    if (h.substr(0, eol).find("BINARY") != std::string::npos) return nullptr;
  }
  if (format == ".ply") {
    const std::string h = head(in, 64 * 1024);  // checkPlyHeader's limit
    const bool crHeader = h.compare(0, 4, "ply\r") == 0 && h.compare(0, 5, "ply\r\n") != 0;
    const std::size_t formatLine = h.find_first_of("\r\n") + 1;
    const bool binary = h.compare(formatLine, 13, "format binary") == 0;
    if (binary) {
      if (!crHeader) return nullptr;
      const std::size_t end = h.find("\rend_header\r");
      if (end == std::string::npos) return nullptr;  // checkPlyHeader says what is wrong
      textEnd = end + 12;
    }
  }
  if (textEnd == size && !hasLoneCr(in, 0)) return nullptr;

  auto copy = std::make_unique<TempFile>(format);
  std::ofstream out(copy->path(), std::ios::binary | std::ios::trunc);
  if (!out) throw MeshIOError("cannot write the temporary file " + copy->path());
  if (textEnd == size) {
    copyConverted(in, 0, out);
  } else {
    // The header's CRs become LFs; the binary body follows byte for byte.
    std::string header = head(in, std::size_t(textEnd));
    for (char& c : header)
      if (c == '\r') c = '\n';
    out.write(header.data(), std::streamsize(header.size()));
    if (textEnd < size) {
      in.clear();
      in.seekg(std::streamoff(textEnd));
      out << in.rdbuf();
    }
  }
  out.flush();
  if (!out) throw MeshIOError("cannot write the temporary file " + copy->path() + " (disk full?)");
  return copy;
}

}  // namespace isoz
