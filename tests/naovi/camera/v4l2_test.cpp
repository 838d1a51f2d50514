// The real V4L2 backend code against a fake device (fake_v4l2.h) with the kernel's semantics: the
// set-up sequence, frames as views of the mmap'd buffers, drain to the newest, timeouts, timestamps,
// controls, the Nao V3 camera switch, and errors (EAGAIN, EIO, error buffers, a vanished device).
#include "naovi/camera/v4l2.h"

#include <gtest/gtest.h>
#include <linux/videodev2.h>

#include <algorithm>

#include "fake_v4l2.h"
#include "test_util.h"

namespace cam = naovi::camera;
using camtest::cameraErrorOf;
using fake::FakeV4l2;

namespace {

// Index of the first call equal to `what` at or after `from`; calls.size() if none.
std::size_t find(const FakeV4l2& d, const std::string& what, std::size_t from = 0) {
  for (std::size_t i = from; i < d.calls.size(); ++i)
    if (d.calls[i] == what) return i;
  return d.calls.size();
}

std::size_t count(const FakeV4l2& d, const std::string& prefix) {
  return static_cast<std::size_t>(std::count_if(
      d.calls.begin(), d.calls.end(), [&](const std::string& c) { return c.compare(0, prefix.size(), prefix) == 0; }));
}

}  // namespace

TEST(V4l2, OpensAndConfiguresTheDeviceInOrder) {
  FakeV4l2 dev;
  {
    cam::V4l2Camera c({}, dev);
    EXPECT_EQ(c.bufferCount(), 4);
    EXPECT_EQ(c.stride(), 1280);
    EXPECT_EQ(c.driver(), "fake");
    const std::vector<std::string> expect = {
        "open /dev/video0", "QUERYCAP", "S_FMT 640x480", "S_PARM 1/30", "REQBUFS 4",  "QUERYBUF 0", "mmap 0",
        "QUERYBUF 1",       "mmap 1",   "QUERYBUF 2",    "mmap 2",      "QUERYBUF 3", "mmap 3"};
    ASSERT_GE(dev.calls.size(), expect.size());
    EXPECT_EQ(std::vector<std::string>(dev.calls.begin(), dev.calls.begin() + expect.size()), expect);
    EXPECT_EQ(dev.fpsNum, 1u);
    EXPECT_EQ(dev.fpsDen, 30u);
    EXPECT_FALSE(dev.streaming);
  }
  // Destruction unmaps every buffer, frees them and closes the device.
  EXPECT_EQ(count(dev, "munmap"), 4u);
  EXPECT_EQ(dev.calls.back(), "close video");
  EXPECT_EQ(dev.openFds, 0);
  for (const auto& b : dev.bufs) EXPECT_FALSE(b.mapped);
}

TEST(V4l2, QvgaWithThreeBuffersAndPaddedRows) {
  FakeV4l2 dev;
  dev.extraBytesPerLine = 64;
  cam::V4l2Options o;
  o.width = 320;
  o.height = 240;
  o.buffers = 3;
  cam::V4l2Camera c(o, dev);
  EXPECT_EQ(c.bufferCount(), 3);
  EXPECT_EQ(c.stride(), 704);
  c.start();
  dev.produce();
  cam::Frame f;
  ASSERT_EQ(c.waitFrame(f, 10), cam::WaitStatus::Frame);
  EXPECT_EQ(f.image.width, 320);
  EXPECT_EQ(f.image.height, 240);
  EXPECT_EQ(f.image.stride, 704);
  EXPECT_EQ(f.image.row(1)[0], 1);  // produce() writes (sequence + row) into every byte of a row
  c.release(f);
}

