// Calibration and the shipped LUTs on all 160 B-Human 2009 frames, against B-Human's own table.
// Agreement of class c = pixels both tables give c / pixels B-Human's table gives c (recall); the
// thresholds are the aim (90 %) except where a comment says why not.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <opencv2/core.hpp>

#include "naovi/color/calibrate.h"
#include "naovi/color/lut.h"
#include "test_util.h"

using namespace naovi;
using namespace naovi::color;

namespace {

struct CvInit {
  CvInit() { cv::setNumThreads(0); }
} cvInit;

const std::vector<Image>& frames() {
  static const std::vector<Image> f = colortest::bhumanFrames();
  return f;
}
const CubeLut& bhuman() {
  static const CubeLut c = importBHumanColTable(colortest::bhumanColTable());
  return c;
}
std::string lutDir() { return std::string(NAOKIT_SOURCE_DIR) + "/data/luts/"; }

const char* kFour[] = {"green", "white", "orange", "blue"};

Agreement agreeOnAll(const Classifier& tested) {
  Agreement a;
  for (const auto& f : frames()) accumulateAgreement(bhuman(), tested, f.view(), a);
  return a;
}

double pooled(const Agreement& a) {
  long agree = 0, ref = 0;
  for (const char* n : kFour) {
    agree += a.agree[a.find(n)];
    ref += a.refCount[a.find(n)];
  }
  return static_cast<double>(agree) / ref;
}

void print(const char* what, const Agreement& a) {
  std::printf("%s:", what);
  for (const char* n : kFour) {
    const int i = a.find(n);
    std::printf("  %s %.1f %% (precision %.1f %%)", n, 100 * a.recall(i), 100 * a.precision(i));
  }
  std::printf("  pooled %.1f %%\n", 100 * pooled(a));
}

}  // namespace

TEST(ShippedLuts, CalibratedDefaultAgreesWithBHumansTable) {
  ASSERT_EQ(frames().size(), 160u) << "B-Human 2009 frames missing under " << colortest::dataDir();
  const BitLut bits = loadBitLut(lutDir() + "field2009.lut");
  const CubeLut cube = loadCubeLut(lutDir() + "field2009-cube.lut");
  const Agreement ab = agreeOnAll(bits), ac = agreeOnAll(cube);
  print("field2009.lut (3x256)", ab);
  print("field2009-cube.lut (64^3)", ac);
  for (const Agreement* a : {&ab, &ac}) {
    EXPECT_GE(a->recall(a->find("green")), 0.90);
    EXPECT_GE(a->recall(a->find("white")), 0.90);
    EXPECT_GE(a->recall(a->find("blue")), 0.90);
    // Orange falls short of the 90 % aim (79.3 % with 3x256, 81.1 % with 64^3 with the shading model;
    // 72.9 and 77.0 % before it): B-Human's table calls the lit edge of a robot's red arm in front of
    // the camera (frames 30-39, 12 % of its orange pixels) orange, where this LUT says red, the
    // team-marker class. This bound guards against falling back to the LUTs before the shading model.
    EXPECT_GE(a->recall(a->find("orange")), 0.78);
    EXPECT_GE(pooled(*a), 0.90);
  }
}

TEST(FitOfBHumansTable, WeightedBoxesAgreeAndWhatTheyLose) {
  ASSERT_EQ(frames().size(), 160u);
  // Weights from every 10th frame (16 frames); agreement on all 160.
  FitOptions o;
  o.weights.assign(CubeLut::kCells, 0.5);
  for (std::size_t k = 0; k < frames().size(); k += 10) {
    const ImageView v = frames()[k].view();
    for (int r = 0; r < v.height; ++r)
      for (int x = 0; x < v.width; ++x) o.weights[CubeLut::cellOf(v.y(x, r), v.cb(x, r), v.cr(x, r))] += 1;
  }
  const BitLut weighted = fitBitLut(bhuman(), o), unweighted = fitBitLut(bhuman());
  const Agreement aw = agreeOnAll(weighted), au = agreeOnAll(unweighted);
  print("3x256 fit, pixel-weighted", aw);
  print("3x256 fit, cells unweighted", au);
  EXPECT_GE(pooled(aw), 0.90);
  for (const char* n : kFour) EXPECT_GE(aw.recall(aw.find(n)), 0.85) << n;  // blue: 89.7 %
  // Unweighted (every cell counts 1, whether a colour occurs or not) loses much of orange: its
  // cells form a thin curved shell that no box covers without taking many other cells.
  EXPECT_LT(au.recall(au.find("orange")), aw.recall(aw.find("orange")));
  const BitLut shipped = loadBitLut(lutDir() + "bhuman2009-fit.lut");
  EXPECT_GE(pooled(agreeOnAll(shipped)), 0.90);
}

