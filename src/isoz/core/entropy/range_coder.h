// Binary adaptive range coder (a carry-propagating coder in the style of LZMA's).
//
// RangeEncoder and RangeDecoder share one interface, code(model, bit), so the
// codec traversals are written once as templates over the coder. The encoder
// takes the bit from the callable it is given; the decoder ignores the callable
// and returns the decoded bit. Both update the model identically.
//
// Stream properties the format relies on (docs/FORMAT.md):
// - the first byte a classic LZMA coder emits is always zero, so it is dropped;
// - flush() emits the shortest tail that decodes correctly when the decoder
//   pads with zero bytes, and trailing zero bytes are trimmed;
// - the decoder reads zeros past the end of its buffer and remembers whether
//   any decision depended on such padding, so a decoder of a truncated chunk
//   knows exactly which bits it decoded reliably.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "isoz/core/entropy/bit_model.h"

namespace isoz {

class RangeEncoder {
 public:
  static constexpr bool kEncoding = true;

  template <class BitSource>
  int code(BitModel& model, BitSource&& bitSource) {
    const int bit = bitSource() ? 1 : 0;
    encode(model, bit);
    return bit;
  }
  void encode(BitModel& model, int bit) {
    encodeWith(model.p1(), bit);
    model.update(bit);
  }
  // A bit with a given probability of a 1 (BitModel units, in [31, 2^16 - 31]),
  // e.g. a mixed one (logistic_mixer.h); the caller updates its models.
  template <class BitSource>
  int codeWith(std::uint32_t p1, BitSource&& bitSource) {
    const int bit = bitSource() ? 1 : 0;
    encodeWith(p1, bit);
    return bit;
  }
  void encodeWith(std::uint32_t p1, int bit) {
    const std::uint32_t bound = (range_ >> BitModel::kProbBits) * p1;
    if (bit) {
      range_ = bound;
    } else {
      low_ += bound;
      range_ -= bound;
    }
    while (range_ < kTop) {
      range_ <<= 8;
      shiftLow();
    }
    ++symbols_;
  }

  // Ends the stream and returns its bytes; the encoder is reset afterwards.
  std::vector<std::uint8_t> finish();
  std::uint64_t symbols() const { return symbols_; }
  // An encoder always knows its bits (the decoder's counterpart can lose them).
  static constexpr bool unreliable() { return false; }

 private:
  static constexpr std::uint32_t kTop = 1u << 24;
  void shiftLow();
  void emit(std::uint8_t b) {
    if (dropFirst_)
      dropFirst_ = false;  // always zero, see the header comment
    else
      out_.push_back(b);
  }

  std::uint64_t low_ = 0;
  std::uint32_t range_ = 0xFFFFFFFFu;
  std::uint8_t cache_ = 0;
  std::uint64_t cacheSize_ = 1;
  bool dropFirst_ = true;
  std::uint64_t symbols_ = 0;
  std::vector<std::uint8_t> out_;
};

class RangeDecoder {
 public:
  static constexpr bool kEncoding = false;

  RangeDecoder() = default;
  // `truncated`: the buffer is only a prefix of the chunk the encoder wrote.
  RangeDecoder(const std::uint8_t* data, std::size_t size, bool truncated = false)
      : p_(data), end_(data + size), truncated_(truncated) {
    for (int i = 0; i < 4; ++i) code_ = (code_ << 8) | next();
  }

  template <class BitSource>
  int code(BitModel& model, BitSource&&) {
    return decode(model);
  }
  int decode(BitModel& model) {
    const int bit = decodeWith(model.p1());
    model.update(bit);
    return bit;
  }
  template <class BitSource>
  int codeWith(std::uint32_t p1, BitSource&&) {
    return decodeWith(p1);
  }
  int decodeWith(std::uint32_t p1) {
    if (overrun_ > 0 && truncated_) unreliable_ = true;
    const std::uint32_t bound = (range_ >> BitModel::kProbBits) * p1;
    int bit;
    if (code_ < bound) {
      range_ = bound;
      bit = 1;
    } else {
      code_ -= bound;
      range_ -= bound;
      bit = 0;
    }
    while (range_ < kTop) {
      range_ <<= 8;
      code_ = (code_ << 8) | next();
    }
    return bit;
  }

  // True once a bit was decoded that depends on bytes past the end of a
  // truncated buffer: that bit and all later ones are not to be trusted.
  bool unreliable() const { return unreliable_; }
  // Bytes requested past the end of the buffer (zeros were returned).
  std::size_t overrun() const { return overrun_; }

 private:
  static constexpr std::uint32_t kTop = 1u << 24;
  std::uint8_t next() {
    if (p_ < end_) return *p_++;
    ++overrun_;
    return 0;
  }

  const std::uint8_t* p_ = nullptr;
  const std::uint8_t* end_ = nullptr;
  std::uint32_t range_ = 0xFFFFFFFFu;
  std::uint32_t code_ = 0;
  std::size_t overrun_ = 0;
  bool truncated_ = false;
  bool unreliable_ = false;
};

}  // namespace isoz
