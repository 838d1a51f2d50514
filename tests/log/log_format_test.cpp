// Round trips through the writer and reader, the encodings and the frame codec.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <thread>

#include "log_test_util.h"
#include "naokit/log/bytes.h"
#include "naokit/log/compress.h"
#include "naokit/log/crc32.h"

using namespace naokit::log;
using logtest::Lcg;

namespace {
// The plain bitwise CRC-32 as reference for the table version.
std::uint32_t crcReference(const std::uint8_t* p, std::size_t n) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
  }
  return ~c;
}
}  // namespace

TEST(LogCrc32, MatchesTheStandardCheckValueAndTheBitwiseReference) {
  const char* check = "123456789";
  EXPECT_EQ(crc32(check, 9), 0xCBF43926u);
  Lcg r(7);
  std::vector<std::uint8_t> b(1001);
  for (auto& x : b) x = static_cast<std::uint8_t>(r.next() >> 24);
  for (std::size_t n : {0u, 1u, 3u, 4u, 5u, 17u, 1001u}) EXPECT_EQ(crc32(b.data(), n), crcReference(b.data(), n)) << n;
  EXPECT_EQ(crc32(b.data() + 10, 991, crc32(b.data(), 10)), crc32(b.data(), 1001));
}

TEST(LogBytes, LittleEndianByteByByte) {
  std::vector<std::uint8_t> out;
  putU32(out, 0x11223344u);
  putU16(out, 0xA1B2u);
  putF32(out, 1.0f);  // 0x3F800000
  putI64(out, -2);
  const std::vector<std::uint8_t> want = {0x44, 0x33, 0x22, 0x11, 0xB2, 0xA1, 0x00, 0x00, 0x80,
                                          0x3F, 0xFE, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF};
  EXPECT_EQ(out, want);
  EXPECT_EQ(loadU32(out.data()), 0x11223344u);
  EXPECT_EQ(loadF32(out.data() + 6), 1.0f);
  EXPECT_EQ(static_cast<std::int64_t>(loadU64(out.data() + 10)), -2);
}

TEST(LogValue, EncodesEveryTypeAndRoundTrips) {
  naokit::Value v(naokit::Value::List{naokit::Value(), naokit::Value(true), naokit::Value(-7), naokit::Value(2.5f),
                                      naokit::Value("héllo"), naokit::Value(std::vector<float>{1, -2, 3.5f}),
                                      naokit::Value(naokit::Binary{{0, 255, 7}}),
                                      naokit::Value(naokit::Value::List{naokit::Value(1)})});
  std::vector<std::uint8_t> b;
  naokit::encodeValue(v, b);
  EXPECT_EQ(decodeValue(b.data(), b.size()), v);
  // Int -7 is type tag 2 then int32 little endian.
  std::vector<std::uint8_t> i;
  naokit::encodeValue(naokit::Value(-7), i);
  EXPECT_EQ(i, (std::vector<std::uint8_t>{2, 0xF9, 0xFF, 0xFF, 0xFF}));
}

TEST(LogValue, MalformedBytesThrowWithTheOffset) {
  const std::uint8_t badTag[] = {42};
  EXPECT_THROW(decodeValue(badTag, 1), LogError);
  const std::uint8_t cutString[] = {4, 10, 0, 0, 0, 'a'};
  try {
    decodeValue(cutString, sizeof cutString);
    FAIL();
  } catch (const LogError& e) {
    // The length prefix at byte 1 promises 10 bytes where 1 is left.
    EXPECT_NE(std::string(e.what()).find("length 10 exceeds the 1 bytes left at byte 1"), std::string::npos)
        << e.what();
  }
  const std::uint8_t hugeList[] = {7, 0xFF, 0xFF, 0xFF, 0xFF};
  EXPECT_THROW(decodeValue(hugeList, sizeof hugeList), LogError);
  const std::uint8_t trailing[] = {0, 0};
  EXPECT_THROW(decodeValue(trailing, 2), LogError);
}