TEST(V4l2, SetUpErrorsNameTheDeviceAndTheStep) {
  {
    FakeV4l2 dev;
    cam::V4l2Options o;
    o.device = "/dev/video7";
    EXPECT_NE(cameraErrorOf([&] { cam::V4l2Camera c(o, dev); }).find("/dev/video7: open failed (ENOENT"),
              std::string::npos);
  }
  {
    FakeV4l2 dev;
    dev.capabilities = V4L2_CAP_VIDEO_CAPTURE;  // no streaming I/O
    EXPECT_NE(cameraErrorOf([&] { cam::V4l2Camera c({}, dev); }).find("does not support streaming"), std::string::npos);
    EXPECT_EQ(dev.openFds, 0);
  }
  {
    FakeV4l2 dev;
    dev.sizes = {{320, 240}};  // the driver adjusts 640x480 down instead of failing
    const std::string m = cameraErrorOf([&] { cam::V4l2Camera c({}, dev); });
    EXPECT_NE(m.find("granted YUYV 320x240"), std::string::npos) << m;
    EXPECT_EQ(dev.openFds, 0);
  }
  {
    FakeV4l2 dev;
    dev.maxBuffers = 1;
    EXPECT_NE(cameraErrorOf([&] { cam::V4l2Camera c({}, dev); }).find("granted 1 buffers"), std::string::npos);
  }
  {
    FakeV4l2 dev;
    dev.failNext(VIDIOC_S_PARM, EINVAL);
    EXPECT_NE(cameraErrorOf([&] { cam::V4l2Camera c({}, dev); }).find("VIDIOC_S_PARM (30 fps) failed (EINVAL"),
              std::string::npos);
  }
  {
    FakeV4l2 dev;
    cam::V4l2Options o;
    o.width = 1280;
    o.height = 960;
    EXPECT_NE(cameraErrorOf([&] { cam::V4l2Camera c(o, dev); }).find("unsupported size"), std::string::npos);
  }
}

TEST(V4l2, FramesAreViewsOfTheMappedBuffersWithDriverTimes) {
  FakeV4l2 dev;
  cam::V4l2Camera c({}, dev);
  c.start();
  EXPECT_EQ(count(dev, "QBUF"), 4u);
  EXPECT_EQ(find(dev, "STREAMON"), dev.calls.size() - 1) << "STREAMON after queueing every buffer";
  const std::int64_t t = dev.mono_us;
  dev.produce();
  cam::Frame f;
  ASSERT_EQ(c.waitFrame(f, 100), cam::WaitStatus::Frame);
  EXPECT_EQ(f.image.data, dev.bufs[f.buffer].mem.data()) << "the frame must be the driver's buffer, not a copy";
  EXPECT_EQ(f.image.width, 640);
  EXPECT_EQ(f.image.height, 480);
  EXPECT_EQ(f.image.format, naovi::PixelFormat::YUYV);
  EXPECT_EQ(f.image.camera, naovi::CameraId::Top);
  EXPECT_EQ(f.image.timestamp_us, t);
  EXPECT_EQ(f.sequence, 0u);
  EXPECT_EQ(f.dropped, 0u);
  EXPECT_EQ(dev.incoming.size(), 3u);
  c.release(f);
  EXPECT_EQ(dev.incoming.size(), 4u);
  EXPECT_FALSE(f.held());
}

TEST(V4l2, OldDriversRealtimeStampsAreMovedToTheMonotonicClock) {
  FakeV4l2 dev;
  dev.realtimeTimestamps = true;
  cam::V4l2Camera c({}, dev);
  c.start();
  const std::int64_t t = dev.mono_us;
  dev.produce();
  dev.advance_us(7000);  // dequeued 7 ms later: the stamp still says when the frame was taken
  cam::Frame f;
  ASSERT_EQ(c.waitFrame(f, 100), cam::WaitStatus::Frame);
  EXPECT_EQ(f.image.timestamp_us, t);
  c.release(f);
}

