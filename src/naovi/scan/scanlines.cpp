#include "naovi/scan/scanlines.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace naovi::scan {

namespace {

int findRoot(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}
void unite(std::vector<int>& parent, int a, int b) {
  a = findRoot(parent, a);
  b = findRoot(parent, b);
  if (a != b) parent[std::max(a, b)] = std::min(a, b);
}

// Joins overlapping runs of equal class of two neighbouring lines [a0, a1) and [b0, b1) (each sorted by
// start, runs touching end to end), where they overlap within rows [r0, r1): the adaptive grid's
// columns are neighbours only in the rows of one spacing; by default everywhere.
void joinNeighbours(const Run* runs, int a0, int a1, int b0, int b1, ClassIndex skip, std::vector<int>& parent,
                    int r0 = std::numeric_limits<int>::min(), int r1 = std::numeric_limits<int>::max()) {
  int i = a0, j = b0;
  while (i < a1 && j < b1) {
    const Run& a = runs[i];
    const Run& b = runs[j];
    const int lo = std::max<int>(std::max<int>(a.start, b.start), r0);
    const int hi = std::min<int>(std::min<int>(a.end, b.end), r1);
    if (lo < hi && a.cls == b.cls && a.cls != 0 && a.cls != skip) unite(parent, i, j);
    if (a.end < b.end)
      ++i;
    else
      ++j;
  }
}

bool powerOfTwo(int n) { return n > 0 && (n & (n - 1)) == 0; }

// Turns union-find roots into blobs; vertical: Run.u is a column and start/end rows, else the reverse.
int collectBlobs(const Run* runs, int nRuns, ClassIndex skip, bool vertical, int spacing, std::vector<int>& parent,
                 std::vector<int>& blobOf, std::vector<Blob>& blobs, const long* runSamples = nullptr) {
  int n = 0;
  for (int i = 0; i < nRuns; ++i) {
    const Run& r = runs[i];
    if (r.cls == 0 || r.cls == skip) {
      blobOf[i] = -1;
      continue;
    }
    const int root = findRoot(parent, i);
    int b;
    if (root == i) {
      b = n++;
      blobOf[i] = b;
      Blob& nb = blobs[b];
      nb = Blob{};
      nb.cls = r.cls;
      nb.uMin = nb.vMin = 1 << 30;
      nb.uMax = nb.vMax = -1;
    } else {
      b = blobOf[root];
      blobOf[i] = b;
    }
    Blob& bl = blobs[b];
    const int c0 = r.u, s0 = r.start, s1 = r.end - 1;
    if (vertical) {
      bl.uMin = std::min(bl.uMin, c0);
      bl.uMax = std::max(bl.uMax, c0);
      bl.vMin = std::min(bl.vMin, s0);
      bl.vMax = std::max(bl.vMax, s1);
    } else {
      bl.vMin = std::min(bl.vMin, c0);
      bl.vMax = std::max(bl.vMax, c0);
      bl.uMin = std::min(bl.uMin, s0);
      bl.uMax = std::max(bl.uMax, s1);
    }
    ++bl.runs;
    bl.samples += runSamples ? runSamples[i] : (r.end - r.start + spacing - 1) / spacing;
  }
  return n;
}

}  // namespace

void checkSegmenterSize(const ImageView& img, int width, int height, const char* who) {
  if (!img.valid())
    throw std::invalid_argument(std::string(who) + ": invalid image view (size " + std::to_string(img.width) + "x" +
                                std::to_string(img.height) + ", stride " + std::to_string(img.stride) + ")");
  if (img.width != width || img.height != height)
    throw std::invalid_argument(std::string(who) + ": image is " + std::to_string(img.width) + "x" +
                                std::to_string(img.height) + ", segmenter was made for " + std::to_string(width) + "x" +
                                std::to_string(height));
}