TEST(LogCodec, DeltaCodecRoundTripsNoiseFlatAndGradients) {
  Lcg r(3);
  std::vector<std::uint8_t> noise(320 * 240 * 2), flat(320 * 240 * 2, 128), ramp(640 * 2 * 3);
  for (auto& x : noise) x = static_cast<std::uint8_t>(r.next() >> 24);
  for (std::size_t i = 0; i < ramp.size(); ++i) ramp[i] = static_cast<std::uint8_t>(i / 8);
  for (const auto* in : {&noise, &flat, &ramp}) {
    std::vector<std::uint8_t> c, back;
    compressDelta(in->data(), in->size(), c);
    decompressDelta(c.data(), c.size(), in->size(), back);
    EXPECT_EQ(back, *in);
  }
  std::vector<std::uint8_t> c;
  compressDelta(flat.data(), flat.size(), c);
  EXPECT_LT(c.size(), flat.size() / 50);  // a flat image shrinks to runs
  std::vector<std::uint8_t> out;
  EXPECT_THROW(decompressDelta(c.data(), c.size(), flat.size() + 1, out), LogError);
  const std::uint8_t badMatch[] = {0x80, 5, 0};  // offset 5 before any output
  EXPECT_THROW(decompressDelta(badMatch, 3, 4, out), LogError);
}

