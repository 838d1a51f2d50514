// naokit's own modules: player, recorder, camera, NaoVi, driven through a real broker (load, threads,
// blackboard) where the brief asks for it, and their engines directly for the exact checks.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "frame_blob.h"
#include "log_player.h"
#include "module_test_util.h"
#include "naokit/broker/broker.h"
#include "naokit/broker/config.h"
#include "naokit/log/reader.h"
#include "naokit/log/writer.h"
#include "naokit/memory/memory.h"
#include "naovi/color/lut.h"
#include "naovi/detect/json.h"
#include "naovi/detect/robots.h"
#include "naovi/geometry/camera_model.h"
#include "naovi/render/renderer.h"
#include "naovi/scan/field_boundary.h"
#include "naovi/scan/scanlines.h"
#include "recorder.h"
#include "sensor_keys.h"

namespace {

namespace L = naokit::log;
namespace M = naokit::modules;
using naokit::Value;

std::string tmp(const std::string& tag) { return "/tmp/naokit-modtest-" + std::to_string(::getpid()) + "-" + tag; }
std::string instance(const std::string& tag) { return "mt-" + modtest::uniq(tag); }
using modtest::eventually;
using modtest::getInt;

// A frame whose bytes depend on its index (so that a mixed-up frame is caught).
naovi::Image testFrame(int w, int h, int index) {
  naovi::Image im(w, h);
  for (std::size_t i = 0; i < im.byteSize(); ++i)
    im.data()[i] = static_cast<std::uint8_t>((i * 7 + static_cast<std::size_t>(index) * 31) & 0xff);
  return im;
}

float frand(std::uint32_t& s) {
  s = s * 1664525u + 1013904223u;
  return static_cast<float>(s >> 8) / 16777216.0f;
}

// A log with every stream type: `frames` frames of the top camera (160x120, 33 ms apart) and between
// them joint sensors and commands (3 per frame), IMU, FSR, sonar, touch, battery and two value streams.
void writeFullLog(const std::string& path, int frames, std::size_t chunkBytes = 1u << 20) {
  L::WriterOptions o;
  o.background = false;
  o.fsync = L::FsyncPolicy::Never;
  o.chunkBytes = chunkBytes;
  L::LogWriter w(path, o);
  const auto cam = w.addStream(L::StreamType::Frame, "camera/top", 0);
  std::map<L::StreamType, std::uint16_t> ids;
  for (const auto& k : M::sensorKeys()) ids[k.type] = w.addStream(k.type, k.stream);
  const auto state = w.addStream(L::StreamType::Value, "Behaviour/State");
  const auto vec = w.addStream(L::StreamType::Value, "Test/Vector");
  std::uint32_t s = 12345;
  const float nan = std::nanf("");
  for (int f = 0; f < frames; ++f) {
    const std::int64_t t = 1000000 + std::int64_t{f} * 33000;
    for (int j = 0; j < 3; ++j) {
      const std::int64_t tj = t - 30000 + j * 10000;
      L::JointSensorsRecord js;
      L::JointCommandsRecord jc;
      for (std::size_t i = 0; i < L::kLogJointCount; ++i) {
        js.position[i] = frand(s) * 4 - 2;
        js.stiffness[i] = frand(s);
        js.current[i] = frand(s);
        js.temperature[i] = 30 + frand(s) * 40;
        jc.position[i] = (i % 5 == 0) ? nan : frand(s);
        jc.stiffness[i] = frand(s);
      }
      w.write(ids[L::StreamType::JointSensors], tj, js);
      w.write(ids[L::StreamType::JointCommands], tj + 1, jc);
    }
    w.write(ids[L::StreamType::Imu], t - 2000,
            L::ImuRecord{{frand(s), frand(s), 9.81f}, {frand(s), frand(s), frand(s)}, {frand(s), frand(s), nan}});
    L::FsrRecord fsr;
    for (auto& x : fsr.weight) x = frand(s);
    w.write(ids[L::StreamType::Fsr], t - 1900, fsr);
    w.write(ids[L::StreamType::Sonar], t - 1800, L::SonarRecord{frand(s), frand(s)});
    w.write(ids[L::StreamType::Touch], t - 1700, L::TouchRecord{static_cast<std::uint32_t>(f * 37 % 16384)});
    w.write(ids[L::StreamType::Battery], t - 1600, L::BatteryRecord{frand(s), -frand(s), 40, 3});
    if (f % 2 == 0) w.write(state, t - 1000, Value("state " + std::to_string(f)));
    w.write(vec, t - 900, Value(std::vector<float>{frand(s), frand(s), static_cast<float>(f)}));
    naovi::Image im = testFrame(160, 120, f);
    naovi::ImageView v = im.view();
    v.timestamp_us = t;
    w.writeFrame(cam, v);
  }
  w.close();
}

struct StreamRecords {
  L::StreamType type;
  std::vector<std::int64_t> t;
  std::vector<std::vector<std::uint8_t>> data;
};
std::map<std::string, StreamRecords> byStream(const L::LogReader& r) {
  std::map<std::string, StreamRecords> out;
  for (const auto& rec : r.records()) {
    const auto* s = r.stream(rec.stream);
    auto& e = out[s->name];
    e.type = s->type;
    e.t.push_back(rec.timestamp_us);
    e.data.emplace_back(r.data(rec), r.data(rec) + rec.size);
  }
  return out;
}

}  // namespace