TEST(V4l2, DrainsToTheNewestFrame) {
  FakeV4l2 dev;
  cam::V4l2Camera c({}, dev);
  c.start();
  dev.produce(3);
  cam::Frame f;
  ASSERT_EQ(c.waitFrame(f, 100), cam::WaitStatus::Frame);
  EXPECT_EQ(f.sequence, 2u);
  EXPECT_EQ(f.dropped, 2u);
  EXPECT_EQ(f.image.row(0)[0], 2);
  EXPECT_EQ(dev.incoming.size(), 3u) << "the two older buffers go straight back to the driver";
  EXPECT_TRUE(dev.done.empty());
  c.release(f);
  // More frames than buffers: the driver drops what it has no buffer for; the sequence shows it.
  dev.produce(6);
  ASSERT_EQ(c.waitFrame(f, 100), cam::WaitStatus::Frame);
  EXPECT_EQ(f.sequence, 6u);  // sequences 3..6 filled the four buffers, 7 and 8 found none
  EXPECT_EQ(f.dropped, 3u);
  c.release(f);
}

TEST(V4l2, WithoutDrainTheOldestFrameComesFirst) {
  FakeV4l2 dev;
  cam::V4l2Options o;
  o.drainToNewest = false;
  cam::V4l2Camera c(o, dev);
  c.start();
  dev.produce(3);
  cam::Frame f;
  for (std::uint64_t s = 0; s < 3; ++s) {
    ASSERT_EQ(c.waitFrame(f, 0), cam::WaitStatus::Frame);
    EXPECT_EQ(f.sequence, s);
    EXPECT_EQ(f.dropped, 0u);
    c.release(f);
  }
  EXPECT_EQ(c.waitFrame(f, 0), cam::WaitStatus::Timeout);
}

TEST(V4l2, TimesOutWhenNoFrameComes) {
  FakeV4l2 dev;
  cam::V4l2Camera c({}, dev);
  c.start();
  cam::Frame f;
  const std::int64_t t = dev.mono_us;
  EXPECT_EQ(c.waitFrame(f, 50), cam::WaitStatus::Timeout);
  EXPECT_FALSE(f.held());
  ASSERT_FALSE(dev.pollTimeouts.empty());
  EXPECT_EQ(dev.pollTimeouts.back(), 50);
  EXPECT_EQ(dev.mono_us - t, 50000);
  EXPECT_EQ(c.waitFrame(f, 0), cam::WaitStatus::Timeout);
  EXPECT_EQ(dev.pollTimeouts.back(), 0);
  // A frame that arrives while the backend waits.
  dev.onPoll = [](FakeV4l2& d) { d.produce(); };
  EXPECT_EQ(c.waitFrame(f, 50), cam::WaitStatus::Frame);
  c.release(f);
}

TEST(V4l2, SpuriousWakeupsAndTransientErrorsAreRetried) {
  FakeV4l2 dev;
  cam::V4l2Camera c({}, dev);
  c.start();
  cam::Frame f;
  // poll() says readable but DQBUF finds nothing (EAGAIN): wait on.
  dev.produce();
  dev.failNext(VIDIOC_DQBUF, EAGAIN);
  ASSERT_EQ(c.waitFrame(f, 100), cam::WaitStatus::Frame);
  EXPECT_EQ(f.sequence, 0u);
  c.release(f);
  // One EIO (signal loss): retried.
  dev.produce();
  dev.failNext(VIDIOC_DQBUF, EIO);
  ASSERT_EQ(c.waitFrame(f, 100), cam::WaitStatus::Frame);
  EXPECT_EQ(f.sequence, 1u);
  c.release(f);
  // A buffer the driver flags as bad goes back and is counted as dropped.
  dev.produce(1, V4L2_BUF_FLAG_ERROR);
  dev.produce(1);
  ASSERT_EQ(c.waitFrame(f, 100), cam::WaitStatus::Frame);
  EXPECT_EQ(f.sequence, 3u);
  EXPECT_EQ(f.dropped, 1u);
  c.release(f);
  dev.produce(1, V4L2_BUF_FLAG_ERROR);
  EXPECT_EQ(c.waitFrame(f, 30), cam::WaitStatus::Timeout);
  EXPECT_EQ(dev.incoming.size(), 4u);
  // EIO that does not stop: an error naming the call.
  dev.produce();
  dev.failNext(VIDIOC_DQBUF, EIO, 100);
  const std::string m = cameraErrorOf([&] { c.waitFrame(f, 100); });
  EXPECT_NE(m.find("/dev/video0: VIDIOC_DQBUF"), std::string::npos) << m;
  EXPECT_NE(m.find("EIO"), std::string::npos) << m;
}

