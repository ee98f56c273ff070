// Helpers shared by the isoz_input tests: synthetic grids, brute-force signs,
// scratch files.
#pragma once

#include <zlib.h>

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <openvdb/openvdb.h>

#include "isoz/input.h"
#include "support/implicit_octree.h"

namespace isoz::test {

// The sign of an index point straight from the float grid (tiles and
// background included), independent of the builder's mask.
class GridSign {
 public:
  explicit GridSign(const InputGrid& in)
      : acc_(in.grid->getConstAccessor()), iso_(in.iso), above_(in.inside == Inside::Above) {}
  bool operator()(const openvdb::Coord& ijk) const {
    const double v = acc_.getValue(ijk);
    return above_ ? v >= iso_ : v <= iso_;
  }
  bool operator()(int i, int j, int k) const { return (*this)(openvdb::Coord(i, j, k)); }

 private:
  mutable openvdb::FloatGrid::ConstAccessor acc_;
  double iso_;
  bool above_;
};

// Reference octree over `domain` (origin and depth taken as given), built by
// brute force from the grid's own values.
inline SignOctree referenceOctree(const InputGrid& in, const Domain& domain) {
  auto sign = std::make_shared<GridSign>(in);
  const auto o = domain.origin;
  ImplicitSignSource src(domain.levels,
                         [sign, o](int x, int y, int z) { return (*sign)(o[0] + x, o[1] + y, o[2] + z); });
  return buildSignOctree(domain, src.surfaceCells(), src);
}

// A scratch directory, removed at the end of the test.
class ScratchDir {
 public:
  ScratchDir() {
    static std::atomic<int> counter{0};
    path_ = std::filesystem::temp_directory_path() /
            ("isoz-input-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

inline void writeBytes(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream f(path, std::ios::binary);
  f.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

inline void writeText(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
}

inline void writeGz(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  gzFile f = gzopen(path.c_str(), "wb");
  gzwrite(f, bytes.data(), unsigned(bytes.size()));
  gzclose(f);
}

inline void writeVdb(const std::string& path, const openvdb::GridPtrVec& grids) {
  openvdb::io::File f(path);
  f.write(grids);
  f.close();
}

}  // namespace isoz::test
