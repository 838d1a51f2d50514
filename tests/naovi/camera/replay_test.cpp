// The replay backend on the recorded data: the B-Human 2009 log, raw frames with and without the
// UT Austin Villa header, PNG and JPEG files, directories; damaged inputs; modes, seeking, buffers
// and the format registry.
#include "naovi/camera/replay.h"

#include <gtest/gtest.h>
#include <jpeglib.h>
#include <png.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <thread>

#include "naovi/camera/convert.h"
#include "test_util.h"

namespace cam = naovi::camera;
using camtest::cameraErrorOf;
using camtest::dataPath;

namespace {

bool viewEquals(const naovi::ImageView& v, const std::uint8_t* bytes, std::size_t n) {
  if (static_cast<std::size_t>(2 * v.width) * static_cast<std::size_t>(v.height) != n) return false;
  for (int r = 0; r < v.height; ++r)
    if (std::memcmp(v.row(r), bytes + static_cast<std::size_t>(r) * 2 * v.width, 2 * static_cast<std::size_t>(v.width)))
      return false;
  return true;
}

// Independent decoders for the expected values: libpng's simplified API and libjpeg's default RGB.
std::vector<std::uint8_t> pngRgb(const std::string& path, int* w, int* h) {
  png_image img;
  std::memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&img, path.c_str())) throw std::runtime_error("png " + path);
  img.format = PNG_FORMAT_RGB;
  std::vector<std::uint8_t> buf(PNG_IMAGE_SIZE(img));
  if (!png_image_finish_read(&img, nullptr, buf.data(), 0, nullptr)) throw std::runtime_error("png " + path);
  *w = static_cast<int>(img.width);
  *h = static_cast<int>(img.height);
  return buf;
}

std::vector<std::uint8_t> jpegRgb(const std::string& path, int* w, int* h) {
  const std::vector<std::uint8_t> bytes = camtest::readBytes(path);
  jpeg_decompress_struct c;
  jpeg_error_mgr err;
  c.err = jpeg_std_error(&err);
  jpeg_create_decompress(&c);
  jpeg_mem_src(&c, bytes.data(), static_cast<unsigned long>(bytes.size()));
  jpeg_read_header(&c, TRUE);
  c.out_color_space = JCS_RGB;
  jpeg_start_decompress(&c);
  *w = static_cast<int>(c.output_width);
  *h = static_cast<int>(c.output_height);
  std::vector<std::uint8_t> buf(static_cast<std::size_t>(*w) * *h * 3);
  while (c.output_scanline < c.output_height) {
    JSAMPROW row = buf.data() + static_cast<std::size_t>(c.output_scanline) * *w * 3;
    jpeg_read_scanlines(&c, &row, 1);
  }
  jpeg_finish_decompress(&c);
  jpeg_destroy_decompress(&c);
  return buf;
}

std::vector<std::uint8_t> pattern(std::size_t n, std::uint32_t seed) {
  std::vector<std::uint8_t> b(n);
  for (auto& v : b) seed = seed * 1664525u + 1013904223u, v = static_cast<std::uint8_t>(seed >> 24);
  return b;
}

void putLe32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

// A 36-byte header as in the UT Austin Villa frames, then the pixels.
std::vector<std::uint8_t> headerFrame(int w, int h, std::uint32_t seed) {
  std::vector<std::uint8_t> f(36, 0);
  putLe32(&f[0x18], static_cast<std::uint32_t>(h));
  putLe32(&f[0x1C], static_cast<std::uint32_t>(w));
  putLe32(&f[0x20], static_cast<std::uint32_t>(2 * w * h));
  const auto px = pattern(static_cast<std::size_t>(2 * w * h), seed);
  f.insert(f.end(), px.begin(), px.end());
  return f;
}

}  // namespace

