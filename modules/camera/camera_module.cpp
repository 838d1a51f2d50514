// camera_module: one camera of the robot, published on the blackboard (frame_blob.h): on the robot the
// V4L2 driver (param.source = v4l2, the default), elsewhere a replayed recording (param.source = any
// input of naovi::camera::openReplay: a naokit log, the B-Human 2009 log, a frame directory, raw, PNG
// or JPEG files). Each cycle waits up to param.timeout_ms for the next frame, publishes it, writes the
// metadata keys and raises the event Camera/NewFrame, which runs an event-driven vision thread
// (`[thread vision] event = Camera/NewFrame`). Put it on a periodic thread of about the frame period or
// shorter (e.g. 10 ms).
//
// V4L2 without a copy (docs/hardware.md, "Camera buffers"): the module lends the driver blackboard
// buffers of the frame key (BinaryWriter::reserve, page-aligned in the shared segment) and the driver
// writes each frame straight into one (V4L2_MEMORY_USERPTR); the module then writes the 48-byte header
// in front of the pixels and publishes that very buffer, stamped with the driver's capture time, and
// lends the driver a fresh one. When readers hold every free buffer the frame is dropped (its buffer goes
// straight back to the driver) and counted in Camera/<C>/DroppedHeld: the driver is never left without
// buffers and nothing waits. Drivers without USERPTR (param.io = auto falls back; mmap forces it) stream
// into their own mmap'd buffers, and each frame is copied once into the blackboard. Camera/<C>/IoMode
// says which ("userptr" or "mmap"; "replay").
//
// V4L2 parameters: device (/dev/video0), i2c_device (/dev/i2c-0), nao = v3 | v4, width x height
// (320x240 or 640x480), fps, buffers (driver slots, 3 or 4), io = auto | userptr | mmap, blackboard_buffers
// (buffers of the frame key, at least buffers + 2, at most 8; default 8), drain (drain to the newest
// frame, default true), control.<Name> = value (set at init: control.Exposure = 100, ...). On a V3 the
// module serves both cameras (one device, switched over I2C) and writes both frame keys.
//
// Methods: setControl(name, value) / getControl(name) (V4L2 controls; replay records them),
// selectCamera(top | bottom) (the V3 switch, streaming stopped meanwhile), and for replay step(n),
// seekIndex(i), position().
#include <algorithm>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "frame_blob.h"
#include "module_util.h"
#include "naokit/memory/memory.h"
#include "naokit/module.h"
#include "naovi/camera/camera.h"
#include "naovi/camera/replay.h"
#include "naovi/camera/v4l2.h"