ScanlineSegmenter::ScanlineSegmenter(int width, int height, const ScanlineConfig& cfg)
    : cfg_(cfg), width_(width), height_(height) {
  if (width <= 0 || height <= 0 || width > 32767 || height > 32767)
    throw std::invalid_argument("ScanlineSegmenter: bad image size " + std::to_string(width) + "x" +
                                std::to_string(height));
  if (cfg.lowerSpacing < 1 || cfg.upperSpacing < 1 || cfg.step < 1)
    throw std::invalid_argument("ScanlineConfig: lowerSpacing, upperSpacing and step must be >= 1 (got " +
                                std::to_string(cfg.lowerSpacing) + ", " + std::to_string(cfg.upperSpacing) + ", " +
                                std::to_string(cfg.step) + ")");
  if (cfg.fineRows < 0)
    throw std::invalid_argument("ScanlineConfig: fineRows must be >= 0 (got " + std::to_string(cfg.fineRows) + ")");
  if (cfg.adaptive) {
    const auto finitePositive = [](double x) { return std::isfinite(x) && x > 0; };
    if (cfg.minSpacing < 1 || cfg.lowerSpacing % cfg.minSpacing != 0 ||
        !powerOfTwo(cfg.lowerSpacing / cfg.minSpacing) || cfg.maxSpacing % cfg.lowerSpacing != 0 ||
        !powerOfTwo(cfg.maxSpacing / cfg.lowerSpacing))
      throw std::invalid_argument(
          "ScanlineConfig (adaptive): need minSpacing >= 1 and lowerSpacing / minSpacing, maxSpacing / lowerSpacing "
          "powers of two (got minSpacing " +
          std::to_string(cfg.minSpacing) + ", lowerSpacing " + std::to_string(cfg.lowerSpacing) + ", maxSpacing " +
          std::to_string(cfg.maxSpacing) + ")");
    if (!(cfg.ballStepFraction >= 0) || !std::isfinite(cfg.ballStepFraction) || cfg.lineColumns < 0 ||
        !(cfg.gridTolerance_px >= 0) || !std::isfinite(cfg.gridTolerance_px))
      throw std::invalid_argument(
          "ScanlineConfig (adaptive): ballStepFraction, lineColumns and gridTolerance_px must be >= 0 (got " +
          std::to_string(cfg.ballStepFraction) + ", " + std::to_string(cfg.lineColumns) + ", " +
          std::to_string(cfg.gridTolerance_px) + ")");
    if (cfg.maxStep < 1 || cfg.bandRows < 1)
      throw std::invalid_argument("ScanlineConfig (adaptive): maxStep and bandRows must be >= 1 (got " +
                                  std::to_string(cfg.maxStep) + ", " + std::to_string(cfg.bandRows) + ")");
    if (!finitePositive(cfg.ballDiameter) || !finitePositive(cfg.lineWidth) || !finitePositive(cfg.ballFraction) ||
        !finitePositive(cfg.lineFraction))
      throw std::invalid_argument(
          "ScanlineConfig (adaptive): ballDiameter, lineWidth, ballFraction and lineFraction must be positive (got " +
          std::to_string(cfg.ballDiameter) + ", " + std::to_string(cfg.lineWidth) + ", " +
          std::to_string(cfg.ballFraction) + ", " + std::to_string(cfg.lineFraction) + ")");
  }
  // The adaptive grid's line columns: every lineSpacing-th column from the anchor (lineSpacing the
  // largest power-of-two multiple of minSpacing not above width / lineColumns; may exceed maxSpacing).
  int lineSpacing = cfg.minSpacing;
  if (cfg.adaptive && cfg.lineColumns > 0)
    while (2 * lineSpacing * cfg.lineColumns <= width) lineSpacing *= 2;
  const auto mod = [](int a, int m) { return (a % m + m) % m; };
  for (int level = 0; level < 2; ++level) {
    const int sp = level == 0 ? (cfg.adaptive ? cfg.minSpacing : cfg.lowerSpacing) : cfg.upperSpacing;
    // The adaptive columns: u = lowerSpacing / 2 mod minSpacing, so that those of spacing lowerSpacing
    // are the fixed grid's; a column's spacing is the coarsest power-of-two multiple of minSpacing (up
    // to maxSpacing) whose grid, anchored at lowerSpacing / 2, contains it.
    const int anchor = cfg.lowerSpacing / 2;
    for (int u = level == 0 && cfg.adaptive ? anchor % sp : sp / 2; u < width; u += sp) {
      Scanline s;
      s.u = u;
      s.level = static_cast<std::uint8_t>(level);
      s.spacing = sp;
      if (level == 0 && cfg.adaptive) {
        while (2 * s.spacing <= cfg.maxSpacing && mod(u - anchor, 2 * s.spacing) == 0) s.spacing *= 2;
        s.lineColumn = cfg.lineColumns == 0 || mod(u - anchor, lineSpacing) == 0;
      }
      lines_.push_back(s);
      nLower_ += level == 0;
    }
  }
  if (cfg.adaptive) {
    levelOf_.assign(lines_.size(), 0);
    for (std::size_t i = 0; i < lines_.size(); ++i)
      while ((cfg.minSpacing << levelOf_[i]) < lines_[i].spacing) ++levelOf_[i];
    int levels = 1;
    while ((cfg.minSpacing << (levels - 1)) < cfg.maxSpacing) ++levels;
    spacingEnd_.assign(static_cast<std::size_t>(levels), height);
    const int nb = (height + cfg.bandRows - 1) / cfg.bandRows;
    bands_.assign(static_cast<std::size_t>(nb), Band{});
    for (int k = 0; k < 2; ++k) {
      segStart_[k].assign(static_cast<std::size_t>(nb) + 1, height);
      segStep_[k].assign(static_cast<std::size_t>(nb), 1);
      gridRows_[k].assign(static_cast<std::size_t>(height) + 1, static_cast<std::int16_t>(height));
      gridIndex_[k].assign(static_cast<std::size_t>(height) + 1, 0);
      rowOff_[k].assign(static_cast<std::size_t>(height) + 1, 0);
    }
  }
  lowerEnd_[0].assign(static_cast<std::size_t>(nLower_), height);
  lowerEnd_[1].assign(static_cast<std::size_t>(nLower_), height);
  if (cfg.adaptive)  // without a camera: the fixed grid's columns only
    for (int i = 0; i < nLower_; ++i) lowerEnd_[0][i] = lines_[i].spacing >= cfg.lowerSpacing ? height : 0;
  // At most one run per sample: a scanline of `height` rows has at most height / step + 1 grid samples
  // (plus the fine rows), and with refinement at most one sample per row (the adaptive grid may sample
  // every row).
  perLine_ = cfg.refine || cfg.adaptive
                 ? static_cast<std::size_t>(height) + 2
                 : static_cast<std::size_t>(std::min(std::max(cfg.fineRows, 0), height) + height / cfg.step + 2);
  runs_.resize(lines_.size() * perLine_);
  parent_.resize(runs_.size());
  blobOf_.resize(runs_.size());
  blobs_.resize(runs_.size());
  runSamples_.resize(runs_.size());
}

