// The naokit log format (byte by byte in docs/log-format.md): constants, the stream types and the
// typed records, with their encoders and decoders. Records carry SI units and the joints in
// Aldebaran's order (include/naomo/joints.h; kLogJointCount == naomo::kJointCount).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "naokit/value.h"
#include "naokit/value_codec.h"

namespace naokit::log {

// Every malformed input: what() names the file (or record) and the byte offset.
class LogError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr char kFileMagic[8] = {'N', 'A', 'O', 'K', 'I', 'T', 'L', 'G'};
inline constexpr std::uint16_t kFormatVersion = 1;
inline constexpr std::size_t kFileHeaderSize = 16;
inline constexpr std::uint8_t kChunkMagic[4] = {'N', 'K', 'C', 'H'};
inline constexpr std::size_t kChunkHeaderSize = 24;
inline constexpr std::size_t kRecordHeaderSize = 16;
// A chunk's payload is at most this long; a longer length field is damage.
inline constexpr std::uint32_t kMaxChunkPayload = 64u << 20;
inline constexpr std::size_t kLogJointCount = 26;
inline constexpr std::uint16_t kDefinitionStream = 0;

enum class StreamType : std::uint8_t {
  Frame = 1,          // camera frames of one camera (YUV422)
  JointSensors = 2,   // measured joint angles, stiffness, current, temperature
  JointCommands = 3,  // commanded joint angles and stiffness (NaN: no command for that actuator)
  Imu = 4,            // accelerometer, gyroscope, torso angles
  Fsr = 5,            // foot pressure sensors, 4 per foot
  Sonar = 6,          // left and right sonar distance
  Touch = 7,          // bumpers and buttons (bit mask)
  Battery = 8,        // charge, current, temperature, status
  Value = 9,          // a blackboard key as naokit::Value
};
const char* toString(StreamType t);
bool validStreamType(std::uint8_t t);

// Frame codecs.
enum class FrameCodec : std::uint8_t {
  Raw = 0,    // the packed YUV422 bytes
  Delta = 1,  // each byte minus the byte 4 before it (same component of the previous macropixel), then
              // the run/LZ coding of compress.h
};

using JointArray = std::array<float, kLogJointCount>;

struct FrameHeader {
  std::uint8_t pixelFormat = 0;  // naovi::PixelFormat: 0 YUYV, 1 UYVY
  FrameCodec codec = FrameCodec::Raw;
  std::uint16_t width = 0;  // luma samples per row
  std::uint16_t height = 0;
  float pixelAspect = 1.0f;
  std::uint32_t rawBytes = 0;  // 2 * width * height
};
inline constexpr std::size_t kFrameHeaderSize = 16;

struct JointSensorsRecord {
  JointArray position{};     // rad
  JointArray stiffness{};    // 0..1
  JointArray current{};      // A
  JointArray temperature{};  // degrees Celsius
  bool operator==(const JointSensorsRecord& o) const;
};
struct JointCommandsRecord {
  JointArray position{};                                // rad, NaN: none
  JointArray stiffness{};                               // 0..1, NaN: none
  bool operator==(const JointCommandsRecord& o) const;  // bitwise (NaN equals NaN)
};
struct ImuRecord {
  std::array<float, 3> accelerometer{};  // m/s^2, torso frame (x forward, y left, z up)
  std::array<float, 3> gyroscope{};      // rad/s
  std::array<float, 3> angles{};         // rad: torso roll (x), pitch (y), yaw (z)
  bool operator==(const ImuRecord& o) const;
};
// Foot pressure in kg: left FrontLeft, FrontRight, RearLeft, RearRight, then the right foot.
struct FsrRecord {
  std::array<float, 8> weight{};
  bool operator==(const FsrRecord& o) const;
};
struct SonarRecord {
  float left = 0, right = 0;  // m
  bool operator==(const SonarRecord& o) const;
};
// Bits of TouchRecord::mask (the naomo::dcm::Touch order).
struct TouchRecord {
  std::uint32_t mask = 0;
  bool operator==(const TouchRecord& o) const { return mask == o.mask; }
};
struct BatteryRecord {
  float charge = 0;       // 0..1
  float current = 0;      // A (negative: discharging)
  float temperature = 0;  // degrees Celsius
  std::uint32_t status = 0;
  bool operator==(const BatteryRecord& o) const;
};

inline constexpr std::size_t kJointSensorsSize = 4 * 4 * kLogJointCount;
inline constexpr std::size_t kJointCommandsSize = 2 * 4 * kLogJointCount;
inline constexpr std::size_t kImuSize = 36;
inline constexpr std::size_t kFsrSize = 32;
inline constexpr std::size_t kSonarSize = 8;
inline constexpr std::size_t kTouchSize = 4;
inline constexpr std::size_t kBatterySize = 16;

// Encoders append the record's data bytes (not the record header) to `out`.
void encodeFrameHeader(std::vector<std::uint8_t>& out, const FrameHeader& h);
void encode(std::vector<std::uint8_t>& out, const JointSensorsRecord& r);
void encode(std::vector<std::uint8_t>& out, const JointCommandsRecord& r);
void encode(std::vector<std::uint8_t>& out, const ImuRecord& r);
void encode(std::vector<std::uint8_t>& out, const FsrRecord& r);
void encode(std::vector<std::uint8_t>& out, const SonarRecord& r);
void encode(std::vector<std::uint8_t>& out, const TouchRecord& r);
void encode(std::vector<std::uint8_t>& out, const BatteryRecord& r);
// Value records: naokit::encodeValue (naokit/value_codec.h).

// Decoders throw LogError (naming the record type and the offset inside the data) on a wrong size
// or malformed content.
FrameHeader decodeFrameHeader(const std::uint8_t* p, std::size_t n);
// The frame's packed YUV422 bytes into `pixels` (resized to rawBytes).
void decodeFramePixels(const std::uint8_t* p, std::size_t n, std::vector<std::uint8_t>& pixels);
JointSensorsRecord decodeJointSensors(const std::uint8_t* p, std::size_t n);
JointCommandsRecord decodeJointCommands(const std::uint8_t* p, std::size_t n);
ImuRecord decodeImu(const std::uint8_t* p, std::size_t n);
FsrRecord decodeFsr(const std::uint8_t* p, std::size_t n);
SonarRecord decodeSonar(const std::uint8_t* p, std::size_t n);
TouchRecord decodeTouch(const std::uint8_t* p, std::size_t n);
BatteryRecord decodeBattery(const std::uint8_t* p, std::size_t n);
naokit::Value decodeValue(const std::uint8_t* p, std::size_t n);

}  // namespace naokit::log
