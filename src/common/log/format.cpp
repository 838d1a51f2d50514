#include "naokit/log/format.h"

#include "naokit/value_codec.h"

#include <cstring>

#include "naokit/log/bytes.h"
#include "naokit/log/compress.h"

namespace naokit::log {

const std::uint8_t* ByteReader::need(std::size_t k) {
  if (k > n_ - pos_)
    throw LogError(std::string(what_) + ": record too short (need " + std::to_string(k) + " bytes at byte " +
                   std::to_string(pos_) + " of " + std::to_string(n_) + ")");
  const std::uint8_t* p = p_ + pos_;
  pos_ += k;
  return p;
}

const char* toString(StreamType t) {
  switch (t) {
    case StreamType::Frame:
      return "frame";
    case StreamType::JointSensors:
      return "joint-sensors";
    case StreamType::JointCommands:
      return "joint-commands";
    case StreamType::Imu:
      return "imu";
    case StreamType::Fsr:
      return "fsr";
    case StreamType::Sonar:
      return "sonar";
    case StreamType::Touch:
      return "touch";
    case StreamType::Battery:
      return "battery";
    case StreamType::Value:
      return "value";
  }
  return "unknown";
}

bool validStreamType(std::uint8_t t) { return t >= 1 && t <= 9; }

namespace {
bool sameBits(const float* a, const float* b, std::size_t n) { return std::memcmp(a, b, n * sizeof(float)) == 0; }
template <std::size_t N>
void putArray(std::vector<std::uint8_t>& out, const std::array<float, N>& a) {
  for (float f : a) putF32(out, f);
}
template <std::size_t N>
void getArray(ByteReader& r, std::array<float, N>& a) {
  for (float& f : a) f = r.f32();
}
void exactSize(std::size_t n, std::size_t want, const char* what) {
  if (n != want)
    throw LogError(std::string(what) + " record has " + std::to_string(n) + " bytes, expected " + std::to_string(want));
}
}  // namespace

bool JointSensorsRecord::operator==(const JointSensorsRecord& o) const {
  return sameBits(position.data(), o.position.data(), kLogJointCount) &&
         sameBits(stiffness.data(), o.stiffness.data(), kLogJointCount) &&
         sameBits(current.data(), o.current.data(), kLogJointCount) &&
         sameBits(temperature.data(), o.temperature.data(), kLogJointCount);
}
bool JointCommandsRecord::operator==(const JointCommandsRecord& o) const {
  return sameBits(position.data(), o.position.data(), kLogJointCount) &&
         sameBits(stiffness.data(), o.stiffness.data(), kLogJointCount);
}
bool ImuRecord::operator==(const ImuRecord& o) const {
  return sameBits(accelerometer.data(), o.accelerometer.data(), 3) &&
         sameBits(gyroscope.data(), o.gyroscope.data(), 3) && sameBits(angles.data(), o.angles.data(), 3);
}
bool FsrRecord::operator==(const FsrRecord& o) const { return sameBits(weight.data(), o.weight.data(), 8); }
bool SonarRecord::operator==(const SonarRecord& o) const {
  return sameBits(&left, &o.left, 1) && sameBits(&right, &o.right, 1);
}
bool BatteryRecord::operator==(const BatteryRecord& o) const {
  return sameBits(&charge, &o.charge, 1) && sameBits(&current, &o.current, 1) &&
         sameBits(&temperature, &o.temperature, 1) && status == o.status;
}

void encodeFrameHeader(std::vector<std::uint8_t>& out, const FrameHeader& h) {
  putU8(out, h.pixelFormat);
  putU8(out, static_cast<std::uint8_t>(h.codec));
  putU16(out, h.width);
  putU16(out, h.height);
  putU16(out, 0);
  putF32(out, h.pixelAspect);
  putU32(out, h.rawBytes);
}
void encode(std::vector<std::uint8_t>& out, const JointSensorsRecord& r) {
  putArray(out, r.position);
  putArray(out, r.stiffness);
  putArray(out, r.current);
  putArray(out, r.temperature);
}
void encode(std::vector<std::uint8_t>& out, const JointCommandsRecord& r) {
  putArray(out, r.position);
  putArray(out, r.stiffness);
}
void encode(std::vector<std::uint8_t>& out, const ImuRecord& r) {
  putArray(out, r.accelerometer);
  putArray(out, r.gyroscope);
  putArray(out, r.angles);
}
void encode(std::vector<std::uint8_t>& out, const FsrRecord& r) { putArray(out, r.weight); }
void encode(std::vector<std::uint8_t>& out, const SonarRecord& r) {
  putF32(out, r.left);
  putF32(out, r.right);
}
void encode(std::vector<std::uint8_t>& out, const TouchRecord& r) { putU32(out, r.mask); }
void encode(std::vector<std::uint8_t>& out, const BatteryRecord& r) {
  putF32(out, r.charge);
  putF32(out, r.current);
  putF32(out, r.temperature);
  putU32(out, r.status);
}

FrameHeader decodeFrameHeader(const std::uint8_t* p, std::size_t n) {
  ByteReader r(p, n, "frame");
  FrameHeader h;
  h.pixelFormat = r.u8();
  std::uint8_t codec = r.u8();
  h.width = r.u16();
  h.height = r.u16();
  r.u16();
  h.pixelAspect = r.f32();
  h.rawBytes = r.u32();
  if (h.pixelFormat > 1) throw LogError("frame: unknown pixel format " + std::to_string(h.pixelFormat) + " at byte 0");
  if (codec > 1) throw LogError("frame: unknown codec " + std::to_string(codec) + " at byte 1");
  h.codec = static_cast<FrameCodec>(codec);
  if (h.width == 0 || h.width % 2 || h.height == 0)
    throw LogError("frame: bad size " + std::to_string(h.width) + "x" + std::to_string(h.height) + " at byte 2");
  if (h.rawBytes != 2u * h.width * h.height)
    throw LogError("frame: byte count " + std::to_string(h.rawBytes) + " at byte 12 does not match " +
                   std::to_string(h.width) + "x" + std::to_string(h.height));
  if (h.codec == FrameCodec::Raw && n - kFrameHeaderSize != h.rawBytes)
    throw LogError("frame: " + std::to_string(n - kFrameHeaderSize) + " pixel bytes, expected " +
                   std::to_string(h.rawBytes));
  return h;
}

void decodeFramePixels(const std::uint8_t* p, std::size_t n, std::vector<std::uint8_t>& pixels) {
  FrameHeader h = decodeFrameHeader(p, n);
  if (h.codec == FrameCodec::Raw) {
    pixels.assign(p + kFrameHeaderSize, p + n);
  } else {
    decompressDelta(p + kFrameHeaderSize, n - kFrameHeaderSize, h.rawBytes, pixels);
  }
}

JointSensorsRecord decodeJointSensors(const std::uint8_t* p, std::size_t n) {
  exactSize(n, kJointSensorsSize, "joint-sensors");
  ByteReader r(p, n, "joint-sensors");
  JointSensorsRecord s;
  getArray(r, s.position);
  getArray(r, s.stiffness);
  getArray(r, s.current);
  getArray(r, s.temperature);
  return s;
}
JointCommandsRecord decodeJointCommands(const std::uint8_t* p, std::size_t n) {
  exactSize(n, kJointCommandsSize, "joint-commands");
  ByteReader r(p, n, "joint-commands");
  JointCommandsRecord s;
  getArray(r, s.position);
  getArray(r, s.stiffness);
  return s;
}
ImuRecord decodeImu(const std::uint8_t* p, std::size_t n) {
  exactSize(n, kImuSize, "imu");
  ByteReader r(p, n, "imu");
  ImuRecord s;
  getArray(r, s.accelerometer);
  getArray(r, s.gyroscope);
  getArray(r, s.angles);
  return s;
}
FsrRecord decodeFsr(const std::uint8_t* p, std::size_t n) {
  exactSize(n, kFsrSize, "fsr");
  ByteReader r(p, n, "fsr");
  FsrRecord s;
  getArray(r, s.weight);
  return s;
}
SonarRecord decodeSonar(const std::uint8_t* p, std::size_t n) {
  exactSize(n, kSonarSize, "sonar");
  ByteReader r(p, n, "sonar");
  SonarRecord s;
  s.left = r.f32();
  s.right = r.f32();
  return s;
}
TouchRecord decodeTouch(const std::uint8_t* p, std::size_t n) {
  exactSize(n, kTouchSize, "touch");
  return TouchRecord{loadU32(p)};
}
BatteryRecord decodeBattery(const std::uint8_t* p, std::size_t n) {
  exactSize(n, kBatterySize, "battery");
  ByteReader r(p, n, "battery");
  BatteryRecord s;
  s.charge = r.f32();
  s.current = r.f32();
  s.temperature = r.f32();
  s.status = r.u32();
  return s;
}

naokit::Value decodeValue(const std::uint8_t* p, std::size_t n) {
  try {
    std::size_t offset = 0;
    naokit::Value v = naokit::decodeValue(p, n, offset);
    if (offset != n) throw ValueCodecError(std::to_string(n - offset) + " trailing bytes", offset);
    return v;
  } catch (const ValueCodecError& e) {
    throw LogError(std::string("value: ") + e.what());
  }
}

}  // namespace naokit::log
