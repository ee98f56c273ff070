// CRC-32 (IEEE 802.3, the polynomial of zlib and PNG), table driven.
#pragma once

#include <cstddef>
#include <cstdint>

namespace isoz {

std::uint32_t crc32(const std::uint8_t* data, std::size_t size, std::uint32_t crc = 0);

// Whether readers check CRCs: a fuzzing build (cmake -DISOZ_FUZZ=ON) ignores
// mismatches, so that mutated streams reach the decoders behind the CRCs.
#ifdef ISOZ_FUZZING_SKIP_CRC
constexpr bool kCheckCrc = false;
#else
constexpr bool kCheckCrc = true;
#endif

}  // namespace isoz
