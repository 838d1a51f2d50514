#include "naovi/scan/field_boundary.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "naovi/color/lut.h"
#include "naovi/scan/scanlines.h"
#include "scene_fixture.h"

namespace naovi::scan {
namespace {

using testing::exactClasses;
using testing::naoCamera;
using testing::Rendered;
using testing::renderFrame;

// Largest distance (rows) between the boundary model and the truth over all columns with truth.
double maxError(const FieldBoundary& fb, const render::Truth& t) {
  double worst = 0;
  for (int u = 0; u < t.width; ++u) {
    if (t.fieldBoundary[u] < 0) continue;
    worst = std::max(worst, std::abs(fb.at(u + 0.5) - t.fieldBoundary[u]));
  }
  return worst;
}

render::Scene plainScene(double x, double y, double heading) {
  render::Scene s;
  s.observer = Eigen::Vector3d(x, y, heading);
  s.hasBall = false;
  s.showGoals = false;
  return s;
}

// Poses that see one straight carpet edge (no field corner in view).
struct Pose {
  double x, y, heading, yaw, pitch, roll;
};
const Pose kStraightEdge[] = {
    {1.5, 0.0, 0.0, 0.0, 0.15, 0.0},  {0.5, 0.5, 0.3, -0.2, 0.1, 0.05}, {-1.0, 1.0, 1.57, 0.0, 0.2, -0.08},
    {2.0, -1.0, 0.0, 0.3, 0.05, 0.0}, {0.0, 0.0, 3.1, 0.1, 0.12, 0.1},
};

TEST(FieldBoundary, WithinTwoPixelsOfTruthOnRenderedFrames) {
  for (const Pose& p : kStraightEdge) {
    const Rendered r = renderFrame(plainScene(p.x, p.y, p.heading), naoCamera(p.yaw, p.pitch, p.roll));
    for (auto model : {FieldBoundaryConfig::Model::Regression, FieldBoundaryConfig::Model::Ransac,
                       FieldBoundaryConfig::Model::Representative}) {
      FieldBoundaryConfig cfg;
      cfg.model = model;
      const FieldBoundary fb = findFieldBoundary(r.image.view(), r.camera, exactClasses(r), cfg);
      ASSERT_EQ(fb.status, FieldBoundary::Status::Found) << p.x << "," << p.y;
      EXPECT_EQ(fb.found, 9);
      const int withTruth = static_cast<int>(
          std::count_if(r.truth.fieldBoundary.begin(), r.truth.fieldBoundary.end(), [](int v) { return v > 0; }));
      EXPECT_EQ(withTruth, r.truth.width) << "pose must see the carpet edge in every column";
      EXPECT_LE(maxError(fb, r.truth), 2.0) << "pose " << p.x << "," << p.y << " model " << static_cast<int>(model);
    }
  }
}

// A robot in front of the carpet edge hides it on one scanline: RANSAC rejects that point, the plain
// regression is pulled off by it.
TEST(FieldBoundary, RansacRejectsAnOccluder) {
  render::Scene s = plainScene(1.5, 0.0, 0.0);
  const auto cam = naoCamera(0.0, 0.15);
  // Put a robot on the ray of the middle scanline (u = 160.5 of 320), 1.2 m ahead.
  const auto g = cam.imageToGround(160.5, 200);
  ASSERT_TRUE(g);
  const Eigen::Vector2d dir = (*g - Eigen::Vector2d(0.05, 0)).normalized();
  s.robots.push_back({Eigen::Vector2d(1.5, 0) + 1.2 * dir, render::Red});
  const Rendered r = renderFrame(s, cam);
  FieldBoundaryConfig cfg;
  cfg.model = FieldBoundaryConfig::Model::Regression;
  const FieldBoundary reg = findFieldBoundary(r.image.view(), r.camera, exactClasses(r), cfg);
  cfg.model = FieldBoundaryConfig::Model::Ransac;
  const FieldBoundary ran = findFieldBoundary(r.image.view(), r.camera, exactClasses(r), cfg);
  ASSERT_EQ(ran.status, FieldBoundary::Status::Found);
  EXPECT_FALSE(ran.inlier[4]) << "the occluded middle scanline must be an outlier";
  EXPECT_GT(ran.v[4], r.truth.fieldBoundary[ran.u[4]] + 10) << "the robot must hide the edge on that scanline";
  EXPECT_LE(maxError(ran, r.truth), 2.0);
  EXPECT_GT(maxError(reg, r.truth), 2.0);
}

// The representative variant follows a field corner (polyline), where one line cannot.
TEST(FieldBoundary, RepresentativesFollowACorner) {
  // Facing the carpet corner (3.7, 2.7) from the centre.
  const Rendered r = renderFrame(plainScene(1.0, 0.5, std::atan2(2.2, 2.7)), naoCamera(0.0, 0.12));
  FieldBoundaryConfig cfg;
  cfg.model = FieldBoundaryConfig::Model::Representative;
  const FieldBoundary rep = findFieldBoundary(r.image.view(), r.camera, exactClasses(r), cfg);
  ASSERT_EQ(rep.status, FieldBoundary::Status::Found);
  ASSERT_EQ(rep.regions, 3);
  for (int i = 0; i < rep.regions; ++i) {
    const int u = static_cast<int>(rep.repU[i]);
    EXPECT_NEAR(rep.repV[i], r.truth.fieldBoundary[u], 2.5) << "region " << i;
  }
  cfg.model = FieldBoundaryConfig::Model::Regression;
  const FieldBoundary reg = findFieldBoundary(r.image.view(), r.camera, exactClasses(r), cfg);
  // The corner is the highest point of the boundary: a single line misses it by more.
  EXPECT_GT(maxError(reg, r.truth), 2.0);
}

// The goal-height limit passes through the tops of the goal posts, which stand on the goal line.
TEST(FieldBoundary, GoalLimitThroughPostTops) {
  render::Scene s = plainScene(1.0, 0.0, 0.0);
  s.showGoals = true;
  const Rendered r = renderFrame(s, naoCamera(0.0, 0.05));
  const FieldBoundary fb = findFieldBoundary(r.image.view(), r.camera, exactClasses(r));
  ASSERT_EQ(fb.status, FieldBoundary::Status::Found);
  int checked = 0;
  for (const auto& o : r.truth.objects) {
    if (o.kind != "post" || o.visiblePixels == 0) continue;
    const double u = o.imageTop.x();
    if (u < 0 || u >= r.truth.width) continue;
    ++checked;
    EXPECT_NEAR(fb.limit.at(u, fb.width), o.imageTop.y(), 2.0);
    EXPECT_LT(fb.limitAt(u), fb.at(u));
  }
  EXPECT_EQ(checked, 2);
}

TEST(FieldBoundary, BadInputAndEmptyResults) {
  const Rendered r = renderFrame(plainScene(1.5, 0, 0), naoCamera(0, 0.15));
  // Wrong size: the image does not match the camera model.
  const auto small = naoCamera(0, 0.15, 0, 160, 120);
  EXPECT_THROW(findFieldBoundary(r.image.view(), small, exactClasses(r)), std::invalid_argument);
  ImageView broken = r.image.view();
  broken.width = 319;
  EXPECT_THROW(findFieldBoundary(broken, r.camera, exactClasses(r)), std::invalid_argument);
  FieldBoundaryConfig bad;
  bad.scanlines = 1;
  EXPECT_THROW(findFieldBoundary(r.image.view(), r.camera, exactClasses(r), bad), std::invalid_argument);
  bad = {};
  bad.regions = 10;
  EXPECT_THROW(findFieldBoundary(r.image.view(), r.camera, exactClasses(r), bad), std::invalid_argument);

  // Looking at the sky: no ground, boundary at the bottom.
  const Rendered sky = renderFrame(plainScene(0, 0, 0), naoCamera(0, -0.7));
  FieldBoundary fb = findFieldBoundary(sky.image.view(), sky.camera, exactClasses(sky));
  EXPECT_EQ(fb.status, FieldBoundary::Status::NoGround);
  EXPECT_EQ(fb.at(100), sky.truth.height);
  EXPECT_EQ(fb.limitAt(100), sky.truth.height);
  // No green at all.
  render::Scene none = plainScene(0, 0, 0);
  none.showCarpet = false;
  const Rendered ng = renderFrame(none, naoCamera(0, 0.3));
  fb = findFieldBoundary(ng.image.view(), ng.camera, exactClasses(ng));
  EXPECT_EQ(fb.status, FieldBoundary::Status::NoGreen);
  EXPECT_EQ(fb.found, 0);
  EXPECT_EQ(fb.at(5), ng.truth.height);
}

// The colour helper's BitLut with boxes around the renderer's class colours, on frames with noise,
// blur and changed light: the boundary still within 2 px, with the LUT's own class indices (the 2009
// order, the same as the renderer's).
TEST(FieldBoundary, WithABitLutOnNoisyFrames) {
  color::BitLut lut;
  ASSERT_EQ(lut.findClass("green"), render::Green);
  lut.setBox(lut.findClass("green"), 40, 160, 80, 120, 65, 105);
  lut.setBox(lut.findClass("white"), 170, 255, 110, 150, 105, 150);
  for (const Pose& p : kStraightEdge) {
    render::Scene s = plainScene(p.x, p.y, p.heading);
    s.effects.noiseSigma = 3;
    s.effects.blurPasses = 1;
    s.lighting.gain = 0.85;
    const Rendered r = renderFrame(s, naoCamera(p.yaw, p.pitch, p.roll));
    const FieldBoundary fb = findFieldBoundary(r.image.view(), r.camera, lutClassifier(lut));
    ASSERT_EQ(fb.status, FieldBoundary::Status::Found);
    EXPECT_LE(maxError(fb, r.truth), 2.0) << "pose " << p.x << "," << p.y;
  }
}

TEST(FieldBoundary, FitOnGivenPoints) {
  FieldBoundary fb;
  fb.width = 320;
  fb.height = 240;
  fb.scanlines = 9;
  for (int i = 0; i < 9; ++i) {
    fb.u[i] = 20 + 35 * i;
    fb.v[i] = static_cast<int>(std::lround(50 + 0.25 * (fb.u[i] + 0.5)));
  }
  fb.v[2] = 200;  // an outlier
  fb.v[7] = -1;   // not found
  FieldBoundaryConfig cfg;
  fitFieldBoundary(fb, cfg, nullptr);
  EXPECT_EQ(fb.status, FieldBoundary::Status::Found);
  EXPECT_EQ(fb.found, 8);
  EXPECT_FALSE(fb.inlier[2]);
  EXPECT_NEAR(fb.ransac.vLeft, 50, 0.6);
  EXPECT_NEAR(fb.ransac.vRight, 50 + 0.25 * 320, 0.6);
  EXPECT_GT(std::abs(fb.regression.vLeft - 50), 5);
}

}  // namespace
}  // namespace naovi::scan