TEST(V4l2, AVanishedDeviceIsAnErrorNotACrash) {
  FakeV4l2 dev;
  auto c = std::make_unique<cam::V4l2Camera>(cam::V4l2Options{}, dev);
  c->start();
  dev.produce();
  cam::Frame f;
  ASSERT_EQ(c->waitFrame(f, 100), cam::WaitStatus::Frame);
  dev.vanish();
  cam::Frame g;
  const std::string m = cameraErrorOf([&] { c->waitFrame(g, 100); });
  EXPECT_NE(m.find("vanished"), std::string::npos) << m;
  EXPECT_NE(m.find("ENODEV"), std::string::npos) << m;
  EXPECT_THROW(c->release(f), cam::CameraError);  // QBUF fails with ENODEV too
  EXPECT_THROW(c->setControl(cam::Control::Gain, 10), cam::CameraError);
  EXPECT_NO_THROW(c.reset());  // destruction unmaps and closes without throwing
  EXPECT_EQ(dev.openFds, 0);
}

TEST(V4l2, BufferBookkeeping) {
  FakeV4l2 dev;
  cam::V4l2Options o;
  o.drainToNewest = false;
  cam::V4l2Camera c(o, dev);
  cam::Frame f[4];
  EXPECT_NE(cameraErrorOf([&] { c.waitFrame(f[0], 0); }).find("not streaming"), std::string::npos);
  c.start();
  dev.produce(4);
  for (auto& x : f) ASSERT_EQ(c.waitFrame(x, 0), cam::WaitStatus::Frame);
  cam::Frame more;
  EXPECT_NE(cameraErrorOf([&] { c.waitFrame(more, 0); }).find("all 4 buffers are held"), std::string::npos);
  cam::Frame copy = f[0];
  c.release(f[0]);
  EXPECT_NE(cameraErrorOf([&] { c.release(copy); }).find("not held"), std::string::npos);
  cam::Frame foreign = f[1];
  foreign.owner = &foreign;
  EXPECT_THROW(c.release(foreign), cam::CameraError);
  // stop() takes every buffer back; releasing afterwards is harmless, start() requeues all.
  c.stop();
  EXPECT_TRUE(dev.incoming.empty());
  for (auto& x : f) EXPECT_NO_THROW(c.release(x));
  c.start();
  EXPECT_EQ(dev.incoming.size(), 4u);
}

