#include "naovi/detect/robots.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace naovi::detect {

namespace {

constexpr double kPi = 3.14159265358979323846;

void openCvOnce() {
#if defined(__i386__)
  static const bool done = [] {
    cv::setNumThreads(0);  // Debian's i386 OpenCV thread pool uses SSE (SIGILL on the Geode)
    return true;
  }();
  (void)done;
#endif
}

}  // namespace

std::array<double, RobotFeatures::kDims> RobotFeatures::vector() const {
  return {std::log(std::max(aspect, 1e-3)),
          density,
          circularity,
          std::abs(std::sin(axisAngle)),
          std::log(std::max(elongation, 1.0)),
          std::log(std::max(relArea, 1e-5)),
          relWidth,
          relHeight};
}

// ---- the view classifier ----

void RobotViewClassifier::train(const std::vector<RobotFeatures>& samples,
                                const std::vector<RobotPercept::View>& labels, int k, int attempts,
                                std::uint64_t seed) {
  openCvOnce();
  const int n = static_cast<int>(samples.size());
  if (static_cast<int>(labels.size()) != n)
    throw std::invalid_argument("RobotViewClassifier::train: " + std::to_string(n) + " samples but " +
                                std::to_string(labels.size()) + " labels");
  if (k < 3 || n < k)
    throw std::invalid_argument("RobotViewClassifier::train: need k >= 3 and at least k samples (k = " +
                                std::to_string(k) + ", " + std::to_string(n) + " samples)");
  for (int i = 0; i < n; ++i)
    if (labels[i] == RobotPercept::View::Unknown)
      throw std::invalid_argument("RobotViewClassifier::train: label " + std::to_string(i) + " is Unknown");
  constexpr int D = RobotFeatures::kDims;
  mean_.fill(0);
  scale_.fill(0);
  std::vector<std::array<double, D>> x(n);
  for (int i = 0; i < n; ++i) {
    x[i] = samples[i].vector();
    for (int d = 0; d < D; ++d) mean_[d] += x[i][d] / n;
  }
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < D; ++d) scale_[d] += (x[i][d] - mean_[d]) * (x[i][d] - mean_[d]) / n;
  for (double& s : scale_) s = s > 1e-18 ? std::sqrt(s) : 1.0;
  cv::Mat data(n, D, CV_32F);
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < D; ++d) data.at<float>(i, d) = static_cast<float>((x[i][d] - mean_[d]) / scale_[d]);
  cv::Mat best, centres;
  cv::theRNG().state = seed;
  cv::kmeans(data, k, best, cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-5), attempts,
             cv::KMEANS_PP_CENTERS, centres);
  centres_.assign(k, {});
  names_.assign(k, RobotPercept::View::Unknown);
  std::vector<std::array<int, 4>> votes(k, {0, 0, 0, 0});
  for (int i = 0; i < n; ++i) ++votes[best.at<int>(i)][static_cast<int>(labels[i])];
  for (int c = 0; c < k; ++c) {
    for (int d = 0; d < D; ++d) centres_[c][d] = centres.at<float>(c, d);
    int arg = 0;
    for (int v = 1; v < 4; ++v)
      if (votes[c][v] > votes[c][arg]) arg = v;
    names_[c] = static_cast<RobotPercept::View>(arg);
  }
}

RobotPercept::View RobotViewClassifier::classify(const RobotFeatures& f) const {
  if (centres_.empty()) return RobotPercept::View::Unknown;
  const auto x = f.vector();
  double best = 1e300;
  RobotPercept::View view = RobotPercept::View::Unknown;
  for (std::size_t c = 0; c < centres_.size(); ++c) {
    double d2 = 0;
    for (int d = 0; d < RobotFeatures::kDims; ++d) {
      const double e = (x[d] - mean_[d]) / scale_[d] - centres_[c][d];
      d2 += e * e;
    }
    if (d2 < best) {
      best = d2;
      view = names_[c];
    }
  }
  return view;
}

std::string RobotViewClassifier::describe() const {
  std::string s;
  char buf[64];
  for (std::size_t c = 0; c < centres_.size(); ++c) {
    s += toString(names_[c]);
    for (int d = 0; d < RobotFeatures::kDims; ++d) {
      std::snprintf(buf, sizeof buf, " %.3f", centres_[c][d] * scale_[d] + mean_[d]);
      s += buf;
    }
    s += '\n';
  }
  return s;
}