TEST(Replay, BHumanLogAll160ImagesWithTimesPixelsAndCameraMatrices) {
  const std::string log = dataPath("bhuman2009/logfile.log");
  auto src = cam::openFrameSource(log);
  auto* bh = dynamic_cast<cam::BHumanLogSource*>(src.get());
  ASSERT_NE(bh, nullptr) << "the log was not detected as a B-Human 2009 log: " << src->describe();
  ASSERT_EQ(bh->size(), 160u);
  EXPECT_TRUE(bh->issues().empty());
  const camtest::Csv csv = camtest::readCsv(dataPath("bhuman2009/csv/images_cameramatrix.csv"));
  ASSERT_EQ(csv.rows.size(), 160u);
  for (std::size_t i = 0; i < 160; ++i) {
    const auto& m = bh->cameraMatrix(i);
    EXPECT_NEAR(m.rotation[2][0], csv.number(i, "cm_r20"), 1e-12) << "image " << i;
    EXPECT_NEAR(m.rotation[0][2], csv.number(i, "cm_r02"), 1e-12) << "image " << i;
    EXPECT_NEAR(m.translation_mm[2], csv.number(i, "cm_tz_mm"), 1e-9) << "image " << i;
    EXPECT_EQ(m.isValid, csv.number(i, "cm_isValid") != 0) << "image " << i;
    EXPECT_NEAR(bh->imageCoordinateSystem(i).cameraInfo.focalLength, 385.54, 1e-9);
  }
  cam::ReplayCamera camera(std::move(src));
  EXPECT_EQ(camera.camera(), naovi::CameraId::Bottom);
  camera.start();
  const std::string refDir = dataPath("bhuman2009/yuyv_640x240");
  const auto refs = camtest::listDir(refDir);
  ASSERT_EQ(refs.size(), 160u);
  cam::Frame f;
  for (std::size_t i = 0; i < 160; ++i) {
    ASSERT_EQ(camera.waitFrame(f, 0), cam::WaitStatus::Frame) << "image " << i;
    EXPECT_EQ(f.sequence, i);
    EXPECT_EQ(f.image.timestamp_us, static_cast<std::int64_t>(csv.number(i, "timestamp_ms")) * 1000);
    EXPECT_EQ(f.image.width, 640);
    EXPECT_EQ(f.image.height, 240);
    EXPECT_EQ(f.image.pixelAspect, 2.0f);
    EXPECT_EQ(f.image.camera, naovi::CameraId::Bottom);
    const auto ref = camtest::readBytes(refDir + "/" + refs[i]);
    EXPECT_TRUE(viewEquals(f.image, ref.data(), ref.size())) << refs[i];
    camera.release(f);
  }
  EXPECT_EQ(camera.waitFrame(f, 0), cam::WaitStatus::End);
  EXPECT_FALSE(f.held());
}

TEST(Replay, RawFramesWithTheUtAustinVillaHeader) {
  for (auto [name, w, h] : {std::tuple<const char*, int, int>{"bottom_0016.yuv", 320, 240},
                            std::tuple<const char*, int, int>{"top_0002.yuv", 1280, 960}}) {
    const std::string path = dataPath(std::string("modern/utaustinvilla_v6_raw/sample_images/") + name);
    const auto bytes = camtest::readBytes(path);
    auto camera = cam::openReplay(path);
    camera->start();
    cam::Frame f;
    ASSERT_EQ(camera->waitFrame(f, 0), cam::WaitStatus::Frame);
    EXPECT_EQ(f.image.width, w);
    EXPECT_EQ(f.image.height, h);
    EXPECT_EQ(f.image.stride, 2 * w);
    EXPECT_EQ(f.image.format, naovi::PixelFormat::YUYV);
    EXPECT_TRUE(viewEquals(f.image, bytes.data() + 36, bytes.size() - 36)) << path;
    camera->release(f);
    EXPECT_EQ(camera->waitFrame(f, 0), cam::WaitStatus::End);
    EXPECT_TRUE(camera->issues().empty());
  }
}

