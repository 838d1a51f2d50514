// The LoLA client against a LoLA peer run by the test (fake_lola.h): joint order mapping, every key,
// one answer per packet, and the failures: no socket, disconnects, stalls, garbage, malformed maps.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <thread>

#include "fake_lola.h"
#include "naomo/dcm/lola.h"

using namespace naomo;
using namespace naomo::dcm;

namespace {
std::string socketPath(const char* tag) { return "/tmp/naokit-lola-" + std::to_string(::getpid()) + "-" + tag; }
// Sends one packet, runs one client cycle, and takes the answer.
CycleStatus exchange(fakelola::Server& srv, LolaClient& c, SensorFrame& s,
                     std::map<std::string, std::vector<float>>& ans,
                     const fakelola::SensorPacket& p = fakelola::defaultPacket()) {
  srv.sendPacket(p);
  CycleStatus st = c.cycle(s, 2000);
  if (st == CycleStatus::Ok) {
    EXPECT_TRUE(srv.receive(ans));
  }
  return st;
}
struct Connected {
  fakelola::Server srv;
  LolaClient client;
  explicit Connected(const char* tag) : srv(socketPath(tag)), client(LolaOptions{srv.path(), {0, 0, 0}, true, true}) {}
  // The client connects inside its first cycle(); connect() on a listening Unix socket succeeds
  // before accept(), so send the first packet after accepting.
  void first(SensorFrame& s, std::map<std::string, std::vector<float>>& ans) {
    std::thread t([this] {
      ASSERT_TRUE(srv.accept());
      srv.sendPacket();
    });
    EXPECT_EQ(client.cycle(s, 2000), CycleStatus::Ok) << client.lastError();
    t.join();
    EXPECT_TRUE(srv.receive(ans));
  }
};
}  // namespace

TEST(DcmLola, JointOrderIsMappedBothWaysAndEveryKeyIsRead) {
  Connected k("map");
  SensorFrame s;
  std::map<std::string, std::vector<float>> ans;
  k.first(s, ans);
  // LoLA index i carries 0.01 * (i + 1).
  for (std::size_t i = 0; i < kLolaJointCount; ++i)
    EXPECT_FLOAT_EQ(s.position[index(kLolaJoints[i])], 0.01f * static_cast<float>(i + 1)) << i;
  EXPECT_FLOAT_EQ(s.position[index(Joint::LHand)], 0.24f);  // LoLA index 23
  EXPECT_FLOAT_EQ(s.position[index(Joint::RShoulderPitch)], 0.19f);
  EXPECT_FLOAT_EQ(s.position[index(Joint::RHipYawPitch)], s.position[index(Joint::LHipYawPitch)]);
  EXPECT_FLOAT_EQ(s.temperature[index(Joint::RHand)], 54.0f);
  EXPECT_FLOAT_EQ(s.accelerometer[2], -9.7f);
  EXPECT_FLOAT_EQ(s.angles[1], -0.06f);
  EXPECT_FLOAT_EQ(s.gyroscope[2], 0.03f);
  EXPECT_FLOAT_EQ(s.fsr[7], 0.8f);
  EXPECT_FLOAT_EQ(s.sonarRight, 1.6f);
  EXPECT_EQ(s.touch, bit(Touch::ChestButton) | bit(Touch::RFootLeft));
  EXPECT_FLOAT_EQ(s.batteryCharge, 0.87f);
  EXPECT_FLOAT_EQ(s.batteryCurrent, -1.2f);
  EXPECT_EQ(s.batteryStatus, 3u);
  EXPECT_FLOAT_EQ(s.batteryTemperature, 41.0f);
  EXPECT_EQ(k.client.robotConfig()[0], "P0000074A05S94700000");
  // The first answer holds the robot where it is (no jump): the measured positions, LoLA order.
  ASSERT_EQ(ans["Position"].size(), 25u);
  for (std::size_t i = 0; i < kLolaJointCount; ++i)
    EXPECT_FLOAT_EQ(ans["Position"][i], 0.01f * static_cast<float>(i + 1));
  EXPECT_EQ(ans["Chest"].size(), 3u);
  EXPECT_EQ(ans["LEar"].size(), 10u);
  EXPECT_EQ(ans["REye"].size(), 24u);
  EXPECT_EQ(ans["Skull"].size(), 12u);
  EXPECT_EQ(ans["LFoot"].size(), 3u);
  EXPECT_EQ(ans["Sonar"], (std::vector<float>{1, 1}));
  // Commands in Aldebaran order come out in LoLA order.
  JointVector q;
  for (std::size_t j = 0; j < kJointCount; ++j) q[j] = -0.1f * static_cast<float>(j);
  JointVector stiff;
  stiff.fill(0.75f);
  k.client.setPositions(q, k.client.getTime(-100), UpdateMode::ClearAll);  // already due
  k.client.setStiffness(stiff, k.client.getTime(-100), UpdateMode::ClearAll);
  ASSERT_EQ(exchange(k.srv, k.client, s, ans), CycleStatus::Ok) << k.client.lastError();
  for (std::size_t i = 0; i < kLolaJointCount; ++i)
    EXPECT_FLOAT_EQ(ans["Position"][i], q[index(kLolaJoints[i])]) << "LoLA joint " << i;
  EXPECT_FLOAT_EQ(ans["Position"][13], -1.5f);  // RHipRoll is Aldebaran index 15
  EXPECT_FLOAT_EQ(ans["Stiffness"][24], 0.75f);
  // Every number of both answers was a float32 (25 + 25 + 3 + 10 + 10 + 24 + 24 + 3 + 3 + 12 each), even 0.
  EXPECT_EQ(k.srv.float32s(), 2 * 139);
}