// ---- the detector ----

RobotDetector::RobotDetector(const RobotConfig& cfg) : cfg_(cfg) {
  if (cfg.maxWindowPixels <= 0 || cfg.maxCandidates <= 0 || cfg.minComponentPixels <= 0 || cfg.greenRun <= 0)
    throw std::invalid_argument(
        "RobotConfig: maxWindowPixels, maxCandidates, minComponentPixels and greenRun must be positive");
  openCvOnce();
  boxes_.reserve(256);
  runs_.reserve(1024);
  bnd_.reserve(1024);
  comps_.reserve(256);
  cands_.reserve(static_cast<std::size_t>(cfg.maxCandidates));
}

namespace {
// Neighbour offsets in counter-clockwise order as seen on the screen (v grows downwards): right, up-right,
// up, up-left, left, down-left, down, down-right.
constexpr int kDu[8] = {1, 1, 0, -1, -1, -1, 0, 1};
constexpr int kDv[8] = {0, -1, -1, -1, 0, 1, 1, 1};
}  // namespace

double outerBorderLength(const std::uint8_t* mask, int stride, int u, int v, double pa) {
  const double stepLen[8] = {1, std::hypot(1.0, pa), pa, std::hypot(1.0, pa),
                             1, std::hypot(1.0, pa), pa, std::hypot(1.0, pa)};
  auto at = [&](int uu, int vv) { return mask[static_cast<std::ptrdiff_t>(vv) * stride + uu] != 0; };
  // Suzuki and Abe, outer border from (u, v) whose left neighbour is 0: (3.1) clockwise from the left
  // neighbour, the first non-zero neighbour is the border's last pixel (i1).
  int d1 = -1;
  for (int k = 0; k < 8; ++k) {
    const int d = (4 - k + 8) & 7;  // the operands are non-negative: & 7 is % 8
    if (at(u + kDu[d], v + kDv[d])) {
      d1 = d;
      break;
    }
  }
  if (d1 < 0) return 0;  // a single pixel
  const int u1 = u + kDu[d1], v1 = v + kDv[d1];
  // (3.3-3.5) counter-clockwise from the neighbour after the previous pixel, until back at the start
  // coming from i1.
  int cu = u, cv = v, from = d1;  // direction from the current pixel to the previous one
  double len = 0;
  for (;;) {
    int d = -1;
    for (int k = 1; k <= 8; ++k) {
      const int dd = (from + k) & 7;
      if (at(cu + kDu[dd], cv + kDv[dd])) {
        d = dd;
        break;
      }
    }
    const int nu = cu + kDu[d], nv = cv + kDv[d];
    len += stepLen[d];
    if (nu == u && nv == v && cu == u1 && cv == v1) break;
    cu = nu;
    cv = nv;
    from = (d + 4) & 7;
  }
  return len;
}

int RobotDetector::find(int i) {
  while (runs_[static_cast<std::size_t>(i)].parent != i) {
    int& p = runs_[static_cast<std::size_t>(i)].parent;
    p = runs_[static_cast<std::size_t>(p)].parent;  // path halving
    i = p;
  }
  return i;
}

namespace {
// The class bit of a 1-based class index (0 for no class).
color::ClassMask bitOf(scan::ClassIndex c) {
  return c == 0 ? color::ClassMask{0} : static_cast<color::ClassMask>(1u << (c - 1));
}

// Pixels of class `cls` in c[0 .. n) (class indices, or with kMask class masks whose index is
// lut.indexOfMask), skipping eight at a time where none has the class's bit.
template <bool kMask>
int countClass(const std::uint8_t* c, int n, const color::Classifier& lut, scan::ClassIndex cls) {
  const std::uint64_t bits = 0x0101010101010101ull * bitOf(cls);
  int count = 0, u = 0;
  if (kMask)
    for (std::uint64_t w; u + 8 <= n; u += 8) {
      std::memcpy(&w, c + u, 8);
      if (!(w & bits)) continue;
      for (int k = 0; k < 8; ++k) count += lut.indexOfMask(c[u + k]) == cls;
    }
  for (; u < n; ++u) count += kMask ? lut.indexOfMask(c[u]) == cls : c[u] == cls;
  return count;
}
}  // namespace