TEST(Replay, RawFramesWithoutHeaderBySizeGuessOrOption) {
  const std::string path = dataPath("modern/htwk_vision/raw_yuyv/image.yuv422");
  const auto bytes = camtest::readBytes(path);
  {  // 614400 bytes: one 640x480 frame, recognised by its size
    auto src = cam::openFrameSource(path);
    ASSERT_EQ(src->size(), 1u);
    naovi::Image scratch;
    const naovi::ImageView v = src->frame(0, scratch);
    EXPECT_EQ(v.width, 640);
    EXPECT_EQ(v.height, 480);
    EXPECT_TRUE(viewEquals(v, bytes.data(), bytes.size()));
    EXPECT_EQ(scratch.byteSize(), 0u) << "a single raw file is mapped, not copied";
  }
  {  // the same bytes read as four 320x240 UYVY frames
    cam::ReplayOptions o;
    o.rawWidth = 320;
    o.rawHeight = 240;
    o.rawFormat = naovi::PixelFormat::UYVY;
    o.rawFormatForced = true;
    auto src = cam::openFrameSource(path, o);
    ASSERT_EQ(src->size(), 4u);
    naovi::Image scratch;
    const naovi::ImageView v = src->frame(3, scratch);
    EXPECT_EQ(v.format, naovi::PixelFormat::UYVY);
    EXPECT_TRUE(viewEquals(v, bytes.data() + 3 * 153600, 153600));
    EXPECT_EQ(src->timestamp_us(3), 100000);  // 30 fps by default
  }
}

TEST(Replay, DamagedRawFilesDeliverTheIntactFramesAndNameTheOffset) {
  camtest::TempDir tmp;
  {  // five QVGA frames and a partial sixth
    std::vector<std::uint8_t> b = pattern(5 * 153600 + 1000, 7);
    const std::string path = tmp.file("five.yuyv");
    camtest::writeBytes(path, b);
    cam::ReplayOptions o;
    o.rawWidth = 320;
    o.rawHeight = 240;
    auto camera = cam::openReplay(path, o);
    camera->start();
    cam::Frame f;
    for (int i = 0; i < 5; ++i) {
      ASSERT_EQ(camera->waitFrame(f, 0), cam::WaitStatus::Frame);
      EXPECT_TRUE(viewEquals(f.image, b.data() + static_cast<std::size_t>(i) * 153600, 153600));
      camera->release(f);
    }
    EXPECT_EQ(camera->waitFrame(f, 0), cam::WaitStatus::End);
    const auto issues = camera->issues();
    ASSERT_EQ(issues.size(), 1u);
    EXPECT_EQ(issues[0].offset, 5u * 153600);
    EXPECT_NE(issues[0].message.find(path), std::string::npos);
    EXPECT_NE(issues[0].message.find("768000"), std::string::npos) << issues[0].message;
  }
  {  // header frames back to back, the third cut inside its pixels, then one with a bad header
    std::vector<std::uint8_t> b = headerFrame(320, 240, 1);
    const auto f2 = headerFrame(320, 240, 2);
    b.insert(b.end(), f2.begin(), f2.end());
    const auto f3 = headerFrame(320, 240, 3);
    b.insert(b.end(), f3.begin(), f3.begin() + 36 + 5000);
    const std::string path = tmp.file("cut.yuv");
    camtest::writeBytes(path, b);
    auto src = cam::openFrameSource(path);
    ASSERT_EQ(src->size(), 2u);
    naovi::Image s;
    EXPECT_TRUE(viewEquals(src->frame(1, s), f2.data() + 36, 153600));
    ASSERT_EQ(src->issues().size(), 1u);
    EXPECT_EQ(src->issues()[0].offset, 2 * f2.size() + 36);
    EXPECT_NE(src->issues()[0].message.find("5000 of 153600"), std::string::npos) << src->issues()[0].message;

    std::vector<std::uint8_t> c = headerFrame(320, 240, 1);
    std::vector<std::uint8_t> bad = headerFrame(320, 240, 2);
    putLe32(&bad[0x20], 12345);  // byte count disagrees with width x height
    c.insert(c.end(), bad.begin(), bad.end());
    const std::string path2 = tmp.file("badheader.yuv");
    camtest::writeBytes(path2, c);
    auto src2 = cam::openFrameSource(path2);
    ASSERT_EQ(src2->size(), 1u);
    ASSERT_EQ(src2->issues().size(), 1u);
    EXPECT_EQ(src2->issues()[0].offset, f2.size());
    EXPECT_NE(src2->issues()[0].message.find("bad raw frame header at byte 153636"), std::string::npos);
  }
  {  // the UT Austin Villa frame cut inside its pixels: no intact frame at all
    const auto real = camtest::readBytes(dataPath("modern/utaustinvilla_v6_raw/sample_images/bottom_0016.yuv"));
    const std::string path = tmp.file("bottom_cut.yuv");
    camtest::writeBytes(path, real.data(), 36 + 1000);
    const std::string msg = cameraErrorOf([&] { cam::openFrameSource(path); });
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find("no intact frame"), std::string::npos) << msg;
    EXPECT_NE(msg.find("at byte 36"), std::string::npos) << msg;
  }
  {  // a raw file whose size fits no frame size, and an odd width
    const std::string path = tmp.file("odd.yuv");
    camtest::writeBytes(path, pattern(1000, 3));
    EXPECT_NE(cameraErrorOf([&] { cam::openFrameSource(path); }).find("no frame size given"), std::string::npos);
    cam::ReplayOptions o;
    o.rawWidth = 15;
    o.rawHeight = 2;
    EXPECT_NE(cameraErrorOf([&] { cam::openFrameSource(path, o); }).find("is not valid"), std::string::npos);
  }
}

