#include "naovi/render/renderer.h"

#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

#include "naovi/color/calibrate.h"
#include "naovi/color/lut.h"

namespace naovi::render {
namespace {

std::string dataDir() {
  const char* d = std::getenv("NAOKIT_DATA_DIR");
  return d ? d : NAOKIT_SOURCE_DIR "/../shared/data";
}
std::string tempPath(const std::string& name) {
  const char* t = std::getenv("TMPDIR");
  return std::string(t ? t : "/tmp") + "/naovi_render_test_" + std::to_string(::getpid()) + "_" + name;
}

geometry::CameraModel camera(double yaw, double pitch, double roll = 0, int w = 320, int h = 240) {
  return geometry::CameraModel(geometry::Intrinsics::naoV3(w, h),
                               geometry::cameraPose(Eigen::Vector3d(0.05, 0, 0.5), yaw, pitch, roll));
}

TEST(FieldDims, ReadsBHumanFieldConfig) {
  const std::string path = dataDir() + "/bhuman2009/config/Locations/Default/field.cfg";
  ASSERT_TRUE(std::ifstream(path).good()) << "missing recorded data: " << path << " (set NAOKIT_DATA_DIR)";
  const FieldDims f = FieldDims::fromBHumanConfig(path);
  const FieldDims d;
  EXPECT_DOUBLE_EQ(f.halfLength, 3.0);
  EXPECT_DOUBLE_EQ(f.halfWidth, 2.0);
  EXPECT_DOUBLE_EQ(f.carpetHalfLength, 3.7);
  EXPECT_DOUBLE_EQ(f.carpetHalfWidth, 2.7);
  EXPECT_DOUBLE_EQ(f.penaltyAreaX, 2.4);
  EXPECT_DOUBLE_EQ(f.penaltyAreaHalfWidth, 1.5);
  EXPECT_DOUBLE_EQ(f.goalPostX, 3.05);
  EXPECT_DOUBLE_EQ(f.goalHalfWidth, 0.7);
  EXPECT_DOUBLE_EQ(f.lineWidth, 0.05);
  EXPECT_DOUBLE_EQ(f.centreCircleRadius, 0.6);
  EXPECT_DOUBLE_EQ(f.goalHeight, 0.8);
  EXPECT_DOUBLE_EQ(f.ballRadius, 0.043);
  EXPECT_DOUBLE_EQ(f.goalPostRadius, d.goalPostRadius);
}

TEST(FieldDims, BadConfigNamesFileLineAndKey) {
  const std::string path = tempPath("bad_field.cfg");
  {
    std::ofstream out(path);
    out << "[dimensions]\n  xPosOpponentGroundline 3000\n  yPosLeftSideline  notAKey\n";
  }
  try {
    FieldDims::fromBHumanConfig(path);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path + ":3"), std::string::npos) << m;
    EXPECT_NE(m.find("yPosLeftSideline"), std::string::npos) << m;
  }
  std::remove(path.c_str());
  EXPECT_THROW(FieldDims::fromBHumanConfig(tempPath("does_not_exist.cfg")), std::runtime_error);
}

TEST(Renderer, LooksStraightDownAtTheCarpet) {
  Scene s;
  s.hasBall = false;
  s.observer = Eigen::Vector3d(1.5, 1.0, 0.0);  // away from every line
  // Pitch 90 degrees: the optical axis points down.
  Image img;
  Truth t;
  renderScene(s, camera(0, 1.5707963267948966), img, t);
  ASSERT_EQ(img.width(), 320);
  ASSERT_EQ(img.height(), 240);
  EXPECT_EQ(t.horizonCase, geometry::Horizon::Case::AboveImage);
  // 0.5 m above the carpet, the image covers about 0.44 x 0.33 m around (1.55, 1.0): all green.
  for (std::uint8_t c : t.classes) ASSERT_EQ(c, Green);
  const Yuv g = classColour(Green);
  const ImageView v = img.view();
  EXPECT_NEAR(v.y(160, 120), g.y, 3);
  EXPECT_EQ(v.cb(160, 120), g.u);
  EXPECT_EQ(v.cr(160, 120), g.v);
  for (int u = 0; u < 320; ++u) EXPECT_EQ(t.fieldBoundary[u], 0);
}

