// isoz::loadVolume over a VolumeView (the Python module's numpy reader):
// every sample type, packed and strided layouts, negative strides included,
// gives the grid that the raw-file reader (another path: whole slices through
// decodeSamples) gives of the same samples written packed.
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "isoz/input.h"

using namespace isoz;

namespace {

constexpr int NX = 14, NY = 11, NZ = 9;

// A ball of radius 4 off the centre (so that no two axes are symmetric), as
// samples of type T: offset + 40 (r - distance), rounded for integer types.
template <typename T>
T sampleAt(int x, int y, int z, double offset) {
  const double d = std::sqrt((x - 6.3) * (x - 6.3) + (y - 5.1) * (y - 5.1) + (z - 4.2) * (z - 4.2));
  const double v = offset + 40 * (4 - d);
  if constexpr (std::is_floating_point_v<T>) return T(v);
  const double lo = double(std::numeric_limits<T>::min()), hi = double(std::numeric_limits<T>::max());
  return T(std::lround(std::clamp(v, lo, hi)));
}

// The samples laid out with element strides s (in samples, any signs, |s|
// large enough for padding between them); returns the buffer and the
// address of sample (0, 0, 0) in it.
template <typename T>
std::pair<std::vector<T>, std::ptrdiff_t> layout(const std::array<std::ptrdiff_t, 3>& s, double offset) {
  // Sample (x, y, z) at origin + x s0 + y s1 + z s2; origin puts the lowest at 0.
  std::ptrdiff_t origin = 0, span = 0;
  const int n[3] = {NX, NY, NZ};
  for (int a = 0; a < 3; ++a) {
    if (s[a] < 0) origin += -s[a] * (n[a] - 1);
    span += std::abs(s[a]) * (n[a] - 1);
  }
  std::vector<T> buffer(std::size_t(span + 1), T(0));
  for (int z = 0; z < NZ; ++z)
    for (int y = 0; y < NY; ++y)
      for (int x = 0; x < NX; ++x)
        buffer[std::size_t(origin + x * s[0] + y * s[1] + z * s[2])] = sampleAt<T>(x, y, z, offset);
  return {std::move(buffer), origin};
}

// The two grids have the same active voxels with the same values and the
// same inactive values, over the whole volume and a voxel around it.
void requireSameGrid(const InputGrid& a, const InputGrid& b) {
  REQUIRE(a.grid);
  REQUIRE(b.grid);
  CHECK(a.grid->activeVoxelCount() == b.grid->activeVoxelCount());
  CHECK(a.grid->activeVoxelCount() > 0);
  CHECK(a.iso == b.iso);
  CHECK(a.inside == b.inside);
  const auto accA = a.grid->getConstAccessor();
  const auto accB = b.grid->getConstAccessor();
  std::size_t differ = 0;
  for (int z = -1; z <= NZ; ++z)
    for (int y = -1; y <= NY; ++y)
      for (int x = -1; x <= NX; ++x) {
        const openvdb::Coord c(x, y, z);
        differ += accA.isValueOn(c) != accB.isValueOn(c) || accA.getValue(c) != accB.getValue(c);
      }
  CHECK(differ == 0);
  CHECK(a.grid->transform() == b.grid->transform());
}

template <typename T>
void checkType(SampleType type, const char* typeName, double offset) {
  CAPTURE(typeName);
  InputOptions opt;
  opt.iso = offset + 0.5;
  // The reference: the samples as a packed raw file, read by loadInput.
  const std::string raw = (std::filesystem::temp_directory_path() /
                           ("isoz_view_" + std::to_string(::getpid()) + "_" + std::to_string(NX) + "x" +
                            std::to_string(NY) + "x" + std::to_string(NZ) + "_" + typeName + ".raw"))
                              .string();
  const auto packed = layout<T>({1, NX, NX * NY}, offset);
  {
    std::ofstream f(raw, std::ios::binary);
    f.write(reinterpret_cast<const char*>(packed.first.data()), std::streamsize(packed.first.size() * sizeof(T)));
  }
  const InputGrid reference = loadInput(raw, opt);
  std::remove(raw.c_str());

  const std::ptrdiff_t b = sizeof(T);
  // Element strides: packed; padded rows with z fastest; every axis reversed;
  // reversed x and z around a padded, transposed y.
  const std::array<std::array<std::ptrdiff_t, 3>, 5> strides{{{1, NX, NX * NY},
                                                              {(NZ + 2) * (NY + 1), NZ + 2, 1},
                                                              {-1, -NX, -NX * NY},
                                                              {-1, -NX - 3, -(NX + 3) * NY},
                                                              {-(3 * NZ * NY + 5), 3 * NZ, -1}}};
  {
    VolumeView v;  // strides {0, 0, 0}: packed
    v.data = packed.first.data();
    v.dims = {NX, NY, NZ};
    v.type = type;
    requireSameGrid(loadVolume(v, opt, "view"), reference);
  }
  for (const auto& s : strides) {
    CAPTURE(s[0], s[1], s[2]);
    const auto laid = layout<T>(s, offset);
    VolumeView v;
    v.data = laid.first.data() + laid.second;
    v.dims = {NX, NY, NZ};
    v.type = type;
    v.strides = {s[0] * b, s[1] * b, s[2] * b};
    requireSameGrid(loadVolume(v, opt, "view"), reference);
  }
}

}  // namespace

TEST_CASE("a strided VolumeView, negative strides included, reads the samples of the packed raw file",
          "[input][raw][view]") {
  checkType<std::uint8_t>(SampleType::U8, "uint8", 128);
  checkType<std::int16_t>(SampleType::I16, "int16le", -300);
  checkType<std::uint16_t>(SampleType::U16, "uint16le", 30000);
  checkType<float>(SampleType::F32, "float32le", -1.25);
}
