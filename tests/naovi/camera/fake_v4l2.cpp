#include "fake_v4l2.h"

#include <fcntl.h>
#include <linux/i2c-dev.h>
#include <linux/i2c.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

namespace fake {

namespace {
int failWith(int err) {
  errno = err;
  return -1;
}
}  // namespace

FakeV4l2::FakeV4l2() {
  // The OV7670 driver of the V3 as B-Human 2009 used it: plain exposure / gain / balance controls.
  controls[V4L2_CID_BRIGHTNESS] = {0, 255, 128, V4L2_CTRL_TYPE_INTEGER, "Brightness"};
  controls[V4L2_CID_CONTRAST] = {0, 127, 64, V4L2_CTRL_TYPE_INTEGER, "Contrast"};
  controls[V4L2_CID_SATURATION] = {0, 255, 128, V4L2_CTRL_TYPE_INTEGER, "Saturation"};
  controls[V4L2_CID_AUTOGAIN] = {0, 1, 1, V4L2_CTRL_TYPE_BOOLEAN, "Auto Gain"};
  controls[V4L2_CID_EXPOSURE] = {0, 510, 100, V4L2_CTRL_TYPE_INTEGER, "Exposure"};
  controls[V4L2_CID_GAIN] = {0, 127, 32, V4L2_CTRL_TYPE_INTEGER, "Gain"};
  controls[V4L2_CID_AUTO_WHITE_BALANCE] = {0, 1, 1, V4L2_CTRL_TYPE_BOOLEAN, "White Balance, Automatic"};
  controls[V4L2_CID_DO_WHITE_BALANCE] = {0, 255, 0, V4L2_CTRL_TYPE_INTEGER, "Do White Balance"};
  controls[V4L2_CID_HFLIP] = {0, 1, 0, V4L2_CTRL_TYPE_BOOLEAN, "Horizontal Flip"};
  controls[V4L2_CID_VFLIP] = {0, 1, 0, V4L2_CTRL_TYPE_BOOLEAN, "Vertical Flip"};
}

void FakeV4l2::failNext(unsigned long request, int err, int times) {
  for (int i = 0; i < times; ++i) failures_[request].push_back(err);
}

void FakeV4l2::produce(int n, std::uint32_t flags) {
  for (int k = 0; k < n; ++k) {
    const std::uint32_t seq = sequence++;
    if (!streaming || incoming.empty()) continue;  // dropped by the driver
    const std::uint32_t i = incoming.front();
    incoming.pop_front();
    Buf& b = bufs[i];
    std::uint8_t* out = memory == V4L2_MEMORY_USERPTR ? b.user : b.mem.data();
    // A recognisable pattern: every byte of row r is (seq + r) & 0xff.
    for (std::uint32_t r = 0; r < height; ++r)
      std::memset(out + static_cast<std::size_t>(r) * bytesPerLine, pattern(seq, r), bytesPerLine);
    written.push_back({seq, out, static_cast<std::size_t>(bytesPerLine) * height});
    b.info.sequence = seq;
    b.info.bytesused = bytesPerLine * height;
    const std::int64_t t = realtimeTimestamps ? mono_us + realtimeOffset_us : mono_us;
    b.info.timestamp.tv_sec = static_cast<decltype(b.info.timestamp.tv_sec)>(t / 1000000);
    b.info.timestamp.tv_usec = static_cast<decltype(b.info.timestamp.tv_usec)>(t % 1000000);
    b.info.flags = (realtimeTimestamps ? V4L2_BUF_FLAG_TIMESTAMP_UNKNOWN : V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC) | flags;
    b.state = Buf::Done;
    done.push_back(i);
    mono_us += 33'333;
  }
}

int FakeV4l2::open(const char* path, int flags) {
  calls.push_back(std::string("open ") + path);
  if (vanished) return failWith(ENODEV);
  if (path == videoPath) {
    if (!(flags & O_NONBLOCK)) return failWith(EINVAL);  // the backend must open non-blocking
    ++openFds;
    return kVideoFd;
  }
  if (path == i2cPath) {
    ++openFds;
    return kI2cFd;
  }
  return failWith(ENOENT);
}

int FakeV4l2::close(int fd) {
  calls.push_back(fd == kVideoFd ? "close video" : "close i2c");
  if (fd != kVideoFd && fd != kI2cFd) return failWith(EBADF);
  --openFds;
  if (fd == kVideoFd) streaming = false;
  return 0;
}

int FakeV4l2::ioctl(int fd, unsigned long request, void* arg) {
  auto f = failures_.find(request);
  if (f != failures_.end() && !f->second.empty()) {
    const int err = f->second.front();
    f->second.pop_front();
    calls.push_back("fail " + std::to_string(err));
    return failWith(err);
  }
  if (fd == kVideoFd) return videoIoctl(request, arg);
  if (fd == kI2cFd) return i2cIoctl(request, arg);
  return failWith(EBADF);
}

int FakeV4l2::videoIoctl(unsigned long request, void* arg) {
  if (vanished) return failWith(ENODEV);
  switch (request) {
    case VIDIOC_QUERYCAP: {
      calls.push_back("QUERYCAP");
      auto* cap = static_cast<v4l2_capability*>(arg);
      std::memset(cap, 0, sizeof *cap);
      std::strcpy(reinterpret_cast<char*>(cap->driver), "fake");
      std::strcpy(reinterpret_cast<char*>(cap->card), "naokit fake camera");
      cap->capabilities = capabilities | V4L2_CAP_DEVICE_CAPS;
      cap->device_caps = capabilities;
      return 0;
    }
    case VIDIOC_S_FMT: {
      auto* fmt = static_cast<v4l2_format*>(arg);
      if (fmt->type != V4L2_BUF_TYPE_VIDEO_CAPTURE) return failWith(EINVAL);
      if (streaming) return failWith(EBUSY);
      // Like real drivers: adjust to the nearest supported size rather than fail.
      std::uint32_t w = sizes.back().first, h = sizes.back().second;
      for (auto& s : sizes)
        if (s.first == fmt->fmt.pix.width && s.second == fmt->fmt.pix.height) w = s.first, h = s.second;
      fmt->fmt.pix.width = w;
      fmt->fmt.pix.height = h;
      fmt->fmt.pix.pixelformat = V4L2_PIX_FMT_YUYV;
      fmt->fmt.pix.bytesperline = 2 * w + extraBytesPerLine;
      fmt->fmt.pix.sizeimage = fmt->fmt.pix.bytesperline * h;
      width = w;
      height = h;
      bytesPerLine = fmt->fmt.pix.bytesperline;
      calls.push_back("S_FMT " + std::to_string(w) + "x" + std::to_string(h));
      return 0;
    }
    case VIDIOC_S_PARM: {
      auto* p = static_cast<v4l2_streamparm*>(arg);
      if (p->type != V4L2_BUF_TYPE_VIDEO_CAPTURE) return failWith(EINVAL);
      fpsNum = p->parm.capture.timeperframe.numerator;
      fpsDen = p->parm.capture.timeperframe.denominator;
      p->parm.capture.capability = V4L2_CAP_TIMEPERFRAME;
      calls.push_back("S_PARM " + std::to_string(fpsNum) + "/" + std::to_string(fpsDen));
      return 0;
    }
    case VIDIOC_REQBUFS: {
      auto* r = static_cast<v4l2_requestbuffers*>(arg);
      if (r->type != V4L2_BUF_TYPE_VIDEO_CAPTURE) return failWith(EINVAL);
      if (r->memory != V4L2_MEMORY_MMAP && !(r->memory == V4L2_MEMORY_USERPTR && userptrSupported))
        return failWith(EINVAL);
      if (streaming) return failWith(EBUSY);
      for (auto& b : bufs)
        if (b.mapped && r->count > 0) return failWith(EBUSY);
      r->count = std::min(r->count, maxBuffers);
      memory = r->memory;
      calls.push_back(std::string("REQBUFS ") + (memory == V4L2_MEMORY_USERPTR ? "USERPTR " : "") +
                      std::to_string(r->count));
      bufs.assign(r->count, Buf{});
      incoming.clear();
      done.clear();
      for (std::uint32_t i = 0; i < r->count; ++i) {
        if (memory == V4L2_MEMORY_MMAP) bufs[i].mem.assign(static_cast<std::size_t>(bytesPerLine) * height, 0);
        bufs[i].info.index = i;
        bufs[i].info.length = bytesPerLine * height;
        bufs[i].info.m.offset = i * 0x100000;
      }
      return 0;
    }
    case VIDIOC_QUERYBUF: {
      auto* b = static_cast<v4l2_buffer*>(arg);
      if (b->index >= bufs.size()) return failWith(EINVAL);
      calls.push_back("QUERYBUF " + std::to_string(b->index));
      *b = bufs[b->index].info;
      b->type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      b->memory = memory;
      return 0;
    }
    case VIDIOC_QBUF: {
      auto* b = static_cast<v4l2_buffer*>(arg);
      if (b->index >= bufs.size() || b->memory != memory) return failWith(EINVAL);
      if (bufs[b->index].state != Buf::User) return failWith(EINVAL);  // queued twice
      if (memory == V4L2_MEMORY_USERPTR) {
        // The buffer must hold a frame; drivers that DMA into it want it page-aligned.
        if (b->m.userptr == 0 || b->length < bytesPerLine * height) return failWith(EINVAL);
        if (userptrPageAligned && b->m.userptr % 4096 != 0) return failWith(EINVAL);
        bufs[b->index].user = reinterpret_cast<std::uint8_t*>(b->m.userptr);
        bufs[b->index].userHistory.push_back(bufs[b->index].user);
        bufs[b->index].info.m.userptr = b->m.userptr;
        bufs[b->index].info.length = b->length;
      }
      calls.push_back("QBUF " + std::to_string(b->index));
      bufs[b->index].state = Buf::Queued;
      incoming.push_back(b->index);
      return 0;
    }
    case VIDIOC_DQBUF: {
      auto* b = static_cast<v4l2_buffer*>(arg);
      if (!streaming || b->memory != memory) return failWith(EINVAL);
      if (done.empty()) return failWith(EAGAIN);
      const std::uint32_t i = done.front();
      done.pop_front();
      bufs[i].state = Buf::User;
      *b = bufs[i].info;
      b->type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      b->memory = memory;
      calls.push_back("DQBUF " + std::to_string(i));
      return 0;
    }
    case VIDIOC_STREAMON:
      if (*static_cast<int*>(arg) != V4L2_BUF_TYPE_VIDEO_CAPTURE) return failWith(EINVAL);
      calls.push_back("STREAMON");
      streaming = true;
      return 0;
    case VIDIOC_STREAMOFF:
      if (*static_cast<int*>(arg) != V4L2_BUF_TYPE_VIDEO_CAPTURE) return failWith(EINVAL);
      calls.push_back("STREAMOFF");
      streaming = false;
      for (auto& b : bufs) b.state = Buf::User;  // the spec: all buffers leave both queues
      incoming.clear();
      done.clear();
      return 0;
    case VIDIOC_QUERYCTRL: {
      auto* q = static_cast<v4l2_queryctrl*>(arg);
      auto it = controls.find(q->id);
      if (it == controls.end()) return failWith(EINVAL);
      const std::uint32_t id = q->id;
      std::memset(q, 0, sizeof *q);
      q->id = id;
      q->type = it->second.type;
      q->minimum = it->second.minimum;
      q->maximum = it->second.maximum;
      q->step = 1;
      std::strncpy(reinterpret_cast<char*>(q->name), it->second.name.c_str(), sizeof q->name - 1);
      return 0;
    }
    case VIDIOC_S_CTRL: {
      auto* c = static_cast<v4l2_control*>(arg);
      auto it = controls.find(c->id);
      if (it == controls.end()) return failWith(EINVAL);
      if (c->value < it->second.minimum || c->value > it->second.maximum) return failWith(ERANGE);
      it->second.value = c->value;
      calls.push_back("S_CTRL " + it->second.name + "=" + std::to_string(c->value));
      return 0;
    }
    case VIDIOC_G_CTRL: {
      auto* c = static_cast<v4l2_control*>(arg);
      auto it = controls.find(c->id);
      if (it == controls.end()) return failWith(EINVAL);
      c->value = it->second.value;
      return 0;
    }
    default:
      return failWith(ENOTTY);
  }
}

int FakeV4l2::i2cIoctl(unsigned long request, void* arg) {
  if (vanished) return failWith(ENODEV);
  if (request == I2C_SLAVE) {
    i2cSlave = static_cast<int>(reinterpret_cast<unsigned long>(arg));
    calls.push_back("I2C_SLAVE " + std::to_string(i2cSlave));
    return 0;
  }
  if (request == I2C_SMBUS) {
    auto* a = static_cast<i2c_smbus_ioctl_data*>(arg);
    if (i2cSlave != 8) return failWith(ENXIO);  // nothing answers at another address
    if (a->read_write == I2C_SMBUS_READ && a->size == I2C_SMBUS_BYTE_DATA && a->command == 170) {
      a->data->byte = boardVersion;
      calls.push_back("SMBUS read 170");
      return 0;
    }
    if (a->read_write == I2C_SMBUS_WRITE && a->size == I2C_SMBUS_BLOCK_DATA && a->command == 220 &&
        a->data->block[0] == 1) {
      if (streaming) calls.push_back("ERROR: camera switched while streaming");
      cameraWrites.push_back(a->data->block[1]);
      calls.push_back("SMBUS write 220 " + std::to_string(a->data->block[1]));
      return 0;
    }
    return failWith(EIO);
  }
  return failWith(ENOTTY);
}

void* FakeV4l2::mmap(void*, std::size_t length, int prot, int flags, int fd, off_t offset) {
  if (vanished) {
    errno = ENODEV;
    return MAP_FAILED;
  }
  const std::size_t i = static_cast<std::size_t>(offset) / 0x100000;
  if (fd != kVideoFd || memory != V4L2_MEMORY_MMAP || i >= bufs.size() ||
      static_cast<std::size_t>(offset) % 0x100000 != 0 || length != bufs[i].info.length || !(flags & MAP_SHARED) ||
      !(prot & PROT_READ)) {
    errno = EINVAL;
    return MAP_FAILED;
  }
  bufs[i].mapped = true;
  calls.push_back("mmap " + std::to_string(i));
  return bufs[i].mem.data();
}

int FakeV4l2::munmap(void* addr, std::size_t) {
  for (std::size_t i = 0; i < bufs.size(); ++i)
    if (bufs[i].mem.data() == addr) {
      bufs[i].mapped = false;
      calls.push_back("munmap " + std::to_string(i));
      return 0;
    }
  return failWith(EINVAL);
}

int FakeV4l2::poll(pollfd* fds, nfds_t n, int timeout_ms) {
  pollTimeouts.push_back(timeout_ms);
  if (n != 1 || fds[0].fd != kVideoFd) return failWith(EINVAL);
  if (vanished) {
    fds[0].revents = POLLERR | POLLHUP;
    return 1;
  }
  if (streaming && incoming.empty() && done.empty()) {
    // videobuf2: polling a streaming queue with no buffer queued reports an error at once.
    calls.push_back("ERROR: poll with no buffer queued");
    fds[0].revents = POLLERR;
    return 1;
  }
  if (done.empty() && onPoll) onPoll(*this);
  if (!done.empty()) {
    fds[0].revents = POLLIN;
    return 1;
  }
  fds[0].revents = 0;
  if (timeout_ms > 0) mono_us += static_cast<std::int64_t>(timeout_ms) * 1000;
  return 0;
}

int FakeV4l2::clock_gettime(clockid_t clock, timespec* ts) {
  const std::int64_t t = clock == CLOCK_REALTIME ? mono_us + realtimeOffset_us : mono_us;
  ts->tv_sec = static_cast<decltype(ts->tv_sec)>(t / 1000000);
  ts->tv_nsec = static_cast<decltype(ts->tv_nsec)>((t % 1000000) * 1000);
  return 0;
}

}  // namespace fake
