#include "naomo/dcm/replay.h"

#include <cstdio>

namespace naomo::dcm {

namespace nl = naokit::log;

SensorStreams addSensorStreams(nl::LogWriter& w) {
  SensorStreams s;
  s.joints = w.addStream(nl::StreamType::JointSensors, kJointSensorsStream);
  s.imu = w.addStream(nl::StreamType::Imu, kImuStream);
  s.fsr = w.addStream(nl::StreamType::Fsr, kFsrStream);
  s.sonar = w.addStream(nl::StreamType::Sonar, kSonarStream);
  s.touch = w.addStream(nl::StreamType::Touch, kTouchStream);
  s.battery = w.addStream(nl::StreamType::Battery, kBatteryStream);
  return s;
}

bool writeSensors(nl::LogWriter& w, const SensorStreams& ids, const SensorFrame& s) {
  const std::int64_t t = s.timestamp_us;
  nl::JointSensorsRecord j;
  j.position = s.position;
  j.stiffness = s.stiffness;
  j.current = s.current;
  j.temperature = s.temperature;
  bool ok = w.write(ids.joints, t, j);
  ok &= w.write(ids.imu, t, nl::ImuRecord{s.accelerometer, s.gyroscope, s.angles});
  ok &= w.write(ids.fsr, t, nl::FsrRecord{s.fsr});
  ok &= w.write(ids.sonar, t, nl::SonarRecord{s.sonarLeft, s.sonarRight});
  ok &= w.write(ids.touch, t, nl::TouchRecord{s.touch});
  ok &= w.write(ids.battery, t,
                nl::BatteryRecord{s.batteryCharge, s.batteryCurrent, s.batteryTemperature, s.batteryStatus});
  return ok;
}

bool writeCommands(nl::LogWriter& w, std::uint16_t stream, std::int64_t t, const JointVector& position,
                   const JointVector& stiffness) {
  nl::JointCommandsRecord c;
  c.position = position;
  c.stiffness = stiffness;
  return w.write(stream, t, c);
}

ReplayBackend::ReplayBackend(const std::string& path, nl::LogWriter* recordTo)
    : log_(nl::LogReader::open(path)), out_(recordTo) {
  init();
}
ReplayBackend::ReplayBackend(nl::LogReader log, nl::LogWriter* recordTo) : log_(std::move(log)), out_(recordTo) {
  init();
}

void ReplayBackend::init() {
  for (const auto& d : log_.damage()) std::fprintf(stderr, "joint replay: %s\n", d.message.c_str());
  const nl::StreamInfo* js = log_.findStream(kJointSensorsStream);
  if (!js || js->type != nl::StreamType::JointSensors) {
    js = nullptr;
    for (const auto& s : log_.streams())
      if (s.type == nl::StreamType::JointSensors) {
        js = &s;
        break;
      }
  }
  if (!js) throw nl::LogError(log_.name() + ": no joint-sensor stream to replay");
  jointStream_ = js->id;
  order_ = log_.byTime();
  for (std::size_t i = 0; i < order_.size(); ++i)
    if (log_.records()[order_[i]].stream == jointStream_) jointRecords_.push_back(i);
  if (jointRecords_.empty()) throw nl::LogError(log_.name() + ": joint-sensor stream '" + js->name + "' is empty");
  now_us_ = log_.records()[order_[jointRecords_[0]]].timestamp_us;
  if (out_) commandsStream_ = out_->addStream(nl::StreamType::JointCommands, kJointCommandsStream);
}

std::string ReplayBackend::describe() const { return "joint replay of " + log_.name(); }

CycleStatus ReplayBackend::cycle(SensorFrame& out, int) {
  if (next_ >= jointRecords_.size()) {
    lastError_ = describe() + ": end of the log after " + std::to_string(jointRecords_.size()) + " cycles";
    return CycleStatus::End;
  }
  const std::size_t upto = jointRecords_[next_];
  const std::int64_t t = log_.records()[order_[upto]].timestamp_us;
  // Apply every record up to this cycle's joint record and the other sensors recorded at the same
  // time (the newest value wins), but not the next joint record.
  for (; cursor_ < order_.size(); ++cursor_) {
    const nl::Record& r = log_.records()[order_[cursor_]];
    if (cursor_ > upto && (r.timestamp_us > t || r.stream == jointStream_)) break;
    const nl::StreamInfo* s = log_.stream(r.stream);
    const std::uint8_t* d = log_.data(r);
    try {
      switch (s->type) {
        case nl::StreamType::JointSensors:
          if (r.stream == jointStream_) {
            const nl::JointSensorsRecord j = nl::decodeJointSensors(d, r.size);
            state_.position = j.position;
            state_.stiffness = j.stiffness;
            state_.current = j.current;
            state_.temperature = j.temperature;
          }
          break;
        case nl::StreamType::Imu: {
          const nl::ImuRecord m = nl::decodeImu(d, r.size);
          state_.accelerometer = m.accelerometer;
          state_.gyroscope = m.gyroscope;
          state_.angles = m.angles;
          break;
        }
        case nl::StreamType::Fsr:
          state_.fsr = nl::decodeFsr(d, r.size).weight;
          break;
        case nl::StreamType::Sonar: {
          const nl::SonarRecord m = nl::decodeSonar(d, r.size);
          state_.sonarLeft = m.left;
          state_.sonarRight = m.right;
          break;
        }
        case nl::StreamType::Touch:
          state_.touch = nl::decodeTouch(d, r.size).mask;
          break;
        case nl::StreamType::Battery: {
          const nl::BatteryRecord b = nl::decodeBattery(d, r.size);
          state_.batteryCharge = b.charge;
          state_.batteryCurrent = b.current;
          state_.batteryTemperature = b.temperature;
          state_.batteryStatus = b.status;
          break;
        }
        default:
          break;
      }
    } catch (const nl::LogError& e) {
      lastError_ = log_.name() + ": byte " + std::to_string(r.offset) + ": " + e.what();
      std::fprintf(stderr, "joint replay: %s (record skipped)\n", lastError_.c_str());
    }
  }
  const nl::Record& jr = log_.records()[order_[upto]];
  now_us_ = jr.timestamp_us;
  state_.timestamp_us = now_us_;
  state_.cycle = ++next_;
  if (next_ == 1) resetTimelines(now_us_, state_.position, state_.stiffness);
  JointVector q, k;
  targetsAt(now_us_, q, k);
  if (out_) writeCommands(*out_, commandsStream_, now_us_, q, k);
  out = state_;
  return CycleStatus::Ok;
}

}  // namespace naomo::dcm
