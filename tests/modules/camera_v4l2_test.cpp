// The camera module's V4L2 path, end to end in a broker, against the fake device of
// tests/naovi/camera (installed behind the module's device path with naovi::camera::installSysCalls):
// frames on the blackboard with the driver's bytes and timestamps, written by the "driver" straight into
// the blackboard buffer a reader then holds (no copy), drain to the newest, frames dropped and counted
// when readers hold every buffer, controls, the Nao V3 camera switch with streaming stopped, and the MMAP
// fallback (one copy) for a driver without USERPTR.
#include <gtest/gtest.h>
#include <linux/videodev2.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <fstream>
#include <functional>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>

#include "fake_v4l2.h"
#include "frame_blob.h"
#include "module_test_util.h"
#include "naokit/broker/broker.h"
#include "naokit/broker/config.h"
#include "naokit/memory/memory.h"
#include "naovi/camera/v4l2.h"

namespace {

namespace M = naokit::modules;
using fake::FakeV4l2;
using naokit::Value;

// The fake device is not thread-safe; the module uses it on its camera thread while the test produces
// frames and inspects it on the main thread: every call, and every test access, under one mutex.
class Locked : public naovi::camera::SysCalls {
 public:
  explicit Locked(FakeV4l2& d) : d_(d) {}
  std::mutex mu;
  int open(const char* path, int flags) override {
    std::lock_guard<std::mutex> l(mu);
    return d_.open(path, flags);
  }
  int close(int fd) override {
    std::lock_guard<std::mutex> l(mu);
    return d_.close(fd);
  }
  int ioctl(int fd, unsigned long request, void* arg) override {
    std::lock_guard<std::mutex> l(mu);
    return d_.ioctl(fd, request, arg);
  }
  void* mmap(void* addr, std::size_t length, int prot, int flags, int fd, off_t offset) override {
    std::lock_guard<std::mutex> l(mu);
    return d_.mmap(addr, length, prot, flags, fd, offset);
  }
  int munmap(void* addr, std::size_t length) override {
    std::lock_guard<std::mutex> l(mu);
    return d_.munmap(addr, length);
  }
  int poll(pollfd* fds, nfds_t n, int timeout_ms) override {
    std::lock_guard<std::mutex> l(mu);
    return d_.poll(fds, n, timeout_ms);
  }
  int clock_gettime(clockid_t clock, timespec* ts) override {
    std::lock_guard<std::mutex> l(mu);
    return d_.clock_gettime(clock, ts);
  }

 private:
  FakeV4l2& d_;
};

using modtest::eventually;
using modtest::getInt;
using modtest::uniq;

// The address range of this process's mapping of the broker's shared segment (/dev/shm/naokit-<instance>).
bool shmRange(const std::string& instance, std::uintptr_t& lo, std::uintptr_t& hi) {
  std::ifstream maps("/proc/self/maps");
  std::string line;
  const std::string name = "/dev/shm/naokit-" + instance;
  lo = hi = 0;
  while (std::getline(maps, line)) {
    if (line.size() < name.size() || line.compare(line.size() - name.size(), name.size(), name) != 0) continue;
    std::istringstream in(line);
    std::string range;
    in >> range;
    const auto dash = range.find('-');
    const std::uintptr_t a = std::stoull(range.substr(0, dash), nullptr, 16);
    const std::uintptr_t b = std::stoull(range.substr(dash + 1), nullptr, 16);
    if (lo == 0 || a < lo) lo = a;
    if (b > hi) hi = b;
  }
  return lo != 0;
}

// Every pixel byte is the fake driver's pattern for frame `seq`.
bool isPattern(const naovi::ImageView& v, std::uint32_t seq) {
  for (int r = 0; r < v.height; ++r)
    for (int x = 0; x < 2 * v.width; ++x)
      if (v.row(r)[x] != FakeV4l2::pattern(seq, static_cast<std::uint32_t>(r))) return false;
  return true;
}

// A fake device at a path of its own, installed for the module, removed at the end.
struct Rig {
  FakeV4l2 dev;
  Locked sys{dev};
  std::string tag, inst;
  explicit Rig(const std::string& t) : tag(uniq(t)), inst("camv4l2-" + tag) {
    dev.videoPath = "/fake/video-" + tag;
    dev.i2cPath = "/fake/i2c-" + tag;
    naovi::camera::installSysCalls(dev.videoPath, &sys);
  }
  ~Rig() { naovi::camera::installSysCalls(dev.videoPath, nullptr); }
  std::string config(const std::string& extra) const {
    return "[broker]\ninstance = " + inst +
           "\ncontrol_socket = false\n[thread camera]\nperiod_ms = 2\n"
           "[module camera]\nlibrary = " CAMERA_MODULE "\nthread = camera\nparam.source = v4l2\nparam.device = " +
           dev.videoPath + "\nparam.i2c_device = " + dev.i2cPath + "\n" + extra;
  }
  template <class F>
  auto locked(F f) {
    std::lock_guard<std::mutex> l(sys.mu);
    return f(dev);
  }
};

struct Produced {
  std::uint32_t sequence;
  const std::uint8_t* at;
  std::int64_t t;
};

// The driver takes one frame now: returns where it wrote it and the capture time it stamped.
Produced produceOne(Rig& rig) {
  return rig.locked([](FakeV4l2& d) {
    const std::int64_t t = d.mono_us;
    const std::size_t before = d.written.size();
    d.produce();
    EXPECT_EQ(d.written.size(), before + 1) << "the driver had no buffer queued";
    const auto& w = d.written.back();
    return Produced{w.sequence, w.at, t};
  });
}

}  // namespace