// ---- the frame blob -----------------------------------------------------------------------------

TEST(FrameBlob, RoundTripAndErrors) {
  naovi::Image im = testFrame(32, 8, 3);
  naovi::ImageView v = im.view();
  v.timestamp_us = -123456789012345;
  v.pixelAspect = 2.0f;
  v.format = naovi::PixelFormat::UYVY;
  v.camera = naovi::CameraId::Bottom;
  std::vector<std::uint8_t> blob(M::kFrameBlobHeader + im.byteSize());
  M::writeFrameHeader(blob.data(), v, 0x1122334455667788ull, 7);
  std::memcpy(blob.data() + M::kFrameBlobHeader, im.data(), im.byteSize());
  EXPECT_EQ(0, std::memcmp(blob.data(), "NKFB\x01\x00\x01\x01\x20\x00\x08\x00", 12));  // byte by byte
  M::FrameBlob b;
  std::string why;
  ASSERT_TRUE(M::parseFrameBlob(blob.data(), blob.size(), b, &why)) << why;
  EXPECT_EQ(b.image.width, 32);
  EXPECT_EQ(b.image.height, 8);
  EXPECT_EQ(b.image.format, naovi::PixelFormat::UYVY);
  EXPECT_EQ(b.image.camera, naovi::CameraId::Bottom);
  EXPECT_EQ(b.image.pixelAspect, 2.0f);
  EXPECT_EQ(b.image.timestamp_us, -123456789012345);
  EXPECT_EQ(b.sequence, 0x1122334455667788ull);
  EXPECT_EQ(b.dropped, 7u);
  EXPECT_EQ(0, std::memcmp(b.image.data, im.data(), im.byteSize()));
  EXPECT_FALSE(M::parseFrameBlob(blob.data(), blob.size() - 1, b, &why));
  EXPECT_NE(why.find("byte 36"), std::string::npos) << why;
  blob[0] = 'X';
  EXPECT_FALSE(M::parseFrameBlob(blob.data(), blob.size(), b, &why));
  EXPECT_NE(why.find("magic"), std::string::npos) << why;
  EXPECT_FALSE(M::parseFrameBlob(blob.data(), 10, b, &why));
}

TEST(SensorKeys, FloatsRoundTripBitExact) {
  std::uint32_t s = 9;
  for (const auto& k : M::sensorKeys()) {
    std::vector<float> f(k.floats);
    for (auto& x : f) x = frand(s);
    if (k.type == L::StreamType::Touch) f[0] = 12345;
    if (k.type == L::StreamType::Battery) f[3] = 77;
    if (k.type == L::StreamType::JointCommands) f[3] = std::nanf("");
    std::vector<std::uint8_t> rec;
    M::floatsToRecord(k.type, f.data(), rec);
    std::vector<float> back(k.floats);
    M::recordToFloats(k.type, rec.data(), rec.size(), back.data());
    EXPECT_EQ(0, std::memcmp(f.data(), back.data(), 4 * f.size())) << k.key;
  }
  std::vector<float> out(104);
  const std::uint8_t few[3] = {};
  EXPECT_THROW(M::recordToFloats(L::StreamType::JointSensors, few, 3, out.data()), L::LogError);
}

// ---- record, then replay: exact, through the broker -----------------------------------------------

