// Packed coordinates of octree cells and grid points.
//
// A key packs three non-negative integers below 2^21 into 63 bits (x in the
// low bits). Cell keys are in the cell's own level: a cell at level l has
// coordinates in [0, 2^l). Point keys are in the finest lattice: [0, 2^L].
#pragma once

#include <array>
#include <cstdint>

namespace isoz {

using Key = std::uint64_t;

constexpr int kKeyBits = 21;
constexpr Key kKeyMask = (Key(1) << kKeyBits) - 1;
// Deepest octree supported: 2^20 + 1 points per axis, so point keys still fit.
constexpr int kMaxLevels = 20;

constexpr Key packKey(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  return Key(x) | (Key(y) << kKeyBits) | (Key(z) << (2 * kKeyBits));
}
constexpr std::uint32_t keyX(Key k) { return std::uint32_t(k & kKeyMask); }
constexpr std::uint32_t keyY(Key k) { return std::uint32_t((k >> kKeyBits) & kKeyMask); }
constexpr std::uint32_t keyZ(Key k) { return std::uint32_t((k >> (2 * kKeyBits)) & kKeyMask); }
inline std::array<std::uint32_t, 3> unpackKey(Key k) { return {keyX(k), keyY(k), keyZ(k)}; }

// Parent of a cell key (one level up).
constexpr Key parentKey(Key k) { return packKey(keyX(k) >> 1, keyY(k) >> 1, keyZ(k) >> 1); }
// Child `c` (0..7, bit 0 = x, bit 1 = y, bit 2 = z) of a cell key.
constexpr Key childKey(Key k, int c) {
  return packKey((keyX(k) << 1) | (c & 1), (keyY(k) << 1) | ((c >> 1) & 1), (keyZ(k) << 1) | ((c >> 2) & 1));
}
// Corner / child offsets share one order: index c has offset (c&1, (c>>1)&1, (c>>2)&1),
// i.e. lexicographic in (z, y, x) with x fastest.
constexpr int cornerDx(int c) { return c & 1; }
constexpr int cornerDy(int c) { return (c >> 1) & 1; }
constexpr int cornerDz(int c) { return (c >> 2) & 1; }

// The Morton code of a key: its bits interleaved, x lowest. A level's cells
// are in breadth-first order with children in childKey order, so they are
// sorted by it.
constexpr std::uint64_t spreadBits3(std::uint64_t v) {
  v &= kKeyMask;
  v = (v | (v << 32)) & 0x1f00000000ffffull;
  v = (v | (v << 16)) & 0x1f0000ff0000ffull;
  v = (v | (v << 8)) & 0x100f00f00f00f00full;
  v = (v | (v << 4)) & 0x10c30c30c30c30c3ull;
  v = (v | (v << 2)) & 0x1249249249249249ull;
  return v;
}
constexpr std::uint64_t mortonCode(Key k) {
  return spreadBits3(keyX(k)) | (spreadBits3(keyY(k)) << 1) | (spreadBits3(keyZ(k)) << 2);
}
// spreadBits3's inverse: every third bit from bit 0, packed.
constexpr std::uint64_t compactBits3(std::uint64_t v) {
  v &= 0x1249249249249249ull;
  v = (v | (v >> 2)) & 0x10c30c30c30c30c3ull;
  v = (v | (v >> 4)) & 0x100f00f00f00f00full;
  v = (v | (v >> 8)) & 0x1f0000ff0000ffull;
  v = (v | (v >> 16)) & 0x1f00000000ffffull;
  v = (v | (v >> 32)) & kKeyMask;
  return v;
}
// The key of a Morton code (mortonCode's inverse).
constexpr Key keyFromMorton(std::uint64_t m) {
  return packKey(std::uint32_t(compactBits3(m)), std::uint32_t(compactBits3(m >> 1)),
                 std::uint32_t(compactBits3(m >> 2)));
}

}  // namespace isoz
