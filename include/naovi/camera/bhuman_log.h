// Reader of the B-Human 2009 log format (../shared/data/bhuman2009/logfile.log), a real log of a peer
// system recorded on a Nao V3. Layout (all little endian, defined byte by byte, never as structs):
//
//   file    := int32 usedSize, int32 numMessages, message*   (usedSize = bytes of messages)
//   message := uint8 id, uint24 size, payload[size]
//
//   id  name                  payload
//    1  ProcessBegin          char process ('c' cognition, 'm' motion)                         1 byte
//    2  ProcessFinished       char process                                                      1 byte
//    4  JPEGImage             int32 width (320), int32 height (240), uint32 timestamp ms,
//                             int32 byteCount, JPEG bytes[byteCount]                      16 + n bytes
//    5  JointData             22 double angles (rad, B-Human 2009 joint order and signs),
//                             uint32 timestamp ms                                             180 bytes
//    6  SensorData            18 float (see SensorData), 22 int16 currents, 22 uint8
//                             temperatures, int32 usSensorType, uint32 timestamp ms           146 bytes
//    7  KeyStates             20 bytes, kept raw                                               20 bytes
//    8  OdometryData          double rotation (rad), double x (mm), double y (mm)             24 bytes
//   17  CameraMatrix          9 double rotation (column major), 3 double translation (mm),
//                             bool isValid (1 byte), 3 bytes padding                          100 bytes
//   18  ImageCoordinateSystem 14 double (rotation 2x2, invRotation 2x2, origin, offset, a, b),
//                             then CameraInfo: int32 width, int32 height, double opening angle
//                             w, h (rad), double focal length (px), double optical centre x, y  160 bytes
//
// The JPEG holds the camera's 640x480 YUYV frame with every second row kept, each 4-byte macropixel
// stored as one pixel of a 4-component 320x240 JPEG (tagged CMYK with an Adobe marker). Its raw
// components, read without the Adobe inversion, are Y0, Cb, Y1, Cr: decoded, that is a 640x240 YUYV
// image whose pixels are twice as tall as wide (pixelAspect 2).
//
// Damage: an unknown id is reported (with its byte offset) and skipped by its size; a record of a
// known id with the wrong size, or an image that does not decode, is reported and skipped; a file
// that ends inside a record is reported with the offset of the cut, and every record before it is
// delivered. The reader never throws for damage inside the file, only when the file cannot be read.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "naovi/image.h"

