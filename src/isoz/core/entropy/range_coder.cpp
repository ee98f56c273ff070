#include "isoz/core/entropy/range_coder.h"

namespace isoz {

void RangeEncoder::shiftLow() {
  if (std::uint32_t(low_) < 0xFF000000u || (low_ >> 32) != 0) {
    const std::uint8_t carry = std::uint8_t(low_ >> 32);
    std::uint8_t pending = cache_;
    do {
      emit(std::uint8_t(pending + carry));
      pending = 0xFF;
    } while (--cacheSize_ != 0);
    cache_ = std::uint8_t(low_ >> 24);
  }
  ++cacheSize_;
  low_ = (low_ & 0x00FFFFFFu) << 8;
}

std::vector<std::uint8_t> RangeEncoder::finish() {
  // Pick the value in [low, low + range) with the most trailing zero bytes:
  // the decoder pads with zeros, so only its leading bytes need to be sent.
  int bytes = 4;
  for (int k = 1; k <= 4; ++k) {
    const std::uint64_t unit = std::uint64_t(1) << (32 - 8 * k);
    const std::uint64_t v = (low_ + unit - 1) & ~(unit - 1);
    if (v < low_ + range_) {
      low_ = v;
      bytes = k;
      break;
    }
  }
  for (int i = 0; i <= bytes; ++i) shiftLow();
  while (!out_.empty() && out_.back() == 0) out_.pop_back();
  std::vector<std::uint8_t> result;
  result.swap(out_);
  *this = RangeEncoder();
  return result;
}

}  // namespace isoz
