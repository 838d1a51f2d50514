#include "naovi/scan/field_boundary.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace naovi::scan {

namespace {

// Least squares v = a + b u over the selected points; false when fewer than 2 distinct columns.
bool fitLine(const FieldBoundary& fb, const bool* use, geometry::ImageLine& out) {
  double n = 0, su = 0, sv = 0, suu = 0, suv = 0;
  for (int i = 0; i < fb.scanlines; ++i) {
    if (!use[i]) continue;
    const double u = fb.u[i] + 0.5, v = fb.v[i];
    n += 1;
    su += u;
    sv += v;
    suu += u * u;
    suv += u * v;
  }
  if (n < 2) return false;
  const double den = n * suu - su * su;
  if (std::abs(den) < 1e-9) return false;
  const double b = (n * suv - su * sv) / den;
  const double a = (sv - b * su) / n;
  out.vLeft = a;
  out.vRight = a + b * fb.width;
  return true;
}

double clampRow(double v, int height) { return std::min(std::max(v, 0.0), static_cast<double>(height)); }

}  // namespace

void checkImageMatchesCamera(const ImageView& img, const geometry::CameraModel& camera, const char* where) {
  if (!img.valid())
    throw std::invalid_argument(std::string(where) + ": invalid image view (size " + std::to_string(img.width) + "x" +
                                std::to_string(img.height) + ", stride " + std::to_string(img.stride) + ")");
  const auto& k = camera.intrinsics();
  if (img.width != k.width || img.height != k.height)
    throw std::invalid_argument(std::string(where) + ": image is " + std::to_string(img.width) + "x" +
                                std::to_string(img.height) + " but the camera model is " + std::to_string(k.width) +
                                "x" + std::to_string(k.height));
}

void checkConfig(const FieldBoundaryConfig& cfg) {
  if (cfg.scanlines < 2 || cfg.scanlines > FieldBoundary::kMaxScanlines)
    throw std::invalid_argument("FieldBoundaryConfig.scanlines must be in [2, " +
                                std::to_string(FieldBoundary::kMaxScanlines) + "], got " +
                                std::to_string(cfg.scanlines));
  if (cfg.minGreenRun < 1)
    throw std::invalid_argument("FieldBoundaryConfig.minGreenRun must be >= 1, got " + std::to_string(cfg.minGreenRun));
  if (cfg.regions < 1 || cfg.regions > cfg.scanlines)
    throw std::invalid_argument("FieldBoundaryConfig.regions must be in [1, scanlines], got " +
                                std::to_string(cfg.regions));
  if (!(cfg.inlierThreshold > 0)) throw std::invalid_argument("FieldBoundaryConfig.inlierThreshold must be positive");
}