namespace {
struct Everything {
  std::vector<std::vector<std::uint8_t>> frames;
  std::vector<JointSensorsRecord> joints;
  std::vector<JointCommandsRecord> commands;
  std::vector<ImuRecord> imu;
  std::vector<naokit::Value> values;
};

Everything writeEverything(const std::string& path, WriterOptions opt, int n) {
  Everything e;
  LogWriter w(path, opt);
  auto top = w.addStream(StreamType::Frame, "camera/top", 0);
  auto bottom = w.addStream(StreamType::Frame, "camera/bottom", 1);
  auto js = w.addStream(StreamType::JointSensors, "joints/sensors");
  auto jc = w.addStream(StreamType::JointCommands, "joints/commands");
  auto imu = w.addStream(StreamType::Imu, "imu");
  auto fsr = w.addStream(StreamType::Fsr, "fsr");
  auto son = w.addStream(StreamType::Sonar, "sonar");
  auto tch = w.addStream(StreamType::Touch, "touch");
  auto bat = w.addStream(StreamType::Battery, "battery");
  auto key = w.addStream(StreamType::Value, "NaoVi/BallPercept");
  EXPECT_EQ(w.addStream(StreamType::Imu, "imu"), imu);
  EXPECT_THROW(w.addStream(StreamType::Sonar, "imu"), LogError);
  Lcg r(11);
  for (int i = 0; i < n; ++i) {
    std::int64_t t = 1000000 + i * 10000;
    std::vector<std::uint8_t> px(2 * 32 * 8);
    for (auto& x : px) x = static_cast<std::uint8_t>(i % 3 ? r.next() >> 24 : 50);
    naovi::ImageView v;
    v.data = px.data();
    v.width = 32;
    v.height = 8;
    v.stride = 64;
    v.format = i % 2 ? naovi::PixelFormat::UYVY : naovi::PixelFormat::YUYV;
    v.pixelAspect = 2.0f;
    v.timestamp_us = t;
    v.camera = naovi::CameraId::Top;
    EXPECT_TRUE(w.writeFrame(i % 2 ? bottom : top, v));
    e.frames.push_back(px);
    e.joints.push_back(logtest::joints(static_cast<std::uint32_t>(i)));
    EXPECT_TRUE(w.write(js, t, e.joints.back()));
    JointCommandsRecord c;
    c.position.fill(std::numeric_limits<float>::quiet_NaN());
    c.position[3] = 0.25f * static_cast<float>(i);
    c.stiffness.fill(1.0f);
    e.commands.push_back(c);
    EXPECT_TRUE(w.write(jc, t + 20000, c));
    ImuRecord m;
    m.accelerometer = {0.1f, -0.2f, 9.81f};
    m.gyroscope = {0, 0, static_cast<float>(i)};
    m.angles = {0.01f, -0.02f, 0};
    e.imu.push_back(m);
    EXPECT_TRUE(w.write(imu, t, m));
    EXPECT_TRUE(w.write(fsr, t, FsrRecord{{1, 2, 3, 4, 5, 6, 7, static_cast<float>(i)}}));
    EXPECT_TRUE(w.write(son, t, SonarRecord{0.5f, 2.55f}));
    EXPECT_TRUE(w.write(tch, t, TouchRecord{static_cast<std::uint32_t>(i)}));
    EXPECT_TRUE(w.write(bat, t, BatteryRecord{0.9f, -1.5f, 40, 7}));
    e.values.push_back(naokit::Value(naokit::Value::List{naokit::Value(i), naokit::Value("ball")}));
    EXPECT_TRUE(w.write(key, t, e.values.back()));
    if (i == n / 2) w.flush();
  }
  w.close();
  EXPECT_EQ(w.stats().records, static_cast<std::uint64_t>(9 * n));
  EXPECT_EQ(w.stats().droppedRecords, 0u);
  return e;
}

void checkEverything(const LogReader& rd, const Everything& e, int n) {
  ASSERT_TRUE(rd.damage().empty()) << rd.damage().front().message;
  ASSERT_EQ(rd.streams().size(), 10u);
  std::string counts;
  for (const auto& s : rd.streams()) counts += s.name + "=" + std::to_string(s.count) + " ";
  ASSERT_EQ(rd.records().size(), static_cast<std::size_t>(9 * n)) << counts;
  EXPECT_EQ(rd.findStream("camera/bottom")->camera, 1);
  EXPECT_EQ(rd.findStream("imu")->count, static_cast<std::uint64_t>(n));
  EXPECT_EQ(rd.first_us(), 1000000);
  EXPECT_EQ(rd.last_us(), 1000000 + (n - 1) * 10000 + 20000);
  int f = 0, j = 0, c = 0, m = 0, v = 0;
  std::vector<std::uint8_t> px;
  for (const Record& r : rd.records()) {
    const StreamInfo* s = rd.stream(r.stream);
    ASSERT_NE(s, nullptr);
    switch (s->type) {
      case StreamType::Frame: {
        FrameHeader h = decodeFrameHeader(rd.data(r), r.size);
        EXPECT_EQ(h.width, 32);
        EXPECT_EQ(h.pixelFormat, f % 2);
        EXPECT_EQ(h.pixelAspect, 2.0f);
        EXPECT_EQ(s->camera, f % 2);
        decodeFramePixels(rd.data(r), r.size, px);
        EXPECT_EQ(px, e.frames[static_cast<std::size_t>(f)]);
        EXPECT_EQ(r.timestamp_us, 1000000 + f * 10000);
        ++f;
        break;
      }
      case StreamType::JointSensors:
        EXPECT_EQ(decodeJointSensors(rd.data(r), r.size), e.joints[static_cast<std::size_t>(j++)]);
        break;
      case StreamType::JointCommands:
        EXPECT_EQ(decodeJointCommands(rd.data(r), r.size), e.commands[static_cast<std::size_t>(c++)]);
        break;
      case StreamType::Imu:
        EXPECT_EQ(decodeImu(rd.data(r), r.size), e.imu[static_cast<std::size_t>(m++)]);
        break;
      case StreamType::Value:
        EXPECT_EQ(decodeValue(rd.data(r), r.size), e.values[static_cast<std::size_t>(v++)]);
        break;
      case StreamType::Battery:
        EXPECT_EQ(decodeBattery(rd.data(r), r.size), (BatteryRecord{0.9f, -1.5f, 40, 7}));
        break;
      default:
        break;
    }
  }
  EXPECT_EQ(f, n);
  EXPECT_EQ(j, n);
  EXPECT_EQ(c, n);
  EXPECT_EQ(v, n);
}
}  // namespace

TEST(LogRoundTrip, EveryStreamTypeIsExactBackgroundWriter) {
  const std::string path = logtest::tempPath("rt");
  WriterOptions opt;
  opt.chunkBytes = 4096;  // many chunks
  opt.fsync = FsyncPolicy::Never;
  Everything e = writeEverything(path, opt, 60);
  LogReader rd = LogReader::open(path);
  EXPECT_GT(rd.chunkCount(), 5u);
  checkEverything(rd, e, 60);
  std::remove(path.c_str());
}

