// LolaClient: the joint-streaming backend of the Nao V6. LoLA (the V6's low-level interface) sends a
// msgpack map of sensor values over a Unix stream socket (/tmp/robocup) at 83 Hz and expects exactly
// one actuator map in answer to each. Key names and array orders follow LoLA's documentation as
// mirrored in ros-sports/nao_lola (lola_enums.hpp, msgpack_packer.cpp); see docs/hardware.md.
//
// LoLA lists 25 joints in its own order (no RHipYawPitch: one motor with LHipYawPitch, hands last);
// kLolaJoints maps it to Aldebaran's order explicitly.
//
// Failures are values, never crashes: a missing socket, a peer that closes, garbage or a map with a
// missing or short key make cycle() return Disconnected with lastError() naming the socket, the
// packet number and the key or byte; the next cycle() reconnects. A peer that stalls gives Timeout.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "naomo/dcm/backend.h"

namespace naomo::dcm {

inline constexpr std::size_t kLolaJointCount = 25;
// LoLA's joint order, as Aldebaran joints.
inline constexpr std::array<Joint, kLolaJointCount> kLolaJoints = {
    Joint::HeadYaw,    Joint::HeadPitch,   Joint::LShoulderPitch, Joint::LShoulderRoll,  Joint::LElbowYaw,
    Joint::LElbowRoll, Joint::LWristYaw,   Joint::LHipYawPitch,   Joint::LHipRoll,       Joint::LHipPitch,
    Joint::LKneePitch, Joint::LAnklePitch, Joint::LAnkleRoll,     Joint::RHipRoll,       Joint::RHipPitch,
    Joint::RKneePitch, Joint::RAnklePitch, Joint::RAnkleRoll,     Joint::RShoulderPitch, Joint::RShoulderRoll,
    Joint::RElbowYaw,  Joint::RElbowRoll,  Joint::RWristYaw,      Joint::LHand,          Joint::RHand,
};
// LoLA's Touch array order as Touch bits: ChestBoard/Button, Head/Touch/Front, Middle, Rear,
// LFoot/Bumper/Left, Right, LHand/Touch/Back, Left, Right, RFoot/Bumper/Left, Right, RHand/Touch/Back,
// Left, Right.
inline constexpr std::array<Touch, 14> kLolaTouch = {
    Touch::ChestButton, Touch::HeadFront, Touch::HeadMiddle, Touch::HeadRear,   Touch::LFootLeft,
    Touch::LFootRight,  Touch::LHandBack, Touch::LHandLeft,  Touch::LHandRight, Touch::RFootLeft,
    Touch::RFootRight,  Touch::RHandBack, Touch::RHandLeft,  Touch::RHandRight,
};

struct LolaOptions {
  std::string socketPath = "/tmp/robocup";
  // LEDs sent with every actuator packet (0..1); sonar emitters on.
  std::array<float, 3> chest{0, 0, 0};
  bool sonarLeft = true, sonarRight = true;
};

class LolaClient : public JointBackend {
 public:
  explicit LolaClient(LolaOptions o = {});
  ~LolaClient() override;
  // naokit's monotonic clock (naokit/clock.h), which also stamps the sensor packets on arrival.
  std::int64_t getTime(int offset_ms = 0) const override;
  CycleStatus cycle(SensorFrame& out, int timeout_ms) override;
  std::string describe() const override;

  bool connected() const { return fd_ >= 0; }
  void disconnect();
  std::uint64_t packets() const { return packets_; }         // sensor packets read
  std::uint64_t skippedPackets() const { return skipped_; }  // late: older packets replaced by newer
  const std::array<std::string, 4>& robotConfig() const { return robotConfig_; }   // body id, version, head id, version
  const std::array<int, kLolaJointCount>& jointStatus() const { return status_; }  // LoLA order

 private:
  bool connect();
  CycleStatus fail(CycleStatus s, const std::string& msg);
  bool parse(const void* obj, SensorFrame& out);  // msgpack::object
  bool send(const JointVector& position, const JointVector& stiffness);

  LolaOptions opt_;
  int fd_ = -1;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::uint64_t packets_ = 0, skipped_ = 0, cycles_ = 0;
  std::array<std::string, 4> robotConfig_;
  std::array<int, kLolaJointCount> status_{};
  bool started_ = false;
  std::vector<char> packed_;
};

}  // namespace naomo::dcm