TEST(RecordReplay, RoundTripThroughTheBrokerIsExact) {
  const std::string src = tmp("rt-src.nklog"), out = tmp("rt-out.nklog");
  const int frames = 12;
  writeFullLog(src, frames);
  const std::string inst = instance("rt");
  const std::string conf = "[broker]\ninstance = " + inst +
                           "\ncontrol_socket = false\n"
                           "[thread replay]\nperiod_ms = 1\n"
                           "[module player]\nlibrary = " PLAYER_MODULE "\nthread = replay\nparam.file = " +
                           src +
                           "\nparam.mode = fast\nparam.records_per_cycle = 1\nparam.stop_at_end = true\n"
                           "[module rec]\nlibrary = " RECORDER_MODULE "\nthread = replay\nparam.file = " +
                           out +
                           "\nparam.cameras = top\nparam.sensors = all\nparam.keys = Behaviour/State, Test/Vector\n"
                           "param.fsync = never\n";
  naokit::Broker b(naokit::parseConfig(conf, "rt.conf"), modtest::quietBroker());
  b.load();
  // The recorder reads what the player writes: ordered after it on their shared thread.
  EXPECT_EQ(b.threadOrder("replay"), (std::vector<std::string>{"player", "rec"}));
  b.start();
  ASSERT_TRUE(b.waitForStop(60.0)) << "the player did not reach the end";
  EXPECT_TRUE(b.memory().getData("Player/player/End").asBool());
  EXPECT_EQ(getInt(b.memory(), "Player/player/Published"), frames);
  b.shutdown();

  const L::LogReader a = L::LogReader::open(src);
  const L::LogReader r = L::LogReader::open(out);
  EXPECT_TRUE(r.damage().empty());
  const auto sa = byStream(a), sr = byStream(r);
  ASSERT_EQ(sa.size(), sr.size());
  for (const auto& [name, ra] : sa) {
    ASSERT_TRUE(sr.count(name)) << name;
    const auto& rb = sr.at(name);
    EXPECT_EQ(ra.type, rb.type) << name;
    ASSERT_EQ(ra.data.size(), rb.data.size()) << name;
    for (std::size_t i = 0; i < ra.data.size(); ++i) {
      EXPECT_EQ(ra.data[i], rb.data[i]) << name << " record " << i;
      // Values are re-inserted on the blackboard, which stamps them with the time of the write;
      // frames and sensors keep their recorded times.
      if (ra.type != L::StreamType::Value) {
        EXPECT_EQ(ra.t[i], rb.t[i]) << name << " record " << i;
      }
    }
  }
  std::remove(src.c_str());
  std::remove(out.c_str());
}

// ---- the recorder's bounded queue ------------------------------------------------------------------

TEST(Recorder, QueueOverflowIsCountedAndEverythingAcceptedIsWritten) {
  // The log goes into a FIFO that nobody reads until the end: the writer thread blocks in write(), the
  // queue fills, and records must be dropped and counted, never waited for.
  const std::string fifo = tmp("overflow.fifo");
  std::remove(fifo.c_str());
  ASSERT_EQ(0, ::mkfifo(fifo.c_str(), 0600));
  std::atomic<bool> drain{false};
  std::vector<std::uint8_t> bytes;
  std::thread reader([&] {
    const int fd = ::open(fifo.c_str(), O_RDONLY);
    if (fd < 0) return;
    while (!drain) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    std::uint8_t buf[65536];
    for (;;) {
      const ssize_t n = ::read(fd, buf, sizeof buf);
      if (n <= 0) break;
      bytes.insert(bytes.end(), buf, buf + n);
    }
    ::close(fd);
  });
  naokit::Memory::Options mo;
  mo.instance = instance("ovf");
  mo.capacityBytes = 4u << 20;
  auto mem = naokit::Memory::create(mo);
  M::FramePublisher pub(*mem, naovi::CameraId::Top, "camera");
  M::RecorderConfig cfg;
  cfg.file = fifo;
  cfg.cameras = {naovi::CameraId::Top};
  cfg.writer.chunkBytes = 64u << 10;
  cfg.writer.maxQueuedBytes = 128u << 10;
  cfg.writer.fsync = L::FsyncPolicy::Never;
  const int n = 100;
  std::uint64_t dropped = 0, records = 0;
  {
    M::Recorder rec(*mem, cfg);
    for (int i = 0; i < n; ++i) {
      naovi::Image im = testFrame(160, 120, i);
      naovi::ImageView v = im.view();
      v.timestamp_us = 1000 + i;
      const auto t0 = std::chrono::steady_clock::now();
      pub.publish(v, static_cast<std::uint64_t>(i), 0);
      rec.poll();
      // Never blocked by the stalled disk (generous bound for sanitizers and qemu).
      EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 0.5) << i;
    }
    const auto s = rec.stats();
    dropped = s.dropped;
    records = s.records;
    EXPECT_GT(s.dropped, 0u) << "the stalled writer's queue never filled";
    EXPECT_EQ(s.records + s.dropped, static_cast<std::uint64_t>(n));
    EXPECT_EQ(s.missed, 0u);
    drain = true;
    rec.close();
  }
  reader.join();
  std::remove(fifo.c_str());
  // What was accepted is all in the file, intact.
  const L::LogReader r = L::LogReader::fromBytes(bytes, "fifo");
  EXPECT_TRUE(r.damage().empty());
  EXPECT_EQ(r.records().size(), records);
  EXPECT_LT(records, static_cast<std::uint64_t>(n));
  (void)dropped;
}

// ---- the player: step and seek ----------------------------------------------------------------------