long ScanlineSegmenter::samplesIn(const Scanline& s, int a, int b) const {
  if (gridOn_ && s.level == 0) return adaptiveSamplesIn(s, a, b);
  a = std::max(a, s.vTop);
  b = std::min(b, s.vBottom);
  if (a >= b) return 0;
  const int f = coarseFrom(s);
  long n = 0;
  if (f > s.vTop) {  // fine part: every row of [vTop, f)
    n += std::max(0, std::min(b, f) - a);
  }
  const int lo = std::max(a, f);  // coarse part: rows f + j * step
  if (lo < b) {
    const int first = f + (lo - f + cfg_.step - 1) / cfg_.step * cfg_.step;
    if (first < b) n += (b - first + cfg_.step - 1) / cfg_.step;
  }
  return n;
}

long ScanlineSegmenter::adaptiveSamplesIn(const Scanline& s, int a, int b) const {
  a = std::max(a, s.vTop);
  b = std::min(b, s.vBottom);
  if (a >= b) return 0;
  long n = a == s.vTop ? 1 : 0;
  const int lo0 = std::max(a, s.vTop + 1), k = s.lineColumn ? 0 : 1;
  for (int i = 0; i < nSeg_[k]; ++i) {
    const int start = segStart_[k][i], step = segStep_[k][i];
    const int lo = std::max(lo0, start), hi = std::min(b, segStart_[k][i + 1]);
    if (lo >= hi) continue;
    const int first = start + (lo - start + step - 1) / step * step;
    if (first < hi) n += (hi - first + step - 1) / step;
  }
  return n;
}

