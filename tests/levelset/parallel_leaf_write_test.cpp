// ParallelWriteGrid: the .vdb file OpenVDB's own serial write makes, byte for
// byte (apart from the file's UUID), for each compression and for leaves of
// every kind io::writeCompressedValues tells apart.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <openvdb/io/File.h>
#include <openvdb/tools/LevelSetSphere.h>
#include <tbb/task_arena.h>

#include "isoz/levelset/parallel_leaf_write.h"

namespace {

std::string tmp(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "isoz_parallel_leaf_write";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

std::vector<char> bytesOf(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::vector<char>(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

void write(const openvdb::GridBase::ConstPtr& grid, const std::string& path, std::uint32_t compression) {
  openvdb::io::File file(path);
  file.setCompression(compression);
  file.write(openvdb::GridCPtrVec{grid});
  file.close();
}

// A level set (after signedFloodFill: inactive values of +-background in its
// leaves) with leaves of the other kinds added: all active, one odd inactive
// value, two odd inactive values, random values.
openvdb::FloatGrid::Ptr testGrid() {
  openvdb::FloatGrid::Ptr grid =
      openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(80.0f, openvdb::Vec3f(3.5f, -2.0f, 1.25f), 1.0f, 3.0f);
  grid->setName("surface");
  auto acc = grid->getAccessor();
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> value(-3.0f, 3.0f);
  for (int kind = 0; kind < 4; ++kind)
    for (int n = 0; n < 40; ++n) {
      const openvdb::Coord o(300 + 8 * n, 8 * kind, 0);
      for (int i = 0; i < 512; ++i) {
        const openvdb::Coord p = o + openvdb::Coord(i >> 6, (i >> 3) & 7, i & 7);
        const bool active = kind == 0 || (i % (kind + 2)) != 0;
        const float v = kind == 3 ? value(rng) : active ? value(rng) : (kind == 1 ? 0.5f : (i & 1 ? 0.5f : -0.25f));
        acc.setValue(p, v);
        acc.setActiveState(p, active);
      }
    }
  return grid;
}

}  // namespace

TEST_CASE("the leaves written in parallel make the bytes of OpenVDB's own write", "[levelset]") {
  openvdb::initialize();
  openvdb::FloatGrid::Ptr grid = testGrid();
  REQUIRE(grid->tree().leafCount() > 4 * 512);  // more than a few batches
  const std::uint32_t zip = openvdb::io::COMPRESS_ZIP | openvdb::io::COMPRESS_ACTIVE_MASK;
  const std::uint32_t blosc = openvdb::io::COMPRESS_BLOSC | openvdb::io::COMPRESS_ACTIVE_MASK;
  std::vector<std::uint32_t> compressions{openvdb::io::COMPRESS_NONE, openvdb::io::COMPRESS_ACTIVE_MASK, zip};
  if (openvdb::io::Archive::hasBloscCompression()) compressions.push_back(blosc);
  // More threads than the machine may have cores, so that batches finish out of order.
  tbb::task_arena arena(4);
  for (const std::uint32_t c : compressions) {
    CAPTURE(c);
    const std::string serial = tmp("serial.vdb"), parallel = tmp("parallel.vdb");
    write(grid, serial, c);
    arena.execute([&] { write(std::make_shared<isoz::levelset::ParallelWriteGrid>(*grid), parallel, c); });
    std::vector<char> a = bytesOf(serial), b = bytesOf(parallel);
    REQUIRE(a.size() == b.size());
    REQUIRE(a.size() > 10000);
    // The file's UUID: 36 characters after the magic number, the file and
    // library versions and the grid-offsets flag.
    for (std::size_t i = 21; i < 57; ++i) a[i] = b[i] = 0;
    const std::size_t firstDifference = std::size_t(std::mismatch(a.begin(), a.end(), b.begin()).first - a.begin());
    CHECK(firstDifference == a.size());
  }
}
