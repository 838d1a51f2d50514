// The one camera interface every backend implements: the V4L2 driver on the robot (v4l2.h), replayed
// recordings (replay.h) and anything a simulator renders. A vision thread runs
//
//   cam.start();
//   for (;;) {
//     naovi::camera::Frame f;
//     if (cam.waitFrame(f, 100) != naovi::camera::WaitStatus::Frame) continue;  // or stop at End
//     process(f.image);   // a view of the backend's buffer: no copy
//     cam.release(f);     // hand the buffer back (the driver refills it)
//   }
//   cam.stop();
//
// Frames are views: the bytes belong to the backend and stay valid until release() (or stop()). A
// backend has a fixed number of buffers (V4L2: 3 or 4); a caller that holds all of them without
// releasing starves the driver, and waitFrame() then throws CameraError.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include "naovi/image.h"

namespace naovi::camera {

inline constexpr std::uint32_t kNoUserBuffer = 0xffffffffu;

// A frame handed out by a backend: the image (YUV422 data, size, stride, pixel aspect, camera id,
// capture timestamp in image.timestamp_us) and the token that gives it back.
struct Frame {
  ImageView image;
  // Backend-private buffer token (V4L2: the mmap buffer index). Pass the frame back to release().
  std::uint32_t buffer = 0;
  // Frame counter of the backend: the driver's sequence number on V4L2 (gaps mean dropped or
  // drained frames), the frame's index in the recording for replay.
  std::uint64_t sequence = 0;
  // Frames the backend skipped to hand out this one (drain to the newest frame): 0 when the caller
  // keeps up.
  std::uint32_t dropped = 0;
  // V4L2 USERPTR streaming: the id of the caller-provided buffer the driver wrote this frame into
  // (BufferProvider, v4l2.h); kNoUserBuffer for every other backend.
  std::uint32_t userBuffer = kNoUserBuffer;
  // Who handed it out; release() checks it. Null for a frame that holds nothing.
  const void* owner = nullptr;

  bool held() const { return owner != nullptr; }
};

enum class WaitStatus : std::uint8_t {
  Frame,    // a frame was delivered
  Timeout,  // no frame within the timeout (or, in stepped replay, no step requested)
  End,      // the recording is over (replay only; a live camera never ends)
};

// Camera controls. Values are the driver's integer units (V4L2 ranges, as NAOqi's ALVideoDevice
// parameters): booleans are 0 / 1.
enum class Control : std::uint8_t {
  AutoExposure,      // 1 auto, 0 manual
  Exposure,          // manual exposure time (driver units; V4L2_CID_EXPOSURE)
  Gain,              // V4L2_CID_GAIN
  AutoWhiteBalance,  // 1 auto, 0 manual
  WhiteBalance,  // colour temperature / manual balance (V4L2_CID_WHITE_BALANCE_TEMPERATURE, DO_WHITE_BALANCE on the V3)
  Brightness,    // V4L2_CID_BRIGHTNESS
  Contrast,      // V4L2_CID_CONTRAST
  Saturation,    // V4L2_CID_SATURATION
  HorizontalFlip,  // V4L2_CID_HFLIP
  VerticalFlip,    // V4L2_CID_VFLIP
};
const char* toString(Control c);

// Any failure of a backend: a device that cannot be opened or configured, an ioctl that fails, a
// vanished device, a bad recording. what() names the device or file (and the byte offset for files).
class CameraError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Camera {
 public:
  virtual ~Camera() = default;
  Camera() = default;
  Camera(const Camera&) = delete;
  Camera& operator=(const Camera&) = delete;

  // Starts streaming. Calling it twice is harmless.
  virtual void start() = 0;
  // Waits up to timeout_ms (0: do not wait; negative: wait without limit) for the next frame. On
  // WaitStatus::Frame, `frame` holds a buffer until release(frame). Throws CameraError on device
  // errors (including a device that vanished).
  virtual WaitStatus waitFrame(Frame& frame, int timeout_ms) = 0;
  // Gives a frame's buffer back and clears `frame`. Releasing an empty frame does nothing; a frame
  // of another camera, or released twice, throws CameraError.
  virtual void release(Frame& frame) = 0;
  // Sets a control. Throws CameraError if the backend or device does not support it or refuses it.
  // Replay backends accept and record the value (they cannot change recorded pixels).
  virtual void setControl(Control c, int value) = 0;
  // The last value set or read back; throws CameraError when unknown.
  virtual int getControl(Control c) = 0;
  // Which of the robot's cameras the next frames come from. On a Nao V3 (one device, two sensors)
  // selectCamera() switches the sensor; on V4 and later each camera is its own device and
  // selectCamera() throws CameraError unless `c` is the camera the backend was opened for.
  virtual CameraId camera() const = 0;
  virtual void selectCamera(CameraId c) = 0;
  // Stops streaming; frames still held become invalid. Calling it twice is harmless.
  virtual void stop() = 0;
  // A short description for messages: device path or file name and format.
  virtual std::string describe() const = 0;
};

// Holds a frame and releases it when it goes out of scope.
class ScopedFrame {
 public:
  explicit ScopedFrame(Camera& cam) : cam_(cam) {}
  ~ScopedFrame() {
    try {
      cam_.release(frame);
    } catch (...) {
    }
  }
  ScopedFrame(const ScopedFrame&) = delete;
  ScopedFrame& operator=(const ScopedFrame&) = delete;
  WaitStatus wait(int timeout_ms) {
    cam_.release(frame);
    return cam_.waitFrame(frame, timeout_ms);
  }
  Frame frame;

 private:
  Camera& cam_;
};

}  // namespace naovi::camera
