#include "naomo/dcm/backend.h"

#include <cmath>

namespace naomo::dcm {

const char* toString(CycleStatus s) {
  switch (s) {
    case CycleStatus::Ok:
      return "ok";
    case CycleStatus::Timeout:
      return "timeout";
    case CycleStatus::End:
      return "end";
    case CycleStatus::Disconnected:
      return "disconnected";
  }
  return "unknown";
}

JointBackend::JointBackend() = default;

void JointBackend::setCommands(Joint j, Actuator a, UpdateMode mode, const TimedCommand* cmds, std::size_t n) {
  const std::string name =
      std::string(naomo::name(j)) + (a == Actuator::Position ? "/Position/Actuator" : "/Hardness/Actuator");
  timelineMut(j, a).apply(mode, cmds, n, name);
}

void JointBackend::setPositions(const JointVector& q, std::int64_t t, UpdateMode mode) {
  for (std::size_t i = 0; i < kJointCount; ++i) {
    if (std::isnan(q[i])) continue;
    TimedCommand c{t, q[i]};
    setCommands(static_cast<Joint>(i), Actuator::Position, mode, &c, 1);
  }
}

void JointBackend::setStiffness(const JointVector& s, std::int64_t t, UpdateMode mode) {
  for (std::size_t i = 0; i < kJointCount; ++i) {
    if (std::isnan(s[i])) continue;
    TimedCommand c{t, s[i]};
    setCommands(static_cast<Joint>(i), Actuator::Stiffness, mode, &c, 1);
  }
}

void JointBackend::targetsAt(std::int64_t t, JointVector& position, JointVector& stiffness) {
  for (std::size_t i = 0; i < kJointCount; ++i) {
    position[i] = timelineMut(static_cast<Joint>(i), Actuator::Position).evaluate(t);
    stiffness[i] = timelineMut(static_cast<Joint>(i), Actuator::Stiffness).evaluate(t);
  }
}

void JointBackend::resetTimelines(std::int64_t t, const JointVector& position, const JointVector& stiffness) {
  for (std::size_t i = 0; i < kJointCount; ++i) {
    timelineMut(static_cast<Joint>(i), Actuator::Position).reset(t, position[i]);
    timelineMut(static_cast<Joint>(i), Actuator::Stiffness).reset(t, stiffness[i]);
  }
}

}  // namespace naomo::dcm
