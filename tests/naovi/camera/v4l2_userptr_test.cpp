// The V4L2 backend's USERPTR streaming (the driver writes into buffers the application provides) against
// the fake device: set-up, frames written in place, exchange() handing a filled buffer over for good,
// drain to the newest with the same buffers, a starved provider (frames dropped, the driver never left
// without buffers), fallback to MMAP, and the Nao V3 camera switch.
#include <gtest/gtest.h>
#include <linux/videodev2.h>

#include <algorithm>
#include <cstdlib>
#include <set>

#include "fake_v4l2.h"
#include "naovi/camera/v4l2.h"

namespace cam = naovi::camera;
using fake::FakeV4l2;

namespace {

// A pool of page-aligned buffers; `limit` caps how many may be out at once (readers holding the rest).
class Pool : public cam::BufferProvider {
 public:
  Pool(std::size_t n, std::size_t bytes) : bytes_(bytes) {
    for (std::size_t i = 0; i < n; ++i) mem_.push_back(static_cast<std::uint8_t*>(std::aligned_alloc(4096, bytes)));
    for (std::size_t i = 0; i < n; ++i) free_.push_back(static_cast<std::uint32_t>(i));
  }
  ~Pool() override {
    for (auto* p : mem_) std::free(p);
  }
  bool acquire(naovi::CameraId c, Buffer& out) override {
    ++asked;
    if (free_.empty() || out_.size() >= limit) return false;
    out.id = free_.front();
    free_.erase(free_.begin());
    out.data = mem_[out.id] + (unaligned ? 8 : 0);
    out_.insert(out.id);
    cameras.push_back(c);
    return true;
  }
  void giveBack(std::uint32_t id) override {
    ASSERT_TRUE(out_.count(id)) << "buffer " << id << " given back twice or never given";
    out_.erase(id);
    free_.push_back(id);
    ++returned;
  }
  std::uint8_t* data(std::uint32_t id) const { return mem_.at(id); }
  std::size_t outstanding() const { return out_.size(); }
  std::size_t bytes() const { return bytes_; }

  std::size_t limit = 1000, asked = 0, returned = 0;
  bool unaligned = false;
  std::vector<naovi::CameraId> cameras;  // the camera of each acquire

 private:
  std::size_t bytes_;
  std::vector<std::uint8_t*> mem_;
  std::vector<std::uint32_t> free_;
  std::set<std::uint32_t> out_;
};

constexpr std::size_t kVga = 640 * 480 * 2;

cam::V4l2Options userptr(Pool& pool) {
  cam::V4l2Options o;
  o.provider = &pool;
  return o;
}

std::size_t count(const FakeV4l2& d, const std::string& prefix) {
  return static_cast<std::size_t>(std::count_if(
      d.calls.begin(), d.calls.end(), [&](const std::string& c) { return c.compare(0, prefix.size(), prefix) == 0; }));
}

std::size_t find(const FakeV4l2& d, const std::string& what, std::size_t from = 0) {
  for (std::size_t i = from; i < d.calls.size(); ++i)
    if (d.calls[i] == what) return i;
  return d.calls.size();
}

// Every byte of the frame is the fake driver's pattern for `seq`.
bool isPattern(const naovi::ImageView& v, std::uint32_t seq) {
  for (int r = 0; r < v.height; ++r)
    for (int x = 0; x < 2 * v.width; ++x)
      if (v.row(r)[x] != FakeV4l2::pattern(seq, static_cast<std::uint32_t>(r))) return false;
  return true;
}

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const cam::CameraError& e) {
    return e.what();
  }
  return "(no CameraError)";
}

}  // namespace

