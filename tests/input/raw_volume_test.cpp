// Raw volumes: name parsing, sample decoding, byte counts, sparse loading.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

#include "input_test_support.h"
#include "isoz/input/raw_volume.h"

using namespace isoz;
using namespace isoz::test;
using isoz::input::decodeSamples;
using isoz::input::parseRawDims;
using isoz::input::parseRawType;
using openvdb::Coord;

TEST_CASE("raw names give the size and the sample type", "[input][raw]") {
  CHECK(parseRawDims("data/engine_256x256x128_uint8.raw.gz") == std::array<int, 3>{256, 256, 128});
  CHECK(parseRawType("data/engine_256x256x128_uint8.raw.gz") == SampleType::U8);
  CHECK(parseRawDims("stent_128x128x256_int16le.raw") == std::array<int, 3>{128, 128, 256});
  CHECK(parseRawType("stent_128x128x256_int16le.raw") == SampleType::I16);
  CHECK(parseRawType("a_2x3x4_uint16le.raw") == SampleType::U16);
  CHECK(parseRawType("a_2x3x4_uint16.raw") == SampleType::U16);
  CHECK(parseRawType("a_2x3x4_int16.raw") == SampleType::I16);
  CHECK(parseRawType("skull_64x64x64_float32le.raw.gz") == SampleType::F32);
  CHECK(parseRawType("skull-64x64x64-FLOAT32.raw") == SampleType::F32);
  CHECK(parseRawType("x.u8.raw") == SampleType::U8);
  CHECK(parseRawType("x_i16.raw") == SampleType::I16);
  CHECK(parseRawType("x_u16.raw") == SampleType::U16);
  CHECK(parseRawType("x_f32.raw") == SampleType::F32);
  CHECK(parseRawDims("x_f32.raw") == std::nullopt);
  CHECK(parseRawType("x_64x64x64.raw") == std::nullopt);
  CHECK(parseRawDims("x_64x64.raw") == std::nullopt);
  CHECK(parseRawDims("x_64x0x64.raw") == std::nullopt);
  CHECK(parseRawDims("x_64x64x64x2.raw") == std::nullopt);
  // The directory does not count, only the file name.
  CHECK(parseRawDims("/data/v_8x8x8_u8/plain.raw") == std::nullopt);
}

TEST_CASE("samples decode little endian", "[input][raw]") {
  float out[4];
  const std::uint8_t u8[] = {0, 1, 128, 255};
  decodeSamples(u8, 4, SampleType::U8, out);
  CHECK(out[0] == 0.0f);
  CHECK(out[1] == 1.0f);
  CHECK(out[2] == 128.0f);
  CHECK(out[3] == 255.0f);
  const std::uint8_t i16[] = {0xFF, 0xFF, 0x00, 0x80, 0xFF, 0x7F, 0x34, 0x12};
  decodeSamples(i16, 4, SampleType::I16, out);
  CHECK(out[0] == -1.0f);
  CHECK(out[1] == -32768.0f);
  CHECK(out[2] == 32767.0f);
  CHECK(out[3] == float(0x1234));
  decodeSamples(i16, 4, SampleType::U16, out);
  CHECK(out[0] == 65535.0f);
  CHECK(out[1] == 32768.0f);
  CHECK(out[2] == 32767.0f);
  CHECK(out[3] == float(0x1234));
  const float values[] = {1.5f, -2.25e-3f, 3.0e30f, -0.0f};
  std::uint8_t f32[16];
  for (int i = 0; i < 4; ++i) {
    std::uint32_t u;
    std::memcpy(&u, &values[i], 4);
    for (int b = 0; b < 4; ++b) f32[4 * i + b] = std::uint8_t(u >> (8 * b));
  }
  decodeSamples(f32, 4, SampleType::F32, out);
  for (int i = 0; i < 4; ++i) CHECK(std::memcmp(&out[i], &values[i], 4) == 0);
}

