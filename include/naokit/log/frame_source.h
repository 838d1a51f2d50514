// The frames of a naokit log as a naovi replay source (naovi/camera/replay.h), so that a log replays
// through ReplayCamera like any recording: `registerLogFrameSource()` adds the format "naokit-log" to
// openFrameSource (detected by the file's magic). Header-only because the log lives in naokit_core,
// which cannot depend on naovi; code that links naokit_naovi includes this and registers once.
//
// Raw frames are handed out as views into the mapped file (no copy); compressed ones are decoded into
// the caller's scratch image.
#pragma once

#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "naokit/log/reader.h"
#include "naovi/camera/replay.h"

namespace naokit::log {

class LogFrameSource : public naovi::camera::FrameSource {
 public:
  // The frame stream named `stream`, or else the first frame stream of camera options.camera, or else
  // the first frame stream. Throws naovi::camera::CameraError when the log has no frames.
  LogFrameSource(const std::string& path, const naovi::camera::ReplayOptions& options, const std::string& stream = "")
      : log_(openLog(path)) {
    const StreamInfo* s = stream.empty() ? nullptr : log_.findStream(stream);
    for (const auto& st : log_.streams())
      if (!s && st.type == StreamType::Frame && st.camera == static_cast<std::uint8_t>(options.camera)) s = &st;
    for (const auto& st : log_.streams())
      if (!s && st.type == StreamType::Frame) s = &st;
    if (!s || s->type != StreamType::Frame || s->count == 0)
      throw naovi::camera::CameraError(path + ": naokit log without camera frames");
    stream_ = s->id;
    name_ = s->name;
    camera_ = s->camera ? naovi::CameraId::Bottom : naovi::CameraId::Top;
    for (std::size_t i = 0; i < log_.records().size(); ++i)
      if (log_.records()[i].stream == stream_) frames_.push_back(i);
    for (const auto& d : log_.damage()) issues_.push_back({log_.name(), static_cast<std::size_t>(d.offset), d.message});
  }
  std::size_t size() const override { return frames_.size(); }
  std::int64_t timestamp_us(std::size_t i) const override { return log_.records()[frames_.at(i)].timestamp_us; }
  naovi::ImageView frame(std::size_t i, naovi::Image& scratch) override {
    const Record& r = log_.records()[frames_.at(i)];
    const std::uint8_t* d = log_.data(r);
    FrameHeader h;
    try {
      h = decodeFrameHeader(d, r.size);
    } catch (const LogError& e) {
      throw naovi::camera::CameraError(frameName(i) + ": " + e.what());
    }
    const auto format = h.pixelFormat ? naovi::PixelFormat::UYVY : naovi::PixelFormat::YUYV;
    naovi::ImageView v;
    if (h.codec == FrameCodec::Raw) {
      v.data = d + kFrameHeaderSize;
      v.width = h.width;
      v.height = h.height;
      v.stride = 2 * h.width;
      v.format = format;
    } else {
      try {
        decodeFramePixels(d, r.size, pixels_);
      } catch (const LogError& e) {
        throw naovi::camera::CameraError(frameName(i) + ": " + e.what());
      }
      if (scratch.width() != h.width || scratch.height() != h.height || scratch.format() != format)
        scratch = naovi::Image(h.width, h.height, format);
      std::memcpy(scratch.data(), pixels_.data(), pixels_.size());
      v = scratch.view();
    }
    v.pixelAspect = h.pixelAspect;
    v.timestamp_us = r.timestamp_us;
    v.camera = camera_;
    return v;
  }
  std::string frameName(std::size_t i) const override {
    return log_.name() + ": frame " + std::to_string(i) + " of '" + name_ + "' at byte " +
           std::to_string(log_.records()[frames_.at(i)].offset);
  }
  std::string describe() const override { return "naokit log " + log_.name() + " ('" + name_ + "')"; }
  const LogReader& log() const { return log_; }

 private:
  static LogReader openLog(const std::string& path) {
    try {
      return LogReader::open(path);
    } catch (const LogError& e) {
      throw naovi::camera::CameraError(e.what());
    }
  }
  LogReader log_;
  std::uint16_t stream_ = 0;
  std::string name_;
  std::vector<std::size_t> frames_;
  std::vector<std::uint8_t> pixels_;
};

// Adds "naokit-log" to naovi::camera::openFrameSource. Idempotent.
inline void registerLogFrameSource() {
  static const bool once = [] {
    naovi::camera::registerFrameSourceFormat(
        "naokit-log",
        [](const std::string&, const std::uint8_t* head, std::size_t n) {
          return n >= 8 && std::memcmp(head, kFileMagic, 8) == 0;
        },
        [](const std::string& path, const naovi::camera::ReplayOptions& o)
            -> std::unique_ptr<naovi::camera::FrameSource> { return std::make_unique<LogFrameSource>(path, o); });
    return true;
  }();
  (void)once;
}

}  // namespace naokit::log