TEST(V4l2UserPtr, DriverWritesTheFrameIntoTheProvidersBuffer) {
  FakeV4l2 dev;
  Pool pool(8, kVga);
  {
    cam::V4l2Camera c(userptr(pool), dev);
    EXPECT_EQ(c.ioMode(), cam::IoMode::UserPtr);
    EXPECT_EQ(c.userBufferBytes(), kVga);  // 614400 is a multiple of 4096
    EXPECT_EQ(find(dev, "REQBUFS USERPTR 4"), 4u) << "after QUERYCAP, S_FMT, S_PARM";
    EXPECT_EQ(count(dev, "mmap"), 0u);
    EXPECT_EQ(count(dev, "QUERYBUF"), 0u);
    EXPECT_EQ(pool.outstanding(), 0u) << "buffers are taken when streaming starts";
    c.start();
    EXPECT_EQ(pool.outstanding(), 4u);
    EXPECT_EQ(count(dev, "QBUF"), 4u);

    const std::int64_t t = dev.mono_us;
    dev.produce();
    cam::Frame f;
    ASSERT_EQ(c.waitFrame(f, 100), cam::WaitStatus::Frame);
    ASSERT_NE(f.userBuffer, cam::kNoUserBuffer);
    EXPECT_EQ(f.image.data, pool.data(f.userBuffer)) << "the frame must be the provider's buffer, not a copy";
    ASSERT_EQ(dev.written.size(), 1u);
    EXPECT_EQ(dev.written[0].at, pool.data(f.userBuffer));
    EXPECT_TRUE(isPattern(f.image, 0));
    EXPECT_EQ(f.image.timestamp_us, t);
    EXPECT_EQ(f.sequence, 0u);

    // exchange(): the filled buffer is the caller's; a fresh one takes its slot in the driver's queue.
    const std::uint32_t mine = f.userBuffer, slot = f.buffer;
    ASSERT_TRUE(c.exchange(f));
    EXPECT_FALSE(f.held());
    EXPECT_EQ(pool.outstanding(), 5u);
    EXPECT_EQ(dev.incoming.size(), 4u);
    ASSERT_EQ(dev.bufs[slot].userHistory.size(), 2u);
    EXPECT_NE(dev.bufs[slot].userHistory[1], pool.data(mine));
    for (const auto& b : dev.bufs)
      EXPECT_NE(b.user, pool.data(mine)) << "the driver must not keep the handed-over buffer";

    // The next frames go to the other buffers; the handed-over one keeps its bytes.
    dev.produce();
    ASSERT_EQ(c.waitFrame(f, 100), cam::WaitStatus::Frame);
    EXPECT_NE(f.image.data, pool.data(mine));
    EXPECT_TRUE(isPattern(f.image, 1));
    c.release(f);  // requeued as it is: no provider call
    EXPECT_EQ(pool.outstanding(), 5u);
    naovi::ImageView kept = f.image;
    kept.data = pool.data(mine);
    kept.width = 640;
    kept.height = 480;
    kept.stride = 1280;
    EXPECT_TRUE(isPattern(kept, 0));
    pool.giveBack(mine);
  }
  // Destruction: the driver's buffers go back to the provider, after the device is closed.
  EXPECT_EQ(pool.outstanding(), 0u);
  EXPECT_EQ(dev.openFds, 0);
  EXPECT_EQ(find(dev, "REQBUFS USERPTR 0"), dev.calls.size() - 2);
}

TEST(V4l2UserPtr, DrainToNewestRequeuesTheSameBuffers) {
  FakeV4l2 dev;
  Pool pool(8, kVga);
  cam::V4l2Camera c(userptr(pool), dev);
  c.start();
  const std::size_t asked = pool.asked;
  dev.produce(3);
  cam::Frame f;
  ASSERT_EQ(c.waitFrame(f, 100), cam::WaitStatus::Frame);
  EXPECT_EQ(f.sequence, 2u);
  EXPECT_EQ(f.dropped, 2u);
  EXPECT_TRUE(isPattern(f.image, 2));
  EXPECT_EQ(pool.asked, asked) << "older frames go back to the driver in their own buffers";
  EXPECT_EQ(dev.incoming.size(), 3u);
  for (const auto& b : dev.bufs) EXPECT_EQ(b.userHistory.front(), b.user);
  const std::uint32_t mine = f.userBuffer;
  ASSERT_TRUE(c.exchange(f));
  pool.giveBack(mine);
}

