#include "naovi/camera/bhuman_log.h"

#include <stdexcept>

#include "bytes.h"
#include "jpeg_codec.h"

namespace naovi::bhuman2009 {

using camera::detail::le24;
using camera::detail::le32;
using camera::detail::ledouble;
using camera::detail::lefloat;
using camera::detail::les16;
using camera::detail::les32;

const std::array<const char*, kNumJoints> kJointNames = {
    "headPan",   "headTilt",  "armLeft0",  "armLeft1",  "armLeft2",  "armLeft3", "armRight0", "armRight1",
    "armRight2", "armRight3", "legLeft0",  "legLeft1",  "legLeft2",  "legLeft3", "legLeft4",  "legLeft5",
    "legRight0", "legRight1", "legRight2", "legRight3", "legRight4", "legRight5"};

const std::array<const char*, kNumSensors> kSensorNames = {
    "gyroX",  "gyroY",  "gyroZ",  "accX",   "accY",   "accZ",   "batteryLevel", "fsrLFL", "fsrLFR",
    "fsrLBL", "fsrLBR", "fsrRFL", "fsrRFR", "fsrRBL", "fsrRBR", "us",           "angleX", "angleY"};

const char* toString(MessageId id) {
  switch (id) {
    case MessageId::ProcessBegin:
      return "ProcessBegin";
    case MessageId::ProcessFinished:
      return "ProcessFinished";
    case MessageId::JPEGImage:
      return "JPEGImage";
    case MessageId::JointData:
      return "JointData";
    case MessageId::SensorData:
      return "SensorData";
    case MessageId::KeyStates:
      return "KeyStates";
    case MessageId::OdometryData:
      return "OdometryData";
    case MessageId::CameraMatrix:
      return "CameraMatrix";
    case MessageId::ImageCoordinateSystem:
      return "ImageCoordinateSystem";
  }
  return "unknown";
}

namespace {

constexpr std::size_t kHeaderSize = 8;
constexpr std::size_t kMessageHeaderSize = 4;
constexpr std::size_t kImageHeaderSize = 16;

// The fixed payload size of each known id; 0 for JPEGImage (variable) and unknown ids (-1).
long fixedSize(std::uint8_t id) {
  switch (static_cast<MessageId>(id)) {
    case MessageId::ProcessBegin:
    case MessageId::ProcessFinished:
      return 1;
    case MessageId::JPEGImage:
      return 0;
    case MessageId::JointData:
      return 8 * kNumJoints + 4;
    case MessageId::SensorData:
      return 4 * kNumSensors + 2 * kNumJoints + kNumJoints + 4 + 4;
    case MessageId::KeyStates:
      return 20;
    case MessageId::OdometryData:
      return 24;
    case MessageId::CameraMatrix:
      return 100;
    case MessageId::ImageCoordinateSystem:
      return 160;
  }
  return -1;
}

std::string at(const std::string& path, std::size_t off) { return path + " at byte " + std::to_string(off); }

}  // namespace

LogReader::LogReader(const std::string& path, ReadOptions options) : path_(path), options_(options) {
  bytes_ = camera::detail::readFile(path);
  if (bytes_.size() < kHeaderSize) {
    report(Issue::Kind::Truncated, 0,
           at(path_, 0) + ": file of " + std::to_string(bytes_.size()) + " bytes ends inside the 8-byte log header");
    done_ = true;
    pos_ = bytes_.size();
    return;
  }
  usedSize_ = les32(bytes_.data());
  numMessages_ = les32(bytes_.data() + 4);
  pos_ = kHeaderSize;
  if (usedSize_ < 0 || numMessages_ < 0)
    report(Issue::Kind::BadHeader, 0,
           path_ + ": log header has a negative size (usedSize " + std::to_string(usedSize_) + ", numMessages " +
               std::to_string(numMessages_) + "); reading the messages anyway");
}

void LogReader::report(Issue::Kind kind, std::size_t offset, const std::string& what) {
  issues_.push_back(Issue{kind, offset, what});
}

bool LogReader::next(Record& record) {
  while (!done_) {
    const std::size_t end = bytes_.size();
    if (pos_ == end) {
      done_ = true;
      // The header promises usedSize bytes of messages: fewer means the file was cut at a message
      // boundary.
      if (usedSize_ >= 0 && static_cast<std::size_t>(usedSize_) + kHeaderSize > end)
        report(Issue::Kind::Truncated, end,
               at(path_, end) + ": file ends after " + std::to_string(index_) + " messages, the header announces " +
                   std::to_string(numMessages_) + " messages in " + std::to_string(usedSize_) + " bytes");
      else if (numMessages_ >= 0 && index_ != static_cast<std::size_t>(numMessages_))
        report(Issue::Kind::BadHeader, end,
               path_ + ": " + std::to_string(index_) + " messages read, the header announces " +
                   std::to_string(numMessages_));
      return false;
    }
    if (end - pos_ < kMessageHeaderSize) {
      report(Issue::Kind::Truncated, pos_,
             at(path_, pos_) + ": file ends inside the header of message " + std::to_string(index_) + " (" +
                 std::to_string(end - pos_) + " of 4 bytes)");
      done_ = true;
      return false;
    }
    const std::size_t off = pos_;
    const std::uint8_t id = bytes_[off];
    const std::size_t size = le24(&bytes_[off + 1]);
    if (end - off - kMessageHeaderSize < size) {
      report(Issue::Kind::Truncated, off,
             at(path_, off) + ": file ends inside message " + std::to_string(index_) + " (id " + std::to_string(id) +
                 " " + toString(static_cast<MessageId>(id)) + ", " + std::to_string(size) + " bytes, only " +
                 std::to_string(end - off - kMessageHeaderSize) + " present)");
      done_ = true;
      return false;
    }
    pos_ = off + kMessageHeaderSize + size;
    const std::size_t index = index_++;
    const long want = fixedSize(id);
    if (want < 0) {
      report(Issue::Kind::UnknownId, off,
             at(path_, off) + ": unknown message id " + std::to_string(id) + " (message " + std::to_string(index) +
                 ", " + std::to_string(size) + " bytes) skipped");
      continue;
    }
    if ((want > 0 && size != static_cast<std::size_t>(want)) || (want == 0 && size < kImageHeaderSize)) {
      report(Issue::Kind::WrongSize, off,
             at(path_, off) + ": " + toString(static_cast<MessageId>(id)) + " message " + std::to_string(index) +
                 " has " + std::to_string(size) + " bytes, expected " +
                 (want > 0 ? std::to_string(want) : std::string("at least 16")) + "; skipped");
      continue;
    }
    record.id = static_cast<MessageId>(id);
    record.offset = off;
    record.index = index;
    if (decodePayload(id, off, &bytes_[off + kMessageHeaderSize], size, record)) return true;
  }
  return false;
}

bool LogReader::decodePayload(std::uint8_t id, std::size_t off, const std::uint8_t* p, std::size_t size, Record& r) {
  switch (static_cast<MessageId>(id)) {
    case MessageId::ProcessBegin:
      r.payload = ProcessBegin{static_cast<char>(p[0])};
      return true;
    case MessageId::ProcessFinished:
      r.payload = ProcessFinished{static_cast<char>(p[0])};
      return true;
    case MessageId::JPEGImage: {
      JpegImage img;
      img.width = les32(p);
      img.height = les32(p + 4);
      img.timestamp_ms = le32(p + 8);
      const std::int32_t count = les32(p + 12);
      if (count < 0 || static_cast<std::size_t>(count) != size - kImageHeaderSize) {
        report(Issue::Kind::WrongSize, off,
               at(path_, off) + ": JPEGImage message " + std::to_string(r.index) + " announces " +
                   std::to_string(count) + " JPEG bytes but carries " + std::to_string(size - kImageHeaderSize) +
                   "; skipped");
        return false;
      }
      const std::uint8_t* jpeg = p + kImageHeaderSize;
      if (options_.decodeImages) {
        try {
          img.frame = decodeJpegImage(jpeg, static_cast<std::size_t>(count), img.width, img.height,
                                      at(path_, off) + " (image " + std::to_string(r.index) + ")");
        } catch (const std::exception& e) {
          report(Issue::Kind::BadImage, off, std::string(e.what()) + "; skipped");
          return false;
        }
        img.frame.timestamp_us = static_cast<std::int64_t>(img.timestamp_ms) * 1000;
      }
      if (options_.keepJpeg) img.jpeg.assign(jpeg, jpeg + count);
      r.payload = std::move(img);
      return true;
    }
    case MessageId::JointData: {
      JointData j;
      for (int i = 0; i < kNumJoints; ++i) j.angles[i] = ledouble(p + 8 * i);
      j.timestamp_ms = le32(p + 8 * kNumJoints);
      r.payload = j;
      return true;
    }
    case MessageId::SensorData: {
      SensorData s;
      const std::uint8_t* q = p;
      for (int i = 0; i < kNumSensors; ++i, q += 4) s.data[i] = lefloat(q);
      for (int i = 0; i < kNumJoints; ++i, q += 2) s.currents[i] = les16(q);
      for (int i = 0; i < kNumJoints; ++i, ++q) s.temperatures[i] = *q;
      s.usSensorType = les32(q);
      s.timestamp_ms = le32(q + 4);
      r.payload = s;
      return true;
    }
    case MessageId::KeyStates: {
      KeyStates k;
      for (std::size_t i = 0; i < k.raw.size(); ++i) k.raw[i] = p[i];
      r.payload = k;
      return true;
    }
    case MessageId::OdometryData:
      r.payload = Odometry{ledouble(p), ledouble(p + 8), ledouble(p + 16)};
      return true;
    case MessageId::CameraMatrix: {
      CameraMatrix m;
      for (int c = 0; c < 3; ++c)
        for (int row = 0; row < 3; ++row) m.rotation[row][c] = ledouble(p + 8 * (3 * c + row));
      for (int i = 0; i < 3; ++i) m.translation_mm[i] = ledouble(p + 72 + 8 * i);
      m.isValid = p[96] != 0;
      r.payload = m;
      return true;
    }
    case MessageId::ImageCoordinateSystem: {
      ImageCoordinateSystem s;
      for (int i = 0; i < 4; ++i) s.rotation[i] = ledouble(p + 8 * i);
      for (int i = 0; i < 4; ++i) s.invRotation[i] = ledouble(p + 32 + 8 * i);
      s.origin = {ledouble(p + 64), ledouble(p + 72)};
      s.offset = {ledouble(p + 80), ledouble(p + 88)};
      s.a = ledouble(p + 96);
      s.b = ledouble(p + 104);
      const std::uint8_t* c = p + 112;
      s.cameraInfo.width = les32(c);
      s.cameraInfo.height = les32(c + 4);
      s.cameraInfo.openingAngleWidth = ledouble(c + 8);
      s.cameraInfo.openingAngleHeight = ledouble(c + 16);
      s.cameraInfo.focalLength = ledouble(c + 24);
      s.cameraInfo.opticalCenterX = ledouble(c + 32);
      s.cameraInfo.opticalCenterY = ledouble(c + 40);
      r.payload = s;
      return true;
    }
  }
  return false;
}

Log readLog(const std::string& path, ReadOptions options) {
  LogReader reader(path, options);
  Log log;
  Record r;
  while (reader.next(r)) log.records.push_back(std::move(r));
  log.issues = reader.issues();
  return log;
}

Image decodeJpegImage(const std::uint8_t* jpeg, std::size_t size, int width, int height, const std::string& where) {
  Image img;
  decodeJpegImage(jpeg, size, width, height, where, img);
  return img;
}

void decodeJpegImage(const std::uint8_t* jpeg, std::size_t size, int width, int height, const std::string& where,
                     Image& out) {
  if (width <= 0 || height <= 0 || width > 4096 || height > 4096)
    throw std::runtime_error(where + ": implausible image size " + std::to_string(width) + "x" +
                             std::to_string(height));
  const camera::detail::DecodedJpeg info = camera::detail::jpegInfo(jpeg, size, where);
  if (info.width != width || info.height != height || info.components != 4)
    throw std::runtime_error(where + ": JPEG is " + std::to_string(info.width) + "x" + std::to_string(info.height) +
                             " with " + std::to_string(info.components) + " components, the record says " +
                             std::to_string(width) + "x" + std::to_string(height) + " macropixels of 4 components");
  // Each 4-component JPEG pixel is one YUYV macropixel (Y0 Cb Y1 Cr): decode straight into the rows.
  if (out.width() != 2 * width || out.height() != height || out.format() != PixelFormat::YUYV)
    out = Image(2 * width, height, PixelFormat::YUYV);
  camera::detail::decodeJpeg(jpeg, size, false, out.data(), out.byteSize(), static_cast<std::size_t>(4 * width), where);
  out.pixelAspect = 2.0f;
  out.camera = CameraId::Bottom;
}

}  // namespace naovi::bhuman2009
