// The one byte encoding of a naokit::Value, shared by the blackboard (list values), the broker's
// control socket and naokit logs. Little-endian, byte by byte, the same on i386 and x86-64: a type
// byte (ValueType), then
//   none: nothing; bool: 1 byte (0 or 1); int: 4 bytes (two's complement); float: 4 bytes (IEEE 754);
//   string, binary: u32 length + bytes; float vector: u32 count + count x 4 bytes;
//   list: u32 count + count encoded values (nested at most 64 deep).
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "naokit/value.h"

namespace naokit {

// A malformed or truncated encoding; what() says what and at which byte.
class ValueCodecError : public std::runtime_error {
 public:
  ValueCodecError(const std::string& reason, std::size_t offset)
      : std::runtime_error(reason + " at byte " + std::to_string(offset)), reason_(reason), offset_(offset) {}
  const std::string& reason() const { return reason_; }
  std::size_t offset() const { return offset_; }

 private:
  std::string reason_;
  std::size_t offset_;
};

void encodeValue(const Value& v, std::vector<std::uint8_t>& out);
// Decodes the value that starts at data[offset] and moves offset past it.
Value decodeValue(const std::uint8_t* data, std::size_t n, std::size_t& offset);

}  // namespace naokit