namespace {
struct TraceSink : M::LogPlayer::Sink {
  std::vector<std::string> events;
  void frame(const naovi::ImageView& v, std::uint64_t index) override {
    events.push_back("F" + std::to_string(index) + "@" + std::to_string(v.timestamp_us));
  }
  void sensor(const M::SensorKey& k, const float*, std::int64_t t) override {
    events.push_back(std::string("S:") + k.stream + "@" + std::to_string(t));
  }
  void value(const std::string& k, const Value&, std::int64_t t) override {
    events.push_back("V:" + k + "@" + std::to_string(t));
  }
  std::vector<std::string> take() {
    auto e = std::move(events);
    events.clear();
    return e;
  }
};

// 10 frames at 100 ms, a sonar record 5 ms and a value 1 ms before each.
std::string writeStepLog() {
  const std::string p = tmp("step.nklog");
  L::WriterOptions o;
  o.background = false;
  o.fsync = L::FsyncPolicy::Never;
  L::LogWriter w(p, o);
  const auto cam = w.addStream(L::StreamType::Frame, "camera/top", 0);
  const auto son = w.addStream(L::StreamType::Sonar, "sonar");
  const auto val = w.addStream(L::StreamType::Value, "Test/Counter");
  for (int f = 0; f < 10; ++f) {
    const std::int64_t t = 100000 * (f + 1);
    w.write(son, t - 5000, L::SonarRecord{0.1f * f, 0.2f});
    w.write(val, t - 1000, Value(f));
    naovi::Image im = testFrame(16, 4, f);
    auto v = im.view();
    v.timestamp_us = t;
    w.writeFrame(cam, v);
  }
  w.close();
  return p;
}
std::vector<std::string> frameEvents(int f) {
  const std::int64_t t = 100000 * (f + 1);
  return {"S:sonar@" + std::to_string(t - 5000), "V:Test/Counter@" + std::to_string(t - 1000),
          "F" + std::to_string(f) + "@" + std::to_string(t)};
}
std::vector<std::string> cat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}
}  // namespace

TEST(Player, SteppedSeekAndModes) {
  const std::string p = writeStepLog();
  M::LogPlayer::Options o;
  o.mode = M::LogPlayer::Mode::Stepped;
  M::LogPlayer pl(p, o);
  TraceSink sink;
  EXPECT_EQ(pl.frameCount(), 10u);
  EXPECT_EQ(pl.recordCount(), 30u);
  EXPECT_EQ(pl.run(sink, 0), 0u);  // no step: nothing
  EXPECT_TRUE(sink.take().empty());
  pl.step(1);
  EXPECT_EQ(pl.run(sink, 0), 1u);
  EXPECT_EQ(sink.take(), frameEvents(0));
  pl.step(2);
  EXPECT_EQ(pl.run(sink, 0), 2u);
  EXPECT_EQ(sink.take(), cat(frameEvents(1), frameEvents(2)));
  EXPECT_EQ(pl.position(), 3u);

  // Seek: the state recorded before frame 6 (the records of frame 5) comes first, then frame 6's step.
  pl.seekIndex(6);
  EXPECT_EQ(pl.position(), 6u);
  EXPECT_EQ(pl.run(sink, 0), 0u);
  EXPECT_EQ(sink.take(), (std::vector<std::string>{"S:sonar@595000", "V:Test/Counter@599000"}));
  pl.step(1);
  pl.run(sink, 0);
  EXPECT_EQ(sink.take(), frameEvents(6));

  pl.seekTime(800000 - 1);  // the first frame at or after: frame 7 (t = 800000)
  EXPECT_EQ(pl.position(), 7u);
  pl.seekTime(800001);
  EXPECT_EQ(pl.position(), 8u);
  pl.seekIndex(0);
  EXPECT_EQ(pl.position(), 0u);
  pl.run(sink, 0);
  EXPECT_TRUE(sink.take().empty());  // nothing recorded before the first record

  // Fast: frames_per_cycle frames per run.
  pl.setMode(M::LogPlayer::Mode::Fast);
  pl.seekIndex(0);
  EXPECT_EQ(pl.run(sink, 0), 1u);
  EXPECT_EQ(sink.take(), frameEvents(0));

  // Recorded speed (x2), against the wall time given to run().
  pl.setMode(M::LogPlayer::Mode::Recorded, 2.0);
  pl.seekIndex(3);  // restores frame 2's records
  sink.take();
  pl.run(sink, 5000000);  // the clock starts at frame 3's first record (t = 395000): it is due now
  EXPECT_EQ(sink.take(), (std::vector<std::string>{"S:sonar@295000", "V:Test/Counter@299000", "S:sonar@395000"}));
  pl.run(sink, 5000000 + 1999);  // the value is 4 ms later in the recording: 2 ms at speed 2
  EXPECT_TRUE(sink.take().empty());
  pl.run(sink, 5000000 + 2500);  // value at 2 ms, frame at 2.5 ms
  EXPECT_EQ(sink.take(), (std::vector<std::string>{"V:Test/Counter@399000", "F3@400000"}));
  pl.run(sink, 5000000 + 1000000);  // much later: everything up to the end
  EXPECT_EQ(sink.take().size(), 18u);
  EXPECT_TRUE(pl.ended());
  EXPECT_EQ(pl.position(), 10u);
  EXPECT_THROW(M::LogPlayer(tmp("does-not-exist"), o), std::runtime_error);
  std::remove(p.c_str());
}

