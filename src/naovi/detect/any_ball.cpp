#include "naovi/detect/any_ball.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "any_ball_patches.h"
#include "naovi/detect/ball.h"

namespace naovi::detect {

namespace {
constexpr double kPi = 3.14159265358979323846;

struct Peak {
  float r;
  int x, y;
};

// The field boundary as the field's outline: per column, the row that best splits the column into
// "not field above, field below" (the row maximising the field pixels minus the other pixels below
// it: a run of field colour on a wall or a green shirt above the field does not win against the
// field under it, nor a robot standing on the field against the field around it); then the lower
// convex hull of these rows over the columns (v down). The field is a convex polygon on the ground,
// and its image (a pinhole projection of the part in front of the camera) is convex too, so its
// upper edge is a convex function of u; whatever stands on the field (robots, the ball, people's
// legs) only ever pushes the observed row down, and the hull spans it. Columns with no field below
// (the split is the image bottom) give no point; outside the first and last point the rows are
// the columns' own.
// score, best and hull are scratch.
void fieldBoundaryHull(const cv::Mat& green, std::vector<int>& split, std::vector<int>& out, std::vector<int>& score,
                       std::vector<int>& best, std::vector<int>& hull) {
  const int W = green.cols, H = green.rows;
  split.assign(static_cast<std::size_t>(W), H);
  score.assign(static_cast<std::size_t>(W), 0);
  best.assign(static_cast<std::size_t>(W), 0);
  for (int r = H - 1; r >= 0; --r) {
    const std::uint8_t* pg = green.ptr<std::uint8_t>(r);
    for (int c = 0; c < W; ++c) {
      score[c] += pg[c] ? 1 : -1;
      if (score[c] > best[c]) {
        best[c] = score[c];
        split[c] = r;
      }
    }
  }
  // Lower hull (monotone chain) of the points (c, split[c]) with split[c] < H.
  hull.clear();
  for (int c = 0; c < W; ++c) {
    if (split[c] >= H) continue;
    while (hull.size() >= 2) {
      const int a = hull[hull.size() - 2], b = hull.back();
      // Keep b when it lies on or above the chord from a to c in the image (a smaller row).
      const long cross =
          static_cast<long>(b - a) * (split[c] - split[a]) - static_cast<long>(split[b] - split[a]) * (c - a);
      if (cross >= 0) break;
      hull.pop_back();
    }
    hull.push_back(c);
  }
  out.assign(split.begin(), split.end());
  for (std::size_t k = 1; k < hull.size(); ++k) {
    const int a = hull[k - 1], b = hull[k];
    for (int c = a; c <= b; ++c)
      out[c] = static_cast<int>(std::floor(split[a] + static_cast<double>(split[b] - split[a]) * (c - a) / (b - a)));
  }
}
// The field colour near each pixel (step 2b): the carpet's chroma varies over the frame (lighting,
// vignetting, the carpet's own wear), so the global field colour needs a radius that spans the whole
// frame's chroma spread, and a ball's white in shade, which has nearly the field's chroma, falls inside
// it. Near any point the carpet's chroma spread is much smaller. Per 32 x 32 cell: the chroma sums of
// its field pixels below the boundary (every second row and column); the local mean is that of the
// 3 x 3 cells around (96 x 96 px: a ball of radius 30 px covers a third of it), then once more over
// the pixels within the local radius of the first mean (trimmed, so that a shaded ball's pixels pull
// it less); the local radius is greenSigmas times
// the pooled within-cell RMS spread, at least `minRadius`. A field pixel whose chroma lies beyond it
// from its neighbourhood's mean is not field. Pixels above the boundary and cells with few field
// pixels around keep the global class. sums and local are scratch.
void refineFieldLocally(const cv::Mat& u, const cv::Mat& v, cv::Mat& green, const std::vector<int>& top, double sigmas,
                        double minRadius, std::vector<std::int64_t>& sums, std::vector<int>& local) {
  constexpr int kCell = 32, kStep = 2;  // the statistics from every second row and column
  const int W = green.cols, H = green.rows, CW = (W + kCell - 1) / kCell, CH = (H + kCell - 1) / kCell;
  const std::size_t NC = static_cast<std::size_t>(CW) * CH;
  // sums: per cell n, U, V, UU, VV (integers: exact, and cheap on the Geode); local: per cell the
  // local mean U, V (rounded) and whether it has enough field pixels around.
  sums.assign(5 * NC, 0);
  local.assign(3 * NC, 0);
  auto accumulate = [&](bool trimmed, int r2) {
    std::fill(sums.begin(), sums.end(), 0);
    for (int r = 0; r < H; r += kStep) {
      const std::uint8_t* pg = green.ptr<std::uint8_t>(r);
      const std::uint8_t* pu = u.ptr<std::uint8_t>(r);
      const std::uint8_t* pv = v.ptr<std::uint8_t>(r);
      const std::size_t row = static_cast<std::size_t>(r / kCell) * CW;
      for (int x0 = 0, cx = 0; x0 < W; x0 += kCell, ++cx) {
        const std::size_t i = row + static_cast<std::size_t>(cx);
        const int* l = &local[3 * i];
        const bool trim = trimmed && l[2];
        std::int64_t n = 0, su = 0, sv = 0, suu = 0, svv = 0;
        for (int c = x0, x1 = std::min(W, x0 + kCell); c < x1; c += kStep) {
          if (!pg[c] || r < top[static_cast<std::size_t>(c)]) continue;
          const int a = pu[c], b = pv[c];
          if (trim) {
            const int du = a - l[0], dv = b - l[1];
            if (du * du + dv * dv > r2) continue;
          }
          ++n;
          su += a;
          sv += b;
          suu += a * a;
          svv += b * b;
        }
        std::int64_t* s = &sums[5 * i];
        s[0] += n;
        s[1] += su;
        s[2] += sv;
        s[3] += suu;
        s[4] += svv;
      }
    }
    for (int cy = 0; cy < CH; ++cy)
      for (int cx = 0; cx < CW; ++cx) {
        std::int64_t n = 0, su = 0, sv = 0;
        for (int y = std::max(0, cy - 1); y <= std::min(CH - 1, cy + 1); ++y)
          for (int x = std::max(0, cx - 1); x <= std::min(CW - 1, cx + 1); ++x) {
            const std::int64_t* s = &sums[5 * (static_cast<std::size_t>(y) * CW + x)];
            n += s[0];
            su += s[1];
            sv += s[2];
          }
        int* l = &local[3 * (static_cast<std::size_t>(cy) * CW + cx)];
        l[2] = n >= kCell * kCell / (4 * kStep * kStep);  // a quarter of a cell's samples among the nine
        l[0] = l[2] ? static_cast<int>((su + n / 2) / n) : 0;
        l[1] = l[2] ? static_cast<int>((sv + n / 2) / n) : 0;
      }
  };
  accumulate(false, 0);
  // Pooled within-cell spread (RMS chroma distance from the cell's own mean).
  double n = 0, ss = 0;
  for (std::size_t i = 0; i < NC; ++i) {
    const std::int64_t* s = &sums[5 * i];
    if (s[0] < 2) continue;
    const double m = static_cast<double>(s[0]);
    n += m;
    ss += static_cast<double>(s[3]) - static_cast<double>(s[1]) * s[1] / m + static_cast<double>(s[4]) -
          static_cast<double>(s[2]) * s[2] / m;
  }
  if (n < 1) return;
  const double radius = std::max(minRadius, sigmas * std::sqrt(std::max(0.0, ss / n)));
  const int r2 = static_cast<int>(std::floor(radius * radius));
  accumulate(true, r2);
  for (int r = 0; r < H; ++r) {
    std::uint8_t* pg = green.ptr<std::uint8_t>(r);
    const std::uint8_t* pu = u.ptr<std::uint8_t>(r);
    const std::uint8_t* pv = v.ptr<std::uint8_t>(r);
    const std::size_t row = static_cast<std::size_t>(r / kCell) * CW;
    for (int x0 = 0, cx = 0; x0 < W; x0 += kCell, ++cx) {
      const int* l = &local[3 * (row + static_cast<std::size_t>(cx))];
      if (!l[2]) continue;
      for (int c = x0, x1 = std::min(W, x0 + kCell); c < x1; ++c) {
        if (!pg[c] || r < top[static_cast<std::size_t>(c)]) continue;
        const int du = pu[c] - l[0], dv = pv[c] - l[1];
        if (du * du + dv * dv > r2) pg[c] = 0;
      }
    }
  }
}
// The share of pixels that are not field colour in the band directly above a region centred at
// (cx, cy) with radius r (working grid): columns cx - r / 2 .. cx + r / 2, rows cy - 2 r .. cy - r - 1,
// clipped to the image (0 when the band lies outside it). Above the field boundary nothing is field
// colour but what has its colour.
double nonFieldShare(const cv::Mat& green, double cx, double cy, double r) {
  const int x0 = std::max(0, static_cast<int>(std::lround(cx - r / 2))),
            x1 = std::min(green.cols - 1, static_cast<int>(std::lround(cx + r / 2)));
  const int y0 = std::max(0, static_cast<int>(std::lround(cy - 2 * r))),
            y1 = std::min(green.rows - 1, static_cast<int>(std::lround(cy - r)) - 1);
  long n = 0, other = 0;
  for (int y = y0; y <= y1; ++y) {
    const std::uint8_t* pg = green.ptr<std::uint8_t>(y);
    for (int x = x0; x <= x1; ++x) {
      ++n;
      other += pg[x] == 0;
    }
  }
  return n ? static_cast<double>(other) / n : 0;
}
}  // namespace

struct AnyBallDetector::Work {
  cv::Mat y, u, v;  // working planes (8U)
  cv::Mat green;    // 255 where field colour
  cv::Mat cand;     // 255 where not field colour on the field
  cv::Mat dist;     // distance transform (with a border of one pixel)
  cv::Mat roi, tmp, labels, stats, centroids;
  cv::Mat openKernel;
  std::vector<int> boundary, envelope, splitScore, splitBest, hull;
  std::vector<Peak> peaks;
  std::vector<std::vector<cv::Point>> contours;
  std::vector<int> hist;
  std::vector<std::int64_t> localSums;
  std::vector<int> localMean, holeArea;
  anyball::PatchScratch patch;
  std::vector<anyball::PatchBall> patchBalls;
};

AnyBallDetector::AnyBallDetector(const AnyBallConfig& cfg) : cfg_(cfg), work_(new Work) {
  if (cfg.maxWidth < 16) throw std::invalid_argument("AnyBallConfig: maxWidth must be >= 16");
  if (cfg.openRadius < 0) throw std::invalid_argument("AnyBallConfig: openRadius must not be negative");
  if (!(cfg.minRadius >= 1)) throw std::invalid_argument("AnyBallConfig: minRadius must be at least 1");
  if (!(cfg.scaleOpen > 0 && cfg.scaleOpen < 1))
    throw std::invalid_argument("AnyBallConfig: scaleOpen must be in (0, 1)");
  if (!(cfg.sizeTolerance >= 1)) throw std::invalid_argument("AnyBallConfig: sizeTolerance must be at least 1");
  if (cfg.maxCandidates < 1 || cfg.maxRegions < 1)
    throw std::invalid_argument("AnyBallConfig: maxCandidates and maxRegions must be at least 1");
  cv::setNumThreads(0);  // Debian's i386 OpenCV thread pool uses SSE (SIGILL on the Geode)
  if (cfg.openRadius > 0)
    work_->openKernel =
        cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * cfg.openRadius + 1, 2 * cfg.openRadius + 1));
}

