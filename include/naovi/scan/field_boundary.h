// The geometral line (field boundary): where the green carpet ends at the top of the image.
//
// Nine (configurable) vertical scanlines, evenly spaced; on each, from the horizon (or the image top
// when the horizon is above the image) downwards, the first run of `minGreenRun` green pixels gives one
// boundary point (its first row). Three line models through the points:
//  - regression: least squares v = a + b u over all points;
//  - RANSAC: every pair of points proposes a line (with at most 16 points this exhaustive consensus is
//    cheaper than random sampling and deterministic); the one with most points within `inlierThreshold`
//    pixels wins and is refitted by least squares on its inliers;
//  - representative (per region): the scanlines are split into `regions` consecutive groups, each
//    represented by its topmost point (occluders only ever push the first green down); the boundary
//    is the polyline through the representatives (its outer segments extended). It follows a field
//    corner, which a line cannot.
// Then the limit above which no goal can appear: the boundary (RANSAC line) back-projected to the
// ground, moved `goalSetback` towards the camera (the goal line), lifted to `goalHeight` and projected.
//
// Empty results (documented, never an exception on image content):
//  - Status::NoGround: the camera looks at the sky (whole image above the horizon); boundary and limit
//    are at the image bottom (nothing below them is field).
//  - Status::NoGreen: fewer than 2 scanlines found green; boundary and limit at the image bottom.
// Wrong input (image size not matching the camera model, a bad configuration) throws
// std::invalid_argument.
#pragma once

#include <array>
#include <cstdint>

#include "naovi/geometry/camera_model.h"
#include "naovi/image.h"
#include "naovi/scan/classifier.h"

namespace naovi::scan {

struct FieldBoundaryConfig {
  int scanlines = 9;  // 2 .. kMaxScanlines
  int minGreenRun = 3;
  ClassIndex greenClass = 1;
  double inlierThreshold = 2.0;  // pixels
  int regions = 3;               // representative variant: 1 .. scanlines
  double goalHeight = 0.8;       // metres (2009 SPL goals)
  double goalSetback = 0.65;     // metres from the carpet edge in to the goal line (3.70 - 3.05 in 2009)
  enum class Model : std::uint8_t { Regression, Ransac, Representative } model = Model::Ransac;
};

struct FieldBoundary {
  static constexpr int kMaxScanlines = 16;
  enum class Status : std::uint8_t { Found, NoGreen, NoGround };
  Status status = Status::NoGreen;
  int width = 0, height = 0;
  FieldBoundaryConfig::Model model = FieldBoundaryConfig::Model::Ransac;

  int scanlines = 0;
  std::array<int, kMaxScanlines> u{};        // scanline columns
  std::array<int, kMaxScanlines> v{};        // first green row, or -1 when none
  std::array<bool, kMaxScanlines> inlier{};  // RANSAC consensus set
  int found = 0;

  geometry::ImageLine regression, ransac;
  int regions = 0;
  std::array<double, kMaxScanlines> repU{}, repV{};  // representatives
  // The goal-height limit at both image edges (unclamped; limitAt clamps to [0, boundary]); rows above
  // it cannot show a goal. {0, 0} when the boundary does not reach the ground.
  geometry::ImageLine limit;

  // Boundary row at column u (continuous) with the configured model, clamped to [0, height].
  double at(double u) const;
  double limitAt(double u) const;
  double representativeAt(double u) const;
};

// Fits the models and the limit from the points already in fb (u, v, scanlines); fills the rest.
// Used by findFieldBoundary; exposed for tests of the fits on given points.
void fitFieldBoundary(FieldBoundary& fb, const FieldBoundaryConfig& cfg, const geometry::CameraModel* camera);

template <class Classifier>
FieldBoundary findFieldBoundary(const ImageView& img, const geometry::CameraModel& camera, const Classifier& cls,
                                const FieldBoundaryConfig& cfg = {});

// Throws std::invalid_argument unless img is valid and matches the camera's image size.
void checkImageMatchesCamera(const ImageView& img, const geometry::CameraModel& camera, const char* where);
// Throws std::invalid_argument naming the bad field of the configuration.
void checkConfig(const FieldBoundaryConfig& cfg);

// ---- implementation ----

template <class Classifier>
FieldBoundary findFieldBoundary(const ImageView& img, const geometry::CameraModel& camera, const Classifier& cls,
                                const FieldBoundaryConfig& cfg) {
  checkImageMatchesCamera(img, camera, "findFieldBoundary");
  checkConfig(cfg);
  FieldBoundary fb;
  fb.width = img.width;
  fb.height = img.height;
  fb.model = cfg.model;
  fb.scanlines = cfg.scanlines;
  const geometry::Horizon h = camera.horizon();
  for (int i = 0; i < cfg.scanlines; ++i) {
    fb.u[i] = static_cast<int>((i + 0.5) * img.width / cfg.scanlines);
    fb.v[i] = -1;
  }
  if (h.kase == geometry::Horizon::Case::ImageAboveHorizon) {
    fb.status = FieldBoundary::Status::NoGround;
    fitFieldBoundary(fb, cfg, &camera);
    return fb;
  }
  for (int i = 0; i < cfg.scanlines; ++i) {
    const int u = fb.u[i];
    int v0 = 0;
    if (h.kase == geometry::Horizon::Case::InsideImage && !h.vertical && h.groundBelow) {
      const double hv = h.line.at(u + 0.5, img.width);
      v0 = hv <= 0 ? 0 : hv >= img.height ? img.height : static_cast<int>(hv);
    }
    // The first run of minGreenRun green rows from v0 down, sampling every m = minGreenRun-th row
    // (rows v0 + m - 1, v0 + 2m - 1, ...: every run of m rows holds exactly one of them); at a green
    // sample, the run around it is measured row by row. Same result as testing every row.
    const int m = cfg.minGreenRun;
    const ColumnWalker<Classifier> col(img, cls, u, m);
    const ClassIndex green = cfg.greenClass;
    col.walk(v0 + m - 1, img.height, [&](int r, ClassIndex c) {
      if (c != green) return true;
      int a = r;
      while (a > v0 && col.at(a - 1) == green) --a;
      int e = r + 1;  // one past the green rows counted from a
      while (e - a < m && e < img.height && col.at(e) == green) ++e;
      if (e - a >= m) {
        fb.v[i] = a;
        return false;
      }
      return true;  // a shorter run [a, e): the next sample r + m is past it, and inside any run of m from e + 1 on
    });
  }
  fitFieldBoundary(fb, cfg, &camera);
  return fb;
}

}  // namespace naovi::scan