namespace {

// A volume with a ball and a slab touching the x = 0 face; the dimensions
// are not multiples of 8 so leaves are cut at the far faces.
constexpr int NX = 21, NY = 13, NZ = 30;

double field(int x, int y, int z) {
  const double d = std::sqrt((x - 11.2) * (x - 11.2) + (y - 6.1) * (y - 6.1) + (z - 18.4) * (z - 18.4));
  double v = 100 - 12 * d;      // ball: high inside
  if (x <= 2 && z < 6) v = 80;  // slab on the volume boundary
  return v;
}

std::vector<std::uint8_t> encode(SampleType type, double scale, double bias) {
  std::vector<std::uint8_t> bytes;
  for (int z = 0; z < NZ; ++z)
    for (int y = 0; y < NY; ++y)
      for (int x = 0; x < NX; ++x) {
        const double v = field(x, y, z) * scale + bias;
        switch (type) {
          case SampleType::U8:
            bytes.push_back(std::uint8_t(std::clamp(v, 0.0, 255.0)));
            break;
          case SampleType::I16:
          case SampleType::U16: {
            const std::uint16_t u = type == SampleType::I16
                                        ? std::uint16_t(std::int16_t(std::clamp(v, -32768.0, 32767.0)))
                                        : std::uint16_t(std::clamp(v, 0.0, 65535.0));
            bytes.push_back(std::uint8_t(u & 0xFF));
            bytes.push_back(std::uint8_t(u >> 8));
            break;
          }
          case SampleType::F32: {
            const float f = float(v);
            std::uint32_t u;
            std::memcpy(&u, &f, 4);
            for (int b = 0; b < 4; ++b) bytes.push_back(std::uint8_t(u >> (8 * b)));
            break;
          }
        }
      }
  return bytes;
}

}  // namespace

TEST_CASE("raw volumes load with the file's signs everywhere and its samples near the surface", "[input][raw]") {
  ScratchDir dir;
  struct Case {
    SampleType type;
    const char* suffix;
    double scale, bias, iso;
  };
  const Case cases[] = {
      {SampleType::U8, "uint8", 1, 50, 60},
      {SampleType::I16, "int16le", 30, -1500, -50},
      {SampleType::U16, "uint16le", 300, 20000, 30000.5},
      {SampleType::F32, "float32le", 0.013, -0.4, 0.3},
  };
  for (const Case& c : cases)
    for (bool gz : {false, true})
      for (Inside side : {Inside::Above, Inside::Below}) {
        CAPTURE(c.suffix, gz, int(side));
        const std::vector<std::uint8_t> bytes = encode(c.type, c.scale, c.bias);
        const std::string path = dir.file(std::string("vol_21x13x30_") + c.suffix + ".raw" + (gz ? ".gz" : ""));
        gz ? writeGz(path, bytes) : writeBytes(path, bytes);
        std::vector<float> expect(std::size_t(NX) * NY * NZ);
        decodeSamples(bytes.data(), expect.size(), c.type, expect.data());

        InputOptions opt;
        opt.iso = c.iso;
        if (side == Inside::Below) opt.inside = Inside::Below;
        // With inside below, the inside is the ball's complement within the box:
        // still bounded, because everything outside the volume is outside.
        const InputGrid in = loadInput(path, opt);
        CHECK(in.source == SourceKind::RawVolume);
        CHECK(in.inside == side);
        CHECK(in.name == std::string("vol_21x13x30_") + c.suffix);
        CHECK(in.grid->transform().isIdentity());
        GridSign sign(in);
        auto acc = in.grid->getConstAccessor();
        auto insideOf = [&](float v) { return side == Inside::Above ? v >= c.iso : v <= c.iso; };
        std::size_t wrongSign = 0, wrongValue = 0;
        for (int z = -2; z < NZ + 2; ++z)
          for (int y = -2; y < NY + 2; ++y)
            for (int x = -2; x < NX + 2; ++x) {
              const bool inVolume = x >= 0 && y >= 0 && z >= 0 && x < NX && y < NY && z < NZ;
              const float v = inVolume ? expect[(std::size_t(z) * NY + y) * NX + x] : 0;
              wrongSign += sign(x, y, z) != (inVolume && insideOf(v));
              // Samples within two voxels of a sign change (corners of mixed cells
              // and their gradient stencils) are kept exactly.
              if (!inVolume) continue;
              bool mixed = false;
              for (int d = 0; d < 125 && !mixed; ++d)
                mixed = sign(x + d % 5 - 2, y + d / 5 % 5 - 2, z + d / 25 - 2) != sign(x, y, z);
              if (mixed) wrongValue += acc.getValue(Coord(x, y, z)) != v;
            }
        CHECK(wrongSign == 0);
        CHECK(wrongValue == 0);
        const BuiltOctree built = buildOctree(in);
        CHECK(built.stats.insideMin[0] >= 0);
        CHECK(built.header.source == SourceKind::RawVolume);
      }
}