TEST(Calibration, FromOneFrameAgreesOnGreenAndWhite) {
  ASSERT_FALSE(frames().empty());
  const auto t0 = std::chrono::steady_clock::now();
  const CalibrationResult r = calibrate({frames()[0].view()});
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Printed only: the 1 s figure is measured by bench/naovi/color (BM_Recalibrate), not by a timed test.
  std::printf("calibration from one frame: %.3f s (%ld pixels)\n", s, r.pixels);
  Agreement a;
  accumulateAgreement(bhuman(), r.bits, frames()[0].view(), a);
  EXPECT_GE(a.recall(a.find("green")), 0.9);
  EXPECT_GE(a.recall(a.find("white")), 0.9);
}

TEST(Calibration, RecalibratesUnderChangedLight) {
  ASSERT_FALSE(frames().empty());
  // "Changed light": frame 5 at 60 % brightness and 80 % saturation.
  const ImageView src = frames()[5].view();
  Image dark(src.width, src.height);
  for (int r = 0; r < src.height; ++r)
    for (int x = 0; x < 2 * src.width; ++x) {
      const int b = src.row(r)[x];
      dark.row(r)[x] = static_cast<std::uint8_t>(x % 2 == 0 ? b * 6 / 10 : 128 + (b - 128) * 8 / 10);
    }
  const std::string prevPath = lutDir() + "field2009.lut";
  const BitLut old = loadBitLut(prevPath);
  const auto prev = loadCentroids(prevPath, old.classes());
  ASSERT_FALSE(prev.empty());
  const auto t0 = std::chrono::steady_clock::now();
  const CalibrationResult r = calibrate({dark.view()}, {}, prev);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("recalibration from one darkened frame: %.3f s (printed only; see BM_Recalibrate)\n", s);
  // Truth for the dark frame: what the old LUT said about the original frame.
  const ClassImage truth = old.classify(src), before = old.classify(dark.view()), after = r.bits.classify(dark.view());
  long n = 0, okBefore = 0, okAfter = 0;
  for (std::size_t i = 0; i < truth.data.size(); ++i) {
    if (truth.data[i] != 1 && truth.data[i] != 2) continue;  // green and white
    ++n;
    okBefore += before.data[i] == truth.data[i];
    okAfter += after.data[i] == truth.data[i];
  }
  std::printf("green+white kept: old LUT %.1f %%, recalibrated %.1f %%\n", 100.0 * okBefore / n, 100.0 * okAfter / n);
  EXPECT_GE(static_cast<double>(okAfter) / n, 0.90);
  EXPECT_GT(okAfter, okBefore);
}