TEST(V4l2, ControlsGoThroughSCtrlWithRangeChecks) {
  FakeV4l2 dev;
  cam::V4l2Camera c({}, dev);
  c.setControl(cam::Control::Exposure, 200);
  EXPECT_EQ(dev.controls[V4L2_CID_EXPOSURE].value, 200);
  EXPECT_EQ(c.getControl(cam::Control::Exposure), 200);
  c.setControl(cam::Control::Gain, 50);
  c.setControl(cam::Control::Brightness, 128);
  c.setControl(cam::Control::AutoWhiteBalance, 0);
  c.setControl(cam::Control::WhiteBalance, 100);  // the V3 driver's DO_WHITE_BALANCE
  EXPECT_EQ(dev.controls[V4L2_CID_DO_WHITE_BALANCE].value, 100);
  c.setControl(cam::Control::AutoExposure, 0);  // no EXPOSURE_AUTO here: AUTOGAIN
  EXPECT_EQ(dev.controls[V4L2_CID_AUTOGAIN].value, 0);
  EXPECT_NE(find(dev, "S_CTRL Exposure=200"), dev.calls.size());
  EXPECT_NE(find(dev, "S_CTRL Gain=50"), dev.calls.size());
  const std::string range = cameraErrorOf([&] { c.setControl(cam::Control::Exposure, 9999); });
  EXPECT_NE(range.find("outside the range 0..510"), std::string::npos) << range;
  EXPECT_EQ(dev.controls[V4L2_CID_EXPOSURE].value, 200);
  dev.failNext(VIDIOC_S_CTRL, EBUSY);
  EXPECT_NE(cameraErrorOf([&] { c.setControl(cam::Control::Gain, 60); }).find("EBUSY"), std::string::npos);

  // A modern driver (V6 style): EXPOSURE_AUTO menu, absolute exposure, white balance temperature.
  FakeV4l2 v6;
  v6.controls.erase(V4L2_CID_AUTOGAIN);
  v6.controls.erase(V4L2_CID_EXPOSURE);
  v6.controls.erase(V4L2_CID_DO_WHITE_BALANCE);
  v6.controls[V4L2_CID_EXPOSURE_AUTO] = {0, 3, V4L2_EXPOSURE_AUTO, V4L2_CTRL_TYPE_MENU, "Auto Exposure"};
  v6.controls[V4L2_CID_EXPOSURE_ABSOLUTE] = {1, 2500, 100, V4L2_CTRL_TYPE_INTEGER, "Exposure (Absolute)"};
  v6.controls[V4L2_CID_WHITE_BALANCE_TEMPERATURE] = {2700, 6500, 4600, V4L2_CTRL_TYPE_INTEGER, "WB Temperature"};
  cam::V4l2Camera c6({}, v6);
  c6.setControl(cam::Control::AutoExposure, 0);
  EXPECT_EQ(v6.controls[V4L2_CID_EXPOSURE_AUTO].value, V4L2_EXPOSURE_MANUAL);
  EXPECT_EQ(c6.getControl(cam::Control::AutoExposure), 0);
  c6.setControl(cam::Control::AutoExposure, 1);
  EXPECT_EQ(v6.controls[V4L2_CID_EXPOSURE_AUTO].value, V4L2_EXPOSURE_AUTO);
  c6.setControl(cam::Control::Exposure, 1000);
  EXPECT_EQ(v6.controls[V4L2_CID_EXPOSURE_ABSOLUTE].value, 1000);
  c6.setControl(cam::Control::WhiteBalance, 5000);
  EXPECT_EQ(v6.controls[V4L2_CID_WHITE_BALANCE_TEMPERATURE].value, 5000);
  v6.controls.erase(V4L2_CID_GAIN);
  EXPECT_NE(cameraErrorOf([&] { c6.setControl(cam::Control::Gain, 1); }).find("has no control for Gain"),
            std::string::npos);
}