TEST(Player, StepAndSeekThroughTheBroker) {
  const std::string p = writeStepLog();
  const std::string conf = "[broker]\ninstance = " + instance("step") +
                           "\ncontrol_socket = false\n[thread replay]\nperiod_ms = 2\n"
                           "[module player]\nlibrary = " PLAYER_MODULE "\nthread = replay\nparam.file = " +
                           p + "\nparam.mode = stepped\n";
  naokit::Broker b(naokit::parseConfig(conf, "step.conf"), modtest::quietBroker());
  b.load();
  b.start();
  auto& m = b.memory();
  auto frameSeq = [&]() -> long {
    auto i = m.info("Camera/Top/Image");
    if (!i || i->sequence == 0) return -1;
    const auto blob = m.getData("Camera/Top/Image").asBinary().bytes;
    M::FrameBlob fb;
    if (!M::parseFrameBlob(blob.data(), blob.size(), fb, nullptr)) return -2;
    return static_cast<long>(fb.sequence);
  };
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(getInt(m, "Player/player/Published"), 0);  // stepped: nothing without a step
  b.call("player", "step", {Value(1)});
  ASSERT_TRUE(eventually([&] { return getInt(m, "Player/player/Published") == 1; }));
  EXPECT_EQ(frameSeq(), 0);
  EXPECT_EQ(m.getData("Test/Counter").asInt(), 0);
  EXPECT_EQ(getInt(m, "Camera/Top/Width"), 16);
  b.call("player", "seekIndex", {Value(5)});
  EXPECT_EQ(b.call("player", "position", {}).asInt(), 5);
  b.call("player", "step", {Value(1)});
  ASSERT_TRUE(eventually([&] { return getInt(m, "Player/player/Published") == 2; }));
  EXPECT_EQ(frameSeq(), 5);
  EXPECT_EQ(m.getData("Test/Counter").asInt(), 5);
  // The sonar key carries the recorded time of its record.
  EXPECT_EQ(m.info("Sensors/Sonar")->timestamp_us, 600000 - 5000);
  b.call("player", "seekTime", {Value(0.7)});  // 0.7 s after the first record (95 ms): frame 7 at 800 ms
  EXPECT_EQ(b.call("player", "position", {}).asInt(), 7);
  EXPECT_THROW(b.call("player", "setMode", {Value("sideways"), Value(1.0)}), naokit::CallError);
  b.shutdown();
  std::remove(p.c_str());
}

// ---- the player on a cut log ------------------------------------------------------------------------

TEST(Player, CutLogDeliversEverythingBeforeTheDamage) {
  const std::string whole = tmp("whole.nklog"), cut = tmp("cut.nklog");
  writeFullLog(whole, 20, 16u << 10);  // small chunks: a frame (38 KB) seals one
  std::vector<std::uint8_t> bytes;
  {
    std::ifstream f(whole, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  }
  const L::LogReader full = L::LogReader::open(whole);
  ASSERT_GT(full.chunkCount(), 10u);
  // Cut 100 bytes before the end: inside the last chunk.
  const std::size_t cutAt = bytes.size() - 100;
  {
    std::ofstream f(cut, std::ios::binary);
    f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(cutAt));
  }
  const std::uint32_t lastChunk = full.records().back().chunk;
  std::size_t expectFrames = 0;
  std::int64_t lastJoints = 0;
  for (const auto& r : full.records()) {
    if (r.chunk >= lastChunk) continue;
    const auto* s = full.stream(r.stream);
    if (s->type == L::StreamType::Frame) ++expectFrames;
    if (s->type == L::StreamType::JointSensors) lastJoints = r.timestamp_us;
  }
  ASSERT_GT(expectFrames, 10u);

  const std::string conf = "[broker]\ninstance = " + instance("cut") +
                           "\ncontrol_socket = false\n[thread replay]\nperiod_ms = 1\n"
                           "[module player]\nlibrary = " PLAYER_MODULE "\nthread = replay\nparam.file = " +
                           cut + "\nparam.mode = fast\nparam.frames_per_cycle = 4\nparam.stop_at_end = true\n";
  naokit::Broker b(naokit::parseConfig(conf, "cut.conf"), modtest::quietBroker());
  b.load();
  b.start();
  ASSERT_TRUE(b.waitForStop(60.0));
  auto& m = b.memory();
  EXPECT_EQ(getInt(m, "Camera/Top/Frames"), static_cast<int>(expectFrames));
  EXPECT_EQ(m.info("Sensors/Joints")->timestamp_us, lastJoints);
  const std::string issues = m.getData("Player/player/Issues").asString();
  EXPECT_NE(issues.find(cut), std::string::npos) << issues;
  EXPECT_NE(issues.find("byte"), std::string::npos) << issues;
  b.shutdown();
  std::remove(whole.c_str());
  std::remove(cut.c_str());
}

// ---- the NaoVi module on rendered frames equals the library ----------------------------------------

