#include "isoz/codec.h"

namespace isoz {

std::size_t StreamStats::leafBytes() const {
  std::size_t n = 0;
  for (const auto& l : levels) n += l.leafBytes;
  return n;
}
std::size_t StreamStats::signBytes() const {
  std::size_t n = 0;
  for (const auto& l : levels) n += l.signBytes;
  return n;
}
std::uint64_t StreamStats::leafBits() const {
  std::uint64_t n = 0;
  for (const auto& l : levels) n += l.leafBits;
  return n;
}
std::uint64_t StreamStats::signBits() const {
  std::uint64_t n = 0;
  for (const auto& l : levels) n += l.signBits;
  return n;
}

}  // namespace isoz
