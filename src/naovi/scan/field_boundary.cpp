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

  // RANSAC, exhaustive over pairs (the found points packed into arrays, consensus sets as bit masks),
  // in integers: with U = 2u + 1 (twice the column centre) and D = Ub - Ua > 0 (the columns increase),
  // point k's distance to the line through a and b is |N| / D with
  // N = (va - vk) D + (vb - va)(Uk - Ua), so the inlier test |N| <= thr D is exact and the residual sums
  // S / D are compared by cross-multiplying (no floating point: the Geode's x87, emulated in software by
  // qemu, made the double version cost most of the boundary there).
  int idx[FieldBoundary::kMaxScanlines];
  std::int32_t pu[FieldBoundary::kMaxScanlines], pv[FieldBoundary::kMaxScanlines];
  int n = 0;
  for (int i = 0; i < fb.scanlines; ++i)
    if (use[i]) {
      idx[n] = i;
      pu[n] = 2 * fb.u[i] + 1;
      pv[n] = fb.v[i];
      ++n;
    }
  // With |U| <= Um and |v| <= Vm: N and its terms are below 8 Um Vm and S <= 16 |N|, so int32 holds
  // them while Um Vm < 2^24 (every camera image: 2 W H; points given to fitFieldBoundary may be
  // anywhere, then int64).
  long long um = 1, vm = 1;
  for (int k = 0; k < n; ++k) {
    um = std::max(um, std::llabs(pu[k]));
    vm = std::max(vm, std::llabs(pv[k]));
  }
  const bool small = um * vm < (1ll << 24);
  int bestCount = -1;
  long long bestS = 0, bestD = 1;
  std::uint32_t bestMask = 0;
  const double thr = cfg.inlierThreshold;
  // Exact shortcuts (the same mask as trying every pair in full): a pair stops where it can no longer
  // win (more outliers than n - bestCount, or a tie on count whose residual sum already reaches the
  // best's); once a pair holds all n points, every later winner would too, and the mask (all points)
  // is all the result depends on.
  for (int a = 0; a < n && bestCount < n; ++a) {
    for (int b = a + 1; b < n && bestCount < n; ++b) {
      std::int32_t d = pu[b] - pu[a], dv = pv[b] - pv[a];
      if (d == 0) continue;  // one column twice (given points): no line of finite slope
      if (d < 0) {           // given points out of order: the same line
        d = -d;
        dv = -dv;
      }
      const double td = thr * d;  // >= 0: truncation is the floor
      int count = 0;
      std::uint32_t mask = 0;
      long long sum = 0;
      if (small) {
        // N = C + dv Uk - d vk with C = va d - dv Ua.
        const std::int32_t c = pv[a] * d - dv * pu[a], t = td < 2e9 ? static_cast<std::int32_t>(td) : 2000000000;
        std::int32_t s = 0;
        std::uint32_t bit = 1;
        int misses = n - bestCount;  // outliers this pair can afford and still beat bestCount (-1: all)
        int k = 0;
        while (k < n) {
          const std::int32_t r = std::abs(c + dv * pu[k] - d * pv[k]);
          ++k;
          if (r > t) {
            bit += bit;
            if (--misses == 0) break;
            continue;
          }
          mask |= bit;
          bit += bit;
          ++count;
          s += r;
        }
        // No outlier left to afford: the pair can at most tie bestCount, and then wins only with a
        // smaller residual (s bestD < bestS d); both only get worse point by point.
        bool lost = false;
        const long long bound = bestS * d;
        for (; k < n; ++k, bit += bit) {
          const std::int32_t r = std::abs(c + dv * pu[k] - d * pv[k]);
          s += r;
          if (r > t || s * bestD >= bound) {
            lost = true;
            break;
          }
          mask |= bit;
          ++count;
        }
        if (lost) continue;
        sum = s;
      } else {
        const long long c = static_cast<long long>(pv[a]) * d - static_cast<long long>(dv) * pu[a];
        const long long t = td < 9e18 ? static_cast<long long>(td) : 9000000000000000000ll;
        for (int k = 0; k < n; ++k) {
          const long long r = std::llabs(c + static_cast<long long>(dv) * pu[k] - static_cast<long long>(d) * pv[k]);
          const bool in = r <= t;
          mask |= static_cast<std::uint32_t>(in) << k;
          count += in;
          sum += in ? r : 0;
        }
      }
      if (count > bestCount || (count == bestCount && sum * bestD < bestS * d)) {
        bestCount = count;
        bestS = sum;
        bestD = d;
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
