// The B-Human 2009 log reader against the real log and the tables extracted from it
// (../shared/data/bhuman2009/csv), the decoded frames against yuyv_640x240/, and damaged copies
// (written to a temporary directory, never into the project).
#include "naovi/camera/bhuman_log.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "test_util.h"

namespace bh = naovi::bhuman2009;
using camtest::dataPath;

namespace {

std::string logPath() { return dataPath("bhuman2009/logfile.log"); }

// Byte-exact comparison of doubles printed with 17 significant digits.
void expectClose(double expected, double actual, const std::string& what) {
  EXPECT_NEAR(expected, actual, 1e-12 * std::max(1.0, std::fabs(expected))) << what;
}

// Read once per process, shared by the tests that only read it. Only the pixel test decodes the images
// (160 JPEG decodes take seconds under qemu, where every test case is its own process).
const bh::Log& fullLog(bool decoded = false) {
  static const bh::Log plain = bh::readLog(logPath(), {false, false});
  if (!decoded) return plain;
  static const bh::Log withImages = bh::readLog(logPath());
  return withImages;
}

template <typename T>
std::vector<const T*> all(const bh::Log& log) {
  std::vector<const T*> out;
  for (const bh::Record& r : log.records)
    if (const T* p = std::get_if<T>(&r.payload)) out.push_back(p);
  return out;
}

void putLe32(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
}

}  // namespace

TEST(BHumanLog, ReadsEveryRecordInOrderWithoutIssues) {
  const bh::Log& log = fullLog();
  for (const bh::Issue& i : log.issues) ADD_FAILURE() << i.message;
  bh::LogReader header(logPath(), {false, false});
  EXPECT_EQ(static_cast<std::size_t>(header.headerNumMessages()), log.records.size());
  EXPECT_EQ(static_cast<std::size_t>(header.headerUsedSize()) + 8, header.fileSize());
  // The README's counts: 160 images with a camera matrix each, 274 joint / sensor / odometry records.
  EXPECT_EQ(all<bh::JpegImage>(log).size(), 160u);
  EXPECT_EQ(all<bh::CameraMatrix>(log).size(), 160u);
  EXPECT_EQ(all<bh::ImageCoordinateSystem>(log).size(), 160u);
  EXPECT_EQ(all<bh::JointData>(log).size(), 274u);
  EXPECT_EQ(all<bh::SensorData>(log).size(), 274u);
  EXPECT_EQ(all<bh::Odometry>(log).size(), 274u);
  EXPECT_EQ(all<bh::KeyStates>(log).size(), 274u);
  // Offsets strictly increase and start right after the 8-byte header; indices count up.
  ASSERT_FALSE(log.records.empty());
  EXPECT_EQ(log.records.front().offset, 8u);
  for (std::size_t i = 1; i < log.records.size(); ++i) {
    EXPECT_GT(log.records[i].offset, log.records[i - 1].offset);
    EXPECT_EQ(log.records[i].index, i);
  }
  // Every ProcessBegin names cognition or motion and is closed by a ProcessFinished of the same.
  char open = 0;
  for (const bh::Record& r : log.records) {
    if (auto* b = std::get_if<bh::ProcessBegin>(&r.payload)) {
      EXPECT_EQ(open, 0) << "at byte " << r.offset;
      EXPECT_TRUE(b->process == 'c' || b->process == 'm');
      open = b->process;
    } else if (auto* f = std::get_if<bh::ProcessFinished>(&r.payload)) {
      EXPECT_EQ(f->process, open) << "at byte " << r.offset;
      open = 0;
    } else {
      EXPECT_NE(open, 0) << "record outside a process frame at byte " << r.offset;
    }
    // Images and camera records come from cognition, joints and sensors from motion.
    if (r.id == bh::MessageId::JPEGImage || r.id == bh::MessageId::CameraMatrix) {
      EXPECT_EQ(open, 'c');
    }
    if (r.id == bh::MessageId::JointData || r.id == bh::MessageId::SensorData) {
      EXPECT_EQ(open, 'm');
    }
  }
}