TEST(Replay, UnknownFormatsAndMissingFilesAreClearErrors) {
  camtest::TempDir tmp;
  const std::string path = tmp.file("notes.txt");
  const std::string text = "just some text, not a frame";
  camtest::writeBytes(path, reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
  std::string msg = cameraErrorOf([&] { cam::openFrameSource(path); });
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown input format"), std::string::npos) << msg;
  msg = cameraErrorOf([&] { cam::openFrameSource(tmp.file("missing.png")); });
  EXPECT_NE(msg.find("missing.png: cannot open"), std::string::npos) << msg;
  cam::ReplayOptions o;
  o.format = "nosuchformat";
  EXPECT_NE(cameraErrorOf([&] { cam::openFrameSource(path, o); }).find("unknown replay format"), std::string::npos);
  EXPECT_NE(cameraErrorOf([&] { cam::openFrameSource(tmp.path()); }).find("no intact frame"), std::string::npos);
}

TEST(Replay, PngFilesAreConvertedAsTheCameraDeliversThem) {
  const std::vector<std::string> files = {
      "modern/htwk_vision/images/GO2018G5C_MrBurns_00312222_U.png",
      "modern/roboeireann_labeled/images/eobr219.png",
      "modern/naoth_deeplearning/4602.png",
  };
  for (const std::string& rel : files) {
    const std::string path = dataPath(rel);
    int w = 0, h = 0;
    const auto rgb = pngRgb(path, &w, &h);
    naovi::Image expect;
    cam::rgbToYuv422(rgb.data(), w, h, static_cast<std::size_t>(3 * w), naovi::PixelFormat::YUYV, expect);
    auto camera = cam::openReplay(path);
    camera->start();
    cam::Frame f;
    ASSERT_EQ(camera->waitFrame(f, 0), cam::WaitStatus::Frame) << path;
    EXPECT_EQ(f.image.width, 640);
    EXPECT_EQ(f.image.height, 480);
    EXPECT_TRUE(viewEquals(f.image, expect.data(), expect.byteSize())) << path;
    camera->release(f);
  }
}

TEST(Replay, JpegFilesAreConvertedAsTheCameraDeliversThem) {
  const std::vector<std::string> files = {"modern/utaustinvilla_v6_raw/sample_images/top.jpg",
                                          "indoor_v4_sonar/davesnowdon_nao-datasets_2013062101/20130621-01-0.jpg"};
  for (const std::string& rel : files) {
    const std::string path = dataPath(rel);
    int w = 0, h = 0;
    const auto rgb = jpegRgb(path, &w, &h);
    naovi::Image expect;
    cam::ReplayOptions o;
    o.convertFormat = naovi::PixelFormat::UYVY;
    cam::rgbToYuv422(rgb.data(), w, h, static_cast<std::size_t>(3 * w), naovi::PixelFormat::UYVY, expect);
    auto src = cam::openFrameSource(path, o);
    naovi::Image scratch;
    const naovi::ImageView v = src->frame(0, scratch);
    EXPECT_EQ(v.width, 1280);
    EXPECT_EQ(v.height, 960);
    EXPECT_EQ(v.format, naovi::PixelFormat::UYVY);
    EXPECT_TRUE(viewEquals(v, expect.data(), expect.byteSize())) << path;
  }
}

// The HTWK folder holds a raw YUYV frame and an RGB PNG made from it by an unknown YUV->RGB
// conversion. Converting that PNG back must give the raw frame up to the losses of two conversions:
// the RGB rounding and clamping of the unknown one and this one's rounding. Measured here: see below.
TEST(Replay, PngMadeFromARawFrameConvertsBackCloseToIt) {
  const auto raw = camtest::readBytes(dataPath("modern/htwk_vision/raw_yuyv/image.yuv422"));
  auto src = cam::openFrameSource(dataPath("modern/htwk_vision/derived/image.yuv422_as_YUYV_rgb.png"));
  naovi::Image scratch;
  const naovi::ImageView v = src->frame(0, scratch);
  ASSERT_EQ(v.byteSize(), raw.size());
  std::size_t big = 0;
  long sumY = 0, sumC = 0;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const int d = std::abs(static_cast<int>(v.data[i]) - raw[i]);
    (i % 2 == 0 ? sumY : sumC) += d;
    big += d > 4;
  }
  const double n = static_cast<double>(raw.size() / 2);
  std::printf("HTWK derived PNG back to the raw frame: mean |dY| %.3f, mean |dC| %.3f, %.3f %% of samples off by > 4\n",
              sumY / n, sumC / n, 100.0 * static_cast<double>(big) / static_cast<double>(raw.size()));
  // Mean absolute error in Y and in chroma below one code value, and almost no sample off by more
  // than 4 (those are saturated colours the RGB image had to clamp).
  EXPECT_LT(sumY / n, 1.0);
  EXPECT_LT(sumC / n, 1.0);
  EXPECT_LT(static_cast<double>(big) / static_cast<double>(raw.size()), 0.01);
}