TEST(NaoViModule, OutputOnRenderedFramesEqualsTheLibrary) {
  namespace geo = naovi::geometry;
  namespace scan = naovi::scan;
  // A LUT made from the renderer's own class colours (boxes around them), so that the frames have a
  // field to find; the module loads it from the file, the test uses the same table directly.
  const std::string lutPath = tmp("render.lut");
  {
    naovi::color::BitLut made;
    for (int c = 1; c <= 7; ++c) {
      const auto k = naovi::render::classColour(static_cast<naovi::render::Class>(c));
      auto lo = [](int x, int d) { return x - d < 0 ? 0 : x - d; };
      auto hi = [](int x, int d) { return x + d > 255 ? 255 : x + d; };
      made.setBox(c, lo(k.y, 40), hi(k.y, 40), lo(k.u, 12), hi(k.u, 12), lo(k.v, 12), hi(k.v, 12));
    }
    naovi::color::saveLut(made, lutPath, "modules_test: boxes around naovi::render::classColour");
  }
  const geo::CameraModel camera(geo::Intrinsics::naoV3(320, 240), geo::cameraPose({0, 0, 0.5}, 0, 0.25, 0));
  const int n = 6;
  std::vector<naovi::Image> images(n);
  std::vector<naovi::render::Truth> truths(n);
  const std::string logPath = tmp("render.nklog");
  {
    L::WriterOptions o;
    o.background = false;
    o.fsync = L::FsyncPolicy::Never;
    L::LogWriter w(logPath, o);
    const auto cam = w.addStream(L::StreamType::Frame, "camera/top", 0);
    for (int i = 0; i < n; ++i) {
      naovi::render::Scene scene;
      scene.observer = Eigen::Vector3d(-1.5 + 0.5 * i, 0.3 * (i % 3) - 0.3, 0.2 * i - 0.5);
      scene.ball = Eigen::Vector2d(scene.observer.x() + 1.0, scene.observer.y());
      naovi::render::renderScene(scene, camera, images[i], truths[i]);
      images[i].timestamp_us = 1000000 + 33333 * i;
      w.writeFrame(cam, images[i].view());
    }
    w.close();
  }
  const std::string conf = "[broker]\ninstance = " + instance("naovi") +
                           "\ncontrol_socket = false\n[thread replay]\nperiod_ms = 2\n"
                           "[thread vision]\nevent = Camera/NewFrame\n"
                           "[module player]\nlibrary = " PLAYER_MODULE "\nthread = replay\nparam.file = " +
                           logPath +
                           "\nparam.mode = stepped\n"
                           "[module naovi]\nlibrary = " NAOVI_MODULE "\nthread = vision\nparam.lut = " +
                           lutPath +
                           "\nparam.camera = top\nparam.pose_source = fixed\nparam.camera_height = 0.5\n"
                           "param.camera_pitch = 0.25\n";
  naokit::Broker b(naokit::parseConfig(conf, "naovi.conf"), modtest::quietBroker());
  b.load();
  b.start();
  auto& m = b.memory();

  const naovi::color::BitLut lut = naovi::color::loadBitLut(lutPath);
  scan::FieldBoundaryConfig cfg;
  cfg.greenClass = static_cast<scan::ClassIndex>(lut.findClass("green"));
  const auto cls = scan::lutClassifier(lut);
  scan::ScanlineSegmenter seg(320, 240);
  int found = 0, balls = 0;
  for (int i = 0; i < n; ++i) {
    b.call("player", "step", {Value(1)});
    ASSERT_TRUE(eventually([&] { return getInt(m, "NaoVi/Top/Frames") == i + 1; })) << "frame " << i;
    EXPECT_EQ(getInt(m, "NaoVi/Top/FrameSequence"), i);
    // The library, called directly on the same frame.
    const naovi::ImageView v = images[i].view();
    const geo::Horizon h = camera.horizon();
    const scan::FieldBoundary fb = scan::findFieldBoundary(v, camera, cls, cfg);
    seg.segment(v, fb, cls);
    seg.makeBlobs(cfg.greenClass);
    const auto hz = m.getData("NaoVi/Top/Horizon").asFloatVector();
    ASSERT_EQ(hz.size(), 3u);
    EXPECT_EQ(hz[0], static_cast<float>(h.kase));
    EXPECT_EQ(hz[1], static_cast<float>(h.line.vLeft));
    EXPECT_EQ(hz[2], static_cast<float>(h.line.vRight));
    // And the truth of the renderer (independent of CameraModel::horizon): within 2 px.
    if (truths[i].horizonCase == geo::Horizon::Case::InsideImage) {
      EXPECT_NEAR(hz[1], truths[i].horizonLeft, 2.0);
      EXPECT_NEAR(hz[2], truths[i].horizonRight, 2.0);
    }
    const auto bv = m.getData("NaoVi/Top/FieldBoundary").asFloatVector();
    ASSERT_EQ(bv.size(), 36u);
    EXPECT_EQ(bv[0], static_cast<float>(fb.status));
    EXPECT_EQ(bv[1], static_cast<float>(fb.found));
    EXPECT_EQ(bv[2], static_cast<float>(fb.ransac.vLeft));
    EXPECT_EQ(bv[3], static_cast<float>(fb.ransac.vRight));
    for (int k = 0; k < fb.scanlines; ++k) {
      EXPECT_EQ(bv[4 + 2 * k], static_cast<float>(fb.u[k]));
      EXPECT_EQ(bv[5 + 2 * k], static_cast<float>(fb.v[k]));
    }
    EXPECT_EQ(getInt(m, "NaoVi/Top/Runs"), seg.runCount());
    EXPECT_EQ(getInt(m, "NaoVi/Top/Blobs"), seg.blobCount());
    EXPECT_EQ(getInt(m, "NaoVi/Top/Samples"), static_cast<int>(seg.samples()));
    EXPECT_GT(seg.runCount(), 0);
    if (fb.status == scan::FieldBoundary::Status::Found) ++found;
    // The detection pipeline's percepts of this frame (JSON) and the ball key.
    const std::string json = m.getData("NaoVi/Top/Percepts").asString();
    const auto pj = naovi::detect::parseJson(json, "NaoVi/Top/Percepts");
    EXPECT_EQ(pj.num("index"), i) << json;
    if (m.getData("NaoVi/Top/Ball").asFloatVector()[0] == 1.0f) ++balls;
    // Every key of this frame carries the frame's capture time, not the time it was written.
    for (const char* k : {"Horizon", "FieldBoundary", "Runs", "Blobs", "Samples", "FrameTimestampMs", "TimeUs",
                          "Skipped", "FrameSequence", "Frames", "Percepts", "Ball", "DetectUs"})
      EXPECT_EQ(m.info(std::string("NaoVi/Top/") + k)->timestamp_us, images[i].timestamp_us) << k << ", frame " << i;
  }
  EXPECT_EQ(m.info("NaoVi/Top/DetectError")->sequence, 0u) << m.getData("NaoVi/Top/DetectError").asString();
  EXPECT_GT(balls, 0) << "the pipeline saw the rendered ball (1 m ahead) in no frame";
  EXPECT_EQ(m.getData("NaoVi/Top/PoseSource").asString(), "fixed");
  EXPECT_EQ(getInt(m, "NaoVi/Top/Skipped"), 0);
  EXPECT_GT(found, n / 2) << "the default LUT found the field in too few rendered frames";
  b.shutdown();
  std::remove(logPath.c_str());
  std::remove(lutPath.c_str());
}