TEST(DcmLola, OneActuatorPacketPerSensorPacketAndInterpolationOnTheClientClock) {
  Connected k("rate");
  SensorFrame s;
  std::map<std::string, std::vector<float>> ans;
  k.first(s, ans);
  // A command 1 s ahead: each answer moves a little toward it, monotonically.
  const TimedCommand c{k.client.getTime(1000), 1.0f};
  k.client.setCommands(Joint::HeadYaw, Actuator::Position, UpdateMode::ClearAll, &c, 1);
  float prev = ans["Position"][0];
  for (int i = 0; i < 5; ++i) {
    ASSERT_EQ(exchange(k.srv, k.client, s, ans), CycleStatus::Ok) << k.client.lastError();
    EXPECT_GE(ans["Position"][0], prev);
    EXPECT_LT(ans["Position"][0], 1.0f);
    prev = ans["Position"][0];
  }
  EXPECT_EQ(k.srv.answers(), 6);
  EXPECT_EQ(k.client.packets(), 6u);
}

TEST(DcmLola, LatePacketsAreDrainedToTheNewestAndAnsweredOnce) {
  Connected k("late");
  SensorFrame s;
  std::map<std::string, std::vector<float>> ans;
  k.first(s, ans);
  fakelola::SensorPacket p = fakelola::defaultPacket();
  k.srv.sendPacket(p);
  p.arrays["Sonar"] = {0.3f, 0.3f};
  k.srv.sendPacket(p);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));  // both arrive before the cycle
  ASSERT_EQ(k.client.cycle(s, 2000), CycleStatus::Ok);
  EXPECT_FLOAT_EQ(s.sonarLeft, 0.3f);
  EXPECT_EQ(k.client.skippedPackets(), 1u);
  EXPECT_TRUE(k.srv.receive(ans));
  EXPECT_FALSE(k.srv.receive(ans, 50));  // only one answer
}

