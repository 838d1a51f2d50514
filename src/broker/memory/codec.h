// List values on the blackboard are stored in naokit's one Value encoding (naokit/value_codec.h,
// docs/memory.md "List values"); this adds the blackboard's error (naming the key) and the check
// that the stored bytes hold exactly one value.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "naokit/value.h"
#include "naokit/value_codec.h"

namespace naokit::memory_detail {

// Throws MemoryError naming `key` and the byte offset for a malformed or truncated encoding.
Value decodeValue(const std::uint8_t* data, std::size_t n, const std::string& key);

}  // namespace naokit::memory_detail
