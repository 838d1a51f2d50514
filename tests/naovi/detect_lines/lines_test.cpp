// Field lines, intersections and the centre circle against the renderer's exact truth.
#include "naovi/detect/lines.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "frame_fixture.h"

namespace naovi::detect {
namespace {

using testing::ContextView;
using testing::fieldToRobot;
using testing::scanFrame;
using testing::ScannedFrame;
using testing::seenAs;
using testing::v3Camera;

constexpr double kPi = 3.14159265358979323846;

render::Scene plainScene(double x, double y, double heading) {
  render::Scene s;
  s.observer = Eigen::Vector3d(x, y, heading);
  s.hasBall = false;
  return s;
}

// ---- eq. 8.6 and the classification, on given segments ----

TEST(Intersections, Equation86) {
  Eigen::Vector2d p;
  ASSERT_TRUE(intersectLines({0, 0}, {2, 2}, {0, 2}, {2, 0}, p));
  EXPECT_NEAR(p.x(), 1, 1e-12);
  EXPECT_NEAR(p.y(), 1, 1e-12);
  ASSERT_TRUE(intersectLines({1, -3}, {1, 5}, {-4, 2}, {-2, 2}, p));  // beyond both segments
  EXPECT_NEAR(p.x(), 1, 1e-12);
  EXPECT_NEAR(p.y(), 2, 1e-12);
  EXPECT_FALSE(intersectLines({0, 0}, {1, 0}, {0, 1}, {3, 1}, p));  // parallel
  EXPECT_FALSE(intersectLines({0, 0}, {0, 0}, {0, 1}, {3, 1}, p));  // degenerate
}

TEST(Intersections, TypesOnTheGround) {
  const LineConfig cfg;
  IntersectionPercept::Type t{};
  Eigen::Vector2d p;
  // L: two segments ending near the same point (one 10 cm short of it).
  ASSERT_TRUE(classifyIntersection({0, 0}, {2, 0}, false, false, {2.1, 0.1}, {2.1, 2}, false, false, cfg, t, p));
  EXPECT_EQ(t, IntersectionPercept::Type::L);
  EXPECT_NEAR(p.x(), 2.1, 1e-9);
  EXPECT_NEAR(p.y(), 0, 1e-9);
  // T: the stem ends on the bar's middle.
  ASSERT_TRUE(classifyIntersection({0, -1}, {0, 1}, false, false, {0.05, 0}, {1.5, 0}, false, false, cfg, t, p));
  EXPECT_EQ(t, IntersectionPercept::Type::T);
  // X: crossing in both middles.
  ASSERT_TRUE(classifyIntersection({-1, 0}, {1, 0}, false, false, {0.2, -1}, {0.4, 1}, false, false, cfg, t, p));
  EXPECT_EQ(t, IntersectionPercept::Type::X);
  // The L's end is at the image border: the type is unknown.
  EXPECT_FALSE(classifyIntersection({0, 0}, {2, 0}, false, true, {2.1, 0.1}, {2.1, 2}, false, false, cfg, t, p));
  // A cut end far from the point does not matter (T).
  ASSERT_TRUE(classifyIntersection({0, -1}, {0, 1}, true, true, {0.05, 0}, {1.5, 0}, false, true, cfg, t, p));
  EXPECT_EQ(t, IntersectionPercept::Type::T);
  // Too far beyond an end, or too flat an angle: none.
  EXPECT_FALSE(classifyIntersection({0, 0}, {1, 0}, false, false, {2, -1}, {2, 1}, false, false, cfg, t, p));
  EXPECT_FALSE(classifyIntersection({0, 0}, {2, 0}, false, false, {1, -0.2}, {3, 0.3}, false, false, cfg, t, p));
}

// ---- truth helpers ----

struct TruthSegment {
  Eigen::Vector2d a, b;  // robot frame, the visible extent
  double length() const { return (b - a).norm(); }
};

// The visible part of each painted segment: 1 cm samples that the camera sees as white (not occluded,
// inside the image), from the first to the last.
std::vector<TruthSegment> visibleSegments(const ScannedFrame& f, double maxDistance) {
  std::vector<TruthSegment> out;
  for (const render::SegmentTruth& st : f.truth.lines) {
    const Eigen::Vector2d a = fieldToRobot(f.scene, st.field.a), b = fieldToRobot(f.scene, st.field.b);
    const double len = (b - a).norm();
    const int n = static_cast<int>(len / 0.01);
    double t0 = -1, t1 = -1;
    for (int i = 0; i <= n; ++i) {
      const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(i) / n);
      if (p.norm() > maxDistance || !seenAs(f, p, render::White)) continue;
      const double t = static_cast<double>(i) / n;
      if (t0 < 0) t0 = t;
      t1 = t;
    }
    if (t0 >= 0 && (t1 - t0) * len > 0.05) out.push_back({a + (b - a) * t0, a + (b - a) * t1});
  }
  return out;
}

double pointToLine(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = (b - a).normalized();
  return std::abs(d.x() * (p.y() - a.y()) - d.y() * (p.x() - a.x()));
}

// The ground size of one pixel at a robot-frame ground point (the distance error a 1-pixel error gives).
double pixelSize(const ScannedFrame& f, const Eigen::Vector2d& g) {
  const auto p = f.camera.project(Eigen::Vector3d(g.x(), g.y(), 0));
  if (!p) return 1;
  const auto q = f.camera.imageToGround(p->x(), p->y() + 1), r = f.camera.imageToGround(p->x() + 1, p->y());
  double s = 0;
  if (q) s = std::max(s, (*q - g).norm());
  if (r) s = std::max(s, (*r - g).norm());
  return s;
}

struct SegmentStats {
  int truthSegments = 0, found = 0, detected = 0, falseSegments = 0;
  std::vector<double> endErrors;
};

// Matches detected segments to the visible truth. A truth segment of at least 0.8 m counts as found
// when a detected segment lies on its line (both ends within 0.06 m plus 3 pixels' ground size) and
// covers at least 70 % of it; the end errors are measured on those. A detected segment that lies on no
// painted line (and not on the centre circle) is false.
void evaluate(const ScannedFrame& f, const Percepts& out, const LineConfig& cfg, SegmentStats& st) {
  const std::vector<TruthSegment> truth = visibleSegments(f, cfg.maxDistance_m - 0.5);
  auto onLine = [&](const LinePercept& d, const TruthSegment& t) {
    const Eigen::Vector2d e0 = d.ground0.position, e1 = d.ground1.position;
    return pointToLine(e0, t.a, t.b) <= 0.06 + 3 * pixelSize(f, e0) &&
           pointToLine(e1, t.a, t.b) <= 0.06 + 3 * pixelSize(f, e1);
  };
  const Eigen::Vector2d circleCentre = fieldToRobot(f.scene, {0, 0});
  for (const LinePercept& d : out.lines) {
    ++st.detected;
    bool ok = false;
    for (const TruthSegment& t : truth) ok = ok || onLine(d, t);
    // Chords of the centre circle: both ends on the circle.
    auto onCircle = [&](const Eigen::Vector2d& p) {
      return std::abs((p - circleCentre).norm() - f.scene.field.centreCircleRadius) < 0.08 + 3 * pixelSize(f, p);
    };
    ok = ok || (onCircle(d.ground0.position) && onCircle(d.ground1.position));
    st.falseSegments += !ok;
  }
  for (const TruthSegment& t : truth) {
    if (t.length() < 0.8) continue;
    ++st.truthSegments;
    const Eigen::Vector2d dir = (t.b - t.a) / t.length();
    for (const LinePercept& d : out.lines) {
      if (!onLine(d, t)) continue;
      double s0 = dir.dot(d.ground0.position - t.a), s1 = dir.dot(d.ground1.position - t.a);
      Eigen::Vector2d e0 = d.ground0.position, e1 = d.ground1.position;
      if (s0 > s1) {
        std::swap(s0, s1);
        std::swap(e0, e1);
      }
      const double cover = std::min(s1, t.length()) - std::max(s0, 0.0);
      if (cover < 0.7 * t.length()) continue;
      ++st.found;
      st.endErrors.push_back((e0 - t.a).norm());
      st.endErrors.push_back((e1 - t.b).norm());
      break;
    }
  }
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// ---- the field's intersections, looked at from nearby ----

struct FieldIntersection {
  Eigen::Vector2d p;
  IntersectionPercept::Type type;
};

// From the painted segments: where two of them meet, and how (an end of both: L; the end of one on the
// other: T; inside both: X). Throw-in marks (10 cm) are left out.
std::vector<FieldIntersection> fieldIntersections(const render::FieldDims& dims) {
  const auto segs = render::fieldLineSegments(dims);
  std::vector<FieldIntersection> out;
  for (std::size_t i = 0; i < segs.size(); ++i)
    for (std::size_t j = i + 1; j < segs.size(); ++j) {
      const auto &a = segs[i], &b = segs[j];
      if ((a.b - a.a).norm() < 0.5 || (b.b - b.a).norm() < 0.5) continue;
      Eigen::Vector2d p;
      if (!intersectLines(a.a, a.b, b.a, b.b, p)) continue;
      auto role = [&](const render::LineSegment& s) {
        const double len = (s.b - s.a).norm(), t = (p - s.a).dot(s.b - s.a) / len;
        if (t < -1e-6 || t > len + 1e-6) return 0;
        return (t < 1e-6 || t > len - 1e-6) ? 1 : 2;
      };
      const int ra = role(a), rb = role(b);
      if (ra == 0 || rb == 0) continue;
      out.push_back({p, ra == 1 && rb == 1   ? IntersectionPercept::Type::L
                        : ra == 2 && rb == 2 ? IntersectionPercept::Type::X
                                             : IntersectionPercept::Type::T});
    }
  return out;
}

// True when every line arm of the intersection is seen, as white, 0.4 m out from the point and at
// the point itself (so that the frame shows its type).
bool typeVisible(const ScannedFrame& f, const Eigen::Vector2d& pField) {
  if (!seenAs(f, fieldToRobot(f.scene, pField), render::White, 8)) return false;
  for (const render::LineSegment& s : render::fieldLineSegments(f.scene.field)) {
    if (pointToLine(pField, s.a, s.b) > 1e-6 || (s.b - s.a).norm() < 0.5) continue;
    const Eigen::Vector2d d = (s.b - s.a).normalized();
    const double t = (pField - s.a).dot(d), len = (s.b - s.a).norm();
    if (t < -1e-6 || t > len + 1e-6) continue;
    for (double arm : {-0.4, 0.4}) {
      if (t + arm < 0 || t + arm > len) continue;
      if (!seenAs(f, fieldToRobot(f.scene, pField + arm * d), render::White, 8)) return false;
    }
  }
  return true;
}

const char* typeName(IntersectionPercept::Type t) {
  return t == IntersectionPercept::Type::L ? "L" : t == IntersectionPercept::Type::T ? "T" : "X";
}

struct IntersectionStats {
  int visible = 0, found = 0, correct = 0, reported = 0, falseReports = 0;
  std::vector<double> errors;
};

void lookAtIntersections(bool useLut, IntersectionStats& is, SegmentStats& ss) {
  const render::FieldDims dims;
  const LineConfig cfg;
  LineDetector det(cfg);
  const auto all = fieldIntersections(dims);
#if defined(__i386__) || defined(__SANITIZE_ADDRESS__)
  // qemu emulates the x87 in software (the renderer is floating point): one view per intersection.
  const std::vector<double> dists = {1.6}, sides = {0.0};
#else
  const std::vector<double> dists = {1.3, 2.0}, sides = {-0.5, 0.0, 0.5};
#endif
  for (const FieldIntersection& fi : all) {
    for (double dist : dists) {
      for (double side : sides) {
        // Stand inside the field, looking at the point from `dist`, off to one side by `side` rad.
        const Eigen::Vector2d in = (-fi.p).normalized();
        const double a = std::atan2(in.y(), in.x()) + side;
        const Eigen::Vector2d obs = fi.p + dist * Eigen::Vector2d(std::cos(a), std::sin(a));
        render::Scene s = plainScene(obs.x(), obs.y(), std::atan2(fi.p.y() - obs.y(), fi.p.x() - obs.x()));
        if (useLut) {
          s.effects.noiseSigma = 3;
          s.effects.blurPasses = 1;
          s.effects.seed = static_cast<std::uint32_t>(7 + is.visible);
        }
        const auto f = scanFrame(s, v3Camera(0, std::atan2(0.5, dist)), useLut);
        ContextView cv(*f);
        Percepts out;
        det.detect(cv.ctx, out);
        evaluate(*f, out, cfg, ss);
        for (const IntersectionPercept& ip : out.intersections) {
          ++is.reported;
          bool near = false;
          for (const FieldIntersection& g : all)
            near = near || (ip.ground.position - fieldToRobot(s, g.p)).norm() < 0.3;
          is.falseReports += !near;
        }
        if (!typeVisible(*f, fi.p)) continue;
        ++is.visible;
        const Eigen::Vector2d truth = fieldToRobot(s, fi.p);
        const IntersectionPercept* best = nullptr;
        double bestD = 0.3;
        for (const IntersectionPercept& ip : out.intersections) {
          const double d = (ip.ground.position - truth).norm();
          if (d < bestD) {
            bestD = d;
            best = &ip;
          }
        }
        if (!best) {
          std::printf("  missed %s at (%.2f, %.2f) from %.1f m, side %.1f\n", typeName(fi.type), fi.p.x(), fi.p.y(),
                      dist, side);
          continue;
        }
        ++is.found;
        is.errors.push_back(bestD);
        if (best->type == fi.type) {
          ++is.correct;
        } else {
          std::printf("  %s at (%.2f, %.2f) from %.1f m, side %.1f reported as %s\n", typeName(fi.type), fi.p.x(),
                      fi.p.y(), dist, side, typeName(best->type));
        }
      }
    }
  }
}

#if defined(__i386__) || defined(__SANITIZE_ADDRESS__)
constexpr int kMinViews = 8, kMinSegments = 10;
#else
constexpr int kMinViews = 20, kMinSegments = 40;
#endif

void report(const char* what, const IntersectionStats& is, const SegmentStats& ss) {
  std::printf(
      "%s: segments: %d truth (>= 0.8 m), %d found, %d detected, %d false; end error median %.3f m, "
      "90th %.3f m\n",
      what, ss.truthSegments, ss.found, ss.detected, ss.falseSegments, median(ss.endErrors),
      ss.endErrors.empty() ? 0.0 : [&] {
        auto v = ss.endErrors;
        std::sort(v.begin(), v.end());
        return v[v.size() * 9 / 10];
      }());
  std::printf(
      "%s: intersections: %d visible, %d found, %d of type right; %d reported, %d not at a field "
      "intersection; position error median %.3f m\n",
      what, is.visible, is.found, is.correct, is.reported, is.falseReports, median(is.errors));
}

// Exact classes: the geometry alone.
TEST(Lines, IntersectionsAndSegmentsExactClasses) {
  IntersectionStats is;
  SegmentStats ss;
  lookAtIntersections(false, is, ss);
  report("exact classes", is, ss);
  ASSERT_GE(is.visible, kMinViews);
  EXPECT_GE(is.found, 0.9 * is.visible);
  EXPECT_GE(is.correct, 0.9 * is.found);
  EXPECT_LE(is.falseReports, 0.05 * is.reported + 1);
  EXPECT_LE(median(is.errors), 0.08);
  ASSERT_GE(ss.truthSegments, kMinSegments);
  EXPECT_GE(ss.found, 0.9 * ss.truthSegments);
  EXPECT_LE(ss.falseSegments, 0.05 * ss.detected + 1);
  EXPECT_LE(median(ss.endErrors), 0.10);
}

// A LUT on noisy, blurred pixels.
TEST(Lines, IntersectionsAndSegmentsNoisyLut) {
  IntersectionStats is;
  SegmentStats ss;
  lookAtIntersections(true, is, ss);
  report("noisy, LUT", is, ss);
  ASSERT_GE(is.visible, kMinViews);
  EXPECT_GE(is.found, 0.85 * is.visible);
  EXPECT_GE(is.correct, 0.85 * is.found);
  EXPECT_LE(is.falseReports, 0.05 * is.reported + 1);
  EXPECT_GE(ss.found, 0.85 * ss.truthSegments);
  EXPECT_LE(ss.falseSegments, 0.05 * ss.detected + 1);
  EXPECT_LE(median(ss.endErrors), 0.12);
}

// ---- the centre circle ----

TEST(Lines, CentreCircle) {
  const LineConfig cfg;
  LineDetector det(cfg);
  std::vector<double> errors;
  int views = 0, found = 0, radiusOk = 0;
#if defined(__i386__) || defined(__SANITIZE_ADDRESS__)
  const std::vector<double> dists = {1.7};  // qemu is slow: 8 views, exact and noisy
#else
  const std::vector<double> dists = {1.2, 1.7, 2.3};
#endif
  for (double dist : dists) {
    for (double a = 0; a < 2 * kPi - 1e-9; a += kPi / 4) {
      for (bool noisy : {false, true}) {
        const Eigen::Vector2d obs = dist * Eigen::Vector2d(std::cos(a), std::sin(a));
        render::Scene s = plainScene(obs.x(), obs.y(), a + kPi);
        s.effects.noiseSigma = noisy ? 3 : 0;
        s.effects.blurPasses = noisy ? 1 : 0;
        const auto f = scanFrame(s, v3Camera(0, std::atan2(0.5, dist)), noisy);
        ContextView cv(*f);
        Percepts out;
        det.detect(cv.ctx, out);
        ++views;
        if (!out.centreCircle) {
          std::printf("  circle missed from %.1f m at %.0f deg%s\n", dist, a * 180 / kPi, noisy ? " (noisy)" : "");
          continue;
        }
        ++found;
        errors.push_back((out.centreCircle->centre - fieldToRobot(s, {0, 0})).norm());
        radiusOk += std::abs(out.centreCircle->radius - s.field.centreCircleRadius) < 0.05;
      }
    }
  }
  std::printf("centre circle: %d views, %d found, centre error median %.3f m, max %.3f m\n", views, found,
              median(errors), errors.empty() ? 0.0 : *std::max_element(errors.begin(), errors.end()));
  EXPECT_GE(found, 0.9 * views);
  EXPECT_EQ(radiusOk, found);
  EXPECT_LE(median(errors), 0.05);
  EXPECT_LE(*std::max_element(errors.begin(), errors.end()), 0.15);
}

// Corners and T's must not be taken for the circle.
#if defined(__i386__) || defined(__SANITIZE_ADDRESS__)
const std::vector<double> kCornerDists = {1.0}, kCornerSides = {0.0};  // qemu is slow
constexpr int kMinCornerFrames = 4;
#else
const std::vector<double> kCornerDists = {1.0, 1.6}, kCornerSides = {-0.4, 0.0, 0.4};
constexpr int kMinCornerFrames = 20;
#endif
TEST(Lines, NoCircleAtCornersAndPenaltyAreas) {
  LineDetector det;
  int frames = 0, circles = 0;
  for (const FieldIntersection& fi : fieldIntersections(render::FieldDims{})) {
    for (double dist : kCornerDists)
      for (double side : kCornerSides) {
        const Eigen::Vector2d in = (-fi.p).normalized();
        const double a = std::atan2(in.y(), in.x()) + side;
        const Eigen::Vector2d obs = fi.p + dist * Eigen::Vector2d(std::cos(a), std::sin(a));
        if (obs.norm() < 2.2) continue;  // the circle itself would be in view
        render::Scene s = plainScene(obs.x(), obs.y(), std::atan2(fi.p.y() - obs.y(), fi.p.x() - obs.x()));
        const auto f = scanFrame(s, v3Camera(0, std::atan2(0.5, dist)));
        ContextView cv(*f);
        Percepts out;
        det.detect(cv.ctx, out);
        ++frames;
        circles += out.centreCircle.has_value();
      }
  }
  ASSERT_GE(frames, kMinCornerFrames);
  EXPECT_EQ(circles, 0) << "of " << frames << " frames";
}

// ---- bad and empty input ----

TEST(Lines, NoFieldNoLines) {
  render::Scene s = plainScene(-1, 0, 0);
  s.showCarpet = false;
  const auto f = scanFrame(s, v3Camera(0, 0.4));
  ContextView cv(*f);
  Percepts out;
  out.lines.resize(3);  // replaced, not appended to
  detectLines(cv.ctx, LineConfig{}, out);
  EXPECT_TRUE(out.lines.empty());
  EXPECT_TRUE(out.intersections.empty());
  EXPECT_FALSE(out.centreCircle);
}

TEST(Lines, SkyCameraNoLines) {
  const auto f = scanFrame(plainScene(-1, 0, 0), v3Camera(0, -0.6));
  ASSERT_EQ(f->boundary.status, scan::FieldBoundary::Status::NoGround);
  ContextView cv(*f);
  Percepts out;
  detectLines(cv.ctx, LineConfig{}, out);
  EXPECT_TRUE(out.lines.empty());
  EXPECT_TRUE(out.intersections.empty());
}

TEST(Lines, WithoutCameraModelImageOnly) {
  // Looking at the penalty area from the centre: lines in the image, nothing on the ground.
  const auto f = scanFrame(plainScene(1.2, 0.3, 0), v3Camera(0, 0.35));
  ContextView cv(*f);
  cv.ctx.camera = nullptr;
  Percepts out;
  detectLines(cv.ctx, LineConfig{}, out);
  ASSERT_GE(out.lines.size(), 2u);
  for (const LinePercept& l : out.lines) {
    EXPECT_FALSE(l.ground0.valid);
    // Each end on a white pixel of the truth (within 2 px).
    for (const auto& e : {Eigen::Vector2d(l.u0, l.v0), Eigen::Vector2d(l.u1, l.v1)}) {
      bool white = false;
      for (int dv = -2; dv <= 2; ++dv)
        for (int du = -2; du <= 2; ++du) {
          const int u = static_cast<int>(e.x()) + du, v = static_cast<int>(e.y()) + dv;
          if (u >= 0 && v >= 0 && u < 320 && v < 240) white = white || f->truth.classes[v * 320 + u] == render::White;
        }
      EXPECT_TRUE(white) << e.transpose();
    }
  }
  EXPECT_TRUE(out.intersections.empty());
  EXPECT_FALSE(out.centreCircle);
}

// The detector's own Hough transform against cv::HoughLinesPointSet (which it replaced): the same
// lines, votes and order on random point sets with lines in them, in metres and in pixels.
TEST(Lines, HoughEqualsOpenCvPointSet) {
  cv::setNumThreads(0);  // i386 OpenCV's thread pool uses SSE (SIGILL under the Geode model)
  std::uint32_t rng = 12345u;
  auto uni = [&]() {
    rng = rng * 1664525u + 1013904223u;
    return static_cast<double>(rng >> 8) / 16777216.0;
  };
  int lines = 0;
  for (int t = 0; t < 60; ++t) {
    const bool pixels = t % 2 == 1;
    const double scale = pixels ? 300 : 6;
    std::vector<float> xy;
    for (int l = 0; l < 1 + t % 4; ++l) {
      const double x0 = uni() * scale, y0 = (uni() - 0.5) * scale, a = uni() * kPi;
      for (int k = 0; k < 8 + t % 20; ++k) {
        const double s = (uni() - 0.5) * scale * 0.5, e = (uni() - 0.5) * scale * 0.01;
        xy.push_back(static_cast<float>(x0 + s * std::cos(a) - e * std::sin(a)));
        xy.push_back(static_cast<float>(y0 + s * std::sin(a) + e * std::cos(a)));
      }
    }
    for (int k = 0; k < t % 30; ++k) {
      xy.push_back(static_cast<float>(uni() * scale));
      xy.push_back(static_cast<float>((uni() - 0.5) * scale));
    }
    double rhoMax = 0;
    for (std::size_t i = 0; i < xy.size(); i += 2)
      rhoMax = std::max(rhoMax, double(std::abs(xy[i]) + std::abs(xy[i + 1])));
    const double step = pixels ? 2 : 0.05;
    rhoMax += step;
    const cv::Mat pts(static_cast<int>(xy.size() / 2), 1, CV_32FC2, xy.data());
    cv::Mat want;
    cv::HoughLinesPointSet(pts, want, 32, 5, -rhoMax, rhoMax, step, 0, kPi, 0.05235987755982988);
    const auto got = houghLinesPointSet(xy, 32, 5, -rhoMax, rhoMax, step, 0, kPi, 0.05235987755982988);
    ASSERT_EQ(static_cast<int>(got.size()), want.rows) << "set " << t;
    for (int i = 0; i < want.rows; ++i) {
      const cv::Vec3d w = want.at<cv::Vec3d>(i, 0);
      EXPECT_EQ(got[i].votes, static_cast<int>(w[0])) << "set " << t << " line " << i;
      EXPECT_EQ(got[i].rho, w[1]) << "set " << t << " line " << i;
      EXPECT_EQ(got[i].theta, w[2]) << "set " << t << " line " << i;
    }
    lines += want.rows;
  }
  EXPECT_GT(lines, 100);
}

TEST(Lines, BadInput) {
  Percepts out;
  FrameContext ctx;
  EXPECT_THROW(detectLines(ctx, LineConfig{}, out), std::invalid_argument);
  LineConfig bad;
  bad.minPoints = 1;
  EXPECT_THROW(LineDetector{bad}, std::invalid_argument);
}

// The 2009 frame shape (640 x 240, fx = 2 fy): the same geometry through non-square pixels.
TEST(Lines, NonSquarePixels2009Shape) {
  const geometry::CameraModel cam(geometry::Intrinsics::bhuman2009(),
                                  geometry::cameraPose(Eigen::Vector3d(0.05, 0, 0.48), 0, 0.45));
  render::Scene s = plainScene(-2.4 + 1.5, 1.5 - 0.2, kPi);  // looking at the own penalty area's corner
  s.observer = Eigen::Vector3d(-1.0, 1.2, std::atan2(1.5 - 1.2, -2.4 + 1.0));
  const auto f = scanFrame(s, cam);
  ContextView cv(*f);
  Percepts out;
  LineDetector det;
  det.detect(cv.ctx, out);
  SegmentStats ss;
  evaluate(*f, out, det.config(), ss);
  std::printf("2009 shape: %d truth, %d found, %d detected, %d false, end error median %.3f m\n", ss.truthSegments,
              ss.found, ss.detected, ss.falseSegments, median(ss.endErrors));
  ASSERT_GE(ss.truthSegments, 1);
  EXPECT_EQ(ss.found, ss.truthSegments);
  EXPECT_EQ(ss.falseSegments, 0);
  bool l = false;
  for (const IntersectionPercept& ip : out.intersections)
    l = l ||
        (ip.type == IntersectionPercept::Type::L && (ip.ground.position - fieldToRobot(s, {-2.4, 1.5})).norm() < 0.15);
  EXPECT_TRUE(l);
}

}  // namespace
}  // namespace naovi::detect
