// CRC-32 as in zlib, PNG and Ethernet (IEEE 802.3, reflected polynomial 0xEDB88320, initial value
// and final XOR 0xFFFFFFFF): crc32("123456789") == 0xCBF43926.
#pragma once

#include <cstddef>
#include <cstdint>

namespace naokit::log {

// Continues a CRC: crc32(b, crc32(a)) == crc32(a followed by b). Start with crc = 0.
std::uint32_t crc32(const void* data, std::size_t n, std::uint32_t crc = 0);

}  // namespace naokit::log