namespace naovi::bhuman2009 {

enum class MessageId : std::uint8_t {
  ProcessBegin = 1,
  ProcessFinished = 2,
  JPEGImage = 4,
  JointData = 5,
  SensorData = 6,
  KeyStates = 7,
  OdometryData = 8,
  CameraMatrix = 17,
  ImageCoordinateSystem = 18,
};
const char* toString(MessageId id);  // "JPEGImage", ...; "unknown" for other values

constexpr int kNumJoints = 22;
// B-Human 2009 joint names, in the log's order (their sign conventions: see the data README).
extern const std::array<const char*, kNumJoints> kJointNames;
constexpr int kNumSensors = 18;
// gyroX, gyroY, gyroZ, accX, accY, accZ, batteryLevel, fsrLFL, fsrLFR, fsrLBL, fsrLBR, fsrRFL,
// fsrRFR, fsrRBL, fsrRBR, us, angleX, angleY (B-Human 2009 units: raw gyro, g, 0..1, kg, mm, rad).
extern const std::array<const char*, kNumSensors> kSensorNames;

struct ProcessBegin {
  char process = 0;  // 'c' cognition, 'm' motion
};
struct ProcessFinished {
  char process = 0;
};
struct JpegImage {
  std::int32_t width = 0;   // macropixels (320)
  std::int32_t height = 0;  // rows (240)
  std::uint32_t timestamp_ms = 0;
  std::vector<std::uint8_t> jpeg;  // the compressed bytes (kept only if ReadOptions::keepJpeg)
  // The decoded frame: YUYV, 2 * width luma samples by height rows, pixelAspect 2, camera Bottom,
  // timestamp_us = timestamp_ms * 1000. Empty if ReadOptions::decodeImages is false.
  Image frame;
};
struct JointData {
  std::array<double, kNumJoints> angles{};  // rad
  std::uint32_t timestamp_ms = 0;
};
struct SensorData {
  std::array<float, kNumSensors> data{};
  std::array<std::int16_t, kNumJoints> currents{};
  std::array<std::uint8_t, kNumJoints> temperatures{};
  std::int32_t usSensorType = 0;
  std::uint32_t timestamp_ms = 0;
};
struct KeyStates {
  std::array<std::uint8_t, 20> raw{};
};
struct Odometry {
  double rotation = 0;  // rad
  double x_mm = 0, y_mm = 0;
};
struct CameraMatrix {
  // rotation[row][col]; stored column major in the log.
  std::array<std::array<double, 3>, 3> rotation{};
  std::array<double, 3> translation_mm{};  // relative to the robot's ground frame between the feet
  bool isValid = false;
};
struct CameraInfo {
  std::int32_t width = 0, height = 0;                    // 320, 240
  double openingAngleWidth = 0, openingAngleHeight = 0;  // rad
  double focalLength = 0;                                // px
  double opticalCenterX = 0, opticalCenterY = 0;         // px
};
struct ImageCoordinateSystem {
  std::array<double, 4> rotation{};     // 2x2, as stored (c0r0, c0r1, c1r0, c1r1)
  std::array<double, 4> invRotation{};  // 2x2, as stored
  std::array<double, 2> origin{};
  std::array<double, 2> offset{};
  double a = 0, b = 0;
  CameraInfo cameraInfo;
};

using Payload = std::variant<ProcessBegin, ProcessFinished, JpegImage, JointData, SensorData, KeyStates, Odometry,
                             CameraMatrix, ImageCoordinateSystem>;

struct Record {
  MessageId id{};
  std::size_t offset = 0;  // byte offset of the message's id byte in the file
  std::size_t index = 0;   // message number in the file (0-based, counting skipped ones)
  Payload payload;
};

// A problem found in the file: what and where.
struct Issue {
  enum class Kind : std::uint8_t { UnknownId, WrongSize, BadImage, Truncated, BadHeader };
  Kind kind{};
  std::size_t offset = 0;  // byte offset in the file where the problem is
  std::string message;     // complete sentence naming the file and offset
};

struct ReadOptions {
  bool decodeImages = true;  // decode JPEGImage records into JpegImage::frame
  bool keepJpeg = false;     // keep the compressed bytes in JpegImage::jpeg
};

// Streams a log record by record. The file is read into memory once (the 2009 log is 3.7 MB).
class LogReader {
 public:
  // Throws std::runtime_error (naming the path) if the file cannot be opened or read.
  explicit LogReader(const std::string& path, ReadOptions options = {});
  // Reads the next intact record into `record`; false at the end of the file or at a cut. Damaged
  // records are skipped and appended to issues().
  bool next(Record& record);
  // Problems found so far (all of them once next() has returned false).
  const std::vector<Issue>& issues() const { return issues_; }
  const std::string& path() const { return path_; }
  std::size_t fileSize() const { return bytes_.size(); }
  // The header's values (numMessages may disagree with the count read: that is reported).
  std::int32_t headerUsedSize() const { return usedSize_; }
  std::int32_t headerNumMessages() const { return numMessages_; }
  // Byte offset of the next message.
  std::size_t position() const { return pos_; }

 private:
  bool decodePayload(std::uint8_t id, std::size_t off, const std::uint8_t* p, std::size_t size, Record& r);
  void report(Issue::Kind kind, std::size_t offset, const std::string& what);

  std::string path_;
  ReadOptions options_;
  std::vector<std::uint8_t> bytes_;
  std::vector<Issue> issues_;
  std::size_t pos_ = 0;
  std::size_t index_ = 0;
  std::int32_t usedSize_ = 0, numMessages_ = 0;
  bool done_ = false;
};

// Everything in a log: all intact records in file order and the problems found.
struct Log {
  std::vector<Record> records;
  std::vector<Issue> issues;
};
Log readLog(const std::string& path, ReadOptions options = {});

// Decodes one B-Human 2009 image (4-component JPEG macropixels) to a YUYV image of 2 * width by
// height with pixelAspect 2. Throws std::runtime_error naming `where` (file and offset) if the JPEG is
// corrupt or its size disagrees with width x height.
Image decodeJpegImage(const std::uint8_t* jpeg, std::size_t size, int width, int height, const std::string& where);
// The same into `out`, which is reallocated only if its size or format differs (replay reuses buffers).
void decodeJpegImage(const std::uint8_t* jpeg, std::size_t size, int width, int height, const std::string& where,
                     Image& out);

}  // namespace naovi::bhuman2009