TEST(Replay, DirectoriesInNameOrderWithTimesFromNames) {
  cam::ReplayOptions o;
  o.rawWidth = 640;
  o.rawHeight = 240;
  o.rawPixelAspect = 2.0f;
  auto camera = cam::openReplay(dataPath("bhuman2009/yuyv_640x240"), o);
  const camtest::Csv csv = camtest::readCsv(dataPath("bhuman2009/csv/images_cameramatrix.csv"));
  camera->start();
  cam::Frame f;
  std::size_t n = 0;
  while (camera->waitFrame(f, 0) == cam::WaitStatus::Frame) {
    EXPECT_EQ(f.image.timestamp_us, static_cast<std::int64_t>(csv.number(n, "timestamp_ms")) * 1000);
    EXPECT_EQ(f.image.pixelAspect, 2.0f);
    camera->release(f);
    ++n;
  }
  EXPECT_EQ(n, 160u);
  EXPECT_TRUE(camera->issues().empty());
}

TEST(Replay, MixedDirectorySkipsWhatIsNotAFrame) {
  camtest::TempDir tmp;
  const auto a = pattern(153600, 1), b = pattern(153600, 2);
  camtest::writeBytes(tmp.file("b.yuv"), b);
  camtest::writeBytes(tmp.file("a.yuv"), a);
  const auto png = camtest::readBytes(dataPath("modern/naoth_deeplearning/4602.png"));
  camtest::writeBytes(tmp.file("c.png"), png);
  camtest::writeBytes(tmp.file("d.png"), png.data(), png.size() / 2);  // cut in half
  const std::string readme = "frames of a test";
  camtest::writeBytes(tmp.file("README"), reinterpret_cast<const std::uint8_t*>(readme.data()), readme.size());
  auto camera = cam::openReplay(tmp.path());
  ASSERT_EQ(camera->source().size(), 4u);
  camera->start();
  cam::Frame f;
  ASSERT_EQ(camera->waitFrame(f, 0), cam::WaitStatus::Frame);  // README sorts first but is skipped
  EXPECT_TRUE(viewEquals(f.image, a.data(), a.size()));
  EXPECT_EQ(f.image.timestamp_us, 0);
  camera->release(f);
  ASSERT_EQ(camera->waitFrame(f, 0), cam::WaitStatus::Frame);
  EXPECT_TRUE(viewEquals(f.image, b.data(), b.size()));
  EXPECT_EQ(f.image.timestamp_us, 33333);
  camera->release(f);
  ASSERT_EQ(camera->waitFrame(f, 0), cam::WaitStatus::Frame);
  EXPECT_EQ(f.image.width, 640);
  camera->release(f);
  EXPECT_EQ(camera->waitFrame(f, 0), cam::WaitStatus::End);  // d.png is damaged: skipped, reported
  const auto issues = camera->issues();
  ASSERT_EQ(issues.size(), 2u);
  EXPECT_NE(issues[0].message.find("README: not a frame file"), std::string::npos) << issues[0].message;
  EXPECT_NE(issues[1].message.find("d.png"), std::string::npos) << issues[1].message;
  EXPECT_NE(issues[1].message.find("frame skipped"), std::string::npos) << issues[1].message;
  // Opening the damaged PNG on its own fails at once, naming it.
  EXPECT_NE(cameraErrorOf([&] { cam::openFrameSource(tmp.file("d.png")); }).find("d.png"), std::string::npos);
}