TEST(BHumanLog, ImagesAndCameraMatricesMatchTheCsv) {
  const bh::Log& log = fullLog();
  const camtest::Csv csv = camtest::readCsv(dataPath("bhuman2009/csv/images_cameramatrix.csv"));
  ASSERT_EQ(csv.rows.size(), 160u);
  // Pair each image with the CameraMatrix and ImageCoordinateSystem that follow it.
  std::size_t k = 0, valid = 0;
  const bh::JpegImage* img = nullptr;
  for (const bh::Record& r : log.records) {
    if (auto* i = std::get_if<bh::JpegImage>(&r.payload)) {
      img = i;
      ASSERT_LT(k, csv.rows.size());
      EXPECT_EQ(static_cast<double>(i->timestamp_ms), csv.number(k, "timestamp_ms")) << "image " << k;
      EXPECT_EQ(i->width, csv.number(k, "width_macropixels"));
      EXPECT_EQ(i->height, csv.number(k, "height_rows"));
    } else if (auto* m = std::get_if<bh::CameraMatrix>(&r.payload)) {
      ASSERT_NE(img, nullptr) << "CameraMatrix before the first image";
      const std::string at = "image " + std::to_string(k);
      for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 3; ++col) {
          const std::string name = "cm_r" + std::to_string(row) + std::to_string(col);
          expectClose(csv.number(k, name), m->rotation[row][col], at + " " + name);
        }
      expectClose(csv.number(k, "cm_tx_mm"), m->translation_mm[0], at + " tx");
      expectClose(csv.number(k, "cm_ty_mm"), m->translation_mm[1], at + " ty");
      expectClose(csv.number(k, "cm_tz_mm"), m->translation_mm[2], at + " tz");
      EXPECT_EQ(m->isValid, csv.number(k, "cm_isValid") != 0) << at;
      valid += m->isValid;
      // A rotation: orthonormal columns.
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
          double dot = 0;
          for (int i = 0; i < 3; ++i) dot += m->rotation[i][a] * m->rotation[i][b];
          EXPECT_NEAR(dot, a == b ? 1.0 : 0.0, 1e-6) << at;
        }
    } else if (auto* s = std::get_if<bh::ImageCoordinateSystem>(&r.payload)) {
      const std::string at = "image " + std::to_string(k);
      expectClose(csv.number(k, "ics_a"), s->a, at + " a");
      expectClose(csv.number(k, "ics_b"), s->b, at + " b");
      EXPECT_EQ(s->cameraInfo.width, csv.number(k, "ci_resW"));
      EXPECT_EQ(s->cameraInfo.height, csv.number(k, "ci_resH"));
      expectClose(csv.number(k, "ci_openingAngleW_rad"), s->cameraInfo.openingAngleWidth, at);
      expectClose(csv.number(k, "ci_openingAngleH_rad"), s->cameraInfo.openingAngleHeight, at);
      expectClose(csv.number(k, "ci_focalLength_px"), s->cameraInfo.focalLength, at);
      expectClose(csv.number(k, "ci_ocx"), s->cameraInfo.opticalCenterX, at);
      expectClose(csv.number(k, "ci_ocy"), s->cameraInfo.opticalCenterY, at);
      ++k;  // the ImageCoordinateSystem closes an image's group
      img = nullptr;
    }
  }
  EXPECT_EQ(k, 160u);
  EXPECT_EQ(valid, 138u);  // the README: 138 of the 160 matrices are valid
}

