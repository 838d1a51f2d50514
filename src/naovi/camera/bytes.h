// Little-endian field readers for binary formats defined byte by byte (private to src/naovi/camera).
#pragma once

#include <cstdint>
#include <cstring>

namespace naovi::camera::detail {

inline std::uint32_t le32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}
inline std::int32_t les32(const std::uint8_t* p) { return static_cast<std::int32_t>(le32(p)); }
inline std::uint32_t le24(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16;
}
inline std::int16_t les16(const std::uint8_t* p) {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>(p[0] | p[1] << 8));
}
inline std::uint64_t le64(const std::uint8_t* p) {
  return static_cast<std::uint64_t>(le32(p)) | static_cast<std::uint64_t>(le32(p + 4)) << 32;
}
inline double ledouble(const std::uint8_t* p) {
  const std::uint64_t u = le64(p);
  double d;
  std::memcpy(&d, &u, sizeof d);
  return d;
}
inline float lefloat(const std::uint8_t* p) {
  const std::uint32_t u = le32(p);
  float f;
  std::memcpy(&f, &u, sizeof f);
  return f;
}

}  // namespace naovi::camera::detail
