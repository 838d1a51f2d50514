// A naokit log replayed through naovi's camera replay (naovi/camera/log_source.h): frames, times, cameras exact.
#include <gtest/gtest.h>

#include <cstring>

#include "log_test_util.h"
#include "naovi/camera/replay.h"

using namespace naokit::log;

TEST(LogFrameSource, ALogReplaysThroughTheReplayCameraExactly) {
  for (bool compress : {false, true}) {
    const std::string path = logtest::tempPath(compress ? "fsz" : "fs");
    std::vector<std::vector<std::uint8_t>> frames;
    {
      WriterOptions o;
      o.compressFrames = compress;
      o.fsync = FsyncPolicy::Never;
      LogWriter w(path, o);
      const auto top = w.addStream(StreamType::Frame, "camera/top", 0);
      const auto bottom = w.addStream(StreamType::Frame, "camera/bottom", 1);
      logtest::Lcg r(5);
      for (int k = 0; k < 6; ++k) {
        std::vector<std::uint8_t> px(2 * 16 * 4);
        for (auto& x : px) x = static_cast<std::uint8_t>(r.next() >> 24);
        naovi::ImageView v;
        v.data = px.data();
        v.width = 16;
        v.height = 4;
        v.stride = 32;
        v.pixelAspect = 2.0f;
        v.timestamp_us = 1000 * k;
        w.writeFrame(k % 2 ? bottom : top, v);
        if (k % 2) frames.push_back(px);
      }
    }
    naovi::camera::ReplayOptions opt;
    opt.camera = naovi::CameraId::Bottom;
    auto cam = naovi::camera::openReplay(path, opt);
    EXPECT_NE(cam->describe().find("camera/bottom"), std::string::npos) << cam->describe();
    cam->start();
    for (std::size_t i = 0; i < frames.size(); ++i) {
      naovi::camera::Frame f;
      ASSERT_EQ(cam->waitFrame(f, 100), naovi::camera::WaitStatus::Frame);
      EXPECT_EQ(f.image.timestamp_us, static_cast<std::int64_t>(1000 * (2 * i + 1)));
      EXPECT_EQ(f.image.camera, naovi::CameraId::Bottom);
      EXPECT_EQ(f.image.pixelAspect, 2.0f);
      ASSERT_EQ(f.image.width, 16);
      for (int v = 0; v < 4; ++v)
        EXPECT_EQ(std::memcmp(f.image.row(v), &frames[i][static_cast<std::size_t>(v) * 32], 32), 0);
      cam->release(f);
    }
    naovi::camera::Frame f;
    EXPECT_EQ(cam->waitFrame(f, 10), naovi::camera::WaitStatus::End);
    cam->stop();
    std::remove(path.c_str());
  }
}