AnyBallDetector::~AnyBallDetector() { delete work_; }

bool AnyBallDetector::detect(const ImageView& img, const FrameContext* ctx, Percepts& percepts) {
  if (!img.valid()) throw std::invalid_argument("AnyBallDetector: invalid image view");
  candidates_.clear();
  balls_.clear();
  status_ = nullptr;
  Work& w = *work_;
  const double aspect = img.pixelAspect > 0 ? img.pixelAspect : 1.0;
  // Working grid: su x sv input pixels per working pixel, square in the scene.
  const int su = std::max({1, (img.width + cfg_.maxWidth - 1) / cfg_.maxWidth, static_cast<int>(std::lround(aspect))});
  const int sv = std::max(1, static_cast<int>(std::lround(su / aspect)));
  const int W = img.width / su, H = img.height / sv;
  if (W < 8 || H < 8) {
    status_ = "image too small";
    return false;
  }
  w.y.create(H, W, CV_8U);
  w.u.create(H, W, CV_8U);
  w.v.create(H, W, CV_8U);
  for (int r = 0; r < H; ++r) {
    std::uint8_t* py = w.y.ptr<std::uint8_t>(r);
    std::uint8_t* pu = w.u.ptr<std::uint8_t>(r);
    std::uint8_t* pv = w.v.ptr<std::uint8_t>(r);
    // The same samples as img.y / cb / cr, with the row and the byte order resolved once a row.
    const std::uint8_t* src = img.row(r * sv + sv / 2);
    const bool yuyv = img.format == PixelFormat::YUYV;
    const int oy = yuyv ? 0 : 1, ou = yuyv ? 1 : 0, ov = yuyv ? 3 : 2;
    int c = 0;
    if (su == 1)  // every pixel: two at a time, sharing their macropixel's chroma
      for (; c + 1 < W; c += 2) {
        const std::uint8_t* m = src + 2 * c;
        py[c] = m[oy];
        py[c + 1] = m[oy + 2];
        pu[c] = pu[c + 1] = m[ou];
        pv[c] = pv[c + 1] = m[ov];
      }
    for (; c < W; ++c) {
      const int u = c * su + su / 2;
      py[c] = src[2 * u + oy];
      pu[c] = src[4 * (u / 2) + ou];
      pv[c] = src[4 * (u / 2) + ov];
    }
  }
  // 1. Field colour.
  w.green.create(H, W, CV_8U);
  const bool fromLut = ctx && ctx->lut && ctx->ids.green != 0;
  if (fromLut) {
    for (int r = 0; r < H; ++r) {
      std::uint8_t* pg = w.green.ptr<std::uint8_t>(r);
      const std::uint8_t* py = w.y.ptr<std::uint8_t>(r);
      const std::uint8_t* pu = w.u.ptr<std::uint8_t>(r);
      const std::uint8_t* pv = w.v.ptr<std::uint8_t>(r);
      for (int c = 0; c < W; ++c) pg[c] = ctx->lut->classIndex(py[c], pu[c], pv[c]) == ctx->ids.green ? 255 : 0;
    }
  } else {
    std::vector<int>& hist = w.hist;
    hist.assign(64 * 64, 0);
    for (int r = H / 3; r < H; ++r) {
      const std::uint8_t* py = w.y.ptr<std::uint8_t>(r);
      const std::uint8_t* pu = w.u.ptr<std::uint8_t>(r);
      const std::uint8_t* pv = w.v.ptr<std::uint8_t>(r);
      for (int c = 0; c < W; ++c)
        if (py[c] > 24 && py[c] < 235) ++hist[(pu[c] >> 2) * 64 + (pv[c] >> 2)];
    }
    // Peak of the histogram smoothed over 3 x 3 bins, among the bins less red than neutral grey (V
    // below 128: the carpet is green, however the white balance tints it) and not strongly blue (U
    // below 160); it must hold at least 10 % of the counted pixels.
    long total = 0;
    for (int h : hist) total += h;
    int best = -1, bu = 0, bv = 0;
    for (int a = 1; a < 40; ++a)
      for (int b = 1; b < 32; ++b) {
        int s = 0;
        for (int da = -1; da <= 1; ++da)
          for (int db = -1; db <= 1; ++db) s += hist[(a + da) * 64 + b + db];
        if (s > best) {
          best = s;
          bu = a;
          bv = b;
        }
      }
    if (best <= 0 || best < total / 10) {
      status_ = "no field colour (no greenish chroma peak)";
      return false;
    }
    // Refine to a cluster in Y, U, V (calibrated on this frame, robust to the other colours near the
    // field's chroma: the field is a low-saturation colour, and walls, robots and the ball's shading lie
    // near it in chroma): over the pixels of the lower two thirds whose chroma lies within
    // greenChromaRadius of the peak, the mean chroma and its RMS spread, and the median luma and its
    // spread (1.4826 times the median absolute deviation). Field colour: chroma within
    // max(greenChromaRadius, greenSigmas chroma spreads) of the mean, luma within greenSigmas luma
    // spreads of the median (the white of a ball or a line may have the field's chroma under a tinted
    // white balance, never its brightness).
    const int pu0 = bu * 4 + 2, pv0 = bv * 4 + 2;
    const double r0 = cfg_.greenChromaRadius;
    // An integer d2 is <= r0^2 exactly when it is <= r02 (d2 is at most 2 * 255^2).
    const int r02 = static_cast<int>(std::floor(std::min(r0 * r0, 200000.0)));
    // Integer sums (exact): the chroma offsets from the peak are integers.
    std::int64_t su0 = 0, sv0 = 0, scc = 0;
    long n = 0;
    int yh[256] = {0};
    for (int r = H / 3; r < H; ++r) {
      const std::uint8_t* py = w.y.ptr<std::uint8_t>(r);
      const std::uint8_t* pu = w.u.ptr<std::uint8_t>(r);
      const std::uint8_t* pv = w.v.ptr<std::uint8_t>(r);
      for (int c = 0; c < W; ++c) {
        if (py[c] <= 24 || py[c] >= 235) continue;
        const int du = pu[c] - pu0, dv = pv[c] - pv0, d2 = du * du + dv * dv;
        if (d2 > r02) continue;
        ++yh[py[c]];
        su0 += du;
        sv0 += dv;
        scc += d2;
        ++n;
      }
    }
    auto quantile = [](const int* h, long count, double q) {
      long acc = 0;
      for (int i = 0; i < 256; ++i) {
        acc += h[i];
        if (acc >= q * count) return i;
      }
      return 255;
    };
    if (n == 0) {
      status_ = "no field colour (no greenish chroma peak)";
      return false;
    }
    const double mu = static_cast<double>(su0) / n, mv = static_cast<double>(sv0) / n;
    const double cu = pu0 + mu, cv0 = pv0 + mv;
    if (cv0 >= 127) {  // the carpet is green: less red than neutral grey, however the white balance tints it
      status_ = "no field colour (the dominant chroma is not greenish)";
      return false;
    }
    const double sdC = std::sqrt(std::max(0.0, static_cast<double>(scc) / n - mu * mu - mv * mv));
    const int my = quantile(yh, n, 0.5);
    int dh[256] = {0};
    for (int i = 0; i < 256; ++i) dh[std::abs(i - my)] += yh[i];
    const double sdY = std::max(2.0, 1.4826 * quantile(dh, n, 0.5));
    const double radius = std::max(cfg_.greenChromaRadius, cfg_.greenSigmas * sdC);
    const double r2 = radius * radius, ylo = my - cfg_.greenSigmas * sdY, yhi = my + cfg_.greenSigmas * sdY;
    // The same test per pixel as (du^2 + dv^2 <= r2, luma in [ylo, yhi], above 24), tabulated: per U
    // value the interval of V values inside the chroma disc (found with that very expression, so the
    // class is the same), the luma limits rounded inwards to integers.
    int vlo[256], vhi[256];
    for (int a = 0; a < 256; ++a) {
      const double du = a - cu;
      auto inside = [&](int b) {
        const double dv = b - cv0;
        return du * du + dv * dv <= r2;
      };
      int lo = 256, hi = -1;
      if (r2 - du * du >= 0) {
        const double h = std::sqrt(r2 - du * du);
        lo = std::max(0, static_cast<int>(std::ceil(cv0 - h)) - 1);
        hi = std::min(255, static_cast<int>(std::floor(cv0 + h)) + 1);
        while (lo <= hi && !inside(lo)) ++lo;
        while (hi >= lo && !inside(hi)) --hi;
      }
      vlo[a] = lo;
      vhi[a] = hi;
    }
    const int yl = std::max(25, static_cast<int>(std::ceil(ylo))),
              yu = std::min(255, static_cast<int>(std::floor(yhi)));
    for (int r = 0; r < H; ++r) {
      std::uint8_t* pg = w.green.ptr<std::uint8_t>(r);
      const std::uint8_t* py = w.y.ptr<std::uint8_t>(r);
      const std::uint8_t* pu = w.u.ptr<std::uint8_t>(r);
      const std::uint8_t* pv = w.v.ptr<std::uint8_t>(r);
      for (int c = 0; c < W; ++c) {
        const int a = pu[c], b = pv[c], l = py[c];
        pg[c] = l >= yl && l <= yu && b >= vlo[a] && b <= vhi[a] ? 255 : 0;
      }
    }
  }
  // 2. Field boundary per column, then the upper envelope (or the lower convex hull, below).
  w.boundary.assign(static_cast<std::size_t>(W), H);
  long greenCount = 0;
  for (int c = 0; c < W; ++c) {
    int run = 0;
    for (int r = 0; r < H; ++r) {
      if (w.green.at<std::uint8_t>(r, c)) {
        ++greenCount;
        if (++run == cfg_.minGreenRun && w.boundary[c] == H) w.boundary[c] = r - cfg_.minGreenRun + 1;
      } else {
        run = 0;
      }
    }
  }
  if (greenCount < static_cast<long>(W) * H / 20) {
    status_ = "no field (less than 5 % field colour)";
    return false;
  }
  if (cfg_.hullBoundary) {
    fieldBoundaryHull(w.green, w.boundary, w.envelope, w.splitScore, w.splitBest, w.hull);
  } else {
    const int half = std::max(0, cfg_.boundarySmooth / 2);
    w.envelope.assign(static_cast<std::size_t>(W), H);
    for (int c = 0; c < W; ++c) {
      int m = H;
      for (int d = -half; d <= half; ++d) {
        const int k = c + d;
        if (k >= 0 && k < W) m = std::min(m, w.boundary[k]);
      }
      w.envelope[c] = m;
    }
  }
  // 2b. The field colour near each pixel (no LUT: the frame's own calibration).
  if (!fromLut && cfg_.localFieldColour)
    refineFieldLocally(w.u, w.v, w.green, w.envelope, cfg_.greenSigmas, cfg_.localChromaRadius, w.localSums,
                       w.localMean);
  // 3. Not field colour on the field, without single-pixel noise.
  w.cand.create(H, W, CV_8U);
  for (int r = 0; r < H; ++r) {
    std::uint8_t* pc = w.cand.ptr<std::uint8_t>(r);
    const std::uint8_t* pg = w.green.ptr<std::uint8_t>(r);
    for (int c = 0; c < W; ++c) pc[c] = r >= w.envelope[c] && !pg[c] ? 255 : 0;
  }
  if (!w.openKernel.empty()) cv::morphologyEx(w.cand, w.cand, cv::MORPH_OPEN, w.openKernel);
  // Holes: field-coloured regions enclosed by the mask (not touching the image border, at most a
  // quarter of the largest ball's area: a patch of the ball) join it. The modern ball's black patches, and its shading,
  // may take the field's colour class; a ball is one region with its patches.
  // Only the rows from the highest boundary point down are labelled: the rows above it are all field
  // or above the field (not in the mask), so a component reaching the first labelled row joins the
  // image border there, exactly as in the whole frame.
  int top = H;
  for (int e : w.envelope) top = std::min(top, std::max(0, e));
  if (top < H) {
    const int HS = H - top;
    cv::bitwise_not(w.cand.rowRange(top, H), w.tmp);
    // Labels only (no OpenCV statistics: their centroid sums cost more than the labelling); the
    // area per label and whether it touches the border of the labelled rows, counted here.
    const int nh = cv::connectedComponents(w.tmp, w.labels, 4, CV_32S);
    std::vector<int>& area = w.holeArea;
    area.assign(static_cast<std::size_t>(nh), 0);
    for (int r = 0; r < HS; ++r) {
      const int* pl = w.labels.ptr<int>(r);
      for (int c = 0; c < W; ++c) ++area[static_cast<std::size_t>(pl[c])];
    }
    auto border = [&](int r, int c) { area[static_cast<std::size_t>(w.labels.at<int>(r, c))] = -1; };
    for (int c = 0; c < W; ++c) {
      border(0, c);
      border(HS - 1, c);
    }
    for (int r = 0; r < HS; ++r) {
      border(r, 0);
      border(r, W - 1);
    }
    std::vector<std::uint8_t> fill(static_cast<std::size_t>(nh), 0);
    for (int k = 1; k < nh; ++k) fill[k] = area[k] >= 0 && area[k] <= 0.25 * cfg_.maxAreaFraction * W * H;
    for (int r = 0; r < HS; ++r) {
      std::uint8_t* pc = w.cand.ptr<std::uint8_t>(r + top);
      const int* pl = w.labels.ptr<int>(r);
      for (int c = 0; c < W; ++c)
        if (fill[static_cast<std::size_t>(pl[c])]) pc[c] = 255;
    }
  }
  // 4. Discs: local maxima of the distance transform (pixels outside the image count as not field, so
  // that a ball cut by the border keeps its radius).
  cv::copyMakeBorder(w.cand, w.tmp, 1, 1, 1, 1, cv::BORDER_REPLICATE);
  cv::distanceTransform(w.tmp, w.dist, cv::DIST_L2, cv::DIST_MASK_5);
  // Local maxima: at least minRadius and not below any of the 8 neighbours inside the image (a
  // 3 x 3 dilation's test, only where it can matter).
  const cv::Mat dist = w.dist(cv::Rect(1, 1, W, H));
  w.peaks.clear();
  for (int r = 0; r < H; ++r) {
    const float* pd = dist.ptr<float>(r);
    const float* up = r > 0 ? dist.ptr<float>(r - 1) : nullptr;
    const float* dn = r + 1 < H ? dist.ptr<float>(r + 1) : nullptr;
    for (int c = 0; c < W; ++c) {
      const float d = pd[c];
      if (!(d >= cfg_.minRadius)) continue;
      const int c0 = std::max(0, c - 1), c1 = std::min(W - 1, c + 1);
      bool peak = true;
      for (int k = c0; k <= c1 && peak; ++k) peak = pd[k] <= d && (!up || up[k] <= d) && (!dn || dn[k] <= d);
      if (peak) w.peaks.push_back({d, c, r});
    }
  }
  std::stable_sort(w.peaks.begin(), w.peaks.end(), [](const Peak& a, const Peak& b) { return a.r > b.r; });
  const double fieldY = cv::mean(w.y, w.green)[0];
  const geometry::CameraModel* cam = ctx ? ctx->camera : nullptr;
  auto fieldShare = [&](double cx, double cy, double rho, long& inImage, long& greenN) {
    const int n = std::max(16, static_cast<int>(2 * kPi * rho / 2));
    for (int i = 0; i < n; ++i) {
      const double a = 2 * kPi * i / n;
      const int x = static_cast<int>(std::lround(cx + rho * std::cos(a))),
                y = static_cast<int>(std::lround(cy + rho * std::sin(a)));
      if (x < 0 || y < 0 || x >= W || y >= H) continue;
      ++inImage;
      greenN += w.green.at<std::uint8_t>(y, x) != 0;
    }
  };
  // The size for the image point (the region's radius, input grid).
  auto sizeCheck = [&](const AnyBallCandidate& c) -> const char* {
    if (cam) {
      const auto g = cam->imageToPlane(c.u, c.v, cfg_.ballRadius_m);
      if (!g) return "above the horizon";
      const Eigen::Vector3d p(g->x(), g->y(), cfg_.ballRadius_m);
      const double d = (p - cam->cameraToRobot().translation()).norm();
      const double expected = cam->intrinsics().fx * cfg_.ballRadius_m / std::max(d, 1e-3);
      if (c.radius < expected / cfg_.sizeTolerance || c.radius > expected * cfg_.sizeTolerance)
        return "wrong size for its distance";
      return nullptr;
    }
    const int col = std::clamp(static_cast<int>(c.u / su), 0, W - 1);
    const double rows = c.v / sv - w.envelope[static_cast<std::size_t>(col)];
    if (c.radius / su < cfg_.minRadiusPerRow * rows) return "too small for its row";
    return nullptr;
  };
  std::vector<AnyBallCandidate> kept;
  std::vector<Peak> discs;  // examined peaks: a peak inside one of them is not examined
  int examined = 0;
  for (const Peak& pk : w.peaks) {
    bool inside = false;
    for (const Peak& d : discs) {
      const double dx = pk.x - d.x, dy = pk.y - d.y;
      if (dx * dx + dy * dy < static_cast<double>(d.r) * d.r) {
        inside = true;
        break;
      }
    }
    if (inside) continue;
    discs.push_back(pk);
    if (++examined > cfg_.maxCandidates) break;
    AnyBallCandidate c;
    c.discRadius = pk.r;
    c.x0 = c.x1 = pk.x;
    c.y0 = c.y1 = pk.y;
    c.u = (pk.x + 0.5) * su;
    c.v = (pk.y + 0.5) * sv;
    c.radius = pk.r * su;
    long ring = 0, ringGreen = 0;
    fieldShare(pk.x, pk.y, 1.3 * pk.r + 1, ring, ringGreen);
    fieldShare(pk.x, pk.y, 1.7 * pk.r + 2, ring, ringGreen);
    c.fieldAround = ring ? static_cast<double>(ringGreen) / ring : 0;
    if (ring < 16)
      c.rejected = "outside the image";
    else if (c.fieldAround < cfg_.minDiscFieldAround)
      c.rejected = "not surrounded by the field";
    if (!c.rejected && static_cast<int>(kept.size()) >= cfg_.maxRegions) c.rejected = "beyond maxRegions";
    if (c.rejected)
      candidates_.push_back(c);
    else
      kept.push_back(c);  // x0, y0 hold the peak until classified
  }
  // 6a. The modern ball's black patches and the rings around them (any_ball_patches.h), before the
  // regions: a region's own black patches are those whose centre lies on it (step 5).
  w.patchBalls.clear();
  w.patch.patches.clear();
  if (cfg_.darkPatches) {
    anyball::PatchConfig pc;
    pc.maxBallRadius = std::sqrt(cfg_.maxAreaFraction * W * H / kPi);
    anyball::findPatchBalls(w.y, w.green, w.envelope, fieldY, pc, w.patch, w.patchBalls);
  }
  // 5. Each kept disc's region, opened at its own scale.
  std::vector<AnyBallCandidate> classified;
  std::vector<std::uint8_t> ownPatch;  // per region: a black patch's centre lies on it
  classified.reserve(kept.size());
  for (AnyBallCandidate c : kept) {
    const int R = static_cast<int>(std::ceil(3 * c.discRadius)) + 4;
    const int px = c.x0, py = c.y0;
    const cv::Rect box = cv::Rect(px - R, py - R, 2 * R + 1, 2 * R + 1) & cv::Rect(0, 0, W, H);
    // A large candidate is opened on a copy of its window reduced by an integer factor q, so that
    // the kernel radius stays at most 4 (same shapes, a fraction of the cost).
    const double kFull = std::max(1.0, cfg_.scaleOpen * c.discRadius);
    const int q = std::max(1, static_cast<int>(std::ceil(kFull / 4)));
    const int k = std::max(1, static_cast<int>(std::lround(kFull / q)));
    const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * k + 1, 2 * k + 1));
    if (q > 1) {
      cv::resize(w.cand(box), w.tmp, cv::Size((box.width + q - 1) / q, (box.height + q - 1) / q), 0, 0, cv::INTER_AREA);
      cv::threshold(w.tmp, w.roi, 127, 255, cv::THRESH_BINARY);
    } else {
      w.cand(box).copyTo(w.roi);
    }
    // Without the pattern's evidence (the white ball), a region that is round only after the opening
    // (a painted mark with lines attached) is not taken: the raw region under the centre must itself be
    // compact (aspect, inside the window).
    bool rawElongated = false;
    if (!cfg_.darkPatches) {
      const int nr = cv::connectedComponentsWithStats(w.roi, w.labels, w.stats, w.centroids, 8, CV_32S);
      const int lr =
          w.labels.at<int>(std::min(w.roi.rows - 1, (py - box.y) / q), std::min(w.roi.cols - 1, (px - box.x) / q));
      if (lr > 0 && lr < nr) {
        const int rw = w.stats.at<int>(lr, cv::CC_STAT_WIDTH), rh = w.stats.at<int>(lr, cv::CC_STAT_HEIGHT);
        rawElongated = static_cast<double>(std::max(rw, rh)) / std::max(1, std::min(rw, rh)) > cfg_.maxAspect;
      }
    }
    // Opening with the border replicated: a ball cut by the image edge is not eroded from that side.
    cv::morphologyEx(w.roi, w.roi, cv::MORPH_OPEN, kernel, cv::Point(-1, -1), 1, cv::BORDER_REPLICATE);
    const int n = cv::connectedComponentsWithStats(w.roi, w.labels, w.stats, w.centroids, 8, CV_32S);
    const int lab =
        w.labels.at<int>(std::min(w.roi.rows - 1, (py - box.y) / q), std::min(w.roi.cols - 1, (px - box.x) / q));
    if (lab <= 0 || lab >= n) {
      c.rejected = "opened away";
      classified.push_back(c);
      ownPatch.push_back(0);
      continue;
    }
    const int x = w.stats.at<int>(lab, cv::CC_STAT_LEFT), y = w.stats.at<int>(lab, cv::CC_STAT_TOP);
    const int bwq = w.stats.at<int>(lab, cv::CC_STAT_WIDTH), bhq = w.stats.at<int>(lab, cv::CC_STAT_HEIGHT);
    const int bw = std::min(bwq * q, box.width - x * q), bh = std::min(bhq * q, box.height - y * q);
    c.x0 = box.x + x * q;
    c.y0 = box.y + y * q;
    c.x1 = c.x0 + bw - 1;
    c.y1 = c.y0 + bh - 1;
    c.area = static_cast<double>(w.stats.at<int>(lab, cv::CC_STAT_AREA)) * q * q;
    // Cut: by the image border, or by the window (the region goes on: not a ball on its own).
    c.cut = c.x0 == 0 || c.y0 == 0 || c.x1 == W - 1 || c.y1 == H - 1;
    const bool window = (x == 0 && box.x > 0) || (y == 0 && box.y > 0) || (x + bwq == w.roi.cols && box.br().x < W) ||
                        (y + bhq == w.roi.rows && box.br().y < H);
    c.aspect = static_cast<double>(std::max(bwq, bhq)) / std::max(1, std::min(bwq, bhq));
    c.density = w.stats.at<int>(lab, cv::CC_STAT_AREA) / (static_cast<double>(bwq) * bhq);
    cv::compare(w.labels(cv::Rect(x, y, bwq, bhq)), lab, w.tmp, cv::CMP_EQ);
    w.contours.clear();
    cv::findContours(w.tmp, w.contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    double perim = 0;
    for (const auto& ct : w.contours) perim = std::max(perim, cv::arcLength(ct, true));
    const double areaQ = w.stats.at<int>(lab, cv::CC_STAT_AREA);
    c.circularity = perim > 0 ? std::min(1.5, 4 * kPi * areaQ / (perim * perim)) : 0;
    // The pattern: luma inside the region against its bright level (90th percentile).
    int lh[256] = {0};
    long in = 0;
    for (int r = c.y0; r <= c.y1; ++r)
      for (int x2 = c.x0; x2 <= c.x1; ++x2)
        if (w.labels.at<int>((r - box.y) / q, (x2 - box.x) / q) == lab) {
          ++lh[w.y.at<std::uint8_t>(r, x2)];
          ++in;
        }
    int bright90 = 255;
    for (long acc = 0, i = 255; i >= 0; --i) {
      acc += lh[i];
      if (acc * 10 >= in) {
        bright90 = static_cast<int>(i);
        break;
      }
    }
    long dark = 0, bright = 0;
    for (int i = 0; i < 256; ++i) {
      if (i < cfg_.darkLevel * bright90) dark += lh[i];
      if (i > cfg_.brightLevel * bright90) bright += lh[i];
    }
    c.dark = in ? static_cast<double>(dark) / in : 0;
    c.bright = in ? static_cast<double>(bright) / in : 0;
    // Centre and radius in the input grid.
    if (c.cut) {
      // The visible part of a cut ball: the longer box side is (close to) the diameter.
      const double rad = std::max(bw, bh) / 2.0;
      double cx = c.x0 + bw / 2.0, cy = c.y0 + bh / 2.0;
      if (c.y0 == 0 && bh < bw) cy = c.y1 + 1 - rad;
      if (c.y1 == H - 1 && bh < bw) cy = c.y0 + rad;
      if (c.x0 == 0 && bw < bh) cx = c.x1 + 1 - rad;
      if (c.x1 == W - 1 && bw < bh) cx = c.x0 + rad;
      c.u = cx * su;
      c.v = cy * sv;
      c.radius = rad * su;
    } else {
      c.u = (box.x + (w.centroids.at<double>(lab, 0) + 0.5) * q) * su;
      c.v = (box.y + (w.centroids.at<double>(lab, 1) + 0.5) * q) * sv;
      c.radius = std::sqrt(c.area / kPi) * su;
    }
    // The field around the region: the rings at 1.3 and 1.7 times its equivalent radius.
    {
      const double re = std::sqrt(c.area / kPi);
      const double cx = box.x + (w.centroids.at<double>(lab, 0) + 0.5) * q - 0.5,
                   cy = box.y + (w.centroids.at<double>(lab, 1) + 0.5) * q - 0.5;
      long ring = 0, ringGreen = 0;
      fieldShare(cx, cy, 1.3 * re + 1, ring, ringGreen);
      fieldShare(cx, cy, 1.7 * re + 2, ring, ringGreen);
      c.fieldAround = ring ? static_cast<double>(ringGreen) / ring : 0;
    }
    // Its own black patches: a patch whose centre lies on the region (not one of a ball beside it);
    // and its dark blobs before their band test (a patch's core under motion blur), at most half
    // the region's radius (a pentagon's is 0.3 of the ball's; blur widens it).
    auto onRegion = [&](double px2, double py2) {
      const int lx = static_cast<int>(px2 + 0.5) - box.x, ly = static_cast<int>(py2 + 0.5) - box.y;
      if (lx < 0 || ly < 0 || lx >= box.width || ly >= box.height) return false;
      return w.labels.at<int>(std::min(w.roi.rows - 1, ly / q), std::min(w.roi.cols - 1, lx / q)) == lab;
    };
    bool own = false;
    for (const cv::Point2d& pt : w.patch.patches) own = own || onRegion(pt.x, pt.y);
    int blobs = 0;
    const double maxBlob = 0.5 * std::sqrt(c.area / kPi);
    for (const cv::Point3d& b : w.patch.blobs)
      blobs += b.z <= maxBlob && b.x + 0.5 >= c.x0 && b.x - 0.5 <= c.x1 && b.y + 0.5 >= c.y0 && b.y - 0.5 <= c.y1 &&
               onRegion(b.x, b.y);
    // The pattern: a dark share within its bounds, or (blurred) at least two dark blobs; with the
    // ball's white in either case.
    const bool white = c.bright >= cfg_.minBrightShare && bright90 > fieldY && c.dark <= cfg_.maxDarkShare;
    const bool pattern =
        white && (c.dark >= cfg_.minDarkShare || (cfg_.minBlurredPatches > 0 && blobs >= cfg_.minBlurredPatches));
    if (window)
      c.rejected = "part of a larger region";
    else if (c.fieldAround < cfg_.minFieldAround)
      c.rejected = "not surrounded by the field";
    else if (c.area < cfg_.minArea)
      c.rejected = "too small";
    else if (c.area > cfg_.maxAreaFraction * W * H)
      c.rejected = "too large";
    else if (!c.cut && c.aspect > cfg_.maxAspect)
      c.rejected = "elongated";
    else if (!c.cut && rawElongated)
      c.rejected = "elongated before the opening (no pattern evidence)";
    else if (c.circularity < (c.cut ? 0.5 * cfg_.minCircularity : cfg_.minCircularity))
      c.rejected = "not round";
    else if (c.density < cfg_.minDensity)
      c.rejected = "not dense";
    else if (const char* why = sizeCheck(c))
      c.rejected = why;
    else if (cfg_.darkPatches && !pattern)
      c.rejected = "no black-and-white pattern";
    if (!c.rejected)  // a cut ball's aspect is that of its visible part
      c.score = std::min(1.0, c.circularity) * std::min(1.0, c.density / 0.785) * c.fieldAround /
                (c.cut ? 1.0 : std::max(1.0, c.aspect));
    classified.push_back(c);
    ownPatch.push_back(own);
  }
  // 6. The modern ball's black patches and the ring around them (any_ball_patches.h): balls the
  // regions cannot isolate. Scored below the regions (half), so that they add balls rather than
  // replace them.
  if (cfg_.darkPatches) {
    for (const anyball::PatchBall& b : w.patchBalls) {
      AnyBallCandidate c;
      c.u = (b.x + 0.5) * su;
      c.v = (b.y + 0.5) * sv;
      c.radius = b.r * su;
      c.discRadius = b.r;
      c.x0 = static_cast<int>(b.x - b.r);
      c.y0 = static_cast<int>(b.y - b.r);
      c.x1 = static_cast<int>(b.x + b.r);
      c.y1 = static_cast<int>(b.y + b.r);
      c.area = kPi * b.r * b.r;
      c.aspect = 1;
      c.circularity = b.r > 0 ? 1 - b.rms / b.r : 0;
      c.density = 1 - b.fieldInside;
      c.fieldAround = static_cast<double>(b.points) / std::max(1, b.rays);
      c.dark = b.dark;
      c.bright = b.bright;
      c.rejected = b.rejected;
      if (!c.rejected) c.rejected = sizeCheck(c);
      if (!c.rejected) c.score = 0.5 * c.circularity * c.fieldAround;
      classified.push_back(c);
    }
  }
  // Two independent pieces of evidence for one ball: a region confirmed by a ring around black
  // patches (centres within half the radius, radii within a factor 1.5) adds the ring's score.
  if (cfg_.darkPatches) {
    const std::size_t nRegions = classified.size() - w.patchBalls.size();
    for (std::size_t i = 0; i < nRegions; ++i) {
      AnyBallCandidate& c = classified[i];
      if (c.rejected) continue;
      // A region without a black patch of its own (a dark blob ringed by white, step 6) scores half:
      // its dark share may be grey shading, the creases of a robot's foot.
      const bool patch = ownPatch[i] != 0;
      if (!patch) c.score *= 0.5;
      // A region without a black patch that hangs under a structure that is not field (the band
      // directly above it, its middle half wide and from one to two radii above its centre, mostly not
      // field colour): a robot's foot under its leg. A ball lies on the ground, and what is directly
      // above it in the image is what lies behind it; a Nao's shin is about as wide as its foot, so it
      // fills that band above the foot. A ball just in front of a robot's leg has the leg there too,
      // but is kept when it shows one black patch of its own.
      if (!patch && cfg_.maxStructureAbove < 1 &&
          nonFieldShare(w.green, c.u / su, c.v / sv, c.radius / su) > cfg_.maxStructureAbove) {
        c.rejected = "under a structure that is not field (a robot's foot?)";
        c.score = 0;
        continue;
      }
      double extra = 0;
      for (std::size_t j = nRegions; j < classified.size(); ++j) {
        const AnyBallCandidate& p = classified[j];
        if (p.rejected || std::hypot(p.u - c.u, (p.v - c.v) * aspect) > 0.5 * c.radius || p.radius > 1.5 * c.radius ||
            c.radius > 1.5 * p.radius)
          continue;
        extra = std::max(extra, p.score);
      }
      c.score += extra;
    }
  }
  // Accepted regions, best first, none overlapping a better one.
  std::vector<const AnyBallCandidate*> acc;
  for (const AnyBallCandidate& c : classified)
    if (!c.rejected) acc.push_back(&c);
  std::stable_sort(acc.begin(), acc.end(),
                   [](const AnyBallCandidate* a, const AnyBallCandidate* b) { return a->score > b->score; });
  for (const AnyBallCandidate* c : acc) {
    bool overlaps = false;
    for (const BallPercept& b : balls_)
      overlaps = overlaps || std::hypot(b.u - c->u, (b.v - c->v) * aspect) < b.radius + c->radius;
    if (overlaps) continue;
    BallPercept p;
    p.u = c->u;
    p.v = c->v;
    p.radius = c->radius;
    p.cutByEdge = c->cut;
    p.confidence = std::clamp(c->score, 0.0, 1.0);
    p.source = BallPercept::Source::AnyColour;
    p.ground = ballGround(cam, c->u, c->v, cfg_.ballRadius_m);
    balls_.push_back(p);
  }
  candidates_.insert(candidates_.end(), classified.begin(), classified.end());
  if (balls_.empty()) return false;
  percepts.ball = balls_.front();
  return true;
}

}  // namespace naovi::detect