// The runs of class `cls` in one window row c[0 .. ww) (class indices, or with kMask class masks whose
// index is lut.indexOfMask), appended to runs_ and joined (8-connected) to the previous row's runs
// runs_[prevFirst .. prevEnd).
template <bool kMask>
void RobotDetector::rowRuns(const std::uint8_t* c, int ww, int v, const color::Classifier& lut, scan::ClassIndex cls,
                            int& prevFirst, int& prevEnd) {
  const std::uint64_t bits = 0x0101010101010101ull * bitOf(cls);
  auto is = [&](std::uint8_t x) { return kMask ? lut.indexOfMask(x) == cls : x == cls; };
  const int first = static_cast<int>(runs_.size());
  int q = prevFirst;  // runs of the previous row are in start order
  for (int u = 0; u < ww;) {
    if (kMask) {
      // Eight masks at a time while none has the class's bit (no pixel of the class among them).
      for (std::uint64_t w; u + 8 <= ww; u += 8) {
        std::memcpy(&w, c + u, 8);
        if (w & bits) break;
      }
      if (u >= ww) break;
    }
    if (!is(c[u])) {
      ++u;
      continue;
    }
    const int start = u;
    while (u < ww && is(c[u])) ++u;
    const int idx = static_cast<int>(runs_.size());
    runs_.push_back({v, start, u - 1, idx});
    // 8-connected: the previous row's runs with start <= end + 1 and end >= start - 1.
    while (q < prevEnd && runs_[static_cast<std::size_t>(q)].end < start - 1) ++q;
    for (int r = q; r < prevEnd && runs_[static_cast<std::size_t>(r)].start <= u; ++r) {
      const int ra = find(r), rb = find(idx);
      if (ra != rb) runs_[static_cast<std::size_t>(std::max(ra, rb))].parent = std::min(ra, rb);
    }
  }
  prevFirst = first;
  prevEnd = static_cast<int>(runs_.size());
}

