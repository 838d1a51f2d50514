#include "naovi/camera/log_source.h"

#include <cstring>

#include "naokit/log/reader.h"

namespace naovi::camera {

bool isNaokitLog(const std::uint8_t* head, std::size_t n) {
  return head && n >= sizeof naokit::log::kFileMagic &&
         std::memcmp(head, naokit::log::kFileMagic, sizeof naokit::log::kFileMagic) == 0;
}

namespace {

class LogFrameSource : public FrameSource {
 public:
  // The frame stream named `stream`, or else the first frame stream of camera options.camera, or else
  // the first frame stream. Throws CameraError when the log has no frames.
  LogFrameSource(const std::string& path, const ReplayOptions& options, const std::string& stream = "")
      : log_(openLog(path)) {
    const naokit::log::StreamInfo* s = stream.empty() ? nullptr : log_.findStream(stream);
    for (const auto& st : log_.streams())
      if (!s && st.type == naokit::log::StreamType::Frame && st.camera == static_cast<std::uint8_t>(options.camera))
        s = &st;
    for (const auto& st : log_.streams())
      if (!s && st.type == naokit::log::StreamType::Frame) s = &st;
    if (!s || s->type != naokit::log::StreamType::Frame || s->count == 0)
      throw CameraError(path + ": naokit log without camera frames");
    stream_ = s->id;
    name_ = s->name;
    camera_ = s->camera ? CameraId::Bottom : CameraId::Top;
    for (std::size_t i = 0; i < log_.records().size(); ++i)
      if (log_.records()[i].stream == stream_) frames_.push_back(i);
    for (const auto& d : log_.damage()) issues_.push_back({log_.name(), static_cast<std::size_t>(d.offset), d.message});
  }
  std::size_t size() const override { return frames_.size(); }
  std::int64_t timestamp_us(std::size_t i) const override { return log_.records()[frames_.at(i)].timestamp_us; }
  ImageView frame(std::size_t i, Image& scratch) override {
    const naokit::log::Record& r = log_.records()[frames_.at(i)];
    const std::uint8_t* d = log_.data(r);
    naokit::log::FrameHeader h;
    try {
      h = naokit::log::decodeFrameHeader(d, r.size);
    } catch (const naokit::log::LogError& e) {
      throw CameraError(frameName(i) + ": " + e.what());
    }
    const auto format = h.pixelFormat ? PixelFormat::UYVY : PixelFormat::YUYV;
    ImageView v;
    if (h.codec == naokit::log::FrameCodec::Raw) {
      v.data = d + naokit::log::kFrameHeaderSize;
      v.width = h.width;
      v.height = h.height;
      v.stride = 2 * h.width;
      v.format = format;
    } else {
      try {
        naokit::log::decodeFramePixels(d, r.size, pixels_);
      } catch (const naokit::log::LogError& e) {
        throw CameraError(frameName(i) + ": " + e.what());
      }
      if (scratch.width() != h.width || scratch.height() != h.height || scratch.format() != format)
        scratch = Image(h.width, h.height, format);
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
  const naokit::log::LogReader& log() const { return log_; }

 private:
  static naokit::log::LogReader openLog(const std::string& path) {
    try {
      return naokit::log::LogReader::open(path);
    } catch (const naokit::log::LogError& e) {
      throw CameraError(e.what());
    }
  }
  naokit::log::LogReader log_;
  std::uint16_t stream_ = 0;
  std::string name_;
  std::vector<std::size_t> frames_;
  std::vector<std::uint8_t> pixels_;
};

}  // namespace

std::unique_ptr<FrameSource> openNaokitLog(const std::string& path, const ReplayOptions& options,
                                           const std::string& stream) {
  return std::make_unique<LogFrameSource>(path, options, stream);
}

}  // namespace naovi::camera