namespace {
std::unique_ptr<cam::ReplayCamera> tenFrames(cam::ReplayOptions o, camtest::TempDir& tmp) {
  camtest::writeBytes(tmp.file("ten.yuyv"), pattern(10 * 160 * 120 * 2, 5));
  o.rawWidth = 160;
  o.rawHeight = 120;
  return cam::openReplay(tmp.file("ten.yuyv"), o);
}
}  // namespace

TEST(Replay, SteppedModeDeliversOneFramePerStep) {
  camtest::TempDir tmp;
  cam::ReplayOptions o;
  o.mode = cam::ReplayMode::Stepped;
  auto camera = tenFrames(o, tmp);
  camera->start();
  cam::Frame f;
  EXPECT_EQ(camera->waitFrame(f, 0), cam::WaitStatus::Timeout);
  EXPECT_EQ(camera->waitFrame(f, 20), cam::WaitStatus::Timeout);
  camera->step(2);
  ASSERT_EQ(camera->waitFrame(f, 0), cam::WaitStatus::Frame);
  EXPECT_EQ(f.sequence, 0u);
  camera->release(f);
  ASSERT_EQ(camera->waitFrame(f, 0), cam::WaitStatus::Frame);
  EXPECT_EQ(f.sequence, 1u);
  camera->release(f);
  EXPECT_EQ(camera->waitFrame(f, 0), cam::WaitStatus::Timeout);
  // A step from another thread wakes a waiting caller.
  std::thread t([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    camera->step();
  });
  EXPECT_EQ(camera->waitFrame(f, -1), cam::WaitStatus::Frame);
  EXPECT_EQ(f.sequence, 2u);
  t.join();
  camera->release(f);
}