namespace {

namespace cam = naovi::camera;

cam::Control parseControl(const std::string& s) {
  static const cam::Control all[] = {
      cam::Control::AutoExposure,   cam::Control::Exposure,    cam::Control::Gain,     cam::Control::AutoWhiteBalance,
      cam::Control::WhiteBalance,   cam::Control::Brightness,  cam::Control::Contrast, cam::Control::Saturation,
      cam::Control::HorizontalFlip, cam::Control::VerticalFlip};
  std::string known;
  for (auto c : all) {
    if (s == cam::toString(c)) return c;
    known += std::string(known.empty() ? "" : ", ") + cam::toString(c);
  }
  throw std::invalid_argument("unknown camera control '" + s + "' (known: " + known + ")");
}

// Lends the driver blackboard buffers of the frame keys: id = camera * 16 + buffer index.
class BlackboardBuffers final : public cam::BufferProvider {
 public:
  naokit::modules::FramePublisher* pubs[2] = {nullptr, nullptr};
  bool acquire(naovi::CameraId c, Buffer& out) override {
    naokit::modules::FramePublisher* p = pubs[static_cast<int>(c)];
    if (!p || !*p) return false;
    naokit::BinaryWriter::Reservation r;
    try {
      r = p->reserve();
    } catch (const naokit::MemoryError&) {
      return false;  // readers hold every free buffer
    }
    out.id = static_cast<std::uint32_t>(c) * 16 + r.index;
    out.data = r.data + naokit::modules::kInPlacePixelOffset;
    return true;
  }
  void giveBack(std::uint32_t id) override {
    naokit::modules::FramePublisher* p = pubs[id >> 4 & 1];
    if (p && *p) p->unreserve(id & 15);
  }
};

class CameraModule : public naokit::Module {
 public:
  void configure() override {
    const auto& p = params();
    source_ = p.getString("source", "v4l2");
    if (source_ != "v4l2") source_ = naokit::modules::pathParam(p, "source");
    camera_ = naokit::modules::parseCamera(p.getString("camera", "top"), "module " + name() + ": param.camera");
    timeoutMs_ = p.getInt("timeout_ms", 0);
    maxSizeGiven_ = p.has("max_width") || p.has("max_height");
    capacity_ = naokit::modules::kFrameBlobHeader +
                static_cast<std::size_t>(2 * p.getInt("max_width", 640) * p.getInt("max_height", 480));
    if (source_ == "v4l2") {
      v4l2_.device = p.getString("device", "/dev/video0");
      v4l2_.i2cDevice = p.getString("i2c_device", "/dev/i2c-0");
      v4l2_.width = p.getInt("width", 320);
      v4l2_.height = p.getInt("height", 240);
      v4l2_.fps = p.getInt("fps", 30);
      v4l2_.buffers = p.getInt("buffers", 4);
      v4l2_.drainToNewest = p.getBool("drain", true);
      const std::string io = p.getString("io", "auto");
      if (io != "auto" && io != "userptr" && io != "mmap")
        throw naokit::ModuleError("module " + name() + ": param.io must be auto, userptr or mmap, got '" + io + "'");
      v4l2_.io = io == "userptr" ? cam::IoMode::UserPtr : io == "mmap" ? cam::IoMode::Mmap : cam::IoMode::Auto;
      blackboardBuffers_ = p.getInt("blackboard_buffers", static_cast<int>(naokit::Memory::kMaxBinaryBuffers));
      if (blackboardBuffers_ < 2 || blackboardBuffers_ > static_cast<int>(naokit::Memory::kMaxBinaryBuffers))
        throw naokit::ModuleError("module " + name() + ": param.blackboard_buffers must be 2 to " +
                                  std::to_string(naokit::Memory::kMaxBinaryBuffers) + ", got " +
                                  std::to_string(blackboardBuffers_));
      for (const std::string& n : p.names()) {
        if (n.compare(0, 8, "control.") != 0) continue;
        try {
          controls_.push_back({parseControl(n.substr(8)), p.getInt(n)});
        } catch (const std::invalid_argument& e) {
          throw naokit::ModuleError("module " + name() + ": param." + n + ": " + e.what());
        }
      }
      const std::string nao = p.getString("nao", "v4");
      if (nao != "v3" && nao != "v4")
        throw naokit::ModuleError("module " + name() +
                                  ": param.nao must be v3 (one device, I2C switch) or v4 (V4 and later), got '" + nao +
                                  "'");
      v4l2_.model = nao == "v3" ? cam::NaoModel::V3 : cam::NaoModel::V4AndLater;
      v4l2_.camera = camera_;
      v4l2_.provider = &buffers_;
    } else {
      const std::string mode = p.getString("mode", "recorded");
      replay_.mode =
          mode == "fast"      ? cam::ReplayMode::Fast
          : mode == "stepped" ? cam::ReplayMode::Stepped
          : mode == "recorded"
              ? cam::ReplayMode::Recorded
              : throw naokit::ModuleError("module " + name() + ": param.mode must be recorded, fast or stepped, got '" +
                                          mode + "'");
      replay_.speed = p.getDouble("speed", 1.0);
      replay_.loop = p.getBool("loop", false);
      replay_.camera = camera_;
    }
    writes(naokit::modules::frameKey(camera_));
    if (source_ == "v4l2" && v4l2_.model == cam::NaoModel::V3) {
      other_ = camera_ == naovi::CameraId::Top ? naovi::CameraId::Bottom : naovi::CameraId::Top;
      writes(naokit::modules::frameKey(other_));
    }
    bindMethod("setControl", "Sets a camera control (AutoExposure, Exposure, Gain, ...).",
               [this](const naokit::Value::List& a) {
                 cam_->setControl(parseControl(a[0].asString()), a[1].asInt());
                 return naokit::Value();
               })
        .param("control", naokit::ValueType::String, "control name")
        .param("value", naokit::ValueType::Int, "driver units");
    bindMethod(
        "getControl", "A camera control's value.",
        [this](const naokit::Value::List& a) { return naokit::Value(cam_->getControl(parseControl(a[0].asString()))); })
        .param("control", naokit::ValueType::String, "control name")
        .returns(naokit::ValueType::Int, "value");
    bindMethod("selectCamera", "Nao V3: switches to the top or bottom camera (streaming stops meanwhile).",
               [this](const naokit::Value::List& a) {
                 cam_->selectCamera(naokit::modules::parseCamera(a[0].asString(), "selectCamera"));
                 return naokit::Value();
               })
        .param("camera", naokit::ValueType::String, "top | bottom");
    bindMethod("step", "Replay in stepped mode: lets n more frames through.", [this](const naokit::Value::List& a) {
      replay().step(static_cast<std::size_t>(a[0].asInt() < 0 ? 0 : a[0].asInt()));
      return naokit::Value();
    }).param("n", naokit::ValueType::Int, "frames");
    bindMethod("seekIndex", "Replay: the next frame is frame i.", [this](const naokit::Value::List& a) {
      replay().seekIndex(static_cast<std::size_t>(a[0].asInt() < 0 ? 0 : a[0].asInt()));
      return naokit::Value();
    }).param("i", naokit::ValueType::Int, "frame index");
    bindMethod("position", "Replay: index of the next frame.", [this](const naokit::Value::List&) {
      return naokit::Value(static_cast<int>(replay().position()));
    }).returns(naokit::ValueType::Int, "frame index");
  }