TEST(BHumanLog, JointSensorAndOdometryRecordsMatchTheCsv) {
  const bh::Log& log = fullLog();
  const auto joints = all<bh::JointData>(log);
  const camtest::Csv jcsv = camtest::readCsv(dataPath("bhuman2009/csv/joint_data_rad.csv"));
  ASSERT_EQ(jcsv.rows.size(), joints.size());
  for (std::size_t i = 0; i < joints.size(); ++i) {
    EXPECT_EQ(static_cast<double>(joints[i]->timestamp_ms), jcsv.number(i, "timestamp_ms")) << "joint record " << i;
    for (int j = 0; j < bh::kNumJoints; ++j)
      expectClose(jcsv.number(i, bh::kJointNames[j]), joints[i]->angles[j],
                  "joint record " + std::to_string(i) + " " + bh::kJointNames[j]);
  }
  const auto sensors = all<bh::SensorData>(log);
  const camtest::Csv scsv = camtest::readCsv(dataPath("bhuman2009/csv/sensor_data.csv"));
  ASSERT_EQ(scsv.rows.size(), sensors.size());
  for (std::size_t i = 0; i < sensors.size(); ++i) {
    const std::string at = "sensor record " + std::to_string(i);
    EXPECT_EQ(static_cast<double>(sensors[i]->timestamp_ms), scsv.number(i, "timestamp_ms")) << at;
    for (int s = 0; s < bh::kNumSensors; ++s)  // floats, printed as doubles
      expectClose(scsv.number(i, bh::kSensorNames[s]), static_cast<double>(sensors[i]->data[s]),
                  at + " " + bh::kSensorNames[s]);
    for (int j = 0; j < bh::kNumJoints; ++j) {
      EXPECT_EQ(sensors[i]->currents[j], scsv.number(i, std::string("current_") + bh::kJointNames[j])) << at;
      EXPECT_EQ(sensors[i]->temperatures[j], scsv.number(i, std::string("temp_") + bh::kJointNames[j])) << at;
    }
    EXPECT_EQ(sensors[i]->usSensorType, scsv.number(i, "usSensorType")) << at;
  }
  const auto odo = all<bh::Odometry>(log);
  const camtest::Csv ocsv = camtest::readCsv(dataPath("bhuman2009/csv/odometry.csv"));
  ASSERT_EQ(ocsv.rows.size(), odo.size());
  for (std::size_t i = 0; i < odo.size(); ++i) {
    expectClose(ocsv.number(i, "rotation_rad"), odo[i]->rotation, "odometry " + std::to_string(i));
    expectClose(ocsv.number(i, "x_mm"), odo[i]->x_mm, "odometry " + std::to_string(i));
    expectClose(ocsv.number(i, "y_mm"), odo[i]->y_mm, "odometry " + std::to_string(i));
  }
}

// libjpeg-turbo 2.1.5 (Debian 12, amd64 and i386) decodes the images exactly as the reference files:
// the comparison is byte for byte.
TEST(BHumanLog, DecodedFramesEqualTheReferenceYuyvFiles) {
  const bh::Log& log = fullLog(true);
  const std::string dir = dataPath("bhuman2009/yuyv_640x240");
  const std::vector<std::string> files = camtest::listDir(dir);
  const auto images = all<bh::JpegImage>(log);
  ASSERT_EQ(files.size(), images.size());
  for (std::size_t k = 0; k < images.size(); ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "frame_%03zu_t%u.yuyv", k, images[k]->timestamp_ms);
    ASSERT_EQ(files[k], name);
    const naovi::Image& f = images[k]->frame;
    ASSERT_EQ(f.width(), 640);
    ASSERT_EQ(f.height(), 240);
    EXPECT_EQ(f.format(), naovi::PixelFormat::YUYV);
    EXPECT_EQ(f.pixelAspect, 2.0f);
    EXPECT_EQ(f.camera, naovi::CameraId::Bottom);
    EXPECT_EQ(f.timestamp_us, static_cast<std::int64_t>(images[k]->timestamp_ms) * 1000);
    const std::vector<std::uint8_t> ref = camtest::readBytes(dir + "/" + files[k]);
    ASSERT_EQ(ref.size(), f.byteSize());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < ref.size(); ++i) differ += ref[i] != f.data()[i];
    EXPECT_EQ(differ, 0u) << files[k] << ": " << differ << " bytes differ";
  }
}