int ScanlineSegmenter::nextGridRow(int r, int sched) const {
  const int v = r + 1;
  for (int i = 0; i < nSeg_[sched]; ++i) {
    const int start = segStart_[sched][i], end = segStart_[sched][i + 1];
    if (v >= end) continue;
    const int step = segStep_[sched][i];
    const int g = start + (v - start + step - 1) / step * step;
    return std::min(g, end);
  }
  return v;
}

int ScanlineSegmenter::spacingAt(int level, int v) const {
  if (level != 0) return cfg_.upperSpacing;
  if (!gridOn_) return cfg_.lowerSpacing;
  const int b = std::min(std::max(v, 0) / cfg_.bandRows, static_cast<int>(bands_.size()) - 1);
  return bands_[b].spacing;
}

int ScanlineSegmenter::stepAt(int level, int v) const {
  if (level != 0 || !gridOn_) return cfg_.step;
  const int b = std::min(std::max(v, 0) / cfg_.bandRows, static_cast<int>(bands_.size()) - 1);
  return bands_[b].step;
}

int ScanlineSegmenter::stepAt(const Scanline& s, int v) const {
  if (s.level != 0 || !gridOn_) return cfg_.step;
  const int b = std::min(std::max(v, 0) / cfg_.bandRows, static_cast<int>(bands_.size()) - 1);
  return s.lineColumn ? bands_[b].lineStep : bands_[b].step;
}

