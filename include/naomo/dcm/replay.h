// Joint streaming to and from naokit logs: the stream names a recording uses, writing a SensorFrame
// into a log, and ReplayBackend, which plays the sensors of a log back cycle by cycle (one cycle per
// joint-sensor record) and records the commands it is sent into another log.
#pragma once

#include <memory>
#include <string>

#include "naokit/log/reader.h"
#include "naokit/log/writer.h"
#include "naomo/dcm/backend.h"

namespace naomo::dcm {

// Stream names in a naokit log (docs/log-format.md).
inline constexpr const char* kJointSensorsStream = "joints/sensors";
inline constexpr const char* kJointCommandsStream = "joints/commands";
inline constexpr const char* kImuStream = "imu";
inline constexpr const char* kFsrStream = "fsr";
inline constexpr const char* kSonarStream = "sonar";
inline constexpr const char* kTouchStream = "touch";
inline constexpr const char* kBatteryStream = "battery";

struct SensorStreams {
  std::uint16_t joints = 0, imu = 0, fsr = 0, sonar = 0, touch = 0, battery = 0;
};
// Declares the sensor streams in `w` (the names above).
SensorStreams addSensorStreams(naokit::log::LogWriter& w);
// One record per stream, all at s.timestamp_us. False when the writer dropped any (queue full).
bool writeSensors(naokit::log::LogWriter& w, const SensorStreams& ids, const SensorFrame& s);
// The commanded values at time t (one JointCommands record).
bool writeCommands(naokit::log::LogWriter& w, std::uint16_t stream, std::int64_t t_us, const JointVector& position,
                   const JointVector& stiffness);

class ReplayBackend : public JointBackend {
 public:
  // Reads `path` (throws naokit::log::LogError when it is not a log or has no joint-sensor stream;
  // damage in the log is reported on stderr and skipped). When `recordTo` is given, every cycle's
  // interpolated commands are written to it as a joint-commands stream.
  explicit ReplayBackend(const std::string& path, naokit::log::LogWriter* recordTo = nullptr);
  explicit ReplayBackend(naokit::log::LogReader log, naokit::log::LogWriter* recordTo = nullptr);
  // The time of the current cycle's sensor record (before the first cycle: the first record's).
  std::int64_t getTime(int offset_ms = 0) const override { return now_us_ + std::int64_t{offset_ms} * 1000; }
  // The next joint-sensor record with the newest IMU, FSR, sonar, touch and battery records at or
  // before it. End after the last.
  CycleStatus cycle(SensorFrame& out, int timeout_ms = 0) override;
  std::string describe() const override;
  std::size_t cycles() const { return jointRecords_.size(); }
  const naokit::log::LogReader& log() const { return log_; }

 private:
  void init();
  naokit::log::LogReader log_;
  naokit::log::LogWriter* out_;
  std::uint16_t commandsStream_ = 0;
  std::vector<std::size_t> order_;         // records by time
  std::vector<std::size_t> jointRecords_;  // positions in order_ of the joint-sensor records
  std::size_t next_ = 0, cursor_ = 0;
  std::int64_t now_us_ = 0;
  std::uint16_t jointStream_ = 0;
  SensorFrame state_;
};

}  // namespace naomo::dcm