  void init() override {
    std::string io = "replay";
    try {
      if (source_ == "v4l2") {
        // The device path picks the system-call layer: the kernel, or the fake device a test installed.
        auto v = std::make_unique<cam::V4l2Camera>(v4l2_, cam::sysCallsFor(v4l2_.device));
        v4l2Cam_ = v.get();
        cam_ = std::move(v);
        io = cam::toString(v4l2Cam_->ioMode());
        // The size is known: the key holds exactly one frame (more only if max_width/max_height ask).
        std::size_t cap = naokit::modules::kFrameBlobHeader + 2 * static_cast<std::size_t>(v4l2_.width * v4l2_.height);
        if (v4l2Cam_->ioMode() == cam::IoMode::UserPtr) {
          cap = naokit::modules::inPlaceCapacity(static_cast<std::size_t>(v4l2Cam_->stride()),
                                                 static_cast<std::size_t>(v4l2_.height));
          // The driver's slots, the frame being published and the newest must fit, or every frame drops.
          if (blackboardBuffers_ < v4l2Cam_->bufferCount() + 2)
            throw naokit::ModuleError("param.blackboard_buffers = " + std::to_string(blackboardBuffers_) +
                                      " is too few for " + std::to_string(v4l2Cam_->bufferCount()) +
                                      " driver buffers (at least driver buffers + 2; docs/hardware.md)");
        }
        capacity_ = maxSizeGiven_ ? std::max(capacity_, cap) : cap;
        for (const auto& c : controls_) cam_->setControl(c.first, c.second);
      } else {
        cam_ = cam::openReplay(source_, replay_);  // frames are published as param.camera's
      }
    } catch (const std::exception& e) {
      v4l2Cam_ = nullptr;
      cam_.reset();
      // std::runtime_error, not ModuleError: the broker unloads a failed required module's library while
      // it still holds the exception, and ModuleError's vtable (an inline class, hidden visibility here)
      // would go with the library (report to the lead: broker.cpp, Broker::start's phase()).
      throw std::runtime_error("module " + name() + ": " + e.what());
    }
    const unsigned nbuf =
        source_ == "v4l2" ? static_cast<unsigned>(blackboardBuffers_) : naokit::Memory::kDefaultBinaryBuffers;
    pubs_[static_cast<int>(camera_)] = naokit::modules::FramePublisher(memory(), camera_, name(), capacity_, nbuf);
    if (other_ != camera_)
      pubs_[static_cast<int>(other_)] = naokit::modules::FramePublisher(memory(), other_, name(), capacity_, nbuf);
    for (int c = 0; c < 2; ++c) buffers_.pubs[c] = pubs_[c] ? &pubs_[c] : nullptr;
    for (int c = 0; c < 2; ++c) {
      if (!pubs_[c]) continue;
      const auto id = static_cast<naovi::CameraId>(c);
      memory().writer<std::string>(naokit::modules::cameraKey(id, "IoMode"), name()).write(io);
    }
  }
  void start() override { cam_->start(); }