void ScanlineSegmenter::setGrid(const geometry::CameraModel* camera) {
  gridOn_ = cfg_.adaptive && camera != nullptr;
  if (!gridOn_) return;
  const geometry::Intrinsics& k = camera->intrinsics();
  if (k.width != width_ || k.height != height_)
    throw std::invalid_argument("ScanlineSegmenter: camera model is " + std::to_string(k.width) + "x" +
                                std::to_string(k.height) + ", segmenter was made for " + std::to_string(width_) + "x" +
                                std::to_string(height_));
  const Eigen::Isometry3d& pose = camera->cameraToRobot();
  const double h = pose.translation().z();
  const Eigen::Matrix3d& rot = pose.linear();
  {
    // Reuse the last grid while the camera moved by less than gridTolerance_px (ScanlineConfig).
    const double tol = cfg_.gridTolerance_px / std::max(k.fx, k.fy);
    bool same = gridValid_ && tol > 0 && std::abs(h - gridH_) <= tol * std::abs(gridH_) && k.fx == gridK_.fx &&
                k.fy == gridK_.fy && k.cx == gridK_.cx && k.cy == gridK_.cy &&
                k.distortion.k1 == gridK_.distortion.k1 && k.distortion.k2 == gridK_.distortion.k2 &&
                k.distortion.k3 == gridK_.distortion.k3 && k.distortion.p1 == gridK_.distortion.p1 &&
                k.distortion.p2 == gridK_.distortion.p2;
    for (int i = 0; i < 9 && same; ++i) same = std::abs(rot(i / 3, i % 3) - gridR_[i]) <= tol;
    if (same) return;
    gridValid_ = true;
    gridH_ = h;
    gridK_ = k;
    for (int i = 0; i < 9; ++i) gridR_[i] = rot(i / 3, i % 3);
    ++gridComputations_;
  }
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // Distance from the camera to the ground point seen at (u, v); infinite at or above the horizon.
  const auto range = [&](double u, double v) {
    const Eigen::Vector3d d = pose.linear() * camera->pixelToRay(u, v);
    if (!(h > 0) || !(d.z() < 0)) return kInf;
    const double r = h * d.norm() / -d.z();
    return std::isfinite(r) ? r : kInf;
  };
  const int nb = static_cast<int>(bands_.size()), f = cfg_.minSpacing;
  const double w = width_;
  double left = range(0, 0), right = range(w, 0);
  for (int b = 0; b < nb; ++b) {
    const double y1 = std::min((b + 1) * cfg_.bandRows, height_);
    const double l = range(0, y1), r = range(w, y1);
    // The farthest ground point of the band (its corners: along a row the range is largest at an end,
    // and it changes monotonically down a column of a level camera; the max of the four covers both).
    const double rho = std::max(std::max(left, right), std::max(l, r));
    left = l;
    right = r;
    Band& band = bands_[b];
    // A ball whose ground contact is at range rho: about fx D / rho pixels wide (nearer balls, lower in
    // the image, are larger; off the optical axis the image of a sphere is wider, never narrower).
    band.ballWidth_px = std::isfinite(rho) ? k.fx * cfg_.ballDiameter / rho : 0;
    // A line of width w across the view at range rho spans fy w h / rho^2 rows (d row / d elevation is
    // fy / cos^2 of the angle off the optical axis, at least fy; the elevation changes by h w / rho^2).
    band.lineExtent_px = std::isfinite(rho) ? k.fy * cfg_.lineWidth * h / (rho * rho) : 0;
    // A sphere's image is round: about fy D / rho rows high (in rows, so the 2009 frames' pixel aspect
    // 2 is in fy).
    band.ballHeight_px = std::isfinite(rho) ? k.fy * cfg_.ballDiameter / rho : 0;
    int sp = f;
    const double target = cfg_.ballFraction * band.ballWidth_px;
    while (2 * sp <= cfg_.maxSpacing && 2 * sp <= target) sp *= 2;
    band.spacing = sp;
    // Steps are powers of two (the largest not above x, at most maxStep): fewer step segments per
    // column, and the walk's row arithmetic is shifts.
    const auto toStep = [&](double x) {
      int st = 1;
      while (2 * st <= cfg_.maxStep && 2 * st <= x) st *= 2;
      return st;
    };
    band.lineStep = toStep(cfg_.lineFraction * band.lineExtent_px);
    band.step = cfg_.ballStepFraction > 0 ? toStep(cfg_.ballStepFraction * band.ballHeight_px) : band.lineStep;
    band.lineStep = std::min(band.lineStep, band.step);
  }
  // Never coarser than the band below (farther rows never get a coarser grid than nearer ones): the
  // columns of each spacing then cover one contiguous range of rows, and so do the steps.
  for (int b = nb - 2; b >= 0; --b) {
    bands_[b].spacing = std::min(bands_[b].spacing, bands_[b + 1].spacing);
    bands_[b].step = std::min(bands_[b].step, bands_[b + 1].step);
    bands_[b].lineStep = std::min(bands_[b].lineStep, bands_[b + 1].lineStep);
  }
  for (std::size_t lev = 0; lev < spacingEnd_.size(); ++lev) {
    const int c = f << lev;
    int end = height_;
    for (int b = 0; b < nb; ++b)
      if (bands_[b].spacing > c) {
        end = b * cfg_.bandRows;
        break;
      }
    spacingEnd_[lev] = end;
  }
  for (int sched = 0; sched < 2; ++sched) {
    std::vector<int>& start = segStart_[sched];
    std::vector<int>& step = segStep_[sched];
    int& n = nSeg_[sched];
    n = 0;
    for (int b = 0; b < nb; ++b) {
      const int st = sched == 0 ? bands_[b].lineStep : bands_[b].step;
      if (n > 0 && step[n - 1] == st) continue;
      start[n] = b * cfg_.bandRows;
      step[n] = st;
      ++n;
    }
    start[n] = height_;
    // The same rows as a table (walkAdaptive): segment i's rows start[i] + j step[i].
    std::int16_t* rows = gridRows_[sched].data();
    int* index = gridIndex_[sched].data();
    int j = 0;
    for (int i = 0; i < n; ++i)
      for (int v = start[i]; v < start[i + 1]; v += step[i]) rows[j++] = static_cast<std::int16_t>(v);
    const int count = j;
    rows[count] = static_cast<std::int16_t>(height_);
    for (int r = 0, g = 0; r <= height_; ++r) {
      while (g < count && rows[g] < r) ++g;
      index[r] = g;
    }
  }
  for (int i = 0; i < nLower_; ++i) lowerEnd_[1][i] = spacingEnd_[levelOf_[i]];
  offStride_ = -1;  // the row offsets are for the old grid
}