namespace naovi::scan {
namespace {

// findFieldBoundary samples every minGreenRun-th row and measures the run around a green sample: the
// points must be those of the plain walk (every row from the horizon down, the first run of
// minGreenRun green rows), on noisy frames (broken green runs) and random class maps.
TEST(FieldBoundary, SampledWalkFindsThePlainWalksPoints) {
  int compared = 0, found = 0;
  auto plain = [](const ImageView& img, const geometry::CameraModel& cam, const auto& cls, int u, int m) {
    const geometry::Horizon h = cam.horizon();
    if (h.kase == geometry::Horizon::Case::ImageAboveHorizon) return -1;
    int v0 = 0;
    if (h.kase == geometry::Horizon::Case::InsideImage && !h.vertical && h.groundBelow) {
      const double hv = h.line.at(u + 0.5, img.width);
      v0 = hv <= 0 ? 0 : hv >= img.height ? img.height : static_cast<int>(hv);
    }
    for (int v = v0, run = 0; v < img.height; ++v) {
      run = cls(img, u, v) == 1 ? run + 1 : 0;
      if (run == m) return v - m + 1;
    }
    return -1;
  };
  for (int i = 0; i < 4; ++i) {
    render::Scene s;
    s.observer = Eigen::Vector3d(-1.0 + 0.6 * i, 0.3 * i - 0.5, 0.4 * i);
    s.effects.noiseSigma = 3.0 * i;
    const Rendered r = renderFrame(s, naoCamera(0.1 * i - 0.15, 0.1 + 0.05 * i));
    // A class map with scattered non-green rows, so that runs of every length occur.
    std::vector<std::uint8_t> holes = r.truth.classes;
    std::uint32_t seed = 12345u + static_cast<std::uint32_t>(i);
    for (auto& c : holes) {
      seed = seed * 1664525u + 1013904223u;
      if ((seed >> 24) < 90) c = 0;
    }
    const ClassMapClassifier cmaps[2] = {exactClasses(r), ClassMapClassifier{holes.data(), r.truth.width}};
    for (const ClassMapClassifier& cls : cmaps)
      for (int m = 1; m <= 5; ++m) {
        FieldBoundaryConfig cfg;
        cfg.minGreenRun = m;
        cfg.scanlines = 16;
        const FieldBoundary fb = findFieldBoundary(r.image.view(), r.camera, cls, cfg);
        for (int k = 0; k < fb.scanlines; ++k) {
          EXPECT_EQ(fb.v[k], plain(r.image.view(), r.camera, cls, fb.u[k], m)) << "scene " << i << " m " << m;
          ++compared;
          found += fb.v[k] >= 0;
        }
      }
  }
  EXPECT_EQ(compared, 4 * 2 * 5 * 16);
  EXPECT_GT(found, compared / 2);
}

}  // namespace
}  // namespace naovi::scan