bool RobotDetector::grow(const FrameContext& ctx, const color::BitLut* bit, const Box& b, RobotCandidate& out) {
  const ImageView& img = *ctx.image;
  const color::Classifier& lut = *ctx.lut;
  const int W = img.width, H = img.height;
  const double pa = img.pixelAspect > 0 ? img.pixelAspect : 1.0;
  auto clsAt = [&](int u, int v) { return lut.classIndex(img.y(u, v), img.cb(u, v), img.cr(u, v)); };
  const int bw = b.u1 - b.u0 + 1, bh = b.v1 - b.v0 + 1;
  const int gu = static_cast<int>(cfg_.windowFactor * std::max(bw, static_cast<int>(bh * pa))) + cfg_.windowMargin_px;
  const int gv = static_cast<int>(cfg_.windowFactor * std::max(static_cast<int>(bw / pa), bh)) + cfg_.windowMargin_px;
  int u0 = std::max(0, b.u0 - gu), u1 = std::min(W - 1, b.u1 + gu);
  int v0 = std::max(0, b.v0 - gv), v1 = std::min(H - 1, b.v1 + gv);
  while (static_cast<long>(u1 - u0 + 1) * (v1 - v0 + 1) > cfg_.maxWindowPixels) {
    // Crop around the seed box's centre.
    const int cu = (b.u0 + b.u1) / 2, cv = (b.v0 + b.v1) / 2;
    u0 = std::max(u0, cu - (cu - u0) * 7 / 8);
    u1 = std::min(u1, cu + (u1 - cu) * 7 / 8);
    v0 = std::max(v0, cv - (cv - v0) * 7 / 8);
    v1 = std::min(v1, cv + (v1 - cv) * 7 / 8);
  }
  const int ww = u1 - u0 + 1, wh = v1 - v0 + 1;
  // Team-colour runs of each window row (the row classified through the LUT's row fast path, from the
  // macropixel that holds u0), 8-connected to the runs of the row above.
  const int ua = u0 & ~1, classified = std::min(W - ua, (u1 - ua + 2) & ~1);
  // The window's rows are kept (row v at v * classified) for the orange count below.
  const std::size_t keep = static_cast<std::size_t>(classified) * static_cast<std::size_t>(wh);
  if (classes_.size() < keep) classes_.resize(keep);
  runs_.clear();
  int prevFirst = 0, prevEnd = 0;
  for (int v = 0; v < wh; ++v) {
    const std::uint8_t* row = img.row(v0 + v) + 2 * ua;
    std::uint8_t* out = classes_.data() + static_cast<std::ptrdiff_t>(v) * classified;
    const std::uint8_t* c = out + (u0 - ua);
    if (bit) {
      bit->classifyRow(row, classified, img.format, out, color::ClassOutput::Mask);
      rowRuns<true>(c, ww, v, lut, b.cls, prevFirst, prevEnd);
    } else {
      lut.classifyRow(row, classified, img.format, out);
      rowRuns<false>(c, ww, v, lut, b.cls, prevFirst, prevEnd);
    }
  }
  // Components: area and first run (the smallest run index of a component is its root).
  const int nr = static_cast<int>(runs_.size());
  if (compOf_.size() < static_cast<std::size_t>(nr)) compOf_.resize(static_cast<std::size_t>(nr));
  comps_.clear();
  for (int i = 0; i < nr; ++i) {
    const int r = find(i);
    WinRun& run = runs_[static_cast<std::size_t>(i)];
    run.parent = r;
    if (r == i) {
      compOf_[static_cast<std::size_t>(i)] = static_cast<int>(comps_.size());
      comps_.push_back({0, i});
    }
    comps_[static_cast<std::size_t>(compOf_[static_cast<std::size_t>(r)])].area += run.end - run.start + 1;
  }
  int comps = 0;
  for (const Comp& c : comps_) comps += c.area >= cfg_.minComponentPixels;
  // Region moments in square units (v scaled by the pixel aspect), from the kept runs' sums, in
  // window coordinates (x = u - u0 + 0.5, y = (v - v0 + 0.5) pa) to keep the sums small.
  double m0 = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
  int ru0 = W, rv0 = H, ru1 = -1, rv1 = -1;
  for (const WinRun& run : runs_) {
    if (comps_[static_cast<std::size_t>(compOf_[static_cast<std::size_t>(run.parent)])].area < cfg_.minComponentPixels)
      continue;
    const double n = run.end - run.start + 1, a = run.start, e = run.end;
    const double y = (run.row + 0.5) * pa;
    const double su = n * (a + e + 1) / 2;  // sum of u + 0.5
    // sum of (u + 0.5)^2 = sum u^2 + sum u + n / 4
    const double suu = (e * (e + 1) * (2 * e + 1) - (a - 1) * a * (2 * a - 1)) / 6 + n * (a + e) / 2 + n / 4;
    m0 += n;
    sx += su;
    sy += n * y;
    sxx += suu;
    syy += n * y * y;
    sxy += y * su;
    ru0 = std::min(ru0, u0 + run.start);
    ru1 = std::max(ru1, u0 + run.end);
    rv0 = std::min(rv0, v0 + run.row);
    rv1 = std::max(rv1, v0 + run.row);
  }
  if (m0 < cfg_.minRegionPixels) return false;
  // The orange ball's shaded side is partly red in the LUT (2009 log): a red region with more orange
  // than itself around it (its box grown by half its size, within the window) is that, not a marker.
  if (b.cls == ctx.ids.red && ctx.ids.orange != 0 && cfg_.ballSideOrangeRatio > 0) {
    const int gu2 = (ru1 - ru0 + 1) / 2 + 1, gv2 = (rv1 - rv0 + 1) / 2 + 1;
    const int ob0 = std::max(u0, ru0 - gu2), ob1 = std::min(u1, ru1 + gu2);
    long orange = 0;
    for (int v = std::max(v0, rv0 - gv2); v <= std::min(v1, rv1 + gv2); ++v) {
      const std::uint8_t* c = classes_.data() + static_cast<std::ptrdiff_t>(v - v0) * classified + (ob0 - ua);
      orange += bit ? countClass<true>(c, ob1 - ob0 + 1, lut, ctx.ids.orange)
                    : countClass<false>(c, ob1 - ob0 + 1, lut, ctx.ids.orange);
    }
    if (orange >= cfg_.ballSideOrangeRatio * m0) return false;
  }
  const double mx = sx / m0, my = sy / m0;
  const double cu = u0 + mx, cvs = v0 * pa + my;  // cvs in square units
  const double m20 = sxx - m0 * mx * mx, m02 = syy - m0 * my * my, m11 = sxy - m0 * mx * my;
  // The perimeter: the outer border of every kept component, on a mask of the kept runs with a border
  // of zeros.
  const int stride = ww + 2;
  const std::size_t maskSize = static_cast<std::size_t>(stride) * static_cast<std::size_t>(wh + 2);
  if (window_.size() < maskSize) window_.resize(maskSize);
  std::fill(window_.begin(), window_.begin() + static_cast<std::ptrdiff_t>(maskSize), std::uint8_t{0});
  for (const WinRun& run : runs_) {
    if (comps_[static_cast<std::size_t>(compOf_[static_cast<std::size_t>(run.parent)])].area < cfg_.minComponentPixels)
      continue;
    std::uint8_t* m = window_.data() + static_cast<std::ptrdiff_t>(run.row + 1) * stride + run.start + 1;
    std::fill(m, m + (run.end - run.start + 1), std::uint8_t{1});
  }
  double perimeter = 0;
  for (const Comp& c : comps_) {
    if (c.area < cfg_.minComponentPixels) continue;
    const WinRun& first = runs_[static_cast<std::size_t>(c.firstRun)];
    perimeter += outerBorderLength(window_.data(), stride, first.start + 1, first.row + 1, pa);
  }
  RobotFeatures& f = out.features;
  f.area = m0 * pa;
  f.perimeter = perimeter;
  f.cu = cu;
  f.cv = cvs / pa;
  const double rwSq = ru1 - ru0 + 1, rhSq = (rv1 - rv0 + 1) * pa;
  f.aspect = rwSq / rhSq;
  f.circularity = perimeter > 0 ? std::min(1.5, 4 * kPi * f.area / (perimeter * perimeter)) : 0;
  f.density = f.area / (rwSq * rhSq);
  f.axisAngle = 0.5 * std::atan2(2 * m11, m20 - m02);
  const double tr = m20 + m02, det = m20 * m02 - m11 * m11;
  const double disc = std::sqrt(std::max(0.0, tr * tr / 4 - det));
  const double l1 = tr / 2 + disc, l2 = std::max(tr / 2 - disc, 1e-9);
  f.elongation = std::sqrt(l1 / l2);
  f.components = comps;
  out.regionUMin = ru0;
  out.regionUMax = ru1;
  out.regionVMin = rv0;
  out.regionVMax = rv1;

  // The body: across at the region's centre row, then down (at a quarter of the body width either
  // side of the centre, the legs) to the first green, and up to the top.
  const scan::ClassIndex white = ctx.ids.white, green = ctx.ids.green;
  auto body = [&](scan::ClassIndex c) { return c == white || c == b.cls; };
  const int row = std::min(H - 1, std::max(0, static_cast<int>(f.cv)));
  int left = ru0, right = ru1;
  for (int u = ru0 - 1, gap = 0; u >= 0; --u) {
    if (body(clsAt(u, row))) {
      left = u;
      gap = 0;
    } else if (++gap > cfg_.maxBodyGapPx * 2) {
      break;
    }
  }
  for (int u = ru1 + 1, gap = 0; u < W; ++u) {
    if (body(clsAt(u, row))) {
      right = u;
      gap = 0;
    } else if (++gap > cfg_.maxBodyGapPx * 2) {
      break;
    }
  }
  const int ucen = static_cast<int>(cu);
  const int quarter = std::max(1, (right - left + 1) / 4);
  int foot = -1;
  for (int uc : {ucen - quarter, ucen, ucen + quarter}) {
    if (uc < 0 || uc >= W) continue;
    int run = 0;
    for (int v = rv1 + 1; v < H; ++v) {
      if (green != 0 && clsAt(uc, v) == green) {
        if (++run >= cfg_.greenRun) {
          foot = std::max(foot, v - cfg_.greenRun + 1);
          break;
        }
      } else {
        run = 0;
      }
    }
  }
  out.footFound = foot >= 0;
  if (!out.footFound && rv1 >= H - 2) return false;  // the camera robot's own body
  // Team markers are worn on the torso or the arms, higher above the ground than they are tall (a Nao
  // is 0.58 m high and its hips are at about half of that): a region that comes down to within its
  // own height of its foot lies on the ground. In the 2009 log that is the orange ball's shaded side,
  // which the LUT calls red.
  if (out.footFound && foot - rv1 - 1 < cfg_.markerLiftFactor * (rv1 - rv0 + 1)) return false;
  int top = rv0;
  for (int v = rv0 - 1, gap = 0; v >= 0; --v) {
    if (body(clsAt(ucen, v))) {
      top = v;
      gap = 0;
    } else if (++gap > cfg_.maxBodyGapPx) {
      break;
    }
  }
  const int bottom = out.footFound ? foot - 1 : H - 1;
  const double bodyH = std::max(1.0, (bottom - top + 1) * pa);
  f.relArea = f.area / (bodyH * bodyH);
  f.relWidth = rwSq / bodyH;
  f.relHeight = rhSq / bodyH;

  RobotPercept& p = out.percept;
  p.team = b.cls == ctx.ids.red ? RobotPercept::Team::Red : RobotPercept::Team::Blue;
  p.uMin = std::min(left, ru0);
  p.uMax = std::max(right, ru1);
  p.vMin = top;
  p.vMax = bottom;
  p.ground = GroundPoint{};
  if (out.footFound && ctx.camera) {
    const auto g = ctx.camera->imageToGround(cu, foot);
    if (!g) return false;  // a foot above the horizon is no robot on the field
    p.ground.valid = true;
    p.ground.position = *g;
    const auto g1 = ctx.camera->imageToGround(cu, foot + 1);
    p.ground.sigma = g1 ? (*g1 - *g).norm() : 1.0;
  }
  return true;
}