// Independent checks of the truth: class of the pixel at the projected ball centre, at a point of a
// post, at points on the painted lines.
TEST(Renderer, TruthAgreesWithProjection) {
  Scene s;
  s.observer = Eigen::Vector3d(0.5, 0.0, 0.0);
  s.ball = Eigen::Vector2d(1.5, 0.2);
  const auto cam = camera(0.0, 0.25);
  Image img;
  Truth t;
  renderScene(s, cam, img, t);
  const ObjectTruth* ball = nullptr;
  int posts = 0;
  for (const auto& o : t.objects) {
    if (o.kind == "ball") ball = &o;
    if (o.kind == "post") ++posts;
  }
  ASSERT_NE(ball, nullptr);
  EXPECT_EQ(posts, 4);
  ASSERT_TRUE(ball->inFront);
  EXPECT_NEAR(ball->robot.x(), 1.0, 1e-9);
  EXPECT_NEAR(ball->robot.y(), 0.2, 1e-9);
  const auto p = cam.project(ball->robot);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x(), ball->image.x(), 1e-6);
  EXPECT_NEAR(p->y(), ball->image.y(), 1e-6);
  const int bu = static_cast<int>(p->x()), bv = static_cast<int>(p->y());
  EXPECT_EQ(t.classes[bv * 320 + bu], Orange);
  // Visible pixels about pi r^2 (the sphere's outline is slightly larger than fx r / d).
  const double area = 3.14159 * ball->imageRadius * ball->imageRadius * cam.intrinsics().fy / cam.intrinsics().fx;
  EXPECT_NEAR(static_cast<double>(ball->visiblePixels), area, 0.2 * area);
  // The ball's YUV is orange-ish: high V, low U.
  EXPECT_GT(img.view().cr(bu, bv), 170);
  EXPECT_LT(img.view().cb(bu, bv), 80);
  // Points of the painted lines: the midpoints of the visible segments' image parts, when inside the
  // image and not hidden, are white.
  int whiteChecked = 0;
  for (const auto& l : t.lines) {
    if (!l.visible) continue;
    const Eigen::Vector2d m = 0.5 * (l.imageA + l.imageB);
    if (m.x() < 1 || m.x() >= 319 || m.y() < 1 || m.y() >= 239) continue;
    const auto g = cam.imageToGround(m.x(), m.y());
    if (!g) continue;
    ++whiteChecked;
    EXPECT_EQ(t.classes[static_cast<int>(m.y()) * 320 + static_cast<int>(m.x())], White);
  }
  EXPECT_GE(whiteChecked, 1);
  // Yellow goal ahead (positive x): pixels half-way up a visible post are yellow.
  int postChecked = 0;
  for (const auto& o : t.objects) {
    if (o.kind != "post" || !o.inFront || o.visiblePixels == 0) continue;
    const Eigen::Vector2d mid = 0.5 * (o.image + o.imageTop);
    if (mid.x() < 0 || mid.x() >= 320 || mid.y() < 0 || mid.y() >= 240) continue;
    ++postChecked;
    EXPECT_EQ(o.cls, Yellow);
    EXPECT_EQ(t.classes[static_cast<int>(mid.y()) * 320 + static_cast<int>(mid.x())], Yellow);
  }
  EXPECT_EQ(postChecked, 2);
}

