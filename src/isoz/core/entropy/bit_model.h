// Adaptive probability of a binary symbol in one context.
//
// The estimate follows the Krichevsky–Trofimov rule while few symbols have
// been seen (p <- p + (bit - p) / (n + 2) reproduces (ones + 1/2) / (n + 1)
// exactly), then settles to an exponential window of kMaxCount symbols, so
// sparse contexts learn fast and busy ones track slow drift.
#pragma once

#include <array>
#include <cstdint>

namespace isoz {

namespace detail {
// kRate[n] = 2^16 / (n + 2): the step of the estimate after n symbols.
constexpr int kMaxCount = 255;
struct RateTable {
  std::array<std::uint32_t, kMaxCount + 1> r{};
  constexpr RateTable() {
    for (int n = 0; n <= kMaxCount; ++n) r[n] = std::uint32_t(65536.0 / (n + 2.0));
  }
};
inline constexpr RateTable kRate{};
}  // namespace detail

class BitModel {
 public:
  static constexpr int kProbBits = 16;
  static constexpr std::uint32_t kOne = 1u << kProbBits;
  static constexpr std::uint16_t kMaxCount = detail::kMaxCount;

  // Probability that the next bit is 1, in units of 2^-16, in [kMinP, kOne - kMinP].
  std::uint32_t p1() const { return p1_; }

  void update(int bit) {
    const std::int32_t target = bit ? std::int32_t(kOne) : 0;
    const std::int32_t p = std::int32_t(p1_);
    std::int32_t next = p + std::int32_t((std::int64_t(target - p) * detail::kRate.r[count_]) >> 16);
    next = next < kMinP ? kMinP : (next > std::int32_t(kOne) - kMinP ? std::int32_t(kOne) - kMinP : next);
    p1_ = std::uint16_t(next);
    if (count_ < kMaxCount) ++count_;
  }

 private:
  static constexpr std::int32_t kMinP = 31;  // ~2^-11: bounds the cost of a surprise

  std::uint16_t p1_ = kOne / 2;
  std::uint16_t count_ = 0;
};

}  // namespace isoz
