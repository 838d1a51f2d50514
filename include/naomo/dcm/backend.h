// Joint streaming, DCM style: the one interface between NaoMo's 20 ms motion cycle and whatever moves
// the joints (kinematic simulation, log replay, LoLA on the Nao V6, a NAOqi DCM bridge on V3 to V5).
//
//   naomo::dcm::KinematicSim sim;                    // or ReplayBackend, LolaClient
//   naomo::dcm::SensorFrame s;
//   for (;;) {
//     if (sim.cycle(s, 100) != CycleStatus::Ok) ...;  // the sensors measured in this cycle
//     JointVector q = ...;                            // from s
//     sim.setPositions(q, sim.getTime(20));           // reach q 20 ms from now, interpolated
//   }
//
// Commands are time-stamped per actuator (position and stiffness of each of the 26 joints, Aldebaran
// order) on the backend's clock; the backend interpolates linearly between them (timeline.h). Not
// thread-safe: one thread (the motion thread) sends commands and runs cycle().
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "naomo/dcm/timeline.h"
#include "naomo/joints.h"

namespace naomo::dcm {

enum class Actuator : std::uint8_t { Position, Stiffness };

// Bits of SensorFrame::touch.
enum class Touch : std::uint8_t {
  ChestButton,
  HeadFront,
  HeadMiddle,
  HeadRear,
  LFootLeft,  // bumpers
  LFootRight,
  RFootLeft,
  RFootRight,
  LHandBack,
  LHandLeft,
  LHandRight,
  RHandBack,
  RHandLeft,
  RHandRight,
};
inline constexpr std::uint32_t bit(Touch t) { return 1u << static_cast<unsigned>(t); }

// Foot pressure sensor order within SensorFrame::fsr: left foot then right foot, each FrontLeft,
// FrontRight, RearLeft, RearRight.
inline constexpr std::size_t kFsrCount = 8;

// What the robot measured in one cycle. SI units; joint arrays in Aldebaran's order.
struct SensorFrame {
  std::int64_t timestamp_us = 0;         // backend clock
  std::uint64_t cycle = 0;               // counts cycles of this backend
  JointVector position{};                // rad
  JointVector stiffness{};               // 0..1
  JointVector current{};                 // A
  JointVector temperature{};             // degrees Celsius
  std::array<float, 3> accelerometer{};  // m/s^2, torso frame; upright at rest (0, 0, +9.81)
  std::array<float, 3> gyroscope{};      // rad/s about the torso's x, y, z
  std::array<float, 3> angles{};         // torso roll, pitch (and yaw where known), rad
  std::array<float, kFsrCount> fsr{};    // kg
  float sonarLeft = 0, sonarRight = 0;   // m
  std::uint32_t touch = 0;               // bits of Touch
  float batteryCharge = 1;               // 0..1
  float batteryCurrent = 0;              // A, negative when discharging
  float batteryTemperature = 0;          // degrees Celsius
  std::uint32_t batteryStatus = 0;       // backend-specific status bits
};

enum class CycleStatus : std::uint8_t {
  Ok,            // `out` holds this cycle's sensors; the actuators got this cycle's values
  Timeout,       // no sensor data within the timeout (LoLA stalled); lastError() says more
  End,           // the replayed log is over
  Disconnected,  // the peer went away or sent garbage; lastError() names the packet; retry reconnects
};
const char* toString(CycleStatus s);

class JointBackend {
 public:
  JointBackend();
  virtual ~JointBackend() = default;
  JointBackend(const JointBackend&) = delete;
  JointBackend& operator=(const JointBackend&) = delete;

  // The backend's clock in microseconds, plus offset_ms (DCM getTime(offset)): the time base of the
  // commands.
  virtual std::int64_t getTime(int offset_ms = 0) const = 0;
  // Waits (up to timeout_ms; negative: no limit) for the next cycle, sends the actuator values
  // interpolated for it, and returns the sensors measured in it.
  virtual CycleStatus cycle(SensorFrame& out, int timeout_ms) = 0;
  virtual std::string describe() const = 0;
  const std::string& lastError() const { return lastError_; }

  // Time-stamped commands for one actuator. Throws CommandError (naming the actuator) for more than
  // 512 pending, times out of order or non-finite values.
  void setCommands(Joint j, Actuator a, UpdateMode mode, const TimedCommand* cmds, std::size_t n);
  // One command per joint at `time_us` (NaN entries: no command for that joint).
  void setPositions(const JointVector& q, std::int64_t time_us, UpdateMode mode = UpdateMode::ClearAfter);
  void setStiffness(const JointVector& s, std::int64_t time_us, UpdateMode mode = UpdateMode::ClearAfter);
  std::size_t pending(Joint j, Actuator a) const { return timeline(j, a).pending(); }
  const Timeline& timeline(Joint j, Actuator a) const { return timelines_[slot(j, a)]; }

 protected:
  // The interpolated actuator values at time t (consumes the commands up to t).
  void targetsAt(std::int64_t t_us, JointVector& position, JointVector& stiffness);
  // Restarts every timeline holding the given values (backends call it at start-up).
  void resetTimelines(std::int64_t t_us, const JointVector& position, const JointVector& stiffness);
  std::string lastError_;

 private:
  static std::size_t slot(Joint j, Actuator a) { return index(j) * 2 + static_cast<std::size_t>(a); }
  Timeline& timelineMut(Joint j, Actuator a) { return timelines_[slot(j, a)]; }
  std::array<Timeline, 2 * kJointCount> timelines_;
};

}  // namespace naomo::dcm
