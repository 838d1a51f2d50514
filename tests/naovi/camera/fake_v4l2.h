// A fake V4L2 device (and the Nao V3's I2C camera switch) behind naovi::camera::SysCalls, with the
// kernel's semantics: mmap'd buffers or user pointers (V4L2_MEMORY_USERPTR: produce() writes into the
// caller's memory at the queued address, as a driver's DMA would), QBUF / DQBUF queues, non-blocking DQBUF (EAGAIN),
// STREAMOFF emptying the queues, driver timestamps and sequence numbers, controls with ranges, error injection and a
// device that vanishes (ENODEV). Frames arrive only when the test calls produce() (or from the onPoll hook, "while" the
// backend waits), so every test is deterministic.
#pragma once

#include <linux/videodev2.h>

#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "naovi/camera/v4l2.h"

namespace fake {

struct FakeControl {
  std::int32_t minimum = 0, maximum = 255, value = 0;
  std::uint32_t type = V4L2_CTRL_TYPE_INTEGER;
  std::string name;
};

class FakeV4l2 : public naovi::camera::SysCalls {
 public:
  FakeV4l2();

  // Device description.
  std::string videoPath = "/dev/video0";
  std::string i2cPath = "/dev/i2c-0";
  std::uint32_t capabilities = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> sizes{{640, 480}, {320, 240}};
  std::uint32_t extraBytesPerLine = 0;                     // row padding the driver adds
  std::uint32_t maxBuffers = 4;                            // REQBUFS grants at most this many
  bool userptrSupported = true;                            // REQBUFS with V4L2_MEMORY_USERPTR accepted
  bool userptrPageAligned = true;                          // QBUF refuses a user pointer not on a 4096 boundary
  bool realtimeTimestamps = false;                         // stamp with CLOCK_REALTIME and flags UNKNOWN (old drivers)
  std::int64_t realtimeOffset_us = 1'600'000'000'000'000;  // realtime - monotonic
  std::uint8_t boardVersion = 2;                           // I2C register 170
  std::map<std::uint32_t, FakeControl> controls;
  std::function<void(FakeV4l2&)> onPoll;  // called when poll() finds nothing ready

  // Test actions.
  // The driver fills the next n queued buffers (oldest first) with frames; with none queued the frame
  // is lost (sequence still advances), as a real driver drops frames.
  void produce(int n = 1, std::uint32_t flags = 0);
  void advance_us(std::int64_t us) { mono_us += us; }
  void vanish() { vanished = true; }
  // The next call of `request` (an ioctl number) fails with err, `times` times.
  void failNext(unsigned long request, int err, int times = 1);

  // State the tests inspect.
  std::int64_t mono_us = 5'000'000;
  bool vanished = false;
  bool streaming = false;
  std::uint32_t sequence = 0;
  int i2cSlave = -1;
  std::vector<int> cameraWrites;  // values written to register 220
  std::vector<std::string> calls;
  std::uint32_t memory = 0;  // V4L2_MEMORY_MMAP or _USERPTR once REQBUFS succeeded
  struct Buf {
    std::vector<std::uint8_t> mem;           // MMAP: the driver's buffer
    std::uint8_t* user = nullptr;            // USERPTR: the address queued last
    std::vector<std::uint8_t*> userHistory;  // USERPTR: every address queued for this slot, in order
    enum State { User, Queued, Done } state = User;
    v4l2_buffer info{};
    bool mapped = false;
  };
  std::vector<Buf> bufs;
  std::deque<std::uint32_t> incoming, done;
  std::uint32_t width = 0, height = 0, bytesPerLine = 0;
  std::uint32_t fpsNum = 0, fpsDen = 0;
  int openFds = 0;
  // What produce() wrote, frame by frame (sequence, address, bytes): the tests check the bytes arrive
  // unmoved at that address.
  struct Written {
    std::uint32_t sequence;
    const std::uint8_t* at;
    std::size_t bytes;
  };
  std::vector<Written> written;
  // The pattern of frame `seq`: every byte of row r is (seq + r) & 0xff.
  static std::uint8_t pattern(std::uint32_t seq, std::uint32_t row) {
    return static_cast<std::uint8_t>((seq + row) & 0xff);
  }
  std::vector<int> pollTimeouts;

  // SysCalls
  int open(const char* path, int flags) override;
  int close(int fd) override;
  int ioctl(int fd, unsigned long request, void* arg) override;
  void* mmap(void* addr, std::size_t length, int prot, int flags, int fd, off_t offset) override;
  int munmap(void* addr, std::size_t length) override;
  int poll(pollfd* fds, nfds_t n, int timeout_ms) override;
  int clock_gettime(clockid_t clock, timespec* ts) override;

  static constexpr int kVideoFd = 10, kI2cFd = 20;

 private:
  int videoIoctl(unsigned long request, void* arg);
  int i2cIoctl(unsigned long request, void* arg);
  std::map<unsigned long, std::deque<int>> failures_;
};

}  // namespace fake