TEST(Renderer, DeterministicNoiseLightingAndBlur) {
  Scene s;
  s.observer = Eigen::Vector3d(0.0, 0.0, 0.0);
  const auto cam = camera(0.0, 0.3, 0.0, 160, 120);
  Image a, b, c, d;
  Truth t;
  renderScene(s, cam, a, t);
  s.effects.noiseSigma = 4;
  s.effects.seed = 5;
  renderScene(s, cam, b, t);
  renderScene(s, cam, c, t);
  EXPECT_TRUE(std::equal(b.data(), b.data() + b.byteSize(), c.data()));
  EXPECT_FALSE(std::equal(a.data(), a.data() + a.byteSize(), b.data()));
  // Noise: the mean over the frame stays, the deviation is about sigma.
  double sum = 0, sum2 = 0;
  for (std::size_t i = 0; i < a.byteSize(); i += 2) {
    const double e = static_cast<double>(b.data()[i]) - a.data()[i];
    sum += e;
    sum2 += e * e;
  }
  const double n = a.byteSize() / 2.0;
  EXPECT_NEAR(sum / n, 0.0, 0.2);
  EXPECT_NEAR(std::sqrt(sum2 / n), 4.0, 0.4);
  // Lighting: gain 0.5 halves Y (before clamping and rounding).
  s.effects.noiseSigma = 0;
  s.lighting.gain = 0.5;
  renderScene(s, cam, d, t);
  for (std::size_t i = 0; i < a.byteSize(); i += 2) ASSERT_NEAR(d.data()[i], a.data()[i] * 0.5, 1.0);
  // Blur smooths: fewer large steps between neighbouring luma samples.
  s.lighting.gain = 1;
  s.effects.blurPasses = 2;
  Image e;
  renderScene(s, cam, e, t);
  auto steps = [](const Image& im) {
    long big = 0;
    for (int v = 0; v < im.height(); ++v)
      for (int u = 1; u < im.width(); ++u) big += std::abs(im.view().y(u, v) - im.view().y(u - 1, v)) > 40;
    return big;
  };
  EXPECT_LT(steps(e), steps(a));
  EXPECT_GT(steps(a), 0);
}

TEST(Renderer, SkyAndNoCarpet) {
  Scene s;
  Image img;
  Truth t;
  renderScene(s, camera(0, -0.7), img, t);
  EXPECT_EQ(t.horizonCase, geometry::Horizon::Case::ImageAboveHorizon);
  for (int u = 0; u < 320; ++u) EXPECT_EQ(t.fieldBoundary[u], -1);
  s.showCarpet = false;
  renderScene(s, camera(0, 0.4), img, t);
  for (std::uint8_t c : t.classes) EXPECT_NE(c, Green);
  EXPECT_THROW(renderScene(s, geometry::CameraModel(), img, t), std::invalid_argument);
}

TEST(Renderer, BHumanFrameGeometry) {
  Scene s;
  const geometry::CameraModel cam(geometry::Intrinsics::bhuman2009().scaled(0.5, 0.5),
                                  geometry::cameraPose(Eigen::Vector3d(0.05, 0, 0.5), 0, 0.3));
  Image img;
  Truth t;
  renderScene(s, cam, img, t);
  EXPECT_EQ(img.width(), 320);
  EXPECT_EQ(img.height(), 120);
  EXPECT_FLOAT_EQ(img.pixelAspect, 2.0f);
}