void ScanlineSegmenter::setRowOffsets(std::ptrdiff_t stride) {
  for (int k = 0; k < 2; ++k)
    for (std::size_t j = 0; j < rowOff_[k].size(); ++j) rowOff_[k][j] = gridRows_[k][j] * stride;
  offStride_ = stride;
}

void ScanlineSegmenter::check(const ImageView& img) const {
  checkSegmenterSize(img, width_, height_, "ScanlineSegmenter");
}

namespace {
// The rows static_cast<int>(clamp(a + d uc / w, 0, h)) for the columns uc = u0 + 0.5 + i du, i = 0 .. n
// - 1 (the scanlines of one level are evenly spaced), into rows[i * rowStride]: the line stepped in
// 32.32 fixed point (one integer add a column instead of a division; the emulated x87 of the Geode
// build made the per-column doubles cost most of setBounds there). Where the fixed-point value lies
// within 2^-20 of an integer row the double expression decides, so every row is the double
// expression's (with all values within 2^20 rows, the doubles' errors are about 2^-32 a term and the
// fixed point's 2^-33 a column: below 2^-23 over 320 columns).
struct RowLine {
  double a, d, w, h;
  int row(double uc) const { return static_cast<int>(std::min(std::max(a + d * uc / w, 0.0), h)); }
};
template <class Store>
void linearRows(const RowLine& l, int u0, int du, int n, Store store) {
  if (n <= 0) return;
  if (l.d == 0) {  // a level line (a + 0 uc / w is a for every column): one row for all
    const int r = l.row(u0 + 0.5);
    for (int i = 0; i < n; ++i) store(i, r);
    return;
  }
  constexpr double kOne = 4294967296.0;  // 2^32
  const double x0 = l.a + l.d * (u0 + 0.5) / l.w, dx = l.d * du / l.w;
  // Beyond +-2^20 rows (or not finite) the fixed point does not apply: the double expression per column.
  const double far = 1048576.0, xn = x0 + dx * n;
  if (!(std::abs(x0) < far && std::abs(xn) < far && std::abs(dx) < far)) {
    for (int i = 0; i < n; ++i) store(i, l.row(u0 + i * du + 0.5));
    return;
  }
  const std::int64_t step = static_cast<std::int64_t>(std::llround(dx * kOne));
  std::int64_t x = static_cast<std::int64_t>(std::llround(x0 * kOne));
  const int h = static_cast<int>(l.h);
  constexpr std::uint32_t kGuard = 1u << 12;  // 2^-20 in 32.32
  // x is linear in i: when its first and last values lie in [0, h) so do all between, and the clamp
  // of the loop below never applies (the guard test stays: the same rows).
  const std::int64_t xLast = x + step * static_cast<std::int64_t>(n - 1);
  if (x >= 0 && xLast >= 0 && (x >> 32) < h && (xLast >> 32) < h) {
    for (int i = 0; i < n; ++i, x += step) {
      const std::uint32_t frac = static_cast<std::uint32_t>(x);
      store(i, frac + kGuard <= 2 * kGuard ? l.row(u0 + i * du + 0.5) : static_cast<int>(x >> 32));
    }
    return;
  }
  for (int i = 0; i < n; ++i, x += step) {
    const std::uint32_t frac = static_cast<std::uint32_t>(x);
    int r;
    if (frac + kGuard <= 2 * kGuard) {  // frac within 2^-20 of an integer: the double expression
      r = l.row(u0 + i * du + 0.5);
    } else {
      const std::int64_t whole = x >> 32;  // floor
      r = whole < 0 ? 0 : whole >= h ? h : static_cast<int>(whole);
    }
    store(i, r);
  }
}
}  // namespace

