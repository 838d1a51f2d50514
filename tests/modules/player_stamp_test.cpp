// The player module stamps every key it writes with the recorded time: frames (blob header and the key's
// blackboard stamp), each sensor and joint-command key, recorded value keys of every value type, the
// camera metadata keys, and the B-Human 2009 log's camera matrices. Played stepped through a broker.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <thread>

#include "frame_blob.h"
#include "module_test_util.h"
#include "naokit/broker/broker.h"
#include "naokit/broker/config.h"
#include "naokit/log/writer.h"
#include "naokit/memory/memory.h"
#include "sensor_keys.h"

namespace {

namespace L = naokit::log;
namespace M = naokit::modules;
using naokit::Value;

using modtest::eventually;
using modtest::getInt;
using modtest::uniq;

constexpr int kFrames = 5;
// Irregular times, far from the monotonic clock of the run (a write-time stamp cannot match them).
std::int64_t frameTime(int f) { return 2'000'000 + std::int64_t{f} * 40'017 + std::int64_t{f} * f * 13; }

// Every stream type before each frame, at its own offset; "Test/Every2" only before even frames. Returns
// the expected stamp of each key after frame f: expected[f][key].
std::vector<std::map<std::string, std::int64_t>> writeLog(const std::string& path) {
  L::WriterOptions o;
  o.background = false;
  o.fsync = L::FsyncPolicy::Never;
  L::LogWriter w(path, o);
  const auto cam = w.addStream(L::StreamType::Frame, "camera/top", 0);
  std::map<L::StreamType, std::uint16_t> ids;
  for (const auto& k : M::sensorKeys()) ids[k.type] = w.addStream(k.type, k.stream);
  const auto str = w.addStream(L::StreamType::Value, "Test/String");
  const auto vec = w.addStream(L::StreamType::Value, "Test/Vector");
  const auto num = w.addStream(L::StreamType::Value, "Test/Int");
  const auto flt = w.addStream(L::StreamType::Value, "Test/Float");
  const auto every2 = w.addStream(L::StreamType::Value, "Test/Every2");
  std::vector<std::map<std::string, std::int64_t>> expected;
  std::map<std::string, std::int64_t> now;
  for (int f = 0; f < kFrames; ++f) {
    const std::int64_t t = frameTime(f);
    auto stamp = [&](const char* key, std::int64_t at) { now[key] = at; };
    L::JointSensorsRecord js;
    js.position[0] = 0.1f * f;
    w.write(ids[L::StreamType::JointSensors], t - 9001, js);
    stamp("Sensors/Joints", t - 9001);
    L::JointCommandsRecord jc;
    jc.position[1] = 0.2f * f;
    w.write(ids[L::StreamType::JointCommands], t - 8002, jc);
    stamp("Actuators/Joints", t - 8002);
    w.write(ids[L::StreamType::Imu], t - 7003, L::ImuRecord{{0, 0, 9.81f}, {0, 0, 0.01f * f}, {0, 0, 0}});
    stamp("Sensors/Imu", t - 7003);
    L::FsrRecord fsr;
    fsr.weight[2] = 0.3f * f;
    w.write(ids[L::StreamType::Fsr], t - 6004, fsr);
    stamp("Sensors/Fsr", t - 6004);
    w.write(ids[L::StreamType::Sonar], t - 5005, L::SonarRecord{0.5f, 0.1f * f});
    stamp("Sensors/Sonar", t - 5005);
    w.write(ids[L::StreamType::Touch], t - 4006, L::TouchRecord{static_cast<std::uint32_t>(f)});
    stamp("Sensors/Touch", t - 4006);
    w.write(ids[L::StreamType::Battery], t - 3007, L::BatteryRecord{0.9f, -1.0f, 40.0f, 3});
    stamp("Sensors/Battery", t - 3007);
    w.write(str, t - 2008, Value("state " + std::to_string(f)));
    stamp("Test/String", t - 2008);
    w.write(vec, t - 1509, Value(std::vector<float>{1.0f, static_cast<float>(f)}));
    stamp("Test/Vector", t - 1509);
    w.write(num, t - 1010, Value(f));
    stamp("Test/Int", t - 1010);
    w.write(flt, t - 511, Value(0.25f * static_cast<float>(f)));
    stamp("Test/Float", t - 511);
    if (f % 2 == 0) {
      w.write(every2, t - 12, Value(f % 4 == 0));
      stamp("Test/Every2", t - 12);
    }
    naovi::Image im(32, 8);
    for (std::size_t i = 0; i < im.byteSize(); ++i) im.data()[i] = static_cast<std::uint8_t>(i + 7 * f);
    naovi::ImageView v = im.view();
    v.timestamp_us = t;
    w.writeFrame(cam, v);
    for (const char* k : {"Camera/Top/Image", "Camera/Top/Frames", "Camera/Top/Dropped"}) stamp(k, t);
    expected.push_back(now);
  }
  w.close();
  return expected;
}

}  // namespace

TEST(PlayerStamps, EveryKeyCarriesItsRecordedTime) {
  const std::string path = "/tmp/naokit-playerstamp-" + uniq("log") + ".nklog";
  const auto expected = writeLog(path);
  const std::string conf = "[broker]\ninstance = ps-" + uniq("b") +
                           "\ncontrol_socket = false\n[thread replay]\nperiod_ms = 2\n"
                           "[module player]\nlibrary = " PLAYER_MODULE "\nthread = replay\nparam.file = " +
                           path + "\nparam.mode = stepped\n";
  naokit::Broker b(naokit::parseConfig(conf, "ps.conf"), modtest::quietBroker());
  b.load();
  b.start();
  auto& m = b.memory();
  for (int f = 0; f < kFrames; ++f) {
    b.call("player", "step", {Value(1)});
    ASSERT_TRUE(eventually([&] { return getInt(m, "Player/player/Published") == f + 1; })) << f;
    ASSERT_EQ(expected[static_cast<std::size_t>(f)].size(), 15u);  // 7 sensor, 5 value and 3 camera keys
    for (const auto& [key, t] : expected[static_cast<std::size_t>(f)]) {
      const auto info = m.info(key);
      ASSERT_TRUE(info) << key;
      EXPECT_EQ(info->timestamp_us, t) << key << " after frame " << f;
    }
    naokit::HeldBinary h = m.binaryReader("Camera/Top/Image").hold();
    ASSERT_TRUE(h);
    EXPECT_EQ(h.stamp().timestamp_us, frameTime(f));
    M::FrameBlob fb;
    ASSERT_TRUE(M::parseFrameBlob(h.data(), h.size(), fb, nullptr));
    EXPECT_EQ(fb.image.timestamp_us, frameTime(f));
    EXPECT_EQ(fb.image.data[1], static_cast<std::uint8_t>(1 + 7 * f));
  }
  // The values themselves are the recorded ones.
  EXPECT_EQ(m.getData("Test/String").asString(), "state 4");
  EXPECT_EQ(m.getData("Test/Int").asInt(), 4);
  EXPECT_TRUE(m.getData("Test/Every2").asBool());
  b.shutdown();
  std::remove(path.c_str());
}

TEST(PlayerStamps, BHuman2009CameraMatricesCarryTheirFramesTime) {
  const char* dir = std::getenv("NAOKIT_DATA_DIR");
  const std::string log = std::string(dir ? dir : "../shared/data") + "/bhuman2009/logfile.log";
  ASSERT_TRUE(std::ifstream(log).good()) << "the recorded data is missing: " << log
                                         << " (set NAOKIT_DATA_DIR to the folder of ../shared/data)";
  const std::string conf = "[broker]\ninstance = psb-" + uniq("b") +
                           "\ncontrol_socket = false\n[thread replay]\nperiod_ms = 2\n"
                           "[module player]\nlibrary = " PLAYER_MODULE "\nthread = replay\nparam.file = " +
                           log + "\nparam.mode = stepped\n";
  naokit::Broker b(naokit::parseConfig(conf, "psb.conf"), modtest::quietBroker());
  b.load();
  b.start();
  auto& m = b.memory();
  std::int64_t last = 0;
  for (int f = 0; f < 3; ++f) {
    b.call("player", "step", {Value(1)});
    ASSERT_TRUE(eventually([&] { return getInt(m, "Player/player/Published") == f + 1; })) << f;
    const std::string key = m.info("Camera/Top/Image") ? "Camera/Top/Image" : "Camera/Bottom/Image";
    naokit::HeldBinary h = m.binaryReader(key).hold();
    M::FrameBlob fb;
    ASSERT_TRUE(M::parseFrameBlob(h.data(), h.size(), fb, nullptr));
    EXPECT_EQ(h.stamp().timestamp_us, fb.image.timestamp_us);
    EXPECT_GT(fb.image.timestamp_us, last) << "frame " << f;
    last = fb.image.timestamp_us;
    const auto info = m.info("bhuman2009/CameraMatrix");
    ASSERT_TRUE(info);
    EXPECT_EQ(info->timestamp_us, fb.image.timestamp_us) << "frame " << f;
  }
  b.shutdown();
}