namespace naovi::scan {
namespace {

// The RANSAC consensus set of every pair tried in full (the integer exhaustive search as it was before
// fitFieldBoundary stopped hopeless pairs early): most inliers, ties to the smallest residual sum
// |N| / D, the first pair on equal sums.
std::uint32_t exhaustiveConsensus(const FieldBoundary& fb, double thr) {
  int pu[FieldBoundary::kMaxScanlines], pv[FieldBoundary::kMaxScanlines], n = 0;
  for (int i = 0; i < fb.scanlines; ++i)
    if (fb.v[i] >= 0) {
      pu[n] = 2 * fb.u[i] + 1;
      pv[n] = fb.v[i];
      ++n;
    }
  int bestCount = -1;
  long long bestS = 0, bestD = 1;
  std::uint32_t bestMask = 0;
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) {
      long long d = pu[b] - pu[a], dv = pv[b] - pv[a];
      if (d == 0) continue;
      if (d < 0) d = -d, dv = -dv;
      const long long c = pv[a] * d - dv * pu[a], t = static_cast<long long>(thr * static_cast<double>(d));
      int count = 0;
      long long sum = 0;
      std::uint32_t mask = 0;
      for (int k = 0; k < n; ++k) {
        const long long r = std::llabs(c + dv * pu[k] - d * pv[k]);
        if (r > t) continue;
        mask |= 1u << k;
        ++count;
        sum += r;
      }
      if (count > bestCount || (count == bestCount && sum * bestD < bestS * d)) {
        bestCount = count;
        bestS = sum;
        bestD = d;
        bestMask = mask;
      }
    }
  std::uint32_t set = 0;
  for (int i = 0, k = 0; i < fb.scanlines; ++i)
    if (fb.v[i] >= 0) set |= ((bestMask >> k++) & 1u) << i;
  return set;
}

// The early stops of fitFieldBoundary's RANSAC must not change its consensus set: random points on
// noisy lines with outliers, missing points and repeated rows (many ties on count and on residual).
TEST(FieldBoundary, RansacShortcutsKeepTheExhaustiveConsensus) {
  std::uint32_t seed = 2024u;
  const auto rnd = [&](int m) {
    seed = seed * 1664525u + 1013904223u;
    return static_cast<int>((seed >> 8) % static_cast<std::uint32_t>(m));
  };
  int partial = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    FieldBoundary fb;
    fb.width = 320;
    fb.height = 240;
    fb.scanlines = 2 + rnd(15);
    const int a = rnd(200), slope = rnd(9) - 4, noise = 1 + rnd(4), outliers = rnd(4);
    for (int i = 0; i < fb.scanlines; ++i) {
      fb.u[i] = static_cast<int>((i + 0.5) * fb.width / fb.scanlines);
      fb.v[i] = std::max(0, a + slope * fb.u[i] / 16 + rnd(noise));
      if (rnd(fb.scanlines) < outliers) fb.v[i] = rnd(240);
      if (rnd(10) == 0) fb.v[i] = -1;
    }
    FieldBoundaryConfig cfg;
    cfg.inlierThreshold = 0.5 + 0.5 * rnd(5);
    cfg.regions = 1;
    fitFieldBoundary(fb, cfg, nullptr);
    if (fb.status != FieldBoundary::Status::Found) continue;
    std::uint32_t got = 0;
    int inliers = 0;
    for (int i = 0; i < fb.scanlines; ++i) {
      got |= static_cast<std::uint32_t>(fb.inlier[i]) << i;
      inliers += fb.inlier[i];
    }
    ASSERT_EQ(got, exhaustiveConsensus(fb, cfg.inlierThreshold)) << "trial " << trial;
    partial += inliers < fb.found;
  }
  EXPECT_GT(partial, 1000);  // most sets have outliers: the shortcuts are exercised
}

}  // namespace
}  // namespace naovi::scan