void RobotDetector::detect(const FrameContext& ctx, Percepts& out, const RobotViewClassifier* views) {
  if (!ctx.image || !ctx.scan)
    throw std::invalid_argument("detectRobots: the frame context has no image or no scanlines");
  out.robots.clear();
  cands_.clear();
  if (!ctx.lut) return;
  const auto* bit = dynamic_cast<const color::BitLut*>(ctx.lut);
  const scan::ScanlineSegmenter& sg = *ctx.scan;
  const int minLen = cfg_.minSeedSamples * sg.config().step;
  boxes_.clear();
  for (int i = 0; i < sg.runCount(); ++i) {
    const scan::Run& r = sg.runs()[i];
    if (r.cls == 0 || (r.cls != ctx.ids.red && r.cls != ctx.ids.robotblue)) continue;
    if (r.end - r.start < minLen) continue;
    boxes_.push_back({r.u, r.start, r.u, r.end - 1, r.cls});
    if (static_cast<int>(boxes_.size()) >= cfg_.maxSeeds) break;
  }
  // Above the field boundary the scanlines are sparse (the markers stand out there, but a narrow one
  // can fall between two): probe rows there too, every seedRowStep rows and seedColStep columns.
  if (ctx.boundary && cfg_.seedRowStep > 0 && cfg_.seedColStep > 0) {
    const ImageView& img = *ctx.image;
    const color::Classifier& lut = *ctx.lut;
    const int W = img.width;
    double top = img.height, bottom = 0;
    for (int u = 0; u <= W; u += W / 8) {
      top = std::min(top, ctx.boundary->limitAt(u));
      bottom = std::max(bottom, ctx.boundary->at(u));
    }
    if (row_.size() < static_cast<std::size_t>(W)) row_.resize(static_cast<std::size_t>(W));
    // The boundary row at each probed column, once per frame.
    bnd_.clear();
    for (int u = 0; u < W; u += cfg_.seedColStep) bnd_.push_back(ctx.boundary->at(u + 0.5));
    const color::ClassMask team = static_cast<color::ClassMask>(bitOf(ctx.ids.red) | bitOf(ctx.ids.robotblue));
    const std::uint64_t teamWord = 0x0101010101010101ull * team;
    const int skipCols = (8 + cfg_.seedColStep - 1) / cfg_.seedColStep;  // the probed columns in [u, u + 8)
    for (int v = std::max(0, static_cast<int>(top)); v < static_cast<int>(bottom) && v < img.height;
         v += cfg_.seedRowStep) {
      // The row fast path: masks with a BitLut (a pixel without a team bit has no team class).
      if (bit)
        bit->classifyRow(img.row(v), W, img.format, row_.data(), color::ClassOutput::Mask);
      else
        lut.classifyRow(img.row(v), W, img.format, row_.data());
      int start = -1;
      scan::ClassIndex cur = 0;
      std::size_t k = 0;  // u / seedColStep
      for (int u = 0; u <= W; u += cfg_.seedColStep, ++k) {
        if (bit && cur == 0) {
          // Outside a run, the probed columns of eight masks without a team bit change nothing.
          for (std::uint64_t w; u + 8 <= W; u += skipCols * cfg_.seedColStep, k += skipCols) {
            std::memcpy(&w, row_.data() + u, 8);
            if (w & teamWord) break;
          }
        }
        scan::ClassIndex c = 0;
        if (u < W) {
          c = row_[static_cast<std::size_t>(u)];
          if (bit) c = (c & team) ? lut.indexOfMask(c) : 0;
          if ((c != ctx.ids.red && c != ctx.ids.robotblue) || !(v < bnd_[k])) c = 0;
        }
        if (c != cur) {
          if (cur != 0 && u - start >= cfg_.minSeedSamples * cfg_.seedColStep)
            boxes_.push_back({static_cast<int>(start), v, u - 1, v, cur});
          cur = c;
          start = u;
        }
      }
    }
  }
  const int margin = std::max(cfg_.joinMargin_px, sg.config().lowerSpacing + 1);
  const double pa = ctx.image->pixelAspect > 0 ? ctx.image->pixelAspect : 1.0;
  auto grownU = [&](const Box& x) {
    return static_cast<int>(cfg_.joinFactor * std::max(x.u1 - x.u0 + 1, static_cast<int>((x.v1 - x.v0 + 1) * pa))) +
           margin;
  };
  auto grownV = [&](const Box& x) {
    return static_cast<int>(cfg_.joinFactor * std::max(static_cast<int>((x.u1 - x.u0 + 1) / pa), x.v1 - x.v0 + 1)) +
           margin;
  };
  // Passes until nothing merges; in a pass each box swallows every later box it touches.
  for (bool merged = true; merged;) {
    merged = false;
    for (std::size_t i = 0; i < boxes_.size(); ++i) {
      for (std::size_t j = i + 1; j < boxes_.size();) {
        Box &a = boxes_[i], &c = boxes_[j];
        const int gu = std::max(grownU(a), grownU(c)), gv = std::max(grownV(a), grownV(c));
        if (a.cls != c.cls || a.u0 - gu > c.u1 || c.u0 - gu > a.u1 || a.v0 - gv > c.v1 || c.v0 - gv > a.v1) {
          ++j;
          continue;
        }
        a.u0 = std::min(a.u0, c.u0);
        a.v0 = std::min(a.v0, c.v0);
        a.u1 = std::max(a.u1, c.u1);
        a.v1 = std::max(a.v1, c.v1);
        boxes_[j] = boxes_.back();
        boxes_.pop_back();
        merged = true;
      }
    }
  }
  std::sort(boxes_.begin(), boxes_.end(), [](const Box& a, const Box& b) {
    return static_cast<long>(a.u1 - a.u0 + 1) * (a.v1 - a.v0 + 1) >
           static_cast<long>(b.u1 - b.u0 + 1) * (b.v1 - b.v0 + 1);
  });
  for (const Box& b : boxes_) {
    if (static_cast<int>(cands_.size()) >= cfg_.maxCandidates) break;
    RobotCandidate c;
    if (!grow(ctx, bit, b, c)) continue;
    // A second seed box inside an accepted robot is the same robot.
    bool dup = false;
    for (const RobotCandidate& o : cands_)
      dup = dup ||
            (o.percept.team == c.percept.team && c.features.cu >= o.percept.uMin && c.features.cu <= o.percept.uMax &&
             c.features.cv >= o.percept.vMin && c.features.cv <= o.percept.vMax);
    if (dup) continue;
    if (views) c.percept.view = views->classify(c.features);
    cands_.push_back(c);
    out.robots.push_back(c.percept);
  }
}

void detectRobots(const FrameContext& ctx, const RobotConfig& cfg, Percepts& out, const RobotViewClassifier* views) {
  RobotDetector d(cfg);
  d.detect(ctx, out, views);
}

}  // namespace naovi::detect
