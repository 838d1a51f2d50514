// Broker-internal: framing of control-socket messages (see docs/broker.md).
//   frame    = u32 little-endian payload length, payload (at most kMaxFrame bytes)
//   request  = 'N' u8, version u8 (1), op u8, fields (an encoded Value list)
//   response = status u8 (0 ok, 1 error), result (ok) or message string (error), as an encoded Value
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace naokit::control {

constexpr std::uint8_t kMagic = 'N';
constexpr std::uint8_t kVersion = 1;
constexpr std::uint32_t kMaxFrame = 64u << 20;
enum Op : std::uint8_t { ListModules = 1, ListMethods = 2, Help = 3, CallText = 4, Call = 5 };

// Blocking I/O on a connected socket with an overall deadline (monotonicMicros); throw ControlError.
void writeFrame(int fd, const std::vector<std::uint8_t>& payload, std::int64_t deadlineUs);
std::vector<std::uint8_t> readFrame(int fd, std::int64_t deadlineUs);

}  // namespace naokit::control