TEST(V4l2UserPtr, AStarvedProviderDropsTheFrameAndTheDriverKeepsItsBuffers) {
  FakeV4l2 dev;
  Pool pool(4, kVga);  // exactly the driver's four: nothing left to exchange against
  cam::V4l2Camera c(userptr(pool), dev);
  c.start();
  dev.produce();
  cam::Frame f;
  ASSERT_EQ(c.waitFrame(f, 100), cam::WaitStatus::Frame);
  const auto* at = f.image.data;
  EXPECT_FALSE(c.exchange(f));
  EXPECT_TRUE(f.held()) << "a failed exchange changes nothing";
  c.release(f);  // the caller drops the frame
  EXPECT_EQ(dev.incoming.size(), 4u) << "the driver still has every buffer";
  // The buffer comes round again and is filled again in place.
  dev.produce(4);
  ASSERT_EQ(c.waitFrame(f, 100), cam::WaitStatus::Frame);
  EXPECT_EQ(f.sequence, 4u);
  EXPECT_EQ(f.image.data, at) << "FIFO: the dropped frame's buffer was queued last and filled last";
  c.release(f);
}

TEST(V4l2UserPtr, SlotsWithoutABufferAreFilledLaterAndNothingPollsAnEmptyQueue) {
  FakeV4l2 dev;
  Pool pool(8, kVga);
  pool.limit = 0;  // readers hold everything
  cam::V4l2Camera c(userptr(pool), dev);
  c.start();
  EXPECT_TRUE(dev.incoming.empty());
  cam::Frame f;
  EXPECT_EQ(c.waitFrame(f, 100), cam::WaitStatus::Timeout);
  EXPECT_TRUE(dev.pollTimeouts.empty()) << "no poll() without a queued buffer";
  EXPECT_EQ(count(dev, "ERROR"), 0u);
  dev.produce();  // lost: the driver has nowhere to write it
  EXPECT_TRUE(dev.written.empty());
  pool.limit = 2;  // two come free
  dev.produce();   // still lost: the backend refills its slots only when asked for the next frame
  EXPECT_EQ(c.waitFrame(f, 0), cam::WaitStatus::Timeout);
  EXPECT_EQ(dev.incoming.size(), 2u);
  dev.produce();
  ASSERT_EQ(c.waitFrame(f, 0), cam::WaitStatus::Frame);
  EXPECT_EQ(f.sequence, 2u);
  EXPECT_TRUE(isPattern(f.image, 2));
  c.release(f);
  pool.limit = 1000;
  EXPECT_EQ(c.waitFrame(f, 0), cam::WaitStatus::Timeout);
  EXPECT_EQ(dev.incoming.size(), 4u);
}

TEST(V4l2UserPtr, FallsBackToMmapWhenTheDriverRefusesUserPointers) {
  {
    FakeV4l2 dev;
    dev.userptrSupported = false;
    Pool pool(8, kVga);
    cam::V4l2Camera c(userptr(pool), dev);  // IoMode::Auto
    EXPECT_EQ(c.ioMode(), cam::IoMode::Mmap);
    EXPECT_EQ(count(dev, "mmap"), 4u);
    c.start();
    dev.produce();
    cam::Frame f;
    ASSERT_EQ(c.waitFrame(f, 100), cam::WaitStatus::Frame);
    EXPECT_EQ(f.image.data, dev.bufs[f.buffer].mem.data());
    EXPECT_EQ(f.userBuffer, cam::kNoUserBuffer);
    EXPECT_NE(messageOf([&] { c.exchange(f); }).find("exchange() needs USERPTR streaming (this camera uses mmap)"),
              std::string::npos);
    c.release(f);
    EXPECT_EQ(pool.asked, 0u);
  }
  {
    FakeV4l2 dev;
    dev.userptrSupported = false;
    Pool pool(8, kVga);
    cam::V4l2Options o = userptr(pool);
    o.io = cam::IoMode::UserPtr;
    const std::string m = messageOf([&] { cam::V4l2Camera c(o, dev); });
    EXPECT_NE(m.find("/dev/video0: VIDIOC_REQBUFS (USERPTR) failed (EINVAL"), std::string::npos) << m;
    EXPECT_EQ(dev.openFds, 0);
  }
  {
    FakeV4l2 dev;
    cam::V4l2Options o;
    o.io = cam::IoMode::UserPtr;
    EXPECT_NE(messageOf([&] { cam::V4l2Camera c(o, dev); }).find("needs a buffer provider"), std::string::npos);
  }
  {
    FakeV4l2 dev;  // IoMode::Auto without a provider: the driver's buffers, as before
    cam::V4l2Camera c({}, dev);
    EXPECT_EQ(c.ioMode(), cam::IoMode::Mmap);
  }
}

