// player_module: plays a recording into the blackboard so that the modules above cannot tell replay from
// the robot (docs/recording.md). Frames go out exactly as the camera module publishes them (frame_blob.h:
// Camera/<C>/Image with its metadata keys, then the event Camera/NewFrame), sensors as the float-vector
// keys of sensor_keys.h, recorded blackboard keys under their own names (insertData), and the B-Human
// 2009 log's camera matrices as bhuman2009/CameraMatrix: every one stamped on the blackboard with its
// recorded time (Stamp::timestamp_us, Memory::KeyInfo::timestamp_us), frames in their header too.
//
// Parameters: file (required; relative to the configuration file), mode = recorded | fast | stepped,
// speed (recorded), loop, frames_per_cycle and records_per_cycle (fast: limits per cycle), frames / sensors / values
// (what to play), stop_at_end (ask the broker to stop once everything was played; for batch runs and the demo).
// Methods: step(n), seekIndex(i), seekTime(seconds from the first record), setMode(mode, speed),
// position(), info(). Keys: Player/<name>/Position, Frames, Published, End, Issues.
#include <cstdio>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "frame_blob.h"
#include "log_player.h"
#include "module_util.h"
#include "naokit/broker/broker.h"
#include "naokit/clock.h"
#include "naokit/memory/memory.h"
#include "naokit/module.h"
#include "sensor_keys.h"

namespace {

using naokit::modules::LogPlayer;
constexpr std::size_t kIssuesBytes = 4096;  // Player/<name>/Issues holds at most this much text

class PlayerModule : public naokit::Module, private LogPlayer::Sink {
 public:
  void configure() override {
    const auto& p = params();
    file_ = naokit::modules::pathParam(p, "file");
    if (file_.empty()) throw naokit::ModuleError("module " + name() + ": parameter 'param.file' is required");
    LogPlayer::Options o;
    try {
      o.mode = naokit::modules::parseMode(p.getString("mode", "recorded"), "module " + name() + ": param.mode");
    } catch (const std::invalid_argument& e) {
      throw naokit::ModuleError(e.what());
    }
    o.speed = p.getDouble("speed", 1.0);
    o.loop = p.getBool("loop", false);
    o.framesPerCycle = p.getInt("frames_per_cycle", 1);
    o.recordsPerCycle = p.getInt("records_per_cycle", 0);
    o.frames = p.getBool("frames", true);
    o.sensors = p.getBool("sensors", true);
    o.values = p.getBool("values", true);
    stopAtEnd_ = p.getBool("stop_at_end", false);
    try {
      player_ = std::make_unique<LogPlayer>(file_, o);
    } catch (const std::exception& e) {
      throw naokit::ModuleError("module " + name() + ": " + e.what());
    }
    for (const auto& c : player_->cameras()) writes(naokit::modules::frameKey(c.camera));
    for (const auto* k : player_->sensorStreams()) writes(k->key);
    for (const char* leaf : {"Position", "Frames", "Published", "End", "Issues"}) writes(key(leaf));

    bindMethod("step", "Stepped mode: plays n more frames (each with the records before it).",
               [this](const naokit::Value::List& a) {
                 player_->step(static_cast<std::size_t>(a[0].asInt() < 0 ? 0 : a[0].asInt()));
                 return naokit::Value();
               })
        .param("n", naokit::ValueType::Int, "frames");
    bindMethod("seekIndex", "The next frame played is frame i (the state before it is restored first).",
               [this](const naokit::Value::List& a) {
                 player_->seekIndex(static_cast<std::size_t>(a[0].asInt() < 0 ? 0 : a[0].asInt()));
                 publishPosition();
                 return naokit::Value();
               })
        .param("i", naokit::ValueType::Int, "frame index");
    bindMethod("seekTime", "The next frame played is the first at or after this time.",
               [this](const naokit::Value::List& a) {
                 player_->seekTime(player_->first_us() + static_cast<std::int64_t>(a[0].asFloat() * 1e6));
                 publishPosition();
                 return naokit::Value();
               })
        .param("seconds", naokit::ValueType::Float, "seconds after the recording's first record");
    bindMethod("setMode", "recorded, fast or stepped, and the speed of recorded mode.",
               [this](const naokit::Value::List& a) {
                 player_->setMode(naokit::modules::parseMode(a[0].asString(), "setMode"), a[1].asFloat());
                 return naokit::Value();
               })
        .param("mode", naokit::ValueType::String, "recorded | fast | stepped")
        .param("speed", naokit::ValueType::Float, "recorded mode: 2 plays twice as fast");
    bindMethod("position", "Index of the next frame.", [this](const naokit::Value::List&) {
      return naokit::Value(static_cast<int>(player_->position()));
    }).returns(naokit::ValueType::Int, "frame index");
    bindMethod("info", "What is played, the mode and the problems found.", [this](const naokit::Value::List&) {
      std::string s = player_->describe() + ", mode " + toString(player_->mode()) + ", frame " +
                      std::to_string(player_->position()) + " of " + std::to_string(player_->frameCount());
      for (const auto& i : player_->issues()) s += "\n" + i;
      return naokit::Value(s);
    }).returns(naokit::ValueType::String, "description");
  }

