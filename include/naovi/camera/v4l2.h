// The robot's camera through Video4Linux2: mmap'd driver buffers, poll() with a timeout, drain to the
// newest frame, driver timestamps on naokit's monotonic clock, controls, and the Nao V3's camera switch.
//
//   naovi::camera::V4l2Options o;          // /dev/video0, 640x480 YUYV, 30 fps, 4 buffers
//   o.model = naovi::camera::NaoModel::V3;  // one device, two sensors switched over /dev/i2c-0
//   naovi::camera::V4l2Camera cam(o);
//   cam.start(); ... cam.waitFrame(f, 100) ... cam.release(f); ...
//
// Frames are views of the driver's mmap'd buffers: no pixel is copied on the way out. Every system call
// goes through SysCalls, so the tests drive this exact code against a fake device (tests/naovi/camera).
#pragma once

#include <poll.h>
#include <sys/types.h>

#include <cstddef>
#include <cstdint>
#include <ctime>
#include <string>
#include <vector>

#include "naovi/camera/camera.h"

namespace naovi::camera {

// The system calls the V4L2 backend makes, with the kernel's conventions: -1 (MAP_FAILED for mmap) and
// errno on failure. realSysCalls() forwards to the kernel.
class SysCalls {
 public:
  virtual ~SysCalls() = default;
  virtual int open(const char* path, int flags) = 0;
  virtual int close(int fd) = 0;
  virtual int ioctl(int fd, unsigned long request, void* arg) = 0;
  virtual void* mmap(void* addr, std::size_t length, int prot, int flags, int fd, off_t offset) = 0;
  virtual int munmap(void* addr, std::size_t length) = 0;
  virtual int poll(pollfd* fds, nfds_t n, int timeout_ms) = 0;
  virtual int clock_gettime(clockid_t clock, timespec* ts) = 0;
};
SysCalls& realSysCalls();

enum class NaoModel : std::uint8_t {
  V3,         // Nao V3: one /dev/video0, the sensor chosen over I2C (address 8, register 220)
  V4AndLater  // V4, V5, V6: each camera its own device (/dev/video0 top, /dev/video1 bottom)
};

struct V4l2Options {
  std::string device = "/dev/video0";
  int width = 640, height = 480;  // 640x480 or 320x240 (YUYV)
  int fps = 30;
  int buffers = 4;  // 3 or 4 (the driver may grant fewer; at least 2 are needed)
  NaoModel model = NaoModel::V4AndLater;
  // V4+: the camera this device is. V3: the camera selected when the backend opens.
  CameraId camera = CameraId::Top;
  std::string i2cDevice = "/dev/i2c-0";  // V3 camera switch
  // Hand out the newest frame the driver has, requeueing older ones (Frame::dropped counts them).
  bool drainToNewest = true;
  // V3: the top camera is mounted upside down; flip it in the sensor (as B-Human 2009 did).
  bool flipTopCamera = true;
};

// The V4L2 control ids each Control maps to, first found by VIDIOC_QUERYCTRL wins (docs/camera.md).
std::vector<std::uint32_t> v4l2ControlIds(Control c);

class V4l2Camera : public Camera {
 public:
  // Opens and configures the device (QUERYCAP, S_FMT, S_PARM, REQBUFS, QUERYBUF, mmap) and, on a V3,
  // selects options.camera. Throws CameraError naming the device and the failed step.
  explicit V4l2Camera(V4l2Options options = {}, SysCalls& sys = realSysCalls());
  ~V4l2Camera() override;

  void start() override;
  WaitStatus waitFrame(Frame& frame, int timeout_ms) override;
  void release(Frame& frame) override;
  void setControl(Control c, int value) override;
  int getControl(Control c) override;
  CameraId camera() const override { return camera_; }
  // V3: stops streaming, writes the camera number to register 220 of I2C device 8, sets the flip,
  // restarts streaming (frames still held stay valid and are requeued on release). V4+: throws unless c
  // is this device's camera.
  void selectCamera(CameraId c) override;
  void stop() override;
  std::string describe() const override;

  int stride() const { return stride_; }
  int bufferCount() const { return static_cast<int>(buffers_.size()); }
  bool streaming() const { return streaming_; }
  const std::string& driver() const { return driver_; }

 private:
  enum class BufState : std::uint8_t { Dequeued, Queued, Held };
  struct Buffer {
    void* start = nullptr;
    std::size_t length = 0;
    BufState state = BufState::Dequeued;
  };
  int xioctl(unsigned long request, void* arg);
  [[noreturn]] void fail(const std::string& what, int err) const;
  void queue(std::uint32_t index);
  void switchSensor(CameraId c);
  std::int64_t toMonotonicMicros(const void* v4l2buf);
  std::uint32_t controlId(Control c);
  void closeAll();

  V4l2Options options_;
  SysCalls& sys_;
  int fd_ = -1;
  CameraId camera_;
  std::string driver_;
  int stride_ = 0;
  std::size_t imageSize_ = 0;
  std::vector<Buffer> buffers_;
  bool streaming_ = false;
  std::uint32_t controlIds_[16] = {};
  bool controlKnown_[16] = {};
};

}  // namespace naovi::camera