TEST(BHumanLog, TruncatedCopiesDeliverEverythingBeforeTheCut) {
  const std::vector<std::uint8_t> bytes = camtest::readBytes(logPath());
  const bh::Log& full = fullLog();
  ASSERT_GT(full.records.size(), 100u);
  // Cut points: inside the file header, right after it, inside the first message header, inside an
  // image's JPEG bytes, right after a message, one byte into the last message, one byte short.
  std::size_t imageOffset = 0, imageCount = 0;
  for (const bh::Record& r : full.records)
    if (r.id == bh::MessageId::JPEGImage && ++imageCount == 40) imageOffset = r.offset;
  ASSERT_NE(imageOffset, 0u);
  const std::vector<std::size_t> cuts = {0,
                                         5,
                                         8,
                                         10,
                                         imageOffset + 4 + 16 + 5000,
                                         full.records[300].offset,
                                         full.records.back().offset + 1,
                                         bytes.size() - 1};
  camtest::TempDir tmp;
  for (std::size_t cut : cuts) {
    SCOPED_TRACE("cut at byte " + std::to_string(cut));
    const std::string path = tmp.file("cut_" + std::to_string(cut) + ".log");
    camtest::writeBytes(path, bytes.data(), cut);
    // Decode images only for the cut inside an image (decoding 160 JPEGs per cut is slow under qemu).
    const bool decode = cut == cuts[4];
    bh::Log log;
    ASSERT_NO_THROW(log = bh::readLog(path, {decode, false}));
    // Exactly the messages that end at or before the cut, identical to the full read.
    std::size_t expect = 0;
    while (expect < full.records.size() &&
           (expect + 1 < full.records.size() ? full.records[expect + 1].offset : bytes.size()) <= cut)
      ++expect;
    ASSERT_EQ(log.records.size(), expect);
    for (std::size_t i = 0; i < expect; ++i) {
      EXPECT_EQ(log.records[i].offset, full.records[i].offset);
      EXPECT_EQ(log.records[i].id, full.records[i].id);
    }
    ASSERT_EQ(log.issues.size(), 1u);
    const bh::Issue& is = log.issues[0];
    EXPECT_EQ(is.kind, bh::Issue::Kind::Truncated);
    const std::size_t where = cut < 8 ? 0 : (expect < full.records.size() ? full.records[expect].offset : cut);
    // A cut exactly at a message boundary is found where the next message would start.
    EXPECT_EQ(is.offset, where);
    EXPECT_NE(is.message.find(path), std::string::npos) << is.message;
    EXPECT_NE(is.message.find(std::to_string(is.offset)), std::string::npos) << is.message;
  }
}

