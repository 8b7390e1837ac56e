#pragma once

#include <cstddef>
#include <cstdint>

namespace fic {

// CRC-32 as in zlib, PNG and Ethernet (reflected polynomial 0xEDB88320).
std::uint32_t crc32(const std::uint8_t* data, std::size_t size);

}  // namespace fic