void ScanlineSegmenter::setBounds(const FieldBoundary& fb) {
  nRuns_ = 0;
  nBlobs_ = 0;
  samples_ = 0;
  truncated_ = false;
  // FieldBoundary::at and limitAt, with the line models' terms taken out of the loop (the same rows:
  // linearRows); the representative model through at(). The lower scanlines first (lines_[0,
  // nLower_)), then the upper ones, each level evenly spaced (constructor); segment() sets firstRun and
  // runCount.
  const bool found = fb.status == FieldBoundary::Status::Found;
  const bool linear = found && fb.model != FieldBoundaryConfig::Model::Representative;
  const geometry::ImageLine& line = fb.model == FieldBoundaryConfig::Model::Regression ? fb.regression : fb.ransac;
  const double w = fb.width, h = fb.height;
  Scanline* const lines = lines_.data();
  const int n = static_cast<int>(lines_.size());
  const int* const end = lowerEnd_[gridOn_ ? 1 : 0].data();
  if (!found) {
    const int b = static_cast<int>(h);
    for (int i = 0; i < n; ++i) {
      lines[i].vTop = b;
      lines[i].vBottom = i < nLower_ ? std::max(end[i], b) : b;
    }
    return;
  }
  const int nUpper = n - nLower_;
  Scanline* const upper = lines + nLower_;
  if (linear) {
    const RowLine boundary{line.vLeft, line.vRight - line.vLeft, w, h};
    const RowLine limit{fb.limit.vLeft, fb.limit.vRight - fb.limit.vLeft, w, h};
    const auto du = [&](const Scanline* l, int count) { return count > 1 ? l[1].u - l[0].u : 1; };
    linearRows(boundary, nLower_ > 0 ? lines[0].u : 0, du(lines, nLower_), nLower_, [&](int i, int r) {
      lines[i].vTop = r;
      lines[i].vBottom = std::max(end[i], r);
    });
    const int u0 = nUpper > 0 ? upper[0].u : 0, d = du(upper, nUpper);
    linearRows(boundary, u0, d, nUpper, [&](int i, int r) { upper[i].vBottom = r; });
    // static_cast<int>(min(limit, boundary)) = min of the two rows (both >= 0, truncation monotone).
    linearRows(limit, u0, d, nUpper, [&](int i, int r) { upper[i].vTop = std::min(r, upper[i].vBottom); });
    return;
  }
  const double m0 = fb.limit.vLeft, md = fb.limit.vRight - fb.limit.vLeft;
  auto clampRow = [h](double v) { return std::min(std::max(v, 0.0), h); };
  for (int i = 0; i < nLower_; ++i) {
    Scanline& s = lines[i];
    const int boundary = static_cast<int>(fb.at(s.u + 0.5));
    s.vTop = boundary;
    s.vBottom = std::max(end[i], boundary);
  }
  for (int i = 0; i < nUpper; ++i) {
    Scanline& s = upper[i];
    const double uc = s.u + 0.5, bv = fb.at(uc);
    s.vTop = static_cast<int>(std::min(clampRow(m0 + md * uc / w), bv));
    s.vBottom = static_cast<int>(bv);
  }
}

namespace {
void scanlineBlobs(const ScanlineSegmenter& seg, ClassIndex skipClass, std::vector<int>& parent,
                   std::vector<int>& blobOf, std::vector<long>& runSamples, std::vector<Blob>& blobs, int& nBlobs) {
  const int nRuns = seg.runCount();
  const Run* runs = seg.runs();
  const auto& lines = seg.scanlines();
  for (int i = 0; i < nRuns; ++i) parent[i] = i;
  const bool adaptive = seg.adaptiveActive();
  for (std::size_t k = 0; k + 1 < lines.size(); ++k) {
    const Scanline& a = lines[k];
    const Scanline& b = lines[k + 1];
    if (a.level != b.level || (adaptive && a.level == 0)) continue;
    joinNeighbours(runs, a.firstRun, a.firstRun + a.runCount, b.firstRun, b.firstRun + b.runCount, skipClass, parent);
  }
  if (adaptive) {
    // Lower level of the adaptive grid: in the rows of one spacing sp (one contiguous range, the bands
    // being monotone), the neighbours of a column of that spacing or coarser are sp / minSpacing
    // scanlines away.
    const auto& bands = seg.bands();
    const int rows = seg.config().bandRows, f = seg.config().minSpacing;
    const int nb = static_cast<int>(bands.size()), height = lines.empty() ? 0 : seg.config().bandRows * nb;
    int n0 = 0;
    while (n0 < static_cast<int>(lines.size()) && lines[n0].level == 0) ++n0;
    for (int b = 0; b < nb;) {
      const int sp = bands[b].spacing;
      int e = b;
      while (e < nb && bands[e].spacing == sp) ++e;
      const int r0 = b * rows, r1 = e == nb ? height : e * rows, m = sp / f;
      for (int k = 0; k + m < n0; ++k) {
        if (lines[k].spacing < sp) continue;
        const Scanline& a = lines[k];
        const Scanline& c = lines[k + m];
        joinNeighbours(runs, a.firstRun, a.firstRun + a.runCount, c.firstRun, c.firstRun + c.runCount, skipClass,
                       parent, r0, r1);
      }
      b = e;
    }
  }
  for (const Scanline& s : lines)
    for (int i = s.firstRun; i < s.firstRun + s.runCount; ++i)
      runSamples[i] = seg.samplesIn(s, runs[i].start, runs[i].end);
  nBlobs = collectBlobs(runs, nRuns, skipClass, true, seg.config().step, parent, blobOf, blobs, runSamples.data());
}
}  // namespace