  void init() override {
    for (const auto& c : player_->cameras())
      pubs_[static_cast<int>(c.camera)] =
          naokit::modules::FramePublisher(memory(), c.camera, name(), naokit::modules::kFrameBlobHeader + c.frameBytes);
    position_ = memory().writer<std::int32_t>(key("Position"), name());
    frames_ = memory().writer<std::int32_t>(key("Frames"), name());
    published_ = memory().writer<std::int32_t>(key("Published"), name());
    end_ = memory().writer<bool>(key("End"), name());
    memory().declareData(key("Issues"), naokit::ValueType::String, kIssuesBytes, name());
    issues_ = memory().writer<std::string>(key("Issues"), name());
    frames_.write(static_cast<std::int32_t>(player_->frameCount()));
    published_.write(0);
    end_.write(false);
    publishIssues();
    publishPosition();
  }

  void cycle() override {
    const bool wasEnded = player_->ended();
    player_->run(*this, naokit::monotonicMicros());
    publishPosition();
    const bool ended = player_->ended();
    if (ended != lastEnd_) end_.write(lastEnd_ = ended);
    if (ended && !wasEnded) {
      publishIssues();
      if (stopAtEnd_) broker().requestStop("module " + name() + ": the recording " + file_ + " was played to its end");
    }
  }

 private:
  std::string key(const char* leaf) const { return "Player/" + name() + "/" + leaf; }
  void publishPosition() {
    const auto pos = static_cast<std::int32_t>(player_->position());
    if (pos != lastPos_) position_.write(lastPos_ = pos);
  }
  void publishIssues() {
    std::string all;
    for (const auto& i : player_->issues()) all += (all.empty() ? "" : "\n") + i;
    if (all.size() > kIssuesBytes - 8) all = all.substr(0, kIssuesBytes - 8) + " ...";
    if (all != lastIssues_ || !issuesWritten_) issues_.write(lastIssues_ = all);
    issuesWritten_ = true;
  }

  // LogPlayer::Sink
  void frame(const naovi::ImageView& image, std::uint64_t index) override {
    auto& pub = pubs_[static_cast<int>(image.camera)];
    if (!pub) return;
    pub.publish(image, index, 0);
    published_.write(static_cast<std::int32_t>(++publishedCount_));
  }
  void sensor(const naokit::modules::SensorKey& k, const float* v, std::int64_t t) override {
    const std::size_t i = static_cast<std::size_t>(&k - naokit::modules::sensorKeys().data());
    if (!sensorOut_[i]) sensorOut_[i] = memory().floatVectorWriter(k.key, k.floats, name());
    sensorOut_[i].write(v, k.floats, t);
  }
  void value(const std::string& k, const naokit::Value& v, std::int64_t t) override {
    if (blocked_.count(k)) return;
    try {
      memory().insertData(k, v, name(), t);  // stamped with the recorded time, as frames and sensors
    } catch (const std::exception& e) {
      // Another module writes this key (or it has another type): the live writer wins, said once.
      blocked_.insert(k);
      std::fprintf(stderr, "%s: not replaying '%s': %s\n", name().c_str(), k.c_str(), e.what());
    }
  }

  std::string file_;
  bool stopAtEnd_ = false, lastEnd_ = false, issuesWritten_ = false;
  std::unique_ptr<LogPlayer> player_;
  naokit::modules::FramePublisher pubs_[2];
  naokit::FloatVectorWriter sensorOut_[7];
  naokit::Writer<std::int32_t> position_, frames_, published_;
  naokit::Writer<bool> end_;
  naokit::Writer<std::string> issues_;
  std::int32_t lastPos_ = -1;
  std::uint64_t publishedCount_ = 0;
  std::string lastIssues_;
  std::set<std::string> blocked_;
};

}  // namespace

extern "C" NAOKIT_MODULE_EXPORT const naokit::ModuleDescriptor* naokit_module_entry() {
  return naokit::describeModule<PlayerModule>("PlayerModule");
}