TEST(V4l2UserPtr, UnalignedProviderBuffersAreRefused) {
  FakeV4l2 dev;
  Pool pool(8, kVga + 4096);
  pool.unaligned = true;
  cam::V4l2Camera c(userptr(pool), dev);
  EXPECT_NE(messageOf([&] { c.start(); }).find("not page-aligned"), std::string::npos);
  EXPECT_EQ(pool.outstanding(), 0u) << "the refused buffer went back";
}

TEST(V4l2UserPtr, PaddedRowsAndQvga) {
  FakeV4l2 dev;
  dev.extraBytesPerLine = 64;
  Pool pool(8, 42 * 4096);
  cam::V4l2Options o = userptr(pool);
  o.width = 320;
  o.height = 240;
  o.buffers = 3;
  cam::V4l2Camera c(o, dev);
  EXPECT_EQ(c.stride(), 704);
  EXPECT_EQ(c.imageBytes(), 704u * 240u);
  EXPECT_EQ(c.userBufferBytes(), 172032u);  // 168960 rounded up to 42 pages
  c.start();
  EXPECT_EQ(dev.bufs[0].info.length, 172032u);
  dev.produce();
  cam::Frame f;
  ASSERT_EQ(c.waitFrame(f, 10), cam::WaitStatus::Frame);
  EXPECT_EQ(f.image.stride, 704);
  EXPECT_TRUE(isPattern(f.image, 0));
  c.release(f);
}

TEST(V4l2UserPtr, V3CameraSwitchStopsStreamingAndTakesTheNewCamerasBuffers) {
  FakeV4l2 dev;
  Pool pool(8, kVga);
  cam::V4l2Options o = userptr(pool);
  o.model = cam::NaoModel::V3;
  cam::V4l2Camera c(o, dev);
  c.start();
  dev.produce();
  cam::Frame held;
  ASSERT_EQ(c.waitFrame(held, 100), cam::WaitStatus::Frame);
  EXPECT_EQ(held.image.camera, naovi::CameraId::Top);
  const std::size_t mark = dev.calls.size();
  c.selectCamera(naovi::CameraId::Bottom);
  const std::size_t off = find(dev, "STREAMOFF", mark), sw = find(dev, "SMBUS write 220 2", mark),
                    on = find(dev, "STREAMON", mark);
  EXPECT_LT(off, sw);
  EXPECT_LT(sw, on);
  EXPECT_LT(on, dev.calls.size());
  EXPECT_EQ(count(dev, "ERROR"), 0u) << "the camera must never switch while streaming";
  EXPECT_EQ(c.camera(), naovi::CameraId::Bottom);
  // The three idle top buffers went back; three bottom ones are queued; the held top frame is intact.
  EXPECT_EQ(pool.returned, 3u);
  ASSERT_EQ(pool.cameras.size(), 7u);
  for (std::size_t i = 4; i < 7; ++i) EXPECT_EQ(pool.cameras[i], naovi::CameraId::Bottom);
  EXPECT_EQ(dev.incoming.size(), 3u);
  EXPECT_TRUE(isPattern(held.image, 0));
  // Releasing the stale top frame gives its buffer back and queues a bottom one instead.
  c.release(held);
  EXPECT_EQ(pool.returned, 4u);
  EXPECT_EQ(pool.cameras.back(), naovi::CameraId::Bottom);
  EXPECT_EQ(dev.incoming.size(), 4u);
  dev.produce();
  cam::Frame f;
  ASSERT_EQ(c.waitFrame(f, 100), cam::WaitStatus::Frame);
  EXPECT_EQ(f.image.camera, naovi::CameraId::Bottom);
  c.release(f);
}