TEST(Replay, RecordedSpeedKeepsTheRecordedSpacing) {
  camtest::TempDir tmp;
  cam::ReplayOptions o;
  o.mode = cam::ReplayMode::Recorded;
  o.frameRate_hz = 50;  // 20 ms apart
  auto camera = tenFrames(o, tmp);
  camera->start();
  cam::Frame f;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 6; ++i) {
    ASSERT_EQ(camera->waitFrame(f, 1000), cam::WaitStatus::Frame);
    camera->release(f);
  }
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GE(ms, 99.0);  // frame 5 is due 100 ms after frame 0 (upper bound loose: shared machines)
  EXPECT_LT(ms, 3000.0);
  // Not yet due: a zero timeout times out.
  EXPECT_EQ(camera->waitFrame(f, 0), cam::WaitStatus::Timeout);
  // Four times as fast: the remaining 4 frames 5 ms apart.
  camera->setMode(cam::ReplayMode::Recorded, 4.0);
  const auto t1 = std::chrono::steady_clock::now();
  for (int i = 0; i < 4; ++i) {
    ASSERT_EQ(camera->waitFrame(f, 1000), cam::WaitStatus::Frame);
    camera->release(f);
  }
  const double ms4 = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count();
  EXPECT_GE(ms4, 14.0);  // 3 gaps of 5 ms
  EXPECT_EQ(camera->waitFrame(f, 0), cam::WaitStatus::End);
}

TEST(Replay, SeekByIndexAndTimeAndLoop) {
  auto camera = cam::openReplay(dataPath("bhuman2009/logfile.log"));
  const auto& src = camera->source();
  camera->start();
  cam::Frame f;
  camera->seekIndex(150);
  ASSERT_EQ(camera->waitFrame(f, 0), cam::WaitStatus::Frame);
  EXPECT_EQ(f.sequence, 150u);
  camera->release(f);
  camera->seekTime(src.timestamp_us(100) - 1);
  ASSERT_EQ(camera->waitFrame(f, 0), cam::WaitStatus::Frame);
  EXPECT_EQ(f.sequence, 100u);
  camera->release(f);
  camera->seekTime(src.timestamp_us(100));
  EXPECT_EQ(camera->position(), 100u);
  camera->seekTime(src.timestamp_us(159) + 1);
  EXPECT_EQ(camera->waitFrame(f, 0), cam::WaitStatus::End);
  camera->seekIndex(1000);
  EXPECT_EQ(camera->position(), 160u);

  camtest::TempDir tmp;
  cam::ReplayOptions o;
  o.loop = true;
  auto loop = tenFrames(o, tmp);
  loop->start();
  loop->seekIndex(9);
  ASSERT_EQ(loop->waitFrame(f, 0), cam::WaitStatus::Frame);
  EXPECT_EQ(f.sequence, 9u);
  loop->release(f);
  ASSERT_EQ(loop->waitFrame(f, 0), cam::WaitStatus::Frame);
  EXPECT_EQ(f.sequence, 0u);
  loop->release(f);
}

