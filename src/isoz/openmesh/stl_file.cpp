#include "isoz/openmesh/stl_file.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "isoz/mesh_io.h"

namespace isoz {

StlLayout stlLayout(const std::string& file, const std::string& shownName) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw MeshIOError(shownName + ": cannot open it");
  std::error_code ec;
  const std::uint64_t size = std::filesystem::file_size(file, ec);
  if (ec) throw MeshIOError(shownName + ": cannot tell its size: " + ec.message());
  if (size == 0) throw MeshIOError(shownName + ": empty file");

  StlLayout layout;
  unsigned char count[4] = {0, 0, 0, 0};
  in.seekg(80);
  in.read(reinterpret_cast<char*>(count), 4);
  const std::uint64_t n = std::uint64_t(count[0]) | std::uint64_t(count[1]) << 8 | std::uint64_t(count[2]) << 16 |
                          std::uint64_t(count[3]) << 24;
  if (in && size == 84 + 50 * n) {
    layout.binary = true;
    layout.triangles = n;
    return layout;
  }
  in.clear();
  in.seekg(0);
  std::string word;
  in >> word;
  for (char& c : word) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (word != "solid") {
    std::string why = shownName + ": not an STL file: not binary STL (";
    if (size < 84)
      why += "a binary STL has at least 84 bytes, this file " + std::to_string(size) + ")";
    else
      why += "by its triangle count " + std::to_string(n) + " it would have 84 + 50 x " + std::to_string(n) + " = " +
             std::to_string(84 + 50 * n) + " bytes, the file has " + std::to_string(size) + ")";
    throw MeshIOError(why + ", and not ASCII STL (which starts with 'solid')");
  }
  // OpenMesh's ASCII reader takes a coordinate it cannot parse ("nan",
  // "1e999") for whatever its float held: check them here.
  std::uint64_t vertices = 0;
  while (in >> word) {
    if (word == "facet" || word == "FACET") ++layout.triangles;
    if (word != "vertex" && word != "VERTEX") continue;
    ++vertices;
    for (int k = 0; k < 3; ++k) {
      std::string number;
      in >> number;
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(number.c_str(), &end);
      if (number.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
        throw MeshIOError(shownName + ": ASCII STL vertex " + std::to_string(vertices) + " has the coordinate '" +
                          number + "'; isoz needs finite numbers");
    }
  }
  return layout;
}

}  // namespace isoz
