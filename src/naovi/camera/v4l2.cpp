#include "naovi/camera/v4l2.h"

#include <fcntl.h>
#include <linux/i2c-dev.h>
#include <linux/i2c.h>
#include <linux/videodev2.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <map>
#include <mutex>

namespace naovi::camera {

namespace {

class RealSysCalls final : public SysCalls {
 public:
  int open(const char* path, int flags) override { return ::open(path, flags); }
  int close(int fd) override { return ::close(fd); }
  int ioctl(int fd, unsigned long request, void* arg) override { return ::ioctl(fd, request, arg); }
  void* mmap(void* addr, std::size_t length, int prot, int flags, int fd, off_t offset) override {
    return ::mmap(addr, length, prot, flags, fd, offset);
  }
  int munmap(void* addr, std::size_t length) override { return ::munmap(addr, length); }
  int poll(pollfd* fds, nfds_t n, int timeout_ms) override { return ::poll(fds, n, timeout_ms); }
  int clock_gettime(clockid_t clock, timespec* ts) override { return ::clock_gettime(clock, ts); }
};

std::string errnoName(int err) {
  const char* name = nullptr;
  switch (err) {
    case EAGAIN:
      name = "EAGAIN";
      break;
    case EINVAL:
      name = "EINVAL";
      break;
    case EIO:
      name = "EIO";
      break;
    case ENODEV:
      name = "ENODEV";
      break;
    case EBUSY:
      name = "EBUSY";
      break;
    case ENOENT:
      name = "ENOENT";
      break;
    case EACCES:
      name = "EACCES";
      break;
    case ERANGE:
      name = "ERANGE";
      break;
    case ENOMEM:
      name = "ENOMEM";
      break;
    case EPIPE:
      name = "EPIPE";
      break;
    default:
      break;
  }
  std::string s = name ? std::string(name) + ": " : std::string();
  return s + std::strerror(err);
}

std::string fourcc(std::uint32_t f) {
  std::string s;
  for (int i = 0; i < 4; ++i) s += static_cast<char>((f >> (8 * i)) & 0xff);
  return s;
}

constexpr std::uint8_t kI2cCameraAddress = 8;
constexpr std::uint8_t kI2cVersionRegister = 170;
constexpr std::uint8_t kI2cCameraRegister = 220;
constexpr int kMaxEioRetries = 8;

}  // namespace

SysCalls& realSysCalls() {
  static RealSysCalls sys;
  return sys;
}

namespace {
struct Installed {
  std::mutex mu;
  std::map<std::string, SysCalls*> byDevice;
};
Installed& installed() {
  static Installed i;
  return i;
}
}  // namespace

SysCalls& sysCallsFor(const std::string& device) {
  Installed& i = installed();
  std::lock_guard<std::mutex> lock(i.mu);
  auto it = i.byDevice.find(device);
  return it == i.byDevice.end() ? realSysCalls() : *it->second;
}

void installSysCalls(const std::string& device, SysCalls* sys) {
  Installed& i = installed();
  std::lock_guard<std::mutex> lock(i.mu);
  if (sys)
    i.byDevice[device] = sys;
  else
    i.byDevice.erase(device);
}

const char* toString(IoMode m) {
  switch (m) {
    case IoMode::Auto:
      return "auto";
    case IoMode::Mmap:
      return "mmap";
    case IoMode::UserPtr:
      return "userptr";
  }
  return "?";
}

std::vector<std::uint32_t> v4l2ControlIds(Control c) {
  switch (c) {
    case Control::AutoExposure:
      return {V4L2_CID_EXPOSURE_AUTO, V4L2_CID_AUTOGAIN};
    case Control::Exposure:
      return {V4L2_CID_EXPOSURE, V4L2_CID_EXPOSURE_ABSOLUTE};
    case Control::Gain:
      return {V4L2_CID_GAIN};
    case Control::AutoWhiteBalance:
      return {V4L2_CID_AUTO_WHITE_BALANCE};
    case Control::WhiteBalance:
      return {V4L2_CID_WHITE_BALANCE_TEMPERATURE, V4L2_CID_DO_WHITE_BALANCE};
    case Control::Brightness:
      return {V4L2_CID_BRIGHTNESS};
    case Control::Contrast:
      return {V4L2_CID_CONTRAST};
    case Control::Saturation:
      return {V4L2_CID_SATURATION};
    case Control::HorizontalFlip:
      return {V4L2_CID_HFLIP};
    case Control::VerticalFlip:
      return {V4L2_CID_VFLIP};
  }
  return {};
}

int V4l2Camera::xioctl(unsigned long request, void* arg) {
  int r;
  do {
    r = sys_.ioctl(fd_, request, arg);
  } while (r < 0 && errno == EINTR);
  return r;
}

void V4l2Camera::fail(const std::string& what, int err) const {
  std::string msg = options_.device + ": " + what + " failed (" + errnoName(err) + ")";
  if (err == ENODEV) msg += "; the device vanished";
  throw CameraError(msg);
}

V4l2Camera::V4l2Camera(V4l2Options options, SysCalls& sys)
    : options_(std::move(options)), sys_(sys), camera_(options_.camera) {
  if (!((options_.width == 640 && options_.height == 480) || (options_.width == 320 && options_.height == 240)))
    throw CameraError(options_.device + ": unsupported size " + std::to_string(options_.width) + "x" +
                      std::to_string(options_.height) + " (640x480 or 320x240)");
  if (options_.buffers < 2 || options_.buffers > 8)
    throw CameraError(options_.device + ": " + std::to_string(options_.buffers) + " buffers requested (3 or 4)");
  if (options_.fps <= 0) throw CameraError(options_.device + ": frame rate must be positive");
  fd_ = sys_.open(options_.device.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) fail("open", errno);
  try {
    v4l2_capability cap;
    std::memset(&cap, 0, sizeof cap);
    if (xioctl(VIDIOC_QUERYCAP, &cap) < 0) fail("VIDIOC_QUERYCAP", errno);
    driver_ = reinterpret_cast<const char*>(cap.driver);
    const std::uint32_t caps = (cap.capabilities & V4L2_CAP_DEVICE_CAPS) ? cap.device_caps : cap.capabilities;
    if (!(caps & V4L2_CAP_VIDEO_CAPTURE))
      throw CameraError(options_.device + ": driver '" + driver_ + "' is not a video capture device");
    if (!(caps & V4L2_CAP_STREAMING))
      throw CameraError(options_.device + ": driver '" + driver_ + "' does not support streaming I/O (mmap)");

    if (options_.model == NaoModel::V3) switchSensor(camera_);

    v4l2_format fmt;
    std::memset(&fmt, 0, sizeof fmt);
    fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    fmt.fmt.pix.width = static_cast<std::uint32_t>(options_.width);
    fmt.fmt.pix.height = static_cast<std::uint32_t>(options_.height);
    fmt.fmt.pix.pixelformat = V4L2_PIX_FMT_YUYV;
    fmt.fmt.pix.field = V4L2_FIELD_NONE;
    if (xioctl(VIDIOC_S_FMT, &fmt) < 0) fail("VIDIOC_S_FMT", errno);
    // Drivers adjust what they cannot do instead of failing: check what was granted.
    if (fmt.fmt.pix.pixelformat != V4L2_PIX_FMT_YUYV ||
        fmt.fmt.pix.width != static_cast<std::uint32_t>(options_.width) ||
        fmt.fmt.pix.height != static_cast<std::uint32_t>(options_.height))
      throw CameraError(options_.device + ": VIDIOC_S_FMT asked for YUYV " + std::to_string(options_.width) + "x" +
                        std::to_string(options_.height) + ", the driver granted " + fourcc(fmt.fmt.pix.pixelformat) +
                        " " + std::to_string(fmt.fmt.pix.width) + "x" + std::to_string(fmt.fmt.pix.height));
    stride_ = fmt.fmt.pix.bytesperline ? static_cast<int>(fmt.fmt.pix.bytesperline) : 2 * options_.width;
    if (stride_ < 2 * options_.width)
      throw CameraError(options_.device + ": driver reports " + std::to_string(stride_) +
                        " bytes per line for a YUYV row of " + std::to_string(2 * options_.width) + " bytes");
    imageSize_ = static_cast<std::size_t>(stride_) * static_cast<std::size_t>(options_.height);

    v4l2_streamparm parm;
    std::memset(&parm, 0, sizeof parm);
    parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    parm.parm.capture.timeperframe.numerator = 1;
    parm.parm.capture.timeperframe.denominator = static_cast<std::uint32_t>(options_.fps);
    if (xioctl(VIDIOC_S_PARM, &parm) < 0) fail("VIDIOC_S_PARM (" + std::to_string(options_.fps) + " fps)", errno);

    if (options_.io == IoMode::UserPtr && !options_.provider)
      throw CameraError(options_.device + ": USERPTR streaming needs a buffer provider (V4l2Options::provider)");
    v4l2_requestbuffers req;
    if (options_.provider && options_.io != IoMode::Mmap) {
      // Whether the driver can stream into user buffers is learnt by asking (the V4L2 spec: REQBUFS with
      // V4L2_MEMORY_USERPTR fails with EINVAL when it cannot).
      std::memset(&req, 0, sizeof req);
      req.count = static_cast<std::uint32_t>(options_.buffers);
      req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      req.memory = V4L2_MEMORY_USERPTR;
      if (xioctl(VIDIOC_REQBUFS, &req) == 0) {
        io_ = IoMode::UserPtr;
      } else {
        const int err = errno;
        if (options_.io == IoMode::UserPtr || err != EINVAL) fail("VIDIOC_REQBUFS (USERPTR)", err);
      }
    }
    if (io_ == IoMode::UserPtr) {
      if (req.count < 2)
        throw CameraError(options_.device + ": VIDIOC_REQBUFS (USERPTR) granted " + std::to_string(req.count) +
                          " buffers (at least 2 are needed)");
      buffers_.resize(req.count);
      for (Buffer& b : buffers_) b.state = BufState::Empty;  // filled from the provider by start()
      return;
    }
    std::memset(&req, 0, sizeof req);
    req.count = static_cast<std::uint32_t>(options_.buffers);
    req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    req.memory = V4L2_MEMORY_MMAP;
    if (xioctl(VIDIOC_REQBUFS, &req) < 0) fail("VIDIOC_REQBUFS", errno);
    if (req.count < 2)
      throw CameraError(options_.device + ": VIDIOC_REQBUFS granted " + std::to_string(req.count) +
                        " buffers (at least 2 are needed)");
    buffers_.resize(req.count);
    for (std::uint32_t i = 0; i < req.count; ++i) {
      v4l2_buffer b;
      std::memset(&b, 0, sizeof b);
      b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      b.memory = V4L2_MEMORY_MMAP;
      b.index = i;
      if (xioctl(VIDIOC_QUERYBUF, &b) < 0) fail("VIDIOC_QUERYBUF " + std::to_string(i), errno);
      if (b.length < imageSize_)
        throw CameraError(options_.device + ": buffer " + std::to_string(i) + " has " + std::to_string(b.length) +
                          " bytes, a frame needs " + std::to_string(imageSize_));
      void* p = sys_.mmap(nullptr, b.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, static_cast<off_t>(b.m.offset));
      if (p == MAP_FAILED) fail("mmap of buffer " + std::to_string(i), errno);
      buffers_[i].start = p;
      buffers_[i].length = b.length;
    }
  } catch (...) {
    closeAll();
    throw;
  }
}

V4l2Camera::~V4l2Camera() {
  try {
    stop();
  } catch (...) {
  }
  closeAll();
}

void V4l2Camera::closeAll() {
  if (io_ == IoMode::Mmap)
    for (Buffer& b : buffers_)
      if (b.start) sys_.munmap(b.start, b.length), b.start = nullptr;
  if (fd_ >= 0 && !buffers_.empty()) {
    v4l2_requestbuffers req;
    std::memset(&req, 0, sizeof req);
    req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    req.memory = memoryType();
    xioctl(VIDIOC_REQBUFS, &req);  // count 0 frees the buffers; errors do not matter here
  }
  if (fd_ >= 0) sys_.close(fd_);
  fd_ = -1;
  // User buffers go back only once the driver can no longer write into them (after the close).
  if (io_ == IoMode::UserPtr)
    for (std::uint32_t i = 0; i < buffers_.size(); ++i) giveBackSlot(i);
  buffers_.clear();
}

std::uint32_t V4l2Camera::memoryType() const { return io_ == IoMode::UserPtr ? V4L2_MEMORY_USERPTR : V4L2_MEMORY_MMAP; }

void V4l2Camera::giveBackSlot(std::uint32_t index) {
  Buffer& b = buffers_[index];
  if (b.userId == kNoUserBuffer) return;
  const std::uint32_t id = b.userId;
  b.userId = kNoUserBuffer;
  b.start = nullptr;
  b.length = 0;
  b.state = BufState::Empty;
  options_.provider->giveBack(id);
}

bool V4l2Camera::fill(std::uint32_t index) {
  Buffer& b = buffers_[index];
  BufferProvider::Buffer pb;
  if (!options_.provider->acquire(camera_, pb)) return false;
  if (!pb.data || reinterpret_cast<std::uintptr_t>(pb.data) % 4096 != 0) {
    options_.provider->giveBack(pb.id);
    throw CameraError(options_.device + ": the buffer provider gave a buffer that is not page-aligned (USERPTR)");
  }
  b.start = pb.data;
  b.length = userBufferBytes();
  b.userId = pb.id;
  b.generation = switchGeneration_;
  b.state = BufState::Dequeued;
  if (streaming_) queue(index);
  return true;
}

std::string V4l2Camera::describe() const {
  return options_.device + " (V4L2 " + driver_ + ", " + toString(io_) + ", YUYV " + std::to_string(options_.width) +
         "x" + std::to_string(options_.height) + ", " + naovi::toString(camera_) + " camera" +
         (options_.model == NaoModel::V3 ? ", Nao V3 switch)" : ")");
}

void V4l2Camera::queue(std::uint32_t index) {
  v4l2_buffer b;
  std::memset(&b, 0, sizeof b);
  b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  b.memory = memoryType();
  b.index = index;
  if (io_ == IoMode::UserPtr) {
    b.m.userptr = reinterpret_cast<unsigned long>(buffers_[index].start);
    b.length = static_cast<std::uint32_t>(buffers_[index].length);
  }
  if (xioctl(VIDIOC_QBUF, &b) < 0) fail("VIDIOC_QBUF " + std::to_string(index), errno);
  buffers_[index].state = BufState::Queued;
}

void V4l2Camera::start() {
  if (streaming_) return;
  if (fd_ < 0) throw CameraError(options_.device + ": closed");
  for (std::uint32_t i = 0; i < buffers_.size(); ++i) {
    Buffer& b = buffers_[i];
    if (io_ == IoMode::UserPtr && b.state == BufState::Dequeued && b.generation != switchGeneration_)
      giveBackSlot(i);                        // acquired for the other camera before a V3 switch
    if (b.state == BufState::Empty) fill(i);  // not streaming yet: fill() does not queue
    if (b.state == BufState::Dequeued) queue(i);
  }
  int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (xioctl(VIDIOC_STREAMON, &type) < 0) fail("VIDIOC_STREAMON", errno);
  streaming_ = true;
}

void V4l2Camera::stop() {
  if (!streaming_) return;
  streaming_ = false;
  int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  // STREAMOFF takes every buffer out of the driver's queues; held ones become invalid.
  const int r = xioctl(VIDIOC_STREAMOFF, &type);
  const int err = errno;
  for (Buffer& b : buffers_)
    if (b.state != BufState::Empty) b.state = BufState::Dequeued;
  if (r < 0) fail("VIDIOC_STREAMOFF", err);
}

std::int64_t V4l2Camera::toMonotonicMicros(const void* p) {
  const auto* b = static_cast<const v4l2_buffer*>(p);
  const std::int64_t t =
      static_cast<std::int64_t>(b->timestamp.tv_sec) * 1000000 + static_cast<std::int64_t>(b->timestamp.tv_usec);
  timespec mono{};
  sys_.clock_gettime(CLOCK_MONOTONIC, &mono);
  const std::int64_t now = static_cast<std::int64_t>(mono.tv_sec) * 1000000 + mono.tv_nsec / 1000;
  if (t == 0) return now;  // the driver gave no time: the time of dequeueing
  const std::uint32_t kind = b->flags & V4L2_BUF_FLAG_TIMESTAMP_MASK;
  if (kind == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC) return t;  // already naokit's clock
  // Older drivers (the Nao V3's 2.6 kernel) stamp with gettimeofday(): shift by realtime - monotonic.
  timespec real{};
  sys_.clock_gettime(CLOCK_REALTIME, &real);
  const std::int64_t realNow = static_cast<std::int64_t>(real.tv_sec) * 1000000 + real.tv_nsec / 1000;
  return t - (realNow - now);
}

WaitStatus V4l2Camera::waitFrame(Frame& frame, int timeout_ms) {
  if (!streaming_) throw CameraError(options_.device + ": waitFrame() while not streaming (call start())");
  if (frame.held()) throw CameraError(options_.device + ": waitFrame() into a frame that still holds a buffer");
  bool anyQueued = false, anyEmpty = false;
  for (std::uint32_t i = 0; i < buffers_.size(); ++i) {
    if (buffers_[i].state == BufState::Empty) fill(i);
    anyQueued = anyQueued || buffers_[i].state == BufState::Queued;
    anyEmpty = anyEmpty || buffers_[i].state == BufState::Empty;
  }
  // The provider had no buffer to give (readers hold them): the driver drops frames until one is free.
  // Never poll() then: a V4L2 device with nothing queued reports POLLERR.
  if (!anyQueued && anyEmpty) return WaitStatus::Timeout;
  if (!anyQueued)
    throw CameraError(options_.device + ": all " + std::to_string(buffers_.size()) +
                      " buffers are held by the caller; release a frame first");

  timespec t0{};
  sys_.clock_gettime(CLOCK_MONOTONIC, &t0);
  const std::int64_t start_us = static_cast<std::int64_t>(t0.tv_sec) * 1000000 + t0.tv_nsec / 1000;
  int eioCount = 0;
  v4l2_buffer got;
  bool have = false;
  std::uint32_t dropped = 0;
  for (;;) {
    int remaining = timeout_ms;
    if (timeout_ms > 0) {
      timespec t{};
      sys_.clock_gettime(CLOCK_MONOTONIC, &t);
      const std::int64_t now = static_cast<std::int64_t>(t.tv_sec) * 1000000 + t.tv_nsec / 1000;
      const std::int64_t left = static_cast<std::int64_t>(timeout_ms) * 1000 - (now - start_us);
      remaining = left <= 0 ? 0 : static_cast<int>((left + 999) / 1000);
    }
    pollfd pfd{fd_, POLLIN, 0};
    const int pr = sys_.poll(&pfd, 1, remaining);
    if (pr < 0) {
      if (errno == EINTR) continue;
      fail("poll", errno);
    }
    if (pr == 0) return WaitStatus::Timeout;
    if (pfd.revents & (POLLERR | POLLHUP | POLLNVAL)) {
      // Try a dequeue to learn the reason (ENODEV for a vanished device).
      v4l2_buffer b;
      std::memset(&b, 0, sizeof b);
      b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      b.memory = memoryType();
      if (xioctl(VIDIOC_DQBUF, &b) < 0) fail("poll reported an error; VIDIOC_DQBUF", errno);
      if (b.index >= buffers_.size())
        throw CameraError(options_.device + ": VIDIOC_DQBUF returned buffer " + std::to_string(b.index) + " of " +
                          std::to_string(buffers_.size()));
      buffers_[b.index].state = BufState::Dequeued;
      got = b;
      have = true;
    }
    // Dequeue everything that is ready; keep the newest, requeue the older ones.
    for (;;) {
      v4l2_buffer b;
      std::memset(&b, 0, sizeof b);
      b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      b.memory = memoryType();
      if (!(have && !options_.drainToNewest) && xioctl(VIDIOC_DQBUF, &b) == 0) {
        if (b.index >= buffers_.size())
          throw CameraError(options_.device + ": VIDIOC_DQBUF returned buffer " + std::to_string(b.index) + " of " +
                            std::to_string(buffers_.size()));
        buffers_[b.index].state = BufState::Dequeued;
        if (io_ == IoMode::UserPtr && b.m.userptr != reinterpret_cast<unsigned long>(buffers_[b.index].start))
          throw CameraError(options_.device + ": VIDIOC_DQBUF returned buffer " + std::to_string(b.index) +
                            " with another user pointer than was queued");
        // The driver marks bad data (V4L2_BUF_FLAG_ERROR), or the buffer is short: give it back.
        if ((b.flags & V4L2_BUF_FLAG_ERROR) || (b.bytesused != 0 && b.bytesused < imageSize_)) {
          queue(b.index);
          ++dropped;
          continue;
        }
        if (have) {
          queue(got.index);
          ++dropped;
        }
        got = b;
        have = true;
        if (!options_.drainToNewest) break;
        continue;
      }
      if (have && !options_.drainToNewest) break;
      const int err = errno;
      if (err == EAGAIN) break;  // nothing more ready
      if (err == EIO) {
        // A transient driver error (the V4L2 spec: "temporary problems like signal loss"): try again.
        if (++eioCount > kMaxEioRetries) fail("VIDIOC_DQBUF (" + std::to_string(eioCount) + " times)", err);
        continue;
      }
      fail("VIDIOC_DQBUF", err);
    }
    if (have) break;
    if (timeout_ms == 0) return WaitStatus::Timeout;
    // poll() said readable but nothing could be dequeued: wait again for the rest of the timeout.
  }
  Buffer& buf = buffers_[got.index];
  buf.state = BufState::Held;
  frame.image.data = static_cast<const std::uint8_t*>(buf.start);
  frame.image.width = options_.width;
  frame.image.height = options_.height;
  frame.image.stride = stride_;
  frame.image.format = PixelFormat::YUYV;
  frame.image.pixelAspect = 1.0f;
  frame.image.timestamp_us = toMonotonicMicros(&got);
  frame.image.camera = camera_;
  frame.buffer = got.index;
  frame.userBuffer = io_ == IoMode::UserPtr ? buf.userId : kNoUserBuffer;
  frame.sequence = got.sequence;
  frame.dropped = dropped;
  frame.owner = this;
  return WaitStatus::Frame;
}

void V4l2Camera::release(Frame& frame) {
  if (!frame.held()) return;
  if (frame.owner != this) throw CameraError(options_.device + ": release() of a frame from another camera");
  if (frame.buffer >= buffers_.size()) throw CameraError(options_.device + ": release() of an unknown buffer");
  Buffer& b = buffers_[frame.buffer];
  const std::uint32_t idx = frame.buffer;
  frame = Frame{};
  if (b.state != BufState::Held) {
    if (!streaming_ && b.state == BufState::Dequeued) return;  // stop() took it back already
    throw CameraError(options_.device + ": release() of buffer " + std::to_string(idx) + " that is not held");
  }
  b.state = BufState::Dequeued;
  if (io_ == IoMode::UserPtr && b.generation != switchGeneration_) {
    // Filled for the camera selected before a V3 switch: back to the provider, a fresh one instead.
    giveBackSlot(idx);
    if (streaming_) fill(idx);
    return;
  }
  if (streaming_) queue(idx);  // else queued again by start()
}

bool V4l2Camera::exchange(Frame& frame) {
  if (io_ != IoMode::UserPtr)
    throw CameraError(options_.device + ": exchange() needs USERPTR streaming (this camera uses " + toString(io_) +
                      ")");
  if (!frame.held() || frame.owner != this || frame.buffer >= buffers_.size() ||
      buffers_[frame.buffer].state != BufState::Held)
    throw CameraError(options_.device + ": exchange() of a frame this camera does not hold");
  const std::uint32_t idx = frame.buffer;
  BufferProvider::Buffer pb;
  if (!options_.provider->acquire(camera_, pb)) return false;
  if (!pb.data || reinterpret_cast<std::uintptr_t>(pb.data) % 4096 != 0) {
    options_.provider->giveBack(pb.id);
    throw CameraError(options_.device + ": the buffer provider gave a buffer that is not page-aligned (USERPTR)");
  }
  Buffer& b = buffers_[idx];
  frame = Frame{};  // the filled buffer is the caller's now
  b.start = pb.data;
  b.length = userBufferBytes();
  b.userId = pb.id;
  b.generation = switchGeneration_;
  b.state = BufState::Dequeued;
  if (streaming_) queue(idx);
  return true;
}

std::uint32_t V4l2Camera::controlId(Control c) {
  const auto k = static_cast<std::size_t>(c);
  if (controlKnown_[k]) return controlIds_[k];
  for (std::uint32_t id : v4l2ControlIds(c)) {
    v4l2_queryctrl q;
    std::memset(&q, 0, sizeof q);
    q.id = id;
    if (xioctl(VIDIOC_QUERYCTRL, &q) == 0 && !(q.flags & V4L2_CTRL_FLAG_DISABLED)) {
      controlIds_[k] = id;
      controlKnown_[k] = true;
      return id;
    }
    if (errno == ENODEV) fail("VIDIOC_QUERYCTRL", errno);
  }
  throw CameraError(options_.device + ": the driver '" + driver_ + "' has no control for " + toString(c));
}

void V4l2Camera::setControl(Control c, int value) {
  const std::uint32_t id = controlId(c);
  v4l2_queryctrl q;
  std::memset(&q, 0, sizeof q);
  q.id = id;
  if (xioctl(VIDIOC_QUERYCTRL, &q) < 0) fail(std::string("VIDIOC_QUERYCTRL for ") + toString(c), errno);
  int v = value;
  if (id == V4L2_CID_EXPOSURE_AUTO) v = value ? V4L2_EXPOSURE_AUTO : V4L2_EXPOSURE_MANUAL;
  if (q.type != V4L2_CTRL_TYPE_BUTTON && (v < q.minimum || v > q.maximum))
    throw CameraError(options_.device + ": " + toString(c) + " = " + std::to_string(value) + " is outside the range " +
                      std::to_string(q.minimum) + ".." + std::to_string(q.maximum) + " of control '" +
                      reinterpret_cast<const char*>(q.name) + "'");
  v4l2_control ctl;
  std::memset(&ctl, 0, sizeof ctl);
  ctl.id = id;
  ctl.value = v;
  if (xioctl(VIDIOC_S_CTRL, &ctl) < 0)
    fail(std::string("VIDIOC_S_CTRL ") + toString(c) + " = " + std::to_string(value), errno);
}

int V4l2Camera::getControl(Control c) {
  const std::uint32_t id = controlId(c);
  v4l2_control ctl;
  std::memset(&ctl, 0, sizeof ctl);
  ctl.id = id;
  if (xioctl(VIDIOC_G_CTRL, &ctl) < 0) fail(std::string("VIDIOC_G_CTRL ") + toString(c), errno);
  if (id == V4L2_CID_EXPOSURE_AUTO) return ctl.value == V4L2_EXPOSURE_MANUAL ? 0 : 1;
  return ctl.value;
}

void V4l2Camera::switchSensor(CameraId c) {
  const int i2c = sys_.open(options_.i2cDevice.c_str(), O_RDWR | O_CLOEXEC);
  if (i2c < 0)
    throw CameraError(options_.i2cDevice + ": cannot open for the V3 camera switch (" + errnoName(errno) + ")");
  auto i2cFail = [&](const std::string& what) {
    const int err = errno;
    sys_.close(i2c);
    throw CameraError(options_.i2cDevice + ": " + what + " failed (" + errnoName(err) + ")");
  };
  if (sys_.ioctl(i2c, I2C_SLAVE, reinterpret_cast<void*>(static_cast<unsigned long>(kI2cCameraAddress))) < 0)
    i2cFail("I2C_SLAVE 8");
  i2c_smbus_data data;
  std::memset(&data, 0, sizeof data);
  i2c_smbus_ioctl_data args;
  args.read_write = I2C_SMBUS_READ;
  args.command = kI2cVersionRegister;
  args.size = I2C_SMBUS_BYTE_DATA;
  args.data = &data;
  if (sys_.ioctl(i2c, I2C_SMBUS, &args) < 0) i2cFail("reading the board version (register 170)");
  if (data.byte < 2) {
    sys_.close(i2c);
    throw CameraError(options_.i2cDevice + ": board version " + std::to_string(data.byte) +
                      " at register 170 (a Nao V3 has at least 2): not the V3 camera switch");
  }
  std::memset(&data, 0, sizeof data);
  data.block[0] = 1;                           // length
  data.block[1] = c == CameraId::Top ? 1 : 2;  // 1 top, 2 bottom
  args.read_write = I2C_SMBUS_WRITE;
  args.command = kI2cCameraRegister;
  args.size = I2C_SMBUS_BLOCK_DATA;
  args.data = &data;
  if (sys_.ioctl(i2c, I2C_SMBUS, &args) < 0) i2cFail("writing the camera selection (register 220)");
  sys_.close(i2c);
  camera_ = c;
}

void V4l2Camera::selectCamera(CameraId c) {
  if (options_.model != NaoModel::V3) {
    if (c == camera_) return;
    throw CameraError(options_.device + " is the " + naovi::toString(camera_) +
                      " camera; on a Nao V4 or later each camera is its own device (open the other one)");
  }
  if (c == camera_) return;
  const bool wasStreaming = streaming_;
  // Streaming must stop while the sensor switches, or the frames shear. Buffers the caller holds stay
  // out of the queue (STREAMOFF leaves them with the caller) until they are released.
  std::vector<bool> held(buffers_.size());
  for (std::size_t i = 0; i < buffers_.size(); ++i) held[i] = buffers_[i].state == BufState::Held;
  if (wasStreaming) stop();
  for (std::size_t i = 0; i < buffers_.size(); ++i)
    if (held[i]) buffers_[i].state = BufState::Held;
  if (io_ == IoMode::UserPtr) {
    // The provider's buffers belong to one camera (the camera module: one blackboard key per camera):
    // the idle ones go back now, held ones when released; start() asks for the new camera's.
    ++switchGeneration_;
    for (std::uint32_t i = 0; i < buffers_.size(); ++i)
      if (buffers_[i].state == BufState::Dequeued) giveBackSlot(i);
  }
  switchSensor(c);
  if (options_.flipTopCamera) {
    const int flip = c == CameraId::Top ? 1 : 0;
    setControl(Control::VerticalFlip, flip);
    setControl(Control::HorizontalFlip, flip);
  }
  if (wasStreaming) start();
}

}  // namespace naovi::camera