namespace naovi::scan {
namespace {

// With a YUV classifier (the LUT) findFieldBoundary walks a pointer down each column; its points must
// be those of the class-map walk over the same LUT's classes (the ColumnWalker path), in both byte
// orders, on noisy frames (broken green runs), for every minGreenRun.
TEST(FieldBoundary, PointerWalkFindsTheClassMapWalksPoints) {
  const color::BitLut lut = testing::boxLut();
  int compared = 0, found = 0;
  for (int i = 0; i < 4; ++i) {
    render::Scene s;
    s.observer = Eigen::Vector3d(-1.0 + 0.6 * i, 0.3 * i - 0.5, 0.4 * i);
    s.effects.noiseSigma = 4.0 * i;
    const Rendered r = renderFrame(s, naoCamera(0.1 * i - 0.15, 0.1 + 0.05 * i));
    const Image uyvy = testing::toUyvy(r.image);
    std::vector<std::uint8_t> classes(320 * 240);
    classifyImage(r.image.view(), lutClassifier(lut), classes.data());
    const ClassMapClassifier map{classes.data(), 320};
    for (int m = 1; m <= 5; ++m) {
      FieldBoundaryConfig cfg;
      cfg.minGreenRun = m;
      cfg.scanlines = 16;
      cfg.greenClass = lut.findClass("green");
      const FieldBoundary want = findFieldBoundary(r.image.view(), r.camera, map, cfg);
      for (const ImageView& iv : {r.image.view(), uyvy.view()}) {
        const FieldBoundary got = findFieldBoundary(iv, r.camera, lutClassifier(lut), cfg);
        for (int k = 0; k < got.scanlines; ++k) {
          EXPECT_EQ(got.v[k], want.v[k]) << "scene " << i << " m " << m << " column " << got.u[k];
          ++compared;
          found += got.v[k] >= 0;
        }
      }
    }
  }
  EXPECT_EQ(compared, 4 * 5 * 2 * 16);
  EXPECT_GT(found, compared / 2);
}

}  // namespace
}  // namespace naovi::scan