TEST(CameraModuleV4l2, FramesAreWrittenByTheDriverIntoTheBlackboardBufferAReaderHolds) {
  Rig rig("zc");
  naokit::Broker b(naokit::parseConfig(rig.config("param.width = 320\nparam.height = 240\nparam.buffers = 4\n"
                                                  "param.control.Exposure = 200\nparam.control.Gain = 40\n"),
                                       "cam.conf"),
                   modtest::quietBroker());
  b.load();
  b.start();
  auto& m = b.memory();
  ASSERT_TRUE(
      eventually([&] { return rig.locked([](FakeV4l2& d) { return d.streaming && d.incoming.size() == 4; }); }));
  EXPECT_EQ(m.getData("Camera/Top/IoMode").asString(), "userptr");
  rig.locked([](FakeV4l2& d) {
    EXPECT_EQ(d.memory, static_cast<std::uint32_t>(V4L2_MEMORY_USERPTR));
    EXPECT_EQ(d.controls[V4L2_CID_EXPOSURE].value, 200);
    EXPECT_EQ(d.controls[V4L2_CID_GAIN].value, 40);
    for (const auto& c : d.calls) EXPECT_NE(c.compare(0, 4, "mmap"), 0) << "USERPTR maps nothing: " << c;
    return 0;
  });
  b.call("camera", "setControl", {Value("Brightness"), Value(99)});
  EXPECT_EQ(rig.locked([](FakeV4l2& d) { return d.controls[V4L2_CID_BRIGHTNESS].value; }), 99);
  EXPECT_EQ(b.call("camera", "getControl", {Value("Gain")}).asInt(), 40);

  std::uintptr_t lo = 0, hi = 0;
  ASSERT_TRUE(shmRange(rig.inst, lo, hi)) << "no mapping of the segment in /proc/self/maps";
  naokit::BinaryReader reader = m.binaryReader("Camera/Top/Image");
  EXPECT_EQ(reader.capacity(), M::inPlaceCapacity(640, 240));
  std::vector<naokit::HeldBinary> holds;
  for (int i = 0; i < 4; ++i) {
    const Produced p = produceOne(rig);
    ASSERT_GE(reinterpret_cast<std::uintptr_t>(p.at), lo) << "the driver was given memory outside the segment";
    ASSERT_LT(reinterpret_cast<std::uintptr_t>(p.at), hi);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(p.at) % 4096, 0u);
    ASSERT_TRUE(eventually([&] { return getInt(m, "Camera/Top/Frames") == i + 1; })) << i;
    naokit::HeldBinary h = reader.hold();
    ASSERT_TRUE(h);
    // No copy: the bytes the reader holds are where the driver wrote them, inside the segment.
    EXPECT_EQ(h.data() + M::kInPlacePixelOffset, p.at) << "frame " << i << " was moved";
    M::FrameBlob fb;
    std::string why;
    ASSERT_TRUE(M::parseFrameBlob(h.data(), h.size(), fb, &why)) << why;
    EXPECT_EQ(fb.image.data, p.at);
    EXPECT_EQ(fb.image.width, 320);
    EXPECT_EQ(fb.image.height, 240);
    EXPECT_EQ(fb.image.stride, 640);
    EXPECT_EQ(fb.image.camera, naovi::CameraId::Top);
    EXPECT_EQ(fb.sequence, p.sequence);
    EXPECT_TRUE(isPattern(fb.image, p.sequence)) << "frame " << i;
    // The driver's capture time, in the blob and as the key's blackboard stamp.
    EXPECT_EQ(fb.image.timestamp_us, p.t);
    EXPECT_EQ(h.stamp().timestamp_us, p.t);
    holds.push_back(std::move(h));  // a reader keeps every frame: the free buffers run out
  }
  EXPECT_EQ(getInt(m, "Camera/Top/DroppedHeld"), 0);
  // 8 buffers: 4 in the driver, the newest, 3 older frames held: nothing left to lend the driver. The
  // next frame is dropped (its buffer goes straight back to the driver) and counted; nothing blocks.
  produceOne(rig);
  ASSERT_TRUE(eventually([&] { return getInt(m, "Camera/Top/DroppedHeld") == 1; }));
  EXPECT_EQ(getInt(m, "Camera/Top/Frames"), 4);
  EXPECT_EQ(getInt(m, "Camera/Top/Dropped"), 1);
  EXPECT_TRUE(eventually([&] { return rig.locked([](FakeV4l2& d) { return d.incoming.size() == 4; }); }))
      << "the driver must get its buffer back";
  // A reader lets go: the next frame is published, and its blob counts the dropped one.
  holds.erase(holds.begin());
  const Produced p = produceOne(rig);
  ASSERT_TRUE(eventually([&] { return getInt(m, "Camera/Top/Frames") == 5; }));
  {
    naokit::HeldBinary h = reader.hold();
    M::FrameBlob fb;
    ASSERT_TRUE(M::parseFrameBlob(h.data(), h.size(), fb, nullptr));
    EXPECT_EQ(h.data() + M::kInPlacePixelOffset, p.at);
    EXPECT_EQ(fb.dropped, 1u);
    EXPECT_TRUE(isPattern(fb.image, p.sequence));
  }
  holds.clear();
  // Drain to the newest: three frames at once, the newest is published, the other two counted.
  const Produced newest = rig.locked([](FakeV4l2& d) {
    d.produce(2);
    const std::int64_t t = d.mono_us;
    d.produce();
    return Produced{d.written.back().sequence, d.written.back().at, t};
  });
  ASSERT_TRUE(eventually([&] { return getInt(m, "Camera/Top/Frames") == 6; }));
  {
    naokit::HeldBinary h = reader.hold();
    M::FrameBlob fb;
    ASSERT_TRUE(M::parseFrameBlob(h.data(), h.size(), fb, nullptr));
    EXPECT_EQ(fb.sequence, newest.sequence);
    EXPECT_EQ(fb.dropped, 2u);
    EXPECT_EQ(fb.image.timestamp_us, newest.t);
    EXPECT_EQ(h.data() + M::kInPlacePixelOffset, newest.at);
  }
  EXPECT_EQ(getInt(m, "Camera/Top/Dropped"), 3);
  b.shutdown();
  rig.locked([](FakeV4l2& d) {
    EXPECT_EQ(d.openFds, 0);
    EXPECT_FALSE(d.streaming);
    EXPECT_EQ(d.calls.back(), "close video");
    return 0;
  });
}