TEST(Renderer, FilesAndJson) {
  Scene s;
  const auto cam = camera(0.0, 0.25, 0.0, 160, 120);
  Image img;
  Truth t;
  renderScene(s, cam, img, t);
  const std::string raw = tempPath("f.yuyv"), png = tempPath("f.png"), pgm = tempPath("f.pgm");
  writeRaw(raw, img.view());
  writePng(png, img.view(), 2);
  writePgm(pgm, t.classes.data(), 160, 120);
  auto slurp = [](const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  const std::string r = slurp(raw), p = slurp(png), g = slurp(pgm);
  EXPECT_EQ(r.size(), 160u * 120u * 2u);
  EXPECT_EQ(r, std::string(reinterpret_cast<const char*>(img.data()), img.byteSize()));
  ASSERT_GT(p.size(), 24u);
  EXPECT_EQ(p.substr(1, 3), "PNG");
  // IHDR: width and height, big endian, at bytes 16 and 20; rows doubled.
  auto be32 = [&](std::size_t o) {
    return (static_cast<unsigned char>(p[o]) << 24) | (static_cast<unsigned char>(p[o + 1]) << 16) |
           (static_cast<unsigned char>(p[o + 2]) << 8) | static_cast<unsigned char>(p[o + 3]);
  };
  EXPECT_EQ(be32(16), 160u);
  EXPECT_EQ(be32(20), 240u);
  EXPECT_EQ(g.substr(0, 15), "P5\n160 120\n255\n");
  EXPECT_EQ(g.size(), 15u + 160u * 120u);
  const std::string json = truthToJson(t, s, cam, "f.yuyv", "f.pgm");
  for (const char* key : {"\"horizon\"", "\"field_boundary_row_per_column\"", "\"objects\"", "\"line_segments\"",
                          "\"classes\"", "\"ball\"", "\"post\"", "\"camera_to_robot\""})
    EXPECT_NE(json.find(key), std::string::npos) << key;
  int depth = 0;
  for (char c : json) {
    depth += (c == '{' || c == '[') - (c == '}' || c == ']');
    ASSERT_GE(depth, 0);
  }
  EXPECT_EQ(depth, 0);
  EXPECT_THROW(writeRaw("/nonexistent_dir/x.yuyv", img.view()), std::runtime_error);
  EXPECT_THROW(writePng("/nonexistent_dir/x.png", img.view()), std::runtime_error);
  std::remove(raw.c_str());
  std::remove(png.c_str());
  std::remove(pgm.c_str());
}

// Per-class agreement of a classification with the exact classes.
struct Accuracy {
  long agree[kClassCount] = {}, total[kClassCount] = {};
  double of(int c) const { return total[c] ? static_cast<double>(agree[c]) / total[c] : 0.0; }
};
Accuracy accuracy(const color::ClassImage& out, const Truth& t) {
  Accuracy a;
  for (std::size_t i = 0; i < t.classes.size(); ++i) {
    ++a.total[t.classes[i]];
    a.agree[t.classes[i]] += out.data[i] == t.classes[i];
  }
  return a;
}

Scene accuracyScene(double x, double y, double heading) {
  Scene s;
  s.observer = Eigen::Vector3d(x, y, heading);
  s.ball = Eigen::Vector2d(x + 1.0 * std::cos(heading), y + 1.0 * std::sin(heading));
  s.effects.noiseSigma = 3;
  s.lighting.gain = 0.9;
  return s;
}

// Class accuracy of a hand-made BitLut (boxes around the renderer's colours) on a rendered frame with
// noise and a light change, against the exact classes. (Blur is left out here: it turns 2-pixel lines
// into green-white mixtures that no colour table can call white.)
TEST(Renderer, ClassAccuracyOfABitLut) {
  color::BitLut lut;
  lut.setBox(lut.findClass("green"), 40, 160, 80, 120, 65, 105);
  lut.setBox(lut.findClass("white"), 150, 255, 110, 150, 105, 150);
  lut.setBox(lut.findClass("orange"), 60, 220, 0, 80, 170, 255);
  lut.setBox(lut.findClass("yellow"), 110, 255, 0, 60, 120, 180);
  Image img;
  Truth t;
  renderScene(accuracyScene(0.5, 0.0, 0.0), camera(0.0, 0.2), img, t);
  const Accuracy a = accuracy(lut.classify(img.view()), t);
  for (int c : {Green, White, Orange, Yellow}) {
    ASSERT_GT(a.total[c], 20) << className(c);
    EXPECT_GT(a.of(c), 0.9) << className(c);
  }
}

// The project's automatic calibration (naovi::color::calibrate, seeded with the nominal 2009 colours)
// on one rendered frame, applied to another frame from elsewhere on the field: at least 90 % of the
// green, white and orange pixels agree with the exact classes (the aim for real frames).
TEST(Renderer, ClassAccuracyOfAutoCalibratedLut) {
  Image calib, test;
  Truth tc, tt;
  renderScene(accuracyScene(0.5, 0.0, 0.0), camera(0.0, 0.2), calib, tc);
  renderScene(accuracyScene(-1.0, 0.8, 2.5), camera(0.2, 0.3), test, tt);
  const color::CalibrationResult cal = color::calibrate({calib.view()});
  const Accuracy bits = accuracy(cal.bits.classify(test.view()), tt);
  const Accuracy cube = accuracy(cal.cube.classify(test.view()), tt);
  for (int c : {Green, White, Orange}) {
    std::printf("auto-calibrated LUT, %s: BitLut %.3f, CubeLut %.3f of %ld pixels\n", className(c), bits.of(c),
                cube.of(c), bits.total[c]);
    ASSERT_GT(bits.total[c], 20) << className(c);
    EXPECT_GT(bits.of(c), 0.9) << "BitLut " << className(c);
    EXPECT_GT(cube.of(c), 0.9) << "CubeLut " << className(c);
  }
}

}  // namespace
}  // namespace naovi::render
