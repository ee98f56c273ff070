// Sorting 64-bit codes by their low bits: LSD radix sort, 11 bits a pass.
//
// The octree builder sorts the Morton codes of every surface cell (millions
// at scale); only the low 3 L bits are ever set, so three or four passes over
// the array replace std::sort's ~log2 n
// (docs/notes/2026-12-24-figures-from-comments.md).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace isoz {

// Sorts `v` ascending; every value must be below 2^bits (bits <= 64).
inline void radixSort(std::vector<std::uint64_t>& v, int bits) {
  constexpr int kDigit = 11;
  constexpr std::size_t kBuckets = std::size_t(1) << kDigit;
  if (v.size() < 2 || bits <= 0) return;
  std::vector<std::uint64_t> other(v.size());
  for (int shift = 0; shift < bits; shift += kDigit) {
    std::array<std::size_t, kBuckets> count{};
    for (std::uint64_t x : v) ++count[(x >> shift) & (kBuckets - 1)];
    if (count[(v[0] >> shift) & (kBuckets - 1)] == v.size()) continue;  // one digit value: already in order
    std::size_t sum = 0;
    for (std::size_t& c : count) {
      const std::size_t n = c;
      c = sum;
      sum += n;
    }
    for (std::uint64_t x : v) other[count[(x >> shift) & (kBuckets - 1)]++] = x;
    v.swap(other);
  }
}

}  // namespace isoz