TEST(CameraModuleV4l2, NaoV3SwitchesCamerasWithStreamingStopped) {
  Rig rig("v3");
  naokit::Broker b(naokit::parseConfig(rig.config("param.nao = v3\nparam.camera = top\n"), "v3.conf"),
                   modtest::quietBroker());
  b.load();
  b.start();
  auto& m = b.memory();
  ASSERT_TRUE(
      eventually([&] { return rig.locked([](FakeV4l2& d) { return d.streaming && d.incoming.size() == 4; }); }));
  const Produced top = produceOne(rig);
  ASSERT_TRUE(eventually([&] { return getInt(m, "Camera/Top/Frames") == 1; }));
  const std::size_t mark = rig.locked([](FakeV4l2& d) { return d.calls.size(); });
  b.call("camera", "selectCamera", {Value("bottom")});
  rig.locked([&](FakeV4l2& d) {
    auto at = [&](const std::string& what) {
      for (std::size_t i = mark; i < d.calls.size(); ++i)
        if (d.calls[i] == what) return i;
      return d.calls.size();
    };
    EXPECT_LT(at("STREAMOFF"), at("SMBUS write 220 2"));
    EXPECT_LT(at("SMBUS write 220 2"), at("STREAMON"));
    EXPECT_LT(at("STREAMON"), d.calls.size());
    for (const auto& c : d.calls) EXPECT_NE(c, "ERROR: camera switched while streaming");
    EXPECT_EQ(d.cameraWrites, (std::vector<int>{1, 2}));
    EXPECT_EQ(d.controls[V4L2_CID_VFLIP].value, 0) << "only the top camera is flipped";
    return 0;
  });
  ASSERT_TRUE(eventually([&] { return rig.locked([](FakeV4l2& d) { return d.incoming.size() == 4; }); }));
  const Produced bottom = produceOne(rig);
  ASSERT_TRUE(eventually([&] { return getInt(m, "Camera/Bottom/Frames") == 1; }));
  EXPECT_EQ(getInt(m, "Camera/Top/Frames"), 1);
  naokit::HeldBinary hb = m.binaryReader("Camera/Bottom/Image").hold();
  naokit::HeldBinary ht = m.binaryReader("Camera/Top/Image").hold();
  M::FrameBlob fb, ft;
  ASSERT_TRUE(M::parseFrameBlob(hb.data(), hb.size(), fb, nullptr));
  ASSERT_TRUE(M::parseFrameBlob(ht.data(), ht.size(), ft, nullptr));
  EXPECT_EQ(fb.image.camera, naovi::CameraId::Bottom);
  EXPECT_EQ(hb.data() + M::kInPlacePixelOffset, bottom.at) << "the bottom frame is in a bottom-key buffer";
  EXPECT_EQ(ft.image.camera, naovi::CameraId::Top);
  EXPECT_EQ(ht.data() + M::kInPlacePixelOffset, top.at);
  EXPECT_TRUE(isPattern(fb.image, bottom.sequence));
  EXPECT_TRUE(isPattern(ft.image, top.sequence));
  hb.release();
  ht.release();
  b.shutdown();
  EXPECT_EQ(rig.locked([](FakeV4l2& d) { return d.openFds; }), 0);
}