TEST(LogRoundTrip, CompressedFramesAndSynchronousWriterAreExactToo) {
  const std::string path = logtest::tempPath("rtz");
  WriterOptions opt;
  opt.background = false;
  opt.compressFrames = true;
  opt.fsync = FsyncPolicy::EveryChunk;
  Everything e = writeEverything(path, opt, 20);
  LogReader rd = LogReader::open(path);
  checkEverything(rd, e, 20);
  std::size_t delta = 0;
  for (const Record& r : rd.records())
    if (rd.stream(r.stream)->type == StreamType::Frame &&
        decodeFrameHeader(rd.data(r), r.size).codec == FrameCodec::Delta)
      ++delta;
  EXPECT_EQ(delta, 20u);
  std::remove(path.c_str());
}

TEST(LogRoundTrip, TwoThreadsWritingConcurrentlyLoseNothing) {
  const std::string path = logtest::tempPath("mt");
  WriterOptions opt;
  opt.chunkBytes = 2048;
  opt.fsync = FsyncPolicy::Never;
  {
    LogWriter w(path, opt);
    auto a = w.addStream(StreamType::Sonar, "a");
    auto b = w.addStream(StreamType::Value, "b");
    std::thread t1([&] {
      for (int i = 0; i < 2000; ++i) w.write(a, i, SonarRecord{static_cast<float>(i), 0});
    });
    std::thread t2([&] {
      for (int i = 0; i < 2000; ++i) w.write(b, i, naokit::Value(i));
    });
    t1.join();
    t2.join();
  }
  LogReader rd = LogReader::open(path);
  EXPECT_TRUE(rd.damage().empty());
  EXPECT_EQ(rd.findStream("a")->count, 2000u);
  EXPECT_EQ(rd.findStream("b")->count, 2000u);
  // Within one stream the file order is the writing order.
  int next = 0;
  for (const Record& r : rd.records())
    if (r.stream == rd.findStream("b")->id) {
      EXPECT_EQ(decodeValue(rd.data(r), r.size).asInt(), next++);
    }
  std::remove(path.c_str());
}

TEST(LogRoundTrip, AnOldChunkIsSealedByAgeWithoutFurtherWrites) {
  const std::string path = logtest::tempPath("age");
  WriterOptions opt;
  opt.maxChunkAge_us = 20000;
  opt.fsync = FsyncPolicy::Never;
  LogWriter w(path, opt);
  auto s = w.addStream(StreamType::Touch, "t");
  w.write(s, 5, TouchRecord{1});
  // The writer thread seals and writes the chunk by itself (20 ms age); wait for it, bounded.
  for (int i = 0; i < 200 && w.stats().chunks == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(w.stats().chunks, 1u);
  LogReader rd = LogReader::open(path);
  EXPECT_EQ(rd.records().size(), 1u);
  w.close();
  std::remove(path.c_str());
}

TEST(LogRoundTrip, FullQueueDropsAndCountsInsteadOfBlocking) {
  const std::string path = logtest::tempPath("drop");
  WriterOptions opt;
  opt.background = true;
  opt.chunkBytes = 64;
  opt.maxQueuedBytes = 0;  // any queued chunk counts as full
  opt.fsync = FsyncPolicy::Never;
  LogWriter w(path, opt);
  auto s = w.addStream(StreamType::Value, "v");
  std::uint64_t accepted = 0;
  for (int i = 0; i < 5000; ++i) accepted += w.write(s, i, naokit::Value(std::string(100, 'x'))) ? 1 : 0;
  w.close();
  const WriterStats st = w.stats();
  EXPECT_EQ(st.records, accepted);
  EXPECT_EQ(st.records + st.droppedRecords, 5000u);
  LogReader rd = LogReader::open(path);
  EXPECT_EQ(rd.records().size(), accepted);
  std::remove(path.c_str());
}

TEST(LogWriterErrors, BadStreamsAndPathsAreReported) {
  EXPECT_THROW(LogWriter("/nonexistent-dir/x.nklog"), LogError);
  const std::string path = logtest::tempPath("err");
  LogWriter w(path);
  auto s = w.addStream(StreamType::Sonar, "s");
  EXPECT_THROW(w.write(s, 0, ImuRecord{}), LogError);
  EXPECT_THROW(w.write(99, 0, SonarRecord{}), LogError);
  w.close();
  EXPECT_THROW(w.write(s, 0, SonarRecord{}), LogError);
  std::remove(path.c_str());
}