TEST(V4l2, NaoV3SwitchesCamerasOverI2cWithStreamingStopped) {
  FakeV4l2 dev;
  cam::V4l2Options o;
  o.model = cam::NaoModel::V3;
  o.camera = naovi::CameraId::Bottom;
  cam::V4l2Camera c(o, dev);
  // Selected at open, before the format is set: board version check, then register 220 = 2.
  const std::vector<std::string> open = {"open /dev/video0", "QUERYCAP",          "open /dev/i2c-0", "I2C_SLAVE 8",
                                         "SMBUS read 170",   "SMBUS write 220 2", "close i2c",       "S_FMT 640x480"};
  ASSERT_GE(dev.calls.size(), open.size());
  EXPECT_EQ(std::vector<std::string>(dev.calls.begin(), dev.calls.begin() + open.size()), open);
  EXPECT_EQ(c.camera(), naovi::CameraId::Bottom);
  c.start();
  dev.produce();
  cam::Frame held;
  ASSERT_EQ(c.waitFrame(held, 0), cam::WaitStatus::Frame);
  EXPECT_EQ(held.image.camera, naovi::CameraId::Bottom);
  const std::size_t mark = dev.calls.size();
  c.selectCamera(naovi::CameraId::Top);
  // STREAMOFF, the switch, the flips of the upside-down top camera, requeue (not the held buffer),
  // STREAMON: nothing streams while the sensor changes (the fake records it if it does).
  const std::size_t off = find(dev, "STREAMOFF", mark);
  const std::size_t sw = find(dev, "SMBUS write 220 1", mark);
  const std::size_t vflip = find(dev, "S_CTRL Vertical Flip=1", mark);
  const std::size_t hflip = find(dev, "S_CTRL Horizontal Flip=1", mark);
  const std::size_t on = find(dev, "STREAMON", mark);
  ASSERT_LT(on, dev.calls.size());
  EXPECT_LT(off, sw);
  EXPECT_LT(sw, vflip);
  EXPECT_LT(vflip, on);
  EXPECT_LT(hflip, on);
  EXPECT_EQ(find(dev, "ERROR: camera switched while streaming"), dev.calls.size());
  EXPECT_EQ(count(dev, "QBUF") - 4, 3u) << "three free buffers requeued, the held one stays with the caller";
  EXPECT_EQ(dev.cameraWrites, (std::vector<int>{2, 1}));
  EXPECT_EQ(c.camera(), naovi::CameraId::Top);
  EXPECT_TRUE(c.streaming());
  // The held frame is still the caller's and goes back to the driver on release.
  EXPECT_EQ(held.image.data, dev.bufs[held.buffer].mem.data());
  c.release(held);
  EXPECT_EQ(dev.incoming.size(), 4u);
  dev.produce();
  cam::Frame f;
  ASSERT_EQ(c.waitFrame(f, 0), cam::WaitStatus::Frame);
  EXPECT_EQ(f.image.camera, naovi::CameraId::Top);
  c.release(f);
  // Selecting the current camera does nothing.
  const std::size_t before = dev.calls.size();
  c.selectCamera(naovi::CameraId::Top);
  EXPECT_EQ(dev.calls.size(), before);
}

TEST(V4l2, NaoV3SwitchErrors) {
  {
    FakeV4l2 dev;
    dev.boardVersion = 1;
    cam::V4l2Options o;
    o.model = cam::NaoModel::V3;
    const std::string m = cameraErrorOf([&] { cam::V4l2Camera c(o, dev); });
    EXPECT_NE(m.find("board version 1"), std::string::npos) << m;
    EXPECT_EQ(dev.openFds, 0);
  }
  {
    FakeV4l2 dev;
    dev.i2cPath = "/dev/i2c-9";
    cam::V4l2Options o;
    o.model = cam::NaoModel::V3;
    EXPECT_NE(cameraErrorOf([&] { cam::V4l2Camera c(o, dev); }).find("/dev/i2c-0: cannot open"), std::string::npos);
  }
}

TEST(V4l2, NaoV4AndLaterHaveOneDevicePerCamera) {
  FakeV4l2 top, bottom;
  bottom.videoPath = "/dev/video1";
  cam::V4l2Options o;
  cam::V4l2Camera t(o, top);
  o.device = "/dev/video1";
  o.camera = naovi::CameraId::Bottom;
  cam::V4l2Camera b(o, bottom);
  EXPECT_EQ(find(top, "open /dev/i2c-0"), top.calls.size()) << "no I2C switch on V4+";
  t.start();
  b.start();
  top.produce();
  bottom.produce();
  cam::Frame ft, fb;
  ASSERT_EQ(t.waitFrame(ft, 0), cam::WaitStatus::Frame);
  ASSERT_EQ(b.waitFrame(fb, 0), cam::WaitStatus::Frame);
  EXPECT_EQ(ft.image.camera, naovi::CameraId::Top);
  EXPECT_EQ(fb.image.camera, naovi::CameraId::Bottom);
  EXPECT_THROW(t.release(fb), cam::CameraError);  // each camera's frames go back to it
  t.release(ft);
  b.release(fb);
  EXPECT_NO_THROW(t.selectCamera(naovi::CameraId::Top));
  EXPECT_NE(cameraErrorOf([&] { t.selectCamera(naovi::CameraId::Bottom); }).find("its own device"), std::string::npos);
}