TEST(Replay, BuffersControlsAndCameraSelection) {
  camtest::TempDir tmp;
  auto camera = tenFrames({}, tmp);
  cam::Frame f[5];
  EXPECT_THROW(camera->waitFrame(f[0], 0), cam::CameraError);  // not started
  camera->start();
  for (int i = 0; i < 4; ++i) ASSERT_EQ(camera->waitFrame(f[i], 0), cam::WaitStatus::Frame);
  // Views of the mapped file stay valid while held: frame 0 still shows frame 0's bytes.
  const auto bytes = camtest::readBytes(tmp.file("ten.yuyv"));
  EXPECT_TRUE(viewEquals(f[0].image, bytes.data(), 38400));
  EXPECT_NE(cameraErrorOf([&] { camera->waitFrame(f[4], 0); }).find("all 4 buffers are held"), std::string::npos);
  EXPECT_THROW(camera->waitFrame(f[0], 0), cam::CameraError);  // still holds a buffer
  cam::Frame copy = f[1];
  camera->release(f[1]);
  EXPECT_FALSE(f[1].held());
  EXPECT_THROW(camera->release(copy), cam::CameraError);  // released twice
  cam::Frame foreign = f[2];
  foreign.owner = &foreign;
  EXPECT_THROW(camera->release(foreign), cam::CameraError);
  ASSERT_EQ(camera->waitFrame(f[4], 0), cam::WaitStatus::Frame);
  EXPECT_EQ(f[4].sequence, 4u);
  camera->stop();
  for (auto& x : f) EXPECT_NO_THROW(camera->release(x));  // after stop(): harmless

  EXPECT_THROW(camera->getControl(cam::Control::Exposure), cam::CameraError);
  camera->setControl(cam::Control::Exposure, 200);
  EXPECT_EQ(camera->getControl(cam::Control::Exposure), 200);
  EXPECT_NO_THROW(camera->selectCamera(naovi::CameraId::Top));
  EXPECT_THROW(camera->selectCamera(naovi::CameraId::Bottom), cam::CameraError);
  {
    cam::ScopedFrame sf(*camera);
    camera->start();
    EXPECT_EQ(sf.wait(0), cam::WaitStatus::Frame);
    EXPECT_EQ(sf.wait(0), cam::WaitStatus::Frame);  // releases the previous one first
  }
}

namespace {
// A one-frame source in a made-up format, as a naokit log reader would register itself.
class TestSource : public cam::FrameSource {
 public:
  explicit TestSource(std::string path) : path_(std::move(path)), image_(4, 2) {
    for (std::size_t i = 0; i < image_.byteSize(); ++i) image_.data()[i] = static_cast<std::uint8_t>(i);
  }
  std::size_t size() const override { return 1; }
  std::int64_t timestamp_us(std::size_t) const override { return 42; }
  naovi::ImageView frame(std::size_t, naovi::Image&) override { return image_.view(); }
  std::string frameName(std::size_t) const override { return path_; }
  std::string describe() const override { return path_ + " (test format)"; }

 private:
  std::string path_;
  naovi::Image image_;
};
}  // namespace

TEST(Replay, RegisteredFormatsAreProbedFirst) {
  cam::registerFrameSourceFormat(
      "testfmt",
      [](const std::string&, const std::uint8_t* head, std::size_t n) {
        return head && n >= 4 && std::memcmp(head, "TSTF", 4) == 0;
      },
      [](const std::string& path, const cam::ReplayOptions&) { return std::make_unique<TestSource>(path); });
  const auto formats = cam::frameSourceFormats();
  ASSERT_FALSE(formats.empty());
  EXPECT_EQ(formats.front(), "testfmt");
  camtest::TempDir tmp;
  const std::string path = tmp.file("x.yuv");  // the name says raw, the bytes say testfmt
  const std::string body = "TSTF and more";
  camtest::writeBytes(path, reinterpret_cast<const std::uint8_t*>(body.data()), body.size());
  auto camera = cam::openReplay(path);
  EXPECT_NE(camera->describe().find("(test format)"), std::string::npos);
  camera->start();
  cam::Frame f;
  ASSERT_EQ(camera->waitFrame(f, 0), cam::WaitStatus::Frame);
  EXPECT_EQ(f.image.timestamp_us, 42);
  EXPECT_EQ(f.image.width, 4);
  camera->release(f);
  // Forcing a built-in format by name bypasses the probe (and here fails: 13 bytes fit no frame size).
  cam::ReplayOptions o;
  o.format = "raw";
  EXPECT_NE(cameraErrorOf([&] { cam::openFrameSource(path, o); }).find("no frame size given"), std::string::npos);
}
