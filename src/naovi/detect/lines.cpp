#include "naovi/detect/lines.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <stdexcept>
#if defined(__SSE__) || defined(__x86_64__)
#include <xmmintrin.h>
#endif

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "naovi/geometry/inline_camera.h"

namespace naovi::detect {

namespace {

constexpr double kPi = 3.14159265358979323846;

void openCvOnce() {
#if defined(__i386__)
  // Debian's i386 OpenCV thread pool uses SSE: SIGILL on the Geode (docs/building.md).
  static const bool done = [] {
    cv::setNumThreads(0);
    return true;
  }();
  (void)done;
#endif
}

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Principal axis of points p[idx[i]] (i in [a, b)): mean, unit direction, RMS distance from the line
// (not computed when rms is null).
template <class GetP>
void principalAxis(const std::vector<int>& idx, int a, int b, GetP&& get, Eigen::Vector2d& mean, Eigen::Vector2d& dir,
                   double* rms) {
  mean.setZero();
  for (int i = a; i < b; ++i) mean += get(idx[i]);
  mean /= (b - a);
  double sxx = 0, sxy = 0, syy = 0;
  for (int i = a; i < b; ++i) {
    const Eigen::Vector2d d = get(idx[i]) - mean;
    sxx += d.x() * d.x();
    sxy += d.x() * d.y();
    syy += d.y() * d.y();
  }
  const double ang = 0.5 * std::atan2(2 * sxy, sxx - syy);
  dir = Eigen::Vector2d(std::cos(ang), std::sin(ang));
  if (!rms) return;
  const Eigen::Vector2d nrm(-dir.y(), dir.x());
  double s = 0;
  for (int i = a; i < b; ++i) {
    const double e = nrm.dot(get(idx[i]) - mean);
    s += e * e;
  }
  *rms = std::sqrt(s / (b - a));
}

template <class Proj>
GroundPoint groundOf(const Proj& cam, double u, double v) {
  GroundPoint g;
  const auto p = cam.imageToGround(u, v);
  if (!p) return g;
  g.valid = true;
  g.position = *p;
  const auto q = cam.imageToGround(u, v + 1);
  g.sigma = q ? (*q - *p).norm() : 1.0;
  return g;
}

// cvRound of a float (to nearest, ties to even) without a library call: floor by truncation, then the
// fraction, exact in float arithmetic for |f| < 2^23 (larger values are already integers).
// With SSE it is the one instruction OpenCV's cvRound uses (cvtss2si in the default rounding mode).
inline int roundHalfEven(float f) {
#if defined(__SSE__) || defined(__x86_64__)
  return _mm_cvtss_si32(_mm_set_ss(f));
#else
  if (!(std::abs(f) < 8388608.0f)) return static_cast<int>(std::max(-2.0e9f, std::min(2.0e9f, f)));
  int i = static_cast<int>(f);
  if (static_cast<float>(i) > f) --i;  // floor
  const float frac = f - static_cast<float>(i);
  if (frac > 0.5f || (frac == 0.5f && (i & 1) != 0)) ++i;
  return i;
#endif
}

// The votes and the maxima of houghCore in an accumulator of Count (16 bits while the point count
// fits, half the memory to clear per frame).
template <class Count>
void houghVote(const float* xy, int n, int lineMax, int threshold, double minRho, double rhoStep, double minTheta,
               double thetaStep, int numAngle, int numRho, float irhoMin, const float* cosT, const float* sinT,
               Count* A, std::vector<int>& cells, std::vector<HoughLineResult>& out) {
  const int rowLen = numRho + 2;
  const std::size_t cellCount = static_cast<std::size_t>(numAngle + 2) * static_cast<std::size_t>(rowLen);
  std::memset(A, 0, cellCount * sizeof(Count));
  cells.clear();
  const unsigned rhoLimit = static_cast<unsigned>(numRho);
  for (int i = 0; i < n; ++i) {
    const float x = xy[2 * i], y = xy[2 * i + 1];
    Count* row = A + rowLen + 1;  // angle 0, rho bin 0 (the accumulator has a border of one cell)
    for (int a = 0; a < numAngle; ++a, row += rowLen) {
      const float f = x * cosT[a] + y * sinT[a] - irhoMin;
      const int r = roundHalfEven(f);                                                 // cvRound
      if (static_cast<unsigned>(r) > rhoLimit) continue;                              // r < 0 or r > numRho
      if (++row[r] == threshold + 1) cells.push_back(static_cast<int>(row + r - A));  // a candidate
    }
  }
  // Local maxima (OpenCV scans every cell; only the candidates can pass). OpenCV examines rho bins
  // 0 .. numRho - 1 only.
  std::size_t kept = 0;
  for (int cell : cells) {
    const int r = cell % rowLen - 1;
    if (r >= numRho) continue;
    const int v = A[cell];
    if (v > A[cell - 1] && v >= A[cell + 1] && v > A[cell - rowLen] && v >= A[cell + rowLen]) cells[kept++] = cell;
  }
  cells.resize(kept);
  std::sort(cells.begin(), cells.end(), [A](int p, int q) { return A[p] > A[q] || (A[p] == A[q] && p < q); });
  const int m = std::min(lineMax, static_cast<int>(cells.size()));
  for (int i = 0; i < m; ++i) {
    const int cell = cells[static_cast<std::size_t>(i)];
    const int a = cell / rowLen - 1, r = cell % rowLen - 1;
    const float rho = static_cast<float>(minRho) + static_cast<float>(r) * static_cast<float>(rhoStep);
    const float theta = static_cast<float>(minTheta) + static_cast<float>(a) * static_cast<float>(thetaStep);
    out.push_back({static_cast<int>(A[cell]), static_cast<double>(rho), static_cast<double>(theta)});
  }
}

// The Hough transform of houghLinesPointSet into the given buffers (no allocation once they are large
// enough; more than 65535 points take a 32-bit accumulator allocated for the call). The arithmetic
// follows cv::HoughLinesPointSet in OpenCV 4.6 step by step (float trig tables scaled by 1 / rhoStep,
// cvRound of the float sum, the accumulator with a border of one cell), so that the votes fall in the
// same cells.
void houghCore(const float* xy, int n, int lineMax, int threshold, double minRho, double maxRho, double rhoStep,
               double minTheta, double maxTheta, double thetaStep, std::vector<std::uint16_t>& acc,
               std::vector<float>& sinT, std::vector<float>& cosT, std::vector<int>& cells,
               std::vector<HoughLineResult>& out) {
  out.clear();
  const float irho = 1 / static_cast<float>(rhoStep);
  const float irhoMin = static_cast<float>(minRho) * irho;
  int numAngle = static_cast<int>(std::floor((maxTheta - minTheta) / thetaStep)) + 1;
  if (numAngle > 1 && std::abs(kPi - (numAngle - 1) * thetaStep) < thetaStep / 2) --numAngle;  // theta = pi is 0
  const int numRho = static_cast<int>(std::lrint((maxRho - minRho + 1) / rhoStep));            // cvRound
  if (numAngle <= 0 || numRho <= 0 || lineMax <= 0) return;
  const std::size_t cellCount = static_cast<std::size_t>(numAngle + 2) * static_cast<std::size_t>(numRho + 2);
  // The trig tables: sinT/cosT hold numAngle entries and, behind them, the three values they were
  // made from; kept while those stay the same (every frame of one configuration).
  const float key[3] = {static_cast<float>(minTheta), static_cast<float>(thetaStep), irho};
  const std::size_t na = static_cast<std::size_t>(numAngle);
  if (sinT.size() != na + 3 || std::memcmp(sinT.data() + na, key, sizeof key) != 0) {
    sinT.resize(na + 3);
    cosT.resize(na);
    float ang = static_cast<float>(minTheta);
    for (int a = 0; a < numAngle; ang += static_cast<float>(thetaStep), ++a) {
      sinT[static_cast<std::size_t>(a)] = static_cast<float>(std::sin(static_cast<double>(ang)) * irho);
      cosT[static_cast<std::size_t>(a)] = static_cast<float>(std::cos(static_cast<double>(ang)) * irho);
    }
    std::memcpy(sinT.data() + na, key, sizeof key);
  }
  if (n <= 65535) {
    if (acc.size() < cellCount) acc.resize(cellCount);
    houghVote(xy, n, lineMax, threshold, minRho, rhoStep, minTheta, thetaStep, numAngle, numRho, irhoMin, cosT.data(),
              sinT.data(), acc.data(), cells, out);
  } else {
    std::vector<int> wide(cellCount);
    houghVote(xy, n, lineMax, threshold, minRho, rhoStep, minTheta, thetaStep, numAngle, numRho, irhoMin, cosT.data(),
              sinT.data(), wide.data(), cells, out);
  }
}

}  // namespace

std::vector<HoughLineResult> houghLinesPointSet(const std::vector<float>& xy, int lineMax, int threshold, double minRho,
                                                double maxRho, double rhoStep, double minTheta, double maxTheta,
                                                double thetaStep) {
  std::vector<std::uint16_t> acc;
  std::vector<int> cells;
  std::vector<float> sinT, cosT;
  std::vector<HoughLineResult> out;
  houghCore(xy.data(), static_cast<int>(xy.size() / 2), lineMax, threshold, minRho, maxRho, rhoStep, minTheta, maxTheta,
            thetaStep, acc, sinT, cosT, cells, out);
  return out;
}

bool intersectLines(const Eigen::Vector2d& a0, const Eigen::Vector2d& a1, const Eigen::Vector2d& b0,
                    const Eigen::Vector2d& b1, Eigen::Vector2d& out) {
  // Thesis eq. 8.6: with the lines through (x1, y1)-(x2, y2) and (x3, y3)-(x4, y4),
  //   D  = (x1 - x2)(y3 - y4) - (y1 - y2)(x3 - x4)
  //   Px = ((x1 y2 - y1 x2)(x3 - x4) - (x1 - x2)(x3 y4 - y3 x4)) / D
  //   Py = ((x1 y2 - y1 x2)(y3 - y4) - (y1 - y2)(x3 y4 - y3 x4)) / D
  const double x1 = a0.x(), y1 = a0.y(), x2 = a1.x(), y2 = a1.y();
  const double x3 = b0.x(), y3 = b0.y(), x4 = b1.x(), y4 = b1.y();
  const double D = (x1 - x2) * (y3 - y4) - (y1 - y2) * (x3 - x4);
  const double scale = (a1 - a0).squaredNorm() * (b1 - b0).squaredNorm();
  if (!(std::abs(D) > 1e-12 * std::sqrt(scale)) || scale == 0) return false;
  const double c1 = x1 * y2 - y1 * x2, c2 = x3 * y4 - y3 * x4;
  out = Eigen::Vector2d((c1 * (x3 - x4) - (x1 - x2) * c2) / D, (c1 * (y3 - y4) - (y1 - y2) * c2) / D);
  return true;
}

bool classifyIntersection(const Eigen::Vector2d& a0, const Eigen::Vector2d& a1, bool aCut0, bool aCut1,
                          const Eigen::Vector2d& b0, const Eigen::Vector2d& b1, bool bCut0, bool bCut1,
                          const LineConfig& cfg, IntersectionPercept::Type& type, Eigen::Vector2d& point) {
  const Eigen::Vector2d da = a1 - a0, db = b1 - b0;
  const double la = da.norm(), lb = db.norm();
  if (la <= 0 || lb <= 0) return false;
  if (std::abs(cross(da / la, db / lb)) < std::sin(cfg.minIntersectionAngle_rad)) return false;
  if (!intersectLines(a0, a1, b0, b1, point)) return false;
  // 0 = not on the segment, 1 = at an end, 2 = inside, -1 = at a cut end (unknown).
  auto role = [&](const Eigen::Vector2d& s0, const Eigen::Vector2d& d, double len, bool cut0, bool cut1) {
    const double t = (point - s0).dot(d) / len;
    if (t < -cfg.maxExtension_m || t > len + cfg.maxExtension_m) return 0;
    const bool atStart = t <= cfg.endTolerance_m, atEnd = t >= len - cfg.endTolerance_m;
    if (atStart && atEnd) return -1;  // shorter than two tolerances: which end is unknown
    if (atStart) return cut0 ? -1 : 1;
    if (atEnd) return cut1 ? -1 : 1;
    return 2;
  };
  const int ra = role(a0, da, la, aCut0, aCut1), rb = role(b0, db, lb, bCut0, bCut1);
  if (ra <= 0 || rb <= 0) return false;
  type = ra == 1 && rb == 1   ? IntersectionPercept::Type::L
         : ra == 2 && rb == 2 ? IntersectionPercept::Type::X
                              : IntersectionPercept::Type::T;
  return true;
}

LineDetector::LineDetector(const LineConfig& cfg) : cfg_(cfg) {
  if (cfg.maxPoints <= 0 || cfg.minPoints < 2 || cfg.alongStep <= 0 || cfg.rhoStep_m <= 0 || cfg.rhoStep_px <= 0 ||
      cfg.thetaStep_rad <= 0 || cfg.maxHoughLines <= 0 || cfg.circleRadius_m <= 0 || cfg.circleHypotheses < 0)
    throw std::invalid_argument(
        "LineConfig: maxPoints, alongStep, rhoStep_m, rhoStep_px, thetaStep_rad, maxHoughLines and "
        "circleRadius_m must be positive, minPoints at least 2, circleHypotheses not negative");
  openCvOnce();
  dbg_.points.reserve(cfg.maxPoints);
  idx_.reserve(cfg.maxPoints);
  t_.resize(cfg.maxPoints);
  pts_.reserve(2 * static_cast<std::size_t>(cfg.maxPoints));
  dev_.reserve(cfg.maxPoints);
  moments_.reserve(5 * static_cast<std::size_t>(cfg.maxPoints + 1));
  free_.reserve(cfg.maxPoints);
  tol_.reserve(cfg.maxPoints);
  order_.reserve(cfg.maxPoints);
  gx_.reserve(cfg.maxPoints);
  gy_.reserve(cfg.maxPoints);
}

void LineDetector::collectPoints(const FrameContext& ctx) {
  dbg_.points.clear();
  dbg_.truncated = false;
  const scan::ScanlineSegmenter& sg = *ctx.scan;
  const scan::Run* runs = sg.runs();
  const scan::ClassIndex green = ctx.ids.green, white = ctx.ids.white;
  if (green == 0 || white == 0) return;
  const int step = sg.config().step;
  const int maxGapRows = cfg_.maxGapSamples * step;
  const geometry::CameraModel* cam = ctx.camera;
  std::optional<geometry::InlineCamera> proj;
  if (cam) proj.emplace(*cam);
  auto len = [&](int i) { return runs[i].end - runs[i].start; };
  auto add = [&](double u, double v) {
    if (static_cast<int>(dbg_.points.size()) >= cfg_.maxPoints) {
      dbg_.truncated = true;
      return;
    }
    LineDebug::Point p;
    p.u = static_cast<float>(u);
    p.v = static_cast<float>(v);
    if (cam) {
      const GroundPoint g = groundOf(*proj, u, v);
      if (!g.valid || g.distance() > cfg_.maxDistance_m) return;
      p.g = g.position;
      p.sigma = static_cast<float>(g.sigma);
      p.hasGround = true;
    }
    dbg_.points.push_back(p);
  };
  for (const scan::Scanline& s : sg.scanlines()) {
    if (s.level != 0 || s.runCount < 2) continue;
    const int r0 = s.firstRun, r1 = s.firstRun + s.runCount;
    int i = r0;
    while (i < r1) {
      if (runs[i].cls != white) {
        ++i;
        continue;
      }
      // Join white runs separated by short gaps of other classes (not green).
      const int first = i;
      int last = i, gap = 0;
      for (int j = i + 1; j < r1; ++j) {
        if (runs[j].cls == white) {
          last = j;
          gap = 0;
          continue;
        }
        if (runs[j].cls == green) break;
        gap += len(j);
        if (gap > maxGapRows) break;
      }
      i = last + 1;
      bool above = false, below = false;
      gap = 0;
      for (int j = first - 1; j >= r0; --j) {
        if (runs[j].cls == green) {
          above = true;
          break;
        }
        gap += len(j);
        if (gap > maxGapRows) break;
      }
      gap = 0;
      for (int j = last + 1; j < r1; ++j) {
        if (runs[j].cls == green) {
          below = true;
          break;
        }
        gap += len(j);
        if (gap > maxGapRows) break;
      }
      const double u = s.u + 0.5;
      const int vA = runs[first].start, vB = runs[last].end;
      // A line running away from the camera may leave the image at its bottom.
      const bool atBottom = vB >= s.vBottom;
      if (!above || (!below && !atBottom)) continue;
      bool along;
      if (cam) {
        const auto gA = proj->imageToGround(u, vA), gB = proj->imageToGround(u, vB);
        if (!gA || !gB) continue;
        const double l = (*gA - *gB).norm();
        if (l > cfg_.maxRunLength_m) continue;
        along = l > cfg_.alongLength_m;
      } else {
        if (vB - vA > ctx.image->height / 2) continue;
        along = vB - vA > 4 * cfg_.inlierTolerance_px;
      }
      if (!below && !along) continue;
      if (!along) {
        add(u, 0.5 * (vA + vB));
      } else {
        for (int v = vA + cfg_.alongStep / 2; v < vB; v += cfg_.alongStep) add(u, v + 0.5);
      }
    }
  }
}

void LineDetector::findCircle(Percepts& out) {
  dbg_.circleInliers = 0;
  auto& P = dbg_.points;
  const int n = static_cast<int>(P.size());
  if (!cfg_.findCircle || n < cfg_.circleMinPoints) return;
  const double R = cfg_.circleRadius_m, tol = cfg_.circleTolerance_m;
  const double lo2 = (R - tol) * (R - tol), hi2 = (R + tol) * (R + tol);
  std::uint32_t rng = 0x2545F491u;  // deterministic hypotheses
  auto next = [&]() {
    rng = rng * 1664525u + 1013904223u;
    return static_cast<int>((rng >> 8) % static_cast<std::uint32_t>(n));
  };
  // The points sorted by x (ground), as coordinate arrays: a hypothesis counts only the points whose
  // x lies within R + tol of its centre (the others are farther than R + tol from it; the margin makes
  // that certain in floating point), and stops once the points left cannot beat the best count. The
  // counts that can matter are the same as over all points, so the best centre is the same.
  order_.resize(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) order_[static_cast<std::size_t>(k)] = k;
  std::sort(order_.begin(), order_.end(), [&](int a, int b) { return P[a].g.x() < P[b].g.x(); });
  gx_.resize(static_cast<std::size_t>(n));
  gy_.resize(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    gx_[static_cast<std::size_t>(k)] = P[order_[static_cast<std::size_t>(k)]].g.x();
    gy_[static_cast<std::size_t>(k)] = P[order_[static_cast<std::size_t>(k)]].g.y();
  }
  const double reach = (R + tol) * (1 + 1e-9) + 1e-12;
  const double* gx = gx_.data();
  const double* gy = gy_.data();
  int bestCount = 0;
  Eigen::Vector2d best(0, 0);
  for (int h = 0; h < cfg_.circleHypotheses; ++h) {
    const int i = next(), j = next();
    if (i == j) continue;
    const Eigen::Vector2d a = P[i].g, b = P[j].g;
    const double d = (b - a).norm();
    if (d < 0.3 * R || d >= 2 * R) continue;
    const Eigen::Vector2d mid = 0.5 * (a + b), perp = Eigen::Vector2d(a.y() - b.y(), b.x() - a.x()) / d;
    const double off = std::sqrt(R * R - 0.25 * d * d);
    for (int side = -1; side <= 1; side += 2) {
      const Eigen::Vector2d c = mid + side * off * perp;
      const int k0 = static_cast<int>(std::lower_bound(gx, gx + n, c.x() - reach) - gx);
      const int k1 = static_cast<int>(std::upper_bound(gx + k0, gx + n, c.x() + reach) - gx);
      if (k1 - k0 <= bestCount) continue;
      int count = 0;
      const double cx = c.x(), cy = c.y();
      for (int k = k0; k < k1; ++k) {
        const double dx = gx[k] - cx, dy = gy[k] - cy;
        const double r2 = dx * dx + dy * dy;
        count += r2 >= lo2 && r2 <= hi2;
      }
      if (count > bestCount) {
        bestCount = count;
        best = c;
      }
    }
  }
  if (bestCount < cfg_.circleMinPoints) return;
  // Gauss-Newton on the centre (radius fixed), on the inliers of the current centre.
  Eigen::Vector2d c = best;
  auto inlier = [&](int k, const Eigen::Vector2d& cc) {
    return std::abs((P[k].g - cc).norm() - R) <= tol + P[k].sigma;
  };
  for (int it = 0; it < 4; ++it) {
    Eigen::Matrix2d JtJ = Eigen::Matrix2d::Zero();
    Eigen::Vector2d Jtr = Eigen::Vector2d::Zero();
    for (int k = 0; k < n; ++k) {
      if (!inlier(k, c)) continue;
      const Eigen::Vector2d d = P[k].g - c;
      const double r = d.norm();
      if (r <= 1e-9) continue;
      const Eigen::Vector2d J = -d / r;  // d(r - R)/dc
      JtJ += J * J.transpose();
      Jtr += J * (r - R);
    }
    if (std::abs(JtJ.determinant()) < 1e-12) break;
    c -= JtJ.ldlt().solve(Jtr);
  }
  idx_.clear();
  double sumR = 0, sumE2 = 0;
  constexpr int kBins = 36;
  bool bins[kBins] = {};
  for (int k = 0; k < n; ++k) {
    if (!inlier(k, c)) continue;
    idx_.push_back(k);
    const Eigen::Vector2d d = P[k].g - c;
    const double r = d.norm();
    sumR += r;
    sumE2 += (r - R) * (r - R);
    const double angle = std::atan2(d.y(), d.x());
    t_[static_cast<std::size_t>(k)] = angle;  // kept for the angle order below
    int b = static_cast<int>(std::floor((angle + kPi) / (2 * kPi) * kBins));
    bins[std::min(kBins - 1, std::max(0, b))] = true;
  }
  const int m = static_cast<int>(idx_.size());
  if (m < cfg_.circleMinPoints) return;
  // The arc: the complement of the largest circular run of empty bins.
  int occupied = 0, largestGap = 0, run = 0;
  for (int k = 0; k < 2 * kBins; ++k) {
    if (bins[k % kBins]) {
      run = 0;
    } else {
      ++run;
      largestGap = std::max(largestGap, std::min(run, kBins));
    }
  }
  for (bool b : bins) occupied += b;
  const int span = kBins - largestGap;
  if (span <= 0) return;
  if (span * (2 * kPi / kBins) < cfg_.circleMinSpan_rad) return;
  if (occupied < cfg_.circleMinFill * span) return;
  // Clearly curved: two straight lines (the inliers split in two halves by their angle around the
  // centre, one line fitted to each) must fit clearly worse than the circle. This rejects the corner
  // of two straight lines, which a circle of the right radius touches along both arms.
  {
    // Angles relative to the middle of the largest gap, so that the arc does not wrap.
    int gapEnd = 0, runLen = 0, bestLen = -1;
    for (int k = 0; k < 2 * kBins; ++k) {
      if (bins[k % kBins]) {
        runLen = 0;
      } else if (++runLen > bestLen) {
        bestLen = runLen;
        gapEnd = k;
      }
    }
    const double gapMid = -kPi + (gapEnd - 0.5 * bestLen + 1) * (2 * kPi / kBins);
    for (int q = 0; q < m; ++q) t_[idx_[q]] = std::remainder(t_[idx_[q]] - gapMid, 2 * kPi) + 2 * kPi;
    std::sort(idx_.begin(), idx_.end(), [&](int a, int b) { return t_[a] < t_[b]; });
    // Prefix sums of the inliers' moments in angle order (relative to the centre): the principal axis
    // of any run of them in constant time (the same axis as principalAxis, up to rounding).
    moments_.resize(5 * static_cast<std::size_t>(m + 1));
    double* M = moments_.data();
    M[0] = M[1] = M[2] = M[3] = M[4] = 0;
    for (int q = 0; q < m; ++q) {
      const Eigen::Vector2d d = P[idx_[q]].g - c;
      const double* a = M + 5 * q;
      double* b = M + 5 * (q + 1);
      b[0] = a[0] + d.x();
      b[1] = a[1] + d.y();
      b[2] = a[2] + d.x() * d.x();
      b[3] = a[3] + d.x() * d.y();
      b[4] = a[4] + d.y() * d.y();
    }
    // Points [a, b): mean (relative to the centre), unit direction, sum of squared distances from the line.
    auto axis = [M](int a, int b, Eigen::Vector2d& mean, Eigen::Vector2d& dir) {
      const double* lo = M + 5 * a;
      const double* hi = M + 5 * b;
      const double cnt = b - a;
      mean = Eigen::Vector2d(hi[0] - lo[0], hi[1] - lo[1]) / cnt;
      const double sxx = (hi[2] - lo[2]) - cnt * mean.x() * mean.x();
      const double sxy = (hi[3] - lo[3]) - cnt * mean.x() * mean.y();
      const double syy = (hi[4] - lo[4]) - cnt * mean.y() * mean.y();
      // The direction at half the angle atan2(2 sxy, sxx - syy), by the half-angle formulas (the sign
      // of dir does not matter to its callers).
      const double h = std::hypot(2 * sxy, sxx - syy);
      if (h > 0) {
        const double c2 = (sxx - syy) / h;
        dir = Eigen::Vector2d(std::sqrt(std::max(0.0, 0.5 * (1 + c2))),
                              std::copysign(std::sqrt(std::max(0.0, 0.5 * (1 - c2))), sxy));
      } else {
        dir = Eigen::Vector2d(1, 0);
      }
      const double nx = -dir.y(), ny = dir.x();
      return std::max(0.0, nx * nx * sxx + 2 * nx * ny * sxy + ny * ny * syy);
    };
    // The best of several splits (an arm of the corner may hold most of the points).
    Eigen::Vector2d mean, dir;
    double twoLineRms = 1e300;
    for (int q = 1; q < 8; ++q) {
      const int split = m * q / 8;
      if (split < 3 || m - split < 3) continue;
      const double e0 = axis(0, split, mean, dir), e1 = axis(split, m, mean, dir);
      twoLineRms = std::min(twoLineRms, std::sqrt((e0 + e1) / m));
    }
    const double circleRms = std::sqrt(sumE2 / m);
    if (!(circleRms < 0.6 * twoLineRms)) return;
    // Locally the points must run along the circle: the principal axis of each point's neighbours (in
    // angle order) must be tangent to it. Straight pieces touching the circle are tangent at one
    // point only and turn away from it.
    const int w = std::max(2, m / 12);
    std::vector<double>& dev = dev_;
    dev.clear();
    for (int q = w; q + w < m; ++q) {
      Eigen::Vector2d lm, ld;
      axis(q - w, q + w + 1, lm, ld);
      const Eigen::Vector2d radial = lm.normalized();
      dev.push_back(std::abs(ld.dot(radial)));  // sin of the angle from the tangent
    }
    if (dev.empty()) return;
    std::nth_element(dev.begin(), dev.begin() + static_cast<std::ptrdiff_t>(dev.size() / 2), dev.end());
    if (dev[dev.size() / 2] > std::sin(cfg_.circleMaxTangentDeviation_rad)) return;
  }
  for (int k : idx_) P[k].use = 1;
  dbg_.circleInliers = m;
  CirclePercept cp;
  cp.centre = c;
  cp.radius = sumR / m;
  out.centreCircle = cp;
}

void LineDetector::findSegments(const FrameContext& ctx, bool ground) {
  dbg_.segments.clear();
  auto& P = dbg_.points;
  const int n = static_cast<int>(P.size());
  pts_.clear();
  for (const LineDebug::Point& p : P)
    if (p.use == 0) {
      pts_.push_back(ground ? static_cast<float>(p.g.x()) : p.u);
      pts_.push_back(ground ? static_cast<float>(p.g.y()) : p.v);
    }
  const int free = static_cast<int>(pts_.size() / 2);
  if (free < cfg_.minPoints) return;
  const int w = ctx.image->width, h = ctx.image->height;
  // The accumulator spans only the points' own range of rho (its size dominates the transform's cost).
  double rhoMax = 0;
  for (std::size_t i = 0; i < pts_.size(); i += 2)
    rhoMax = std::max(rhoMax, static_cast<double>(std::abs(pts_[i]) + std::abs(pts_[i + 1])));
  rhoMax = ground ? rhoMax + cfg_.rhoStep_m : rhoMax + cfg_.rhoStep_px;
  // cv::HoughLinesPointSet's transform (houghLinesPointSet), in this detector's buffers.
  houghCore(pts_.data(), free, cfg_.maxHoughLines, cfg_.houghThreshold, -rhoMax, rhoMax,
            ground ? cfg_.rhoStep_m : cfg_.rhoStep_px, 0, kPi, cfg_.thetaStep_rad, acc_, sin_, cos_, cells_, hough_);
  auto pos = [&](int k) { return ground ? P[k].g : Eigen::Vector2d(P[k].u, P[k].v); };
  auto tolOf = [&](int k) { return ground ? cfg_.inlierTolerance_m + P[k].sigma : cfg_.inlierTolerance_px; };
  const double minLen = ground ? cfg_.minLength_m : cfg_.minLength_px;
  const double maxGap = ground ? cfg_.maxGap_m : cfg_.maxGap_px;
  // The free points (ascending) and their tolerances; rebuilt when a segment takes points.
  free_.clear();
  tol_.resize(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k)
    if (P[k].use == 0) {
      free_.push_back(k);
      tol_[static_cast<std::size_t>(k)] = tolOf(k);
    }
  for (const HoughLineResult& L : hough_) {
    const double rho = L.rho, theta = L.theta;
    Eigen::Vector2d nrm(std::cos(theta), std::sin(theta));
    Eigen::Vector2d mean = rho * nrm;
    Eigen::Vector2d dir(-nrm.y(), nrm.x());
    if (static_cast<int>(free_.size()) < cfg_.minPoints) break;  // no candidate can have enough points
    for (int it = 0; it < 3; ++it) {
      idx_.clear();
      for (int k : free_)
        if (std::abs(nrm.dot(pos(k) - mean)) <= tol_[static_cast<std::size_t>(k)]) idx_.push_back(k);
      if (static_cast<int>(idx_.size()) < cfg_.minPoints) break;
      principalAxis(idx_, 0, static_cast<int>(idx_.size()), pos, mean, dir, nullptr);
      nrm = Eigen::Vector2d(-dir.y(), dir.x());
    }
    const int m = static_cast<int>(idx_.size());
    if (m < cfg_.minPoints) continue;
    for (int k : idx_) t_[k] = dir.dot(pos(k) - mean);
    std::sort(idx_.begin(), idx_.end(), [&](int a, int b) { return t_[a] < t_[b]; });
    bool taken = false;
    int a = 0;
    for (int b = 1; b <= m; ++b) {
      const bool split =
          b == m || t_[idx_[b]] - t_[idx_[b - 1]] >
                        maxGap + (ground ? cfg_.gapSigmas * (P[idx_[b]].sigma + P[idx_[b - 1]].sigma) : 0.0);
      if (!split) continue;
      if (b - a >= cfg_.minPoints) {
        Eigen::Vector2d pm, pd;
        double prms = 0;
        principalAxis(idx_, a, b, pos, pm, pd, &prms);
        double t0 = 1e300, t1 = -1e300;
        for (int q = a; q < b; ++q) {
          const double t = pd.dot(pos(idx_[q]) - pm);
          t0 = std::min(t0, t);
          t1 = std::max(t1, t);
        }
        if (t1 - t0 >= minLen) {
          LineSegmentInfo s;
          s.points = b - a;
          s.residual = prms;
          const Eigen::Vector2d e0 = pm + t0 * pd, e1 = pm + t1 * pd;
          LinePercept& lp = s.percept;
          if (ground) {
            const auto i0 = ctx.camera->project(Eigen::Vector3d(e0.x(), e0.y(), 0));
            const auto i1 = ctx.camera->project(Eigen::Vector3d(e1.x(), e1.y(), 0));
            if (!i0 || !i1) {
              a = b;
              continue;
            }
            lp.u0 = i0->x();
            lp.v0 = i0->y();
            lp.u1 = i1->x();
            lp.v1 = i1->y();
            lp.ground0 = groundOf(*ctx.camera, lp.u0, lp.v0);
            lp.ground1 = groundOf(*ctx.camera, lp.u1, lp.v1);
            lp.ground0.position = e0;
            lp.ground1.position = e1;
            lp.ground0.valid = lp.ground1.valid = true;
          } else {
            lp.u0 = e0.x();
            lp.v0 = e0.y();
            lp.u1 = e1.x();
            lp.v1 = e1.y();
          }
          const double mu = cfg_.cutMargin_px + ctx.scan->config().lowerSpacing;
          const double mv = cfg_.cutMargin_px + ctx.scan->config().step;
          auto cut = [&](double u, double v, const Eigen::Vector2d& g) {
            if (u < mu || u > w - mu || v > h - mv) return true;
            if (ctx.boundary && v < ctx.boundary->at(u) + mv) return true;
            return ground && g.norm() > cfg_.maxDistance_m - 0.5;
          };
          s.cut0 = cut(lp.u0, lp.v0, e0);
          s.cut1 = cut(lp.u1, lp.v1, e1);
          for (int q = a; q < b; ++q) P[idx_[q]].use = 2;
          taken = true;
          dbg_.segments.push_back(s);
        }
      }
      a = b;
    }
    if (taken)
      free_.erase(std::remove_if(free_.begin(), free_.end(), [&](int k) { return P[k].use != 0; }), free_.end());
  }
}

void LineDetector::findIntersections(const FrameContext& ctx, Percepts& out) {
  const auto& S = dbg_.segments;
  for (std::size_t i = 0; i < S.size(); ++i)
    for (std::size_t j = i + 1; j < S.size(); ++j) {
      const LinePercept &a = S[i].percept, &b = S[j].percept;
      IntersectionPercept ip;
      Eigen::Vector2d p;
      if (!classifyIntersection(a.ground0.position, a.ground1.position, S[i].cut0, S[i].cut1, b.ground0.position,
                                b.ground1.position, S[j].cut0, S[j].cut1, cfg_, ip.type, p))
        continue;
      const auto img = ctx.camera->project(Eigen::Vector3d(p.x(), p.y(), 0));
      if (!img) continue;
      ip.u = img->x();
      ip.v = img->y();
      ip.ground = groundOf(*ctx.camera, ip.u, ip.v);
      ip.ground.position = p;
      ip.ground.valid = true;
      out.intersections.push_back(ip);
    }
}

void LineDetector::detect(const FrameContext& ctx, Percepts& out) {
  if (!ctx.image || !ctx.scan)
    throw std::invalid_argument("detectLines: the frame context has no image or no scanlines");
  out.lines.clear();
  out.intersections.clear();
  out.centreCircle.reset();
  collectPoints(ctx);
  const bool ground = ctx.camera != nullptr;
  if (ground) findCircle(out);
  findSegments(ctx, ground);
  for (const LineSegmentInfo& s : dbg_.segments) out.lines.push_back(s.percept);
  if (ground) findIntersections(ctx, out);
}

void detectLines(const FrameContext& ctx, const LineConfig& cfg, Percepts& out) {
  LineDetector d(cfg);
  d.detect(ctx, out);
}

}  // namespace naovi::detect