TEST(BHumanLog, UnknownIdsAndWrongSizesAreReportedAndSkipped) {
  std::vector<std::uint8_t> bytes = camtest::readBytes(logPath());
  const bh::Log full = bh::readLog(logPath(), {false, false});
  // Insert an unknown id 99 (7 bytes) before message 5 and a JointData of the wrong size (10 bytes)
  // before message 20, and fix the header.
  const std::size_t at1 = full.records[5].offset;
  std::vector<std::uint8_t> unknown = {99, 7, 0, 0, 1, 2, 3, 4, 5, 6, 7};
  bytes.insert(bytes.begin() + static_cast<std::ptrdiff_t>(at1), unknown.begin(), unknown.end());
  const std::size_t at2 = full.records[20].offset + unknown.size();
  std::vector<std::uint8_t> wrong = {5, 10, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  bytes.insert(bytes.begin() + static_cast<std::ptrdiff_t>(at2), wrong.begin(), wrong.end());
  putLe32(bytes, 0, static_cast<std::uint32_t>(bytes.size() - 8));
  putLe32(bytes, 4, static_cast<std::uint32_t>(full.records.size() + 2));
  camtest::TempDir tmp;
  const std::string path = tmp.file("unknown.log");
  camtest::writeBytes(path, bytes);
  const bh::Log log = bh::readLog(path, {false, false});
  ASSERT_EQ(log.records.size(), full.records.size());
  for (std::size_t i = 0; i < log.records.size(); ++i) EXPECT_EQ(log.records[i].id, full.records[i].id);
  ASSERT_EQ(log.issues.size(), 2u);
  EXPECT_EQ(log.issues[0].kind, bh::Issue::Kind::UnknownId);
  EXPECT_EQ(log.issues[0].offset, at1);
  EXPECT_NE(log.issues[0].message.find("unknown message id 99"), std::string::npos) << log.issues[0].message;
  EXPECT_NE(log.issues[0].message.find("byte " + std::to_string(at1)), std::string::npos);
  EXPECT_EQ(log.issues[1].kind, bh::Issue::Kind::WrongSize);
  EXPECT_EQ(log.issues[1].offset, at2);
  EXPECT_NE(log.issues[1].message.find("JointData"), std::string::npos) << log.issues[1].message;
}

TEST(BHumanLog, ABrokenImageIsReportedAndTheOthersDecode) {
  std::vector<std::uint8_t> bytes = camtest::readBytes(logPath());
  const bh::Log full = bh::readLog(logPath(), {false, false});
  std::size_t off = 0, n = 0;
  for (const bh::Record& r : full.records)
    if (r.id == bh::MessageId::JPEGImage && n++ == 3) off = r.offset;
  // Overwrite the JPEG's start-of-image marker.
  bytes[off + 4 + 16] = 0x00;
  camtest::TempDir tmp;
  const std::string path = tmp.file("badimage.log");
  camtest::writeBytes(path, bytes);
  const bh::Log log = bh::readLog(path);
  EXPECT_EQ(all<bh::JpegImage>(log).size(), 159u);
  EXPECT_EQ(log.records.size(), full.records.size() - 1);
  ASSERT_EQ(log.issues.size(), 1u);
  EXPECT_EQ(log.issues[0].kind, bh::Issue::Kind::BadImage);
  EXPECT_EQ(log.issues[0].offset, off);
  EXPECT_NE(log.issues[0].message.find(std::to_string(off)), std::string::npos) << log.issues[0].message;
}

TEST(BHumanLog, AHeaderThatDisagreesIsReported) {
  std::vector<std::uint8_t> bytes = camtest::readBytes(logPath());
  putLe32(bytes, 4, 7);  // numMessages
  camtest::TempDir tmp;
  const std::string path = tmp.file("header.log");
  camtest::writeBytes(path, bytes);
  const bh::Log log = bh::readLog(path, {false, false});
  EXPECT_EQ(log.records.size(), 2444u);
  ASSERT_EQ(log.issues.size(), 1u);
  EXPECT_EQ(log.issues[0].kind, bh::Issue::Kind::BadHeader);
}

TEST(BHumanLog, AMissingFileThrowsNamingIt) {
  try {
    bh::LogReader r("/nonexistent/naokit/logfile.log");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/naokit/logfile.log"), std::string::npos) << e.what();
  }
}

TEST(BHumanLog, KeepJpegKeepsTheCompressedBytes) {
  const bh::Log log = bh::readLog(logPath(), {false, true});
  const auto images = all<bh::JpegImage>(log);
  ASSERT_EQ(images.size(), 160u);
  EXPECT_EQ(images[0]->jpeg.size(), 27128u);  // the byte count field of the first image
  EXPECT_EQ(images[0]->jpeg[0], 0xff);
  EXPECT_EQ(images[0]->jpeg[1], 0xd8);
  EXPECT_EQ(images[0]->frame.byteSize(), 0u);  // not decoded
  // Decoding the kept bytes gives the reference frame.
  const naovi::Image f = bh::decodeJpegImage(images[0]->jpeg.data(), images[0]->jpeg.size(), 320, 240, "image 0");
  const auto ref = camtest::readBytes(dataPath("bhuman2009/yuyv_640x240/frame_000_t486749.yuyv"));
  ASSERT_EQ(ref.size(), f.byteSize());
  EXPECT_TRUE(std::equal(ref.begin(), ref.end(), f.data()));
  EXPECT_THROW(bh::decodeJpegImage(images[0]->jpeg.data(), images[0]->jpeg.size(), 160, 240, "image 0"),
               std::runtime_error);
}