TEST(CameraModuleV4l2, DriversWithoutUserPointersFallBackToMmapAndOneCopy) {
  Rig rig("mmap");
  rig.dev.userptrSupported = false;
  naokit::Broker b(naokit::parseConfig(rig.config("param.buffers = 3\n"), "mmap.conf"), modtest::quietBroker());
  b.load();
  b.start();
  auto& m = b.memory();
  ASSERT_TRUE(
      eventually([&] { return rig.locked([](FakeV4l2& d) { return d.streaming && d.incoming.size() == 3; }); }));
  EXPECT_EQ(m.getData("Camera/Top/IoMode").asString(), "mmap");
  const Produced p = produceOne(rig);
  ASSERT_TRUE(eventually([&] { return getInt(m, "Camera/Top/Frames") == 1; }));
  naokit::HeldBinary h = m.binaryReader("Camera/Top/Image").hold();
  M::FrameBlob fb;
  ASSERT_TRUE(M::parseFrameBlob(h.data(), h.size(), fb, nullptr));
  EXPECT_NE(fb.image.data, p.at) << "an MMAP frame is copied out of the driver's buffer";
  EXPECT_TRUE(isPattern(fb.image, p.sequence));
  EXPECT_EQ(h.stamp().timestamp_us, p.t);
  h.release();
  b.shutdown();
  rig.locked([](FakeV4l2& d) {
    for (const auto& buf : d.bufs) EXPECT_FALSE(buf.mapped);
    return 0;
  });
}

TEST(CameraModuleV4l2, TooFewBlackboardBuffersIsAClearError) {
  Rig rig("few");
  naokit::Broker b(naokit::parseConfig(rig.config("param.blackboard_buffers = 5\n"), "few.conf"),
                   modtest::quietBroker());
  b.load();
  try {
    b.start();
    FAIL() << "start() must fail";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("blackboard_buffers = 5 is too few for 4 driver buffers"), std::string::npos)
        << e.what();
  }
  b.shutdown();
  EXPECT_EQ(rig.locked([](FakeV4l2& d) { return d.openFds; }), 0);
}
