// CRC-32 (IEEE 802.3, the polynomial of zlib and PNG), table driven.
#pragma once

#include <cstddef>
#include <cstdint>

namespace isoz {

std::uint32_t crc32(const std::uint8_t* data, std::size_t size, std::uint32_t crc = 0);

}  // namespace isoz
