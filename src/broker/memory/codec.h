// Byte encoding of a naokit::Value, used to store lists on the blackboard (docs/memory.md,
// "List values"). Little-endian, byte by byte: a type byte, then
//   none: nothing; bool: 1 byte (0 or 1); int: 4 bytes (two's complement); float: 4 bytes (IEEE 754);
//   string, binary: u32 length + bytes; float vector: u32 count + count x 4 bytes;
//   list: u32 count + count encoded values.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "naokit/value.h"

namespace naokit::memory_detail {

void encodeValue(const Value& v, std::vector<std::uint8_t>& out);
// Throws MemoryError naming `key` and the byte offset for a malformed or truncated encoding.
Value decodeValue(const std::uint8_t* data, std::size_t n, const std::string& key);

}  // namespace naokit::memory_detail
