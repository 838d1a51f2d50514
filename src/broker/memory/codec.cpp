#include "broker/memory/codec.h"

#include "naokit/memory/memory.h"
#include "naokit/value_codec.h"

namespace naokit::memory_detail {

Value decodeValue(const std::uint8_t* data, std::size_t n, const std::string& key) {
  try {
    std::size_t offset = 0;
    Value v = naokit::decodeValue(data, n, offset);
    if (offset != n) throw ValueCodecError(std::to_string(n - offset) + " bytes after the value", offset);
    return v;
  } catch (const ValueCodecError& e) {
    throw MemoryError("key '" + key + "': malformed list value at byte " + std::to_string(e.offset()) + ": " +
                      e.reason());
  }
}

}  // namespace naokit::memory_detail
