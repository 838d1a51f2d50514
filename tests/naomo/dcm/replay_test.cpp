// Record-then-replay of joint streaming through naokit logs: exact round trips.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <cstring>

#include "naomo/dcm/kinematic_sim.h"
#include "naomo/dcm/replay.h"

using namespace naomo;
using namespace naomo::dcm;
namespace nl = naokit::log;

namespace {
std::string tempPath(const char* tag) { return "/tmp/naokit-dcm-" + std::to_string(::getpid()) + "-" + tag + ".nklog"; }
bool sameBits(const SensorFrame& a, const SensorFrame& b) {
  return a.timestamp_us == b.timestamp_us &&
         std::memcmp(a.position.data(), b.position.data(), sizeof a.position) == 0 &&
         std::memcmp(a.stiffness.data(), b.stiffness.data(), sizeof a.stiffness) == 0 &&
         std::memcmp(a.current.data(), b.current.data(), sizeof a.current) == 0 &&
         std::memcmp(a.temperature.data(), b.temperature.data(), sizeof a.temperature) == 0 &&
         a.accelerometer == b.accelerometer && a.gyroscope == b.gyroscope && a.angles == b.angles && a.fsr == b.fsr &&
         a.sonarLeft == b.sonarLeft && a.sonarRight == b.sonarRight && a.touch == b.touch &&
         a.batteryCharge == b.batteryCharge && a.batteryCurrent == b.batteryCurrent &&
         a.batteryTemperature == b.batteryTemperature && a.batteryStatus == b.batteryStatus;
}
}  // namespace

TEST(DcmReplay, RecordedSimulatorSensorsReplayExactlyAndCommandsAreRecorded) {
  const std::string rec = tempPath("rec"), cmds = tempPath("cmds");
  std::vector<SensorFrame> recorded;
  {
    KinematicSimOptions o;
    o.initialStiffness = 1.0f;
    KinematicSim sim(o);
    nl::LogWriter w(rec);
    const SensorStreams ids = addSensorStreams(w);
    SensorFrame s;
    for (int i = 0; i < 50; ++i) {
      JointVector q{};
      q[index(Joint::HeadYaw)] = 0.02f * static_cast<float>(i);
      sim.setPositions(q, sim.getTime(20));
      sim.setTorsoAngles(0.001f * static_cast<float>(i), 0.0f);
      sim.setTouch(static_cast<std::uint32_t>(i & 3));
      sim.cycle(s, 0);
      ASSERT_TRUE(writeSensors(w, ids, s));
      recorded.push_back(s);
    }
  }
  {
    nl::LogWriter out(cmds);
    ReplayBackend replay(rec, &out);
    EXPECT_EQ(replay.cycles(), 50u);
    EXPECT_EQ(replay.getTime(), recorded[0].timestamp_us);
    SensorFrame s;
    for (std::size_t i = 0; i < recorded.size(); ++i) {
      if (i == 10) {
        // A command 60 ms after cycle 10's time, at 1.0 rad.
        const TimedCommand c{replay.getTime(60), 1.0f};
        replay.setCommands(Joint::LKneePitch, Actuator::Position, UpdateMode::ClearAll, &c, 1);
      }
      ASSERT_EQ(replay.cycle(s, 0), CycleStatus::Ok);
      EXPECT_TRUE(sameBits(s, recorded[i])) << "cycle " << i;
    }
    EXPECT_EQ(replay.cycle(s, 0), CycleStatus::End);
  }
  nl::LogReader r = nl::LogReader::open(cmds);
  const nl::StreamInfo* c = r.findStream(kJointCommandsStream);
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->count, 50u);
  // Cycle 10's time t10; the 12 ms cycles put 1.0 rad at t10 + 60 ms = cycle 15, halfway at ~cycle 12.5.
  std::vector<float> knee;
  for (const nl::Record& rec2 : r.records())
    knee.push_back(nl::decodeJointCommands(r.data(rec2), rec2.size).position[index(Joint::LKneePitch)]);
  EXPECT_FLOAT_EQ(knee[10], recorded[9].position[index(Joint::LKneePitch)] +
                                (1.0f - recorded[9].position[index(Joint::LKneePitch)]) * 12.0f / 60.0f);
  EXPECT_FLOAT_EQ(knee[14], 1.0f);
  EXPECT_FLOAT_EQ(knee[40], 1.0f);
  std::remove(rec.c_str());
  std::remove(cmds.c_str());
}

TEST(DcmReplay, ALogWithoutJointSensorsIsAClearError) {
  const std::string p = tempPath("nojoints");
  {
    nl::LogWriter w(p);
    w.write(w.addStream(nl::StreamType::Sonar, "sonar"), 1, nl::SonarRecord{1, 1});
  }
  try {
    ReplayBackend r(p);
    FAIL();
  } catch (const nl::LogError& e) {
    EXPECT_NE(std::string(e.what()).find(p), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("no joint-sensor stream"), std::string::npos);
  }
  std::remove(p.c_str());
}