TEST_CASE("raw volumes are stored sparsely", "[input][raw]") {
  ScratchDir dir;
  const int n = 96;
  std::vector<std::uint8_t> bytes(std::size_t(n) * n * n, 3);
  for (int z = 40; z < 50; ++z)
    for (int y = 40; y < 50; ++y)
      for (int x = 40; x < 50; ++x) bytes[(std::size_t(z) * n + y) * n + x] = 200;
  const std::string path = dir.file("tiny_96x96x96_u8.raw.gz");
  writeGz(path, bytes);
  InputOptions opt;
  opt.iso = 100;
  const InputGrid in = loadInput(path, opt);
  // The ball of 10^3 touches at most 3^3 leaves (and their neighbours may hold the outside edge).
  CHECK(in.grid->tree().leafCount() <= 64);
  CHECK(in.grid->tree().leafCount() < std::size_t(n / 8) * (n / 8) * (n / 8) / 10);
  const BuiltOctree built = buildOctree(in);
  CHECK(built.stats.insideMin == std::array<int, 3>{40, 40, 40});
  CHECK(built.stats.insideMax == std::array<int, 3>{49, 49, 49});
  CHECK(built.stats.surfaceCells == std::size_t(11 * 11 * 11 - 9 * 9 * 9));
}

TEST_CASE("raw byte counts must match the dimensions", "[input][raw]") {
  ScratchDir dir;
  InputOptions opt;
  opt.iso = 1;
  const std::vector<std::uint8_t> bytes(4 * 5 * 6 * 2, 1);  // every sample inside at iso 1
  for (bool gz : {false, true}) {
    auto put = [&](const std::string& name, const std::vector<std::uint8_t>& b) {
      const std::string p = dir.file(name + (gz ? ".gz" : ""));
      gz ? writeGz(p, b) : writeBytes(p, b);
      return p;
    };
    CHECK_NOTHROW(loadInput(put("ok_4x5x6_i16.raw", bytes), opt));
    std::vector<std::uint8_t> shortBytes(bytes.begin(), bytes.end() - 3);
    CHECK_THROWS_WITH(loadInput(put("short_4x5x6_i16.raw", shortBytes), opt),
                      Catch::Contains("237") && Catch::Contains("240"));
    std::vector<std::uint8_t> longBytes(bytes);
    longBytes.resize(bytes.size() + 7);
    CHECK_THROWS_WITH(loadInput(put("long_4x5x6_i16.raw", longBytes), opt),
                      Catch::Contains("247") && Catch::Contains("240"));
    // The options override the name.
    InputOptions o2 = opt;
    o2.dims = std::array<int, 3>{8, 5, 6};
    o2.type = SampleType::U8;
    CHECK_NOTHROW(loadInput(put("other_4x5x6_i16.raw", bytes), o2));
    o2.type = SampleType::F32;
    CHECK_THROWS_WITH(loadInput(put("other2_4x5x6_i16.raw", bytes), o2), Catch::Contains("960"));
  }
}
