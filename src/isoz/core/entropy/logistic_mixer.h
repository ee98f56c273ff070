// Logistic mixing of two adaptive bit models (as in the PAQ family of coders).
//
// An inter frame of a sequence knows two things about each bit: what the
// frame's own contexts say (the intra model) and what the previous frame says
// (the reference model). A product context of the two dilutes the intra
// statistics wherever the reference is poor; mixing keeps both models whole
// and learns, per weight set, how much to trust each:
//   p = squash(w0 stretch(p0) + w1 stretch(p1) + w2),
// with the weights moved along the coding-cost gradient after every bit.
// Integer arithmetic only, so the encoder and the decoder mix alike on every
// machine (right shifts of negative numbers are arithmetic, as C++20 says and
// every compiler isoz builds with does).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "isoz/core/entropy/bit_model.h"

namespace isoz {

namespace detail {
// squash(d) = 4096 / (1 + e^(-d / 256)), d in -2047..2047: interpolated from 33 points.
inline constexpr int kSquashPoints[33] = {1,    2,    3,    6,    10,   16,   27,   45,   73,   120,  194,
                                          310,  488,  747,  1101, 1546, 2047, 2549, 2994, 3348, 3607, 3785,
                                          3901, 3975, 4022, 4050, 4068, 4079, 4085, 4089, 4092, 4093, 4094};
constexpr int squash(int d) {
  if (d > 2047) return 4095;
  if (d < -2047) return 1;
  const int w = d & 127;
  const int i = (d >> 7) + 16;
  return (kSquashPoints[i] * (128 - w) + kSquashPoints[i + 1] * w + 64) >> 7;
}
// stretch = squash^-1 on 12-bit probabilities, made at compile time (a
// function-local static would cost a guard check on every call).
struct StretchTable {
  std::array<std::int16_t, 4096> s{};
  constexpr StretchTable() {
    int pi = 0;
    for (int x = -2047; x <= 2047; ++x) {
      const int v = squash(x);
      for (int j = pi; j <= v; ++j) s[std::size_t(j)] = std::int16_t(x);
      pi = v + 1;
    }
    for (int j = pi; j < 4096; ++j) s[std::size_t(j)] = 2047;
  }
};
inline constexpr StretchTable kStretch{};
inline int stretch(std::uint32_t p16) { return kStretch.s[p16 >> 4]; }
}  // namespace detail

template <int N>
class LogisticMixer {
 public:
  // `sets`: how many weight sets (the caller picks one per bit).
  explicit LogisticMixer(std::size_t sets = 0) : w_(sets, initial()) {}

  // The mixed probability of a 1 (BitModel units), for weight set `set`;
  // nothing learns (what a bit would cost, for rate-distortion choices).
  std::uint32_t mix(std::size_t set, const std::array<const BitModel*, N>& models) const {
    int x[N + 1];
    stretchInputs(models, x);
    return probability(mix12(w_[set], x));
  }
  // Codes one bit: codeBit(p) is given the mixed probability and returns the
  // coded bit; then the weights of `set` learn from it (the caller updates
  // its models). Inlined always, one function: the inputs and the mixed
  // probability stay in registers through the coding loop of mixed
  // geometry, where each bit's node depends on the last bit (a mix() and an
  // update() through members were slower:
  // docs/notes/2026-12-24-figures-from-comments.md).
  template <class CodeBit>
  __attribute__((always_inline)) int mixAndUpdate(std::size_t set, const std::array<const BitModel*, N>& models,
                                                  CodeBit&& codeBit) {
    int x[N + 1];
    stretchInputs(models, x);
    Weights& w = w_[set];
    const int p12 = mix12(w, x);
    const int bit = codeBit(probability(p12));
    const int err = ((bit ? 4096 : 0) - p12) * kRate;
    // Bounded, so that no stream (a hostile one included) overflows them;
    // real streams stay far below (|w| of a few units).
    for (int i = 0; i <= N; ++i) {
      const std::int32_t next = w[std::size_t(i)] + ((x[i] * err) >> 10);
      w[std::size_t(i)] = next > kMaxWeight ? kMaxWeight : (next < -kMaxWeight ? -kMaxWeight : next);
    }
    return bit;
  }

 private:
  using Weights = std::array<std::int32_t, N + 1>;
  static Weights initial() {
    Weights w{};
    for (int i = 0; i < N; ++i) w[std::size_t(i)] = (1 << 16) / N;  // the mean of the stretched inputs
    return w;
  }
  __attribute__((always_inline)) static void stretchInputs(const std::array<const BitModel*, N>& models, int x[N + 1]) {
    for (int i = 0; i < N; ++i) x[i] = detail::stretch(models[std::size_t(i)]->p1());
    x[N] = 256;
  }
  // squash(w . x) in 12 bits.
  __attribute__((always_inline)) static int mix12(const Weights& w, const int x[N + 1]) {
    std::int64_t dot = 0;
    for (int i = 0; i <= N; ++i) dot += std::int64_t(w[std::size_t(i)]) * x[i];
    return detail::squash(int(dot >> 16));
  }
  static std::uint32_t probability(int p12) {
    const std::uint32_t p = std::uint32_t(p12) << 4;
    return p < kMinP ? kMinP : (p > BitModel::kOne - kMinP ? BitModel::kOne - kMinP : p);
  }
  static constexpr int kRate = 3;  // of 1, 2, 3, 4, 8: 3 codes the shared sequences smallest
  static constexpr std::uint32_t kMinP = 31;
  static constexpr std::int32_t kMaxWeight = std::int32_t(1) << 22;  // 64.0
  std::vector<Weights> w_;
};

}  // namespace isoz