TEST(DcmLola, NoSocketIsReportedWithItsPath) {
  LolaClient c(LolaOptions{"/tmp/naokit-no-such-lola-socket", {0, 0, 0}, true, true});
  SensorFrame s;
  EXPECT_EQ(c.cycle(s, 10), CycleStatus::Disconnected);
  EXPECT_NE(c.lastError().find("/tmp/naokit-no-such-lola-socket"), std::string::npos) << c.lastError();
}

TEST(DcmLola, DisconnectIsReportedAndTheNextCycleReconnects) {
  Connected k("disc");
  SensorFrame s;
  std::map<std::string, std::vector<float>> ans;
  k.first(s, ans);
  k.srv.dropClient();
  EXPECT_EQ(k.client.cycle(s, 2000), CycleStatus::Disconnected);
  EXPECT_NE(k.client.lastError().find("closed"), std::string::npos) << k.client.lastError();
  EXPECT_FALSE(k.client.connected());
  k.first(s, ans);
  EXPECT_TRUE(k.client.connected());
}

TEST(DcmLola, AStalledPeerGivesTimeoutWithoutLosingTheConnection) {
  Connected k("stall");
  SensorFrame s;
  std::map<std::string, std::vector<float>> ans;
  k.first(s, ans);
  EXPECT_EQ(k.client.cycle(s, 30), CycleStatus::Timeout);
  EXPECT_NE(k.client.lastError().find("no sensor packet within 30 ms"), std::string::npos) << k.client.lastError();
  EXPECT_TRUE(k.client.connected());
  ASSERT_EQ(exchange(k.srv, k.client, s, ans), CycleStatus::Ok);
  // Half a packet, then silence: reported as an incomplete packet and the connection dropped.
  const std::string half = fakelola::pack(fakelola::defaultPacket()).substr(0, 100);
  k.srv.sendBytes(half);
  CycleStatus st = k.client.cycle(s, 30);
  if (st == CycleStatus::Timeout) st = k.client.cycle(s, 30);
  EXPECT_EQ(st, CycleStatus::Disconnected);
  EXPECT_NE(k.client.lastError().find("incomplete sensor packet"), std::string::npos) << k.client.lastError();
}

TEST(DcmLola, GarbageIsReportedWithThePacketNumberAndTheClientRecovers) {
  Connected k("junk");
  SensorFrame s;
  std::map<std::string, std::vector<float>> ans;
  k.first(s, ans);
  k.srv.sendBytes(std::string("\xc1\xc1\xc1garbage", 10));  // 0xc1 is never used in msgpack
  EXPECT_EQ(k.client.cycle(s, 2000), CycleStatus::Disconnected);
  EXPECT_NE(k.client.lastError().find("garbage in sensor packet 2"), std::string::npos) << k.client.lastError();
  k.srv.dropClient();
  k.first(s, ans);
  // Well-formed msgpack that is not a LoLA map, and a map with a short key.
  k.srv.sendBytes(std::string("\x05", 1));
  EXPECT_EQ(k.client.cycle(s, 2000), CycleStatus::Disconnected);
  EXPECT_NE(k.client.lastError().find("not a map"), std::string::npos) << k.client.lastError();
  k.srv.dropClient();
  k.first(s, ans);
  fakelola::SensorPacket p = fakelola::defaultPacket();
  p.arrays["FSR"].resize(7);
  k.srv.sendPacket(p);
  EXPECT_EQ(k.client.cycle(s, 2000), CycleStatus::Disconnected);
  EXPECT_NE(k.client.lastError().find("key FSR has 7 entries, expected 8"), std::string::npos) << k.client.lastError();
  k.srv.dropClient();
  p = fakelola::defaultPacket();
  p.arrays.erase("Gyroscope");
  std::thread t([&] {
    ASSERT_TRUE(k.srv.accept());
    k.srv.sendPacket(p);
  });
  EXPECT_EQ(k.client.cycle(s, 2000), CycleStatus::Disconnected);
  t.join();
  EXPECT_NE(k.client.lastError().find("key Gyroscope missing"), std::string::npos) << k.client.lastError();
}