void fitFieldBoundary(FieldBoundary& fb, const FieldBoundaryConfig& cfg, const geometry::CameraModel* camera) {
  checkConfig(cfg);
  fb.model = cfg.model;
  bool use[FieldBoundary::kMaxScanlines] = {};
  fb.found = 0;
  for (int i = 0; i < fb.scanlines; ++i) {
    use[i] = fb.v[i] >= 0;
    fb.found += use[i];
    fb.inlier[i] = false;
  }
  const double bottom = fb.height;
  auto setEmpty = [&]() {
    fb.regression = fb.ransac = fb.limit = geometry::ImageLine{bottom, bottom};
    fb.regions = 0;
  };
  if (fb.status == FieldBoundary::Status::NoGround) {
    setEmpty();
    return;
  }
  if (fb.found < 2) {
    fb.status = FieldBoundary::Status::NoGreen;
    setEmpty();
    return;
  }
  fb.status = FieldBoundary::Status::Found;
  fitLine(fb, use, fb.regression);

  // RANSAC, exhaustive over pairs (the found points packed into arrays, consensus sets as bit masks).
  int idx[FieldBoundary::kMaxScanlines];
  double pu[FieldBoundary::kMaxScanlines], pv[FieldBoundary::kMaxScanlines];
  int n = 0;
  for (int i = 0; i < fb.scanlines; ++i)
    if (use[i]) {
      idx[n] = i;
      pu[n] = fb.u[i] + 0.5;
      pv[n] = fb.v[i];
      ++n;
    }
  int bestCount = -1;
  double bestResid = 0;
  std::uint32_t bestMask = 0;
  const double thr = cfg.inlierThreshold;
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      const double ua = pu[a], va = pv[a];
      const double slope = (pv[b] - va) / (pu[b] - ua);
      int count = 0;
      double resid = 0;
      std::uint32_t mask = 0;
      for (int k = 0; k < n; ++k) {
        const double r = std::abs(va + slope * (pu[k] - ua) - pv[k]);
        if (r <= thr) {
          mask |= 1u << k;
          ++count;
          resid += r;
        }
      }
      if (count > bestCount || (count == bestCount && resid < bestResid)) {
        bestCount = count;
        bestResid = resid;
        bestMask = mask;
      }
    }
  }
  bool bestSet[FieldBoundary::kMaxScanlines] = {};
  for (int k = 0; k < n; ++k) bestSet[idx[k]] = (bestMask >> k) & 1u;
  if (!fitLine(fb, bestSet, fb.ransac)) fb.ransac = fb.regression;
  for (int i = 0; i < fb.scanlines; ++i) fb.inlier[i] = bestSet[i];

  // Representatives: the topmost point of each region. Occluders (robots, the ball, posts) only push the
  // first green down, so the topmost point is the one least likely hidden; it also keeps a field corner.
  fb.regions = 0;
  for (int r = 0; r < cfg.regions; ++r) {
    const int first = r * fb.scanlines / cfg.regions, last = (r + 1) * fb.scanlines / cfg.regions;
    int best = -1;
    for (int i = first; i < last; ++i)
      if (use[i] && (best < 0 || fb.v[i] < fb.v[best])) best = i;
    if (best < 0) continue;
    fb.repU[fb.regions] = fb.u[best] + 0.5;
    fb.repV[fb.regions] = fb.v[best];
    ++fb.regions;
  }

  // Goal-height limit. The boundary line is the image of the carpet edge, a straight line on the ground;
  // the goals stand `goalSetback` metres inside it. Back-project the boundary at both image edges, move
  // that ground line towards the camera by the setback, lift it to the goal height and project it: the
  // image line through the goal tops. Objects farther than the goals (and goals themselves) cannot reach
  // above it. Nearer tall objects can (a robot close to a low camera): see docs/vision.md.
  fb.limit = geometry::ImageLine{0, 0};
  if (camera) {
    const double W = fb.width;
    const double vb0 = fb.ransac.at(0, fb.width), vb1 = fb.ransac.at(W, fb.width);
    const auto g0 = camera->imageToGround(0, vb0), g1 = camera->imageToGround(W, vb1);
    if (g0 && g1 && (*g1 - *g0).norm() > 1e-6) {
      const Eigen::Vector2d dir = (*g1 - *g0).normalized();
      Eigen::Vector2d nrm(-dir.y(), dir.x());
      const Eigen::Vector2d cam = camera->cameraToRobot().translation().head<2>();
      if (nrm.dot(cam - *g0) < 0) nrm = -nrm;  // towards the camera
      const Eigen::Vector2d a = *g0 + cfg.goalSetback * nrm, b = *g1 + cfg.goalSetback * nrm;
      const auto pa = camera->project(Eigen::Vector3d(a.x(), a.y(), cfg.goalHeight));
      const auto pb = camera->project(Eigen::Vector3d(b.x(), b.y(), cfg.goalHeight));
      if (pa && pb && std::abs(pb->x() - pa->x()) > 1e-6) {
        const double slope = (pb->y() - pa->y()) / (pb->x() - pa->x());
        fb.limit.vLeft = pa->y() - slope * pa->x();
        fb.limit.vRight = pa->y() + slope * (W - pa->x());
      }
    }
  }
}

double FieldBoundary::representativeAt(double uq) const {
  if (regions == 0) return height;
  if (regions == 1) return repV[0];
  // The segment that holds uq; beyond the outer representatives, the outer segments extended.
  int i = 1;
  while (i < regions - 1 && uq > repU[i]) ++i;
  const double t = (uq - repU[i - 1]) / (repU[i] - repU[i - 1]);
  return repV[i - 1] + t * (repV[i] - repV[i - 1]);
}

double FieldBoundary::at(double uq) const {
  if (status != Status::Found) return height;
  double v = 0;
  switch (model) {
    case FieldBoundaryConfig::Model::Regression:
      v = regression.at(uq, width);
      break;
    case FieldBoundaryConfig::Model::Ransac:
      v = ransac.at(uq, width);
      break;
    case FieldBoundaryConfig::Model::Representative:
      v = representativeAt(uq);
      break;
  }
  return clampRow(v, height);
}

double FieldBoundary::limitAt(double uq) const {
  if (status != Status::Found) return height;
  return std::min(clampRow(limit.at(uq, width), height), at(uq));
}

}  // namespace naovi::scan
