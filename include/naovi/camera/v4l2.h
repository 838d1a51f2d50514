// The robot's camera through Video4Linux2: streaming I/O into user buffers (V4L2_MEMORY_USERPTR) or the
// driver's mmap'd buffers (V4L2_MEMORY_MMAP), poll() with a timeout, drain to the newest frame, driver
// timestamps on naokit's monotonic clock, controls, and the Nao V3's camera switch.
//
//   naovi::camera::V4l2Options o;          // /dev/video0, 640x480 YUYV, 30 fps, 4 buffers
//   o.model = naovi::camera::NaoModel::V3;  // one device, two sensors switched over /dev/i2c-0
//   naovi::camera::V4l2Camera cam(o);
//   cam.start(); ... cam.waitFrame(f, 100) ... cam.release(f); ...
//
// Frames are views: no pixel is copied on the way out. With a BufferProvider (o.provider, e.g. the camera
// module's blackboard buffers) the driver writes each frame straight into a buffer the provider gave, and
// exchange() hands that buffer over to the caller for good (the backend queues a fresh one in its place):
// the frame never moves again. Without one, or on drivers that refuse USERPTR, frames are views of the
// driver's mmap'd buffers (docs/hardware.md, "Camera buffers"). Every system call goes through SysCalls,
// so the tests drive this exact code against a fake device (tests/naovi/camera).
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

// The system calls used for a device path: realSysCalls() unless installSysCalls() put another layer in
// front of that path. This is how tests run code that opens its own camera (the camera module, loaded by
// the broker) against the fake device; install before opening and remove (nullptr) after closing.
// Thread-safe; the installed object must outlive every camera opened through it.
SysCalls& sysCallsFor(const std::string& device);
void installSysCalls(const std::string& device, SysCalls* sys);

// Buffers the application owns, which the driver fills in place (V4L2_MEMORY_USERPTR). The backend asks
// for one buffer per driver slot when streaming starts and one more each time exchange() hands a filled
// buffer over to the caller; it gives back (giveBack) the buffers it still has when it stops for good
// (destruction) or when they go stale (a V3 camera switch). Called on the thread that uses the camera.
class BufferProvider {
 public:
  virtual ~BufferProvider() = default;
  struct Buffer {
    std::uint32_t id = kNoUserBuffer;  // the provider's name for it (Frame::userBuffer)
    std::uint8_t* data = nullptr;      // page-aligned (4096), at least V4l2Camera::userBufferBytes() bytes
  };
  // A free buffer for the camera `c` is going to fill; false when none is free now (readers hold them
  // all). Never blocks.
  virtual bool acquire(CameraId c, Buffer& out) = 0;
  virtual void giveBack(std::uint32_t id) = 0;
};

// How frames get from the driver to the caller.
enum class IoMode : std::uint8_t {
  Auto,     // USERPTR when a provider is given and the driver accepts it, otherwise MMAP
  Mmap,     // the driver's buffers, mmap'd (the frame is a view of them until release)
  UserPtr,  // the provider's buffers; CameraError if the driver refuses USERPTR
};
const char* toString(IoMode m);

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
  IoMode io = IoMode::Auto;
  BufferProvider* provider = nullptr;  // USERPTR buffers; must outlive the camera
};

// The V4L2 control ids each Control maps to, first found by VIDIOC_QUERYCTRL wins (docs/camera.md).
std::vector<std::uint32_t> v4l2ControlIds(Control c);

class V4l2Camera : public Camera {
 public:
  // Opens and configures the device (QUERYCAP, S_FMT, S_PARM, REQBUFS; for MMAP also QUERYBUF and mmap)
  // and, on a V3, selects options.camera. Throws CameraError naming the device and the failed step.
  explicit V4l2Camera(V4l2Options options = {}, SysCalls& sys = realSysCalls());
  ~V4l2Camera() override;

  // Queues every slot's buffer (USERPTR: asks the provider for the slots that have none) and streams.
  void start() override;
  // USERPTR: before waiting, slots without a buffer are refilled from the provider. When no slot is
  // queued because the provider had nothing to give, returns Timeout at once (the driver drops frames
  // meanwhile; nothing blocks); when the caller holds them all, throws CameraError as for MMAP.
  WaitStatus waitFrame(Frame& frame, int timeout_ms) override;
  // Gives the frame's buffer back to the driver (requeued as it is).
  void release(Frame& frame) override;
  // USERPTR only: the caller keeps the frame's buffer (Frame::userBuffer, now the caller's to publish or
  // give back to the provider) and the backend queues a fresh buffer from the provider in its slot.
  // Returns false, changing nothing (the frame is still held), when the provider has none free: the
  // caller then drops the frame with release(), so the driver always keeps its buffers. Clears `frame`
  // on success. Throws CameraError for an MMAP camera or a frame it does not hold.
  bool exchange(Frame& frame);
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
  // Bytes of one frame (stride x height) and of one USERPTR buffer (that, rounded up to 4096).
  std::size_t imageBytes() const { return imageSize_; }
  std::size_t userBufferBytes() const { return (imageSize_ + 4095) / 4096 * 4096; }
  IoMode ioMode() const { return io_; }  // Mmap or UserPtr once open
  int bufferCount() const { return static_cast<int>(buffers_.size()); }
  bool streaming() const { return streaming_; }
  const std::string& driver() const { return driver_; }

 private:
  // Empty: USERPTR slot without a buffer; Dequeued: has one, not queued; Queued: the driver has it;
  // Held: a frame the caller holds.
  enum class BufState : std::uint8_t { Empty, Dequeued, Queued, Held };
  struct Buffer {
    void* start = nullptr;
    std::size_t length = 0;
    BufState state = BufState::Dequeued;
    std::uint32_t userId = kNoUserBuffer;  // USERPTR: the provider's id of the buffer in this slot
    std::uint32_t generation = 0;          // USERPTR: switchGeneration_ when acquired
  };
  int xioctl(unsigned long request, void* arg);
  [[noreturn]] void fail(const std::string& what, int err) const;
  void queue(std::uint32_t index);
  bool fill(std::uint32_t index);  // USERPTR: acquire a buffer for an Empty slot and queue it if streaming
  void giveBackSlot(std::uint32_t index);
  std::uint32_t memoryType() const;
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
  IoMode io_ = IoMode::Mmap;
  std::uint32_t switchGeneration_ = 0;
  bool streaming_ = false;
  std::uint32_t controlIds_[16] = {};
  bool controlKnown_[16] = {};
};

}  // namespace naovi::camera