// A robot view model (param.robot_views) is loaded at init; a file that is not one stops the start
// with the file's own error.
TEST(NaoViModule, RobotViewModelIsLoadedOrItsErrorNamed) {
  const std::string lutPath = std::string(NAOKIT_SOURCE_DIR) + "/data/luts/field2009.lut";
  const std::string good = tmp("views-good.txt"), bad = tmp("views-bad.txt");
  {
    std::vector<naovi::detect::RobotFeatures> f(6);
    std::vector<naovi::detect::RobotPercept::View> l;
    for (int i = 0; i < 6; ++i) {
      f[i].aspect = 0.5 + 0.5 * (i % 3);
      l.push_back(static_cast<naovi::detect::RobotPercept::View>(1 + i % 3));
    }
    naovi::detect::RobotViewClassifier c;
    c.train(f, l, 3);
    c.save(good);
    std::ofstream(bad) << "naokit-robot-views 1\nfeatures 8\nmean 1 2 3\n";
  }
  auto conf = [&](const std::string& views, const char* tag) {
    return "[broker]\ninstance = " + instance(tag) + "\ncontrol_socket = false\n[thread vision]\nperiod_ms = 50\n" +
           "[module naovi]\nlibrary = " NAOVI_MODULE "\nthread = vision\nparam.lut = " + lutPath +
           "\nparam.robot_views = " + views + "\n";
  };
  {
    naokit::Broker b(naokit::parseConfig(conf(good, "vg"), "vg.conf"), modtest::quietBroker());
    b.load();
    EXPECT_NO_THROW(b.start());
    b.shutdown();
  }
  {
    naokit::Broker b(naokit::parseConfig(conf(bad, "vb"), "vb.conf"), modtest::quietBroker());
    b.load();
    try {
      b.start();
      ADD_FAILURE() << "a bad view model did not stop the start";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find("param.robot_views: " + bad + " line 3: mean"), std::string::npos)
          << e.what();
    }
    b.shutdown();
  }
  std::remove(good.c_str());
  std::remove(bad.c_str());
}

// ---- the camera module on a replayed recording drives an event-driven vision thread ----------------