void ScanlineSegmenter::makeBlobs(ClassIndex skipClass) {
  scanlineBlobs(*this, skipClass, parent_, blobOf_, runSamples_, blobs_, nBlobs_);
}

void ScanlineBlobs::form(const ScanlineSegmenter& seg, ClassIndex skipClass) {
  if (parent_.size() < seg.maxRuns()) {
    parent_.resize(seg.maxRuns());
    blobOf_.resize(seg.maxRuns());
    runSamples_.resize(seg.maxRuns());
    blobs_.resize(seg.maxRuns());
  }
  scanlineBlobs(seg, skipClass, parent_, blobOf_, runSamples_, blobs_, nBlobs_);
}

RunLengthSegmenter::RunLengthSegmenter(int width, int height) : width_(width), height_(height) {
  if (width <= 0 || height <= 0 || width > 32767 || height > 32767)
    throw std::invalid_argument("RunLengthSegmenter: bad image size " + std::to_string(width) + "x" +
                                std::to_string(height));
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  runs_.resize(n);
  rowStart_.resize(static_cast<std::size_t>(height) + 1);
  parent_.resize(n);
  blobOf_.resize(n);
  blobs_.resize(n);
}

void RunLengthSegmenter::segment(const std::uint8_t* classes) {
  nRuns_ = 0;
  for (int v = 0; v < height_; ++v) {
    rowStart_[v] = nRuns_;
    const std::uint8_t* row = classes + static_cast<std::ptrdiff_t>(v) * width_;
    int start = 0;
    std::uint8_t cur = row[0];
    for (int u = 1; u < width_; ++u) {
      if (row[u] != cur) {
        runs_[nRuns_++] =
            Run{static_cast<std::int16_t>(v), static_cast<std::int16_t>(start), static_cast<std::int16_t>(u), cur, 0};
        cur = row[u];
        start = u;
      }
    }
    runs_[nRuns_++] =
        Run{static_cast<std::int16_t>(v), static_cast<std::int16_t>(start), static_cast<std::int16_t>(width_), cur, 0};
  }
  rowStart_[height_] = nRuns_;
  nBlobs_ = 0;
}

void RunLengthSegmenter::makeBlobs(ClassIndex skipClass) {
  for (int i = 0; i < nRuns_; ++i) parent_[i] = i;
  for (int v = 0; v + 1 < height_; ++v)
    joinNeighbours(runs_.data(), rowStart_[v], rowStart_[v + 1], rowStart_[v + 1], rowStart_[v + 2], skipClass,
                   parent_);
  nBlobs_ = collectBlobs(runs_.data(), nRuns_, skipClass, false, 1, parent_, blobOf_, blobs_);
}

GridSegmenter::GridSegmenter(int width, int height, int spacing) : width_(width), height_(height), spacing_(spacing) {
  if (width <= 0 || height <= 0 || width > 32767 || height > 32767 || spacing < 1)
    throw std::invalid_argument("GridSegmenter: bad image size " + std::to_string(width) + "x" +
                                std::to_string(height) + " or spacing " + std::to_string(spacing));
  runs_.resize(static_cast<std::size_t>((height + spacing - 1) / spacing) *
               static_cast<std::size_t>((width + spacing - 1) / spacing));
}

}  // namespace naovi::scan