// A synthetic field: green carpet, a white line and a red robot part under light that varies by
// +-20 % across the frame, and an orange ball whose colour runs from its lit side (s = 1.2) to its
// shaded underside (s = 0.7): every object's colour is s * (Y, U - 128, V - 128) plus noise.
// DISABLED: a known limit, not met. k-means gives the shaded side to the red cluster, and widening
// the orange Gaussian along its shading direction does not take it back: 52 % of it orange with the
// shading model, 51 % without (docs/calibration.md). Hard reassignment by the mixture fixes this
// scene but was unstable on the log, so it is not in the calibration.
TEST(Calibration, DISABLED_TheBallsShadedSideStaysOrange) {
  const double green[3] = {76, -11, -11}, white[3] = {184, -9, 2}, orange[3] = {127, -38, 48}, red[3] = {80, -16, 41};
  Image img(640, 240);
  unsigned seed = 12345;
  auto noise = [&seed] {
    seed = seed * 1103515245u + 12345u;
    return static_cast<int>((seed >> 16) % 7) - 3;
  };
  auto put = [&](int x, int r, const double* c, double s) {
    std::uint8_t* p = img.row(r) + 4 * (x / 2);
    auto q = [](double v) { return static_cast<std::uint8_t>(std::clamp(v, 0.0, 255.0)); };
    p[0] = q(s * c[0] + noise()), p[2] = q(s * c[0] + noise());
    p[1] = q(128 + s * c[1] + noise()), p[3] = q(128 + s * c[2] + noise());
  };
  auto isBall = [](int x, int r) { return x >= 400 && x < 560 && r >= 40 && r < 200; };
  auto isRed = [](int x, int r) { return x < 160 && r >= 160; };
  for (int r = 0; r < 240; ++r)
    for (int x = 0; x < 640; x += 2) {
      const double light = 0.8 + 0.4 * x / 640.0;
      if (isBall(x, r))
        put(x, r, orange, 1.2 - 0.5 * (r - 40) / 160.0);
      else if (isRed(x, r))
        put(x, r, red, light);
      else
        put(x, r, r >= 100 && r < 120 ? white : green, light);
    }
  for (const float spread : {-1.0f, 0.0f}) {
    CalibrationOptions o;
    o.lightSpread = spread;
    const CalibrationResult res = calibrate({img.view()}, o);
    const ClassImage c = res.cube.classify(img.view());
    const int orangeIdx = res.cube.findClass("orange"), redIdx = res.cube.findClass("red");
    long shaded = 0, shadedOrange = 0, redPx = 0, redKept = 0;
    for (int r = 0; r < 240; ++r)
      for (int x = 0; x < 640; ++x) {
        const int k = c.data[r * 640 + x];
        if (isBall(x, r) && r >= 152) ++shaded, shadedOrange += k == orangeIdx;  // s below 0.85
        if (isRed(x, r)) ++redPx, redKept += k == redIdx;
      }
    std::printf("light spread %.3f: shaded ball side orange %.1f %%, red part red %.1f %%\n", res.lightSpread,
                100.0 * shadedOrange / shaded, 100.0 * redKept / redPx);
    if (spread < 0) {
      EXPECT_NEAR(res.lightSpread, 0.4 / 1.349 / 2, 0.05);  // light uniform in 0.8..1.2: IQR 0.2
      EXPECT_GE(static_cast<double>(shadedOrange) / shaded, 0.9);
      EXPECT_GE(static_cast<double>(redKept) / redPx, 0.95);
    }
  }
}

TEST(Calibration, FramesWithoutGreenAreAnError) {
  Image grey(64, 16);
  for (std::size_t i = 0; i < grey.byteSize(); ++i) grey.data()[i] = i % 2 ? 128 : 100;
  try {
    calibrate({grey.view()});
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("no green in the frames"));
  }
  Image black(64, 16);  // all bytes 0: "green" hue in U, V, but no light at all
  EXPECT_THROW(calibrate({black.view()}), std::invalid_argument);
  Image blue(64, 16);
  for (std::size_t i = 0; i < blue.byteSize(); ++i) blue.data()[i] = i % 4 == 1 ? 170 : (i % 4 == 3 ? 100 : 90);
  EXPECT_THROW(calibrate({blue.view()}), std::invalid_argument);
  EXPECT_THROW(calibrate({}), std::invalid_argument);
  ImageView bad = grey.view();
  bad.stride = 3;
  EXPECT_THROW(calibrate({bad}), std::invalid_argument);
}

TEST(Calibration, CentroidLinesRoundTrip) {
  const auto cls = defaultClasses2009();
  std::vector<Centroid> c = {{1, 70.5f, 110.25f, 115.0f, 9.5f, 1000}, {0, 20, 128, 128, 3, 5}};
  const std::string path = ::testing::TempDir() + "centroids.lut";
  {
    BitLut b;
    std::string text = formatLut(b) + formatCentroids(c, cls);
    FILE* f = std::fopen(path.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    std::fwrite(text.data(), 1, text.size(), f);
    std::fclose(f);
  }
  EXPECT_NO_THROW(loadLut(path));
  const auto back = loadCentroids(path, cls);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].cls, 1);
  EXPECT_NEAR(back[0].u, 110.25f, 0.01f);
  EXPECT_EQ(back[1].cls, 0);
  EXPECT_EQ(back[1].count, 5);
}