TEST(CameraModule, ReplayPublishesFramesAndRaisesNewFrame) {
  const std::string logPath = tmp("cam.nklog");
  writeFullLog(logPath, 8);
  const std::string lutPath = std::string(NAOKIT_SOURCE_DIR) + "/data/luts/field2009.lut";
  const std::string conf = "[broker]\ninstance = " + instance("cam") +
                           "\ncontrol_socket = false\n[thread camera]\nperiod_ms = 2\n"
                           "[thread vision]\nevent = Camera/NewFrame\n"
                           "[module camera]\nlibrary = " CAMERA_MODULE "\nthread = camera\nparam.source = " +
                           logPath +
                           "\nparam.mode = stepped\nparam.camera = top\n"
                           "[module naovi]\nlibrary = " NAOVI_MODULE "\nthread = vision\nparam.lut = " +
                           lutPath + "\nparam.camera = top\nparam.pose_source = fixed\n";
  naokit::Broker b(naokit::parseConfig(conf, "cam.conf"), modtest::quietBroker());
  b.load();
  b.start();
  auto& m = b.memory();
  for (int i = 0; i < 8; ++i) {
    b.call("camera", "step", {Value(1)});
    ASSERT_TRUE(eventually([&] { return getInt(m, "NaoVi/Top/Frames") == i + 1; })) << i;
    EXPECT_EQ(getInt(m, "Camera/Top/Frames"), i + 1);
    EXPECT_EQ(getInt(m, "NaoVi/Top/FrameSequence"), i);
    const auto blob = m.getData("Camera/Top/Image").asBinary().bytes;
    M::FrameBlob fb;
    ASSERT_TRUE(M::parseFrameBlob(blob.data(), blob.size(), fb, nullptr));
    const naovi::Image want = testFrame(160, 120, i);
    ASSERT_EQ(fb.image.width, 160);
    EXPECT_EQ(0, std::memcmp(fb.image.data, want.data(), want.byteSize())) << "frame " << i;
    EXPECT_EQ(fb.image.timestamp_us, 1000000 + std::int64_t{i} * 33000);
  }
  EXPECT_EQ(m.getData("Camera/Top/Format").asString(), naovi::toString(naovi::PixelFormat::YUYV));
  EXPECT_EQ(b.call("camera", "position", {}).asInt(), 8);
  b.shutdown();
  std::remove(logPath.c_str());
}

// ---- the B-Human 2009 log, replayed directly, through NaoVi with its recorded camera matrices -------

TEST(NaoViModule, BHuman2009LogWithRecordedCameraMatrices) {
  const char* dir = std::getenv("NAOKIT_DATA_DIR");
  const std::string log = std::string(dir ? dir : "../shared/data") + "/bhuman2009/logfile.log";
  ASSERT_TRUE(std::ifstream(log).good()) << "the recorded data is missing: " << log
                                         << " (set NAOKIT_DATA_DIR to the folder of ../shared/data)";
  const std::string lutPath = std::string(NAOKIT_SOURCE_DIR) + "/data/luts/field2009.lut";
  const std::string conf = "[broker]\ninstance = " + instance("bh") +
                           "\ncontrol_socket = false\n[thread replay]\nperiod_ms = 2\n"
                           "[thread vision]\nevent = Camera/NewFrame\n"
                           "[module player]\nlibrary = " PLAYER_MODULE "\nthread = replay\nparam.file = " +
                           log +
                           "\nparam.mode = stepped\n"
                           "[module naovi]\nlibrary = " NAOVI_MODULE "\nthread = vision\nparam.lut = " +
                           lutPath + "\nparam.camera = bottom\n";
  naokit::Broker b(naokit::parseConfig(conf, "bh.conf"), modtest::quietBroker());
  b.load();
  b.start();
  auto& m = b.memory();
  ASSERT_EQ(getInt(m, "Player/player/Frames"), 160);
  // Every 8th frame (all 160 natively takes a few seconds under qemu's JPEG decoding).
#if defined(__i386__)
  const int every = 16;
#else
  const int every = 4;
#endif
  int processed = 0, inside = 0, found = 0, matrix = 0;
  for (int i = 0; i < 160; i += every) {
    b.call("player", "seekIndex", {Value(i)});
    b.call("player", "step", {Value(1)});
    ++processed;
    ASSERT_TRUE(eventually([&] { return getInt(m, "NaoVi/Bottom/FrameSequence") == i; })) << i;
    ASSERT_TRUE(eventually([&] { return getInt(m, "NaoVi/Bottom/Frames") == processed; })) << i;
    const auto hz = m.getData("NaoVi/Bottom/Horizon").asFloatVector();
    if (hz[0] == static_cast<float>(naovi::geometry::Horizon::Case::InsideImage)) ++inside;
    if (m.getData("NaoVi/Bottom/FieldBoundary").asFloatVector()[0] == 0.0f) ++found;
    // 138 of the 160 recorded matrices are flagged valid; the others fall back to the fixed pose.
    if (m.getData("NaoVi/Bottom/PoseSource").asString() == "matrix") ++matrix;
  }
  EXPECT_GT(matrix, processed * 3 / 4) << matrix << " of " << processed;
  EXPECT_EQ(getInt(m, "Camera/Bottom/Width"), 640);
  EXPECT_EQ(m.getData("Camera/Bottom/PixelAspect").asFloat(), 2.0f);
  // The bottom camera looks down at the field: a field boundary in most frames.
  EXPECT_GT(found, processed / 2) << "found " << found << " of " << processed << ", horizon inside " << inside;
  b.shutdown();
}