  void cycle() override {
    cam::ScopedFrame f(*cam_);
    if (f.wait(timeoutMs_) != cam::WaitStatus::Frame) return;
    // Replay: as param.camera's. V4L2: the camera the frame came from (a V3 switches between the two).
    auto& pub = v4l2Cam_ && pubs_[static_cast<int>(f.frame.image.camera)]
                    ? pubs_[static_cast<int>(f.frame.image.camera)]
                    : pubs_[static_cast<int>(camera_)];
    if (f.frame.userBuffer == cam::kNoUserBuffer) {
      pub.publish(f.frame.image, f.frame.sequence, f.frame.dropped);  // one copy (replay, V4L2 MMAP)
      return;
    }
    // Zero copy: the driver wrote this frame into blackboard buffer `id`; a fresh one takes its place.
    const std::uint32_t id = f.frame.userBuffer;
    const naovi::ImageView image = f.frame.image;
    const std::uint64_t sequence = f.frame.sequence;
    const std::uint32_t dropped = f.frame.dropped;
    if (!v4l2Cam_->exchange(f.frame)) {
      pub.dropHeld(dropped, image.timestamp_us);  // readers hold every free buffer: ScopedFrame requeues it
      return;
    }
    auto& owner = pubs_[id >> 4 & 1];
    try {
      owner.publishInPlace(id & 15, image, sequence, dropped);
    } catch (...) {
      owner.unreserve(id & 15);
      throw;
    }
  }

  void stop() override {
    if (cam_) cam_->stop();
  }
  // The camera goes first: it stops the driver and gives its blackboard buffers back while the keys'
  // writers still exist.
  void exit() override {
    v4l2Cam_ = nullptr;
    cam_.reset();
  }
  ~CameraModule() override {
    v4l2Cam_ = nullptr;
    cam_.reset();
  }

 private:
  cam::ReplayCamera& replay() {
    auto* r = dynamic_cast<cam::ReplayCamera*>(cam_.get());
    if (!r) throw std::runtime_error("module " + name() + ": not a replay camera (param.source = v4l2)");
    return *r;
  }
  std::string source_;
  naovi::CameraId camera_ = naovi::CameraId::Top;
  naovi::CameraId other_ = naovi::CameraId::Top;  // V3: the other camera (== camera_ otherwise)
  bool maxSizeGiven_ = false;
  int blackboardBuffers_ = static_cast<int>(naokit::Memory::kMaxBinaryBuffers);
  std::vector<std::pair<cam::Control, int>> controls_;
  int timeoutMs_ = 0;
  std::size_t capacity_ = naokit::modules::kDefaultFrameCapacity;
  cam::V4l2Options v4l2_;
  cam::ReplayOptions replay_;
  // Declared before the camera so that they outlive it (the camera gives their buffers back).
  naokit::modules::FramePublisher pubs_[2];
  BlackboardBuffers buffers_;
  std::unique_ptr<cam::Camera> cam_;
  cam::V4l2Camera* v4l2Cam_ = nullptr;
};

}  // namespace

extern "C" NAOKIT_MODULE_EXPORT const naokit::ModuleDescriptor* naokit_module_entry() {
  return naokit::describeModule<CameraModule>("CameraModule");
}
