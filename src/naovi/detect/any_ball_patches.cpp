#include "any_ball_patches.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "naovi/detect/ball.h"

namespace naovi::detect::anyball {

namespace {
constexpr double kPi = 3.14159265358979323846;

struct Patch {
  double x, y, p;  // centroid, equivalent radius
  int area;
  bool used;
};

// The ball detector's algebraic circle fit (naovi/detect/ball.h) on a point list.
bool fitCircle(const std::vector<cv::Point2d>& pts, std::vector<double>& xs, std::vector<double>& ys, double& cx,
               double& cy, double& r) {
  xs.clear();
  ys.clear();
  for (const auto& p : pts) {
    xs.push_back(p.x);
    ys.push_back(p.y);
  }
  return naovi::detect::fitCircle(xs.data(), ys.data(), nullptr, static_cast<int>(pts.size()), cx, cy, r);
}
}  // namespace

void findPatchBalls(const cv::Mat& y, const cv::Mat& green, const std::vector<int>& envelope, double fieldY,
                    const PatchConfig& cfg, PatchScratch& s, std::vector<PatchBall>& out) {
  const int W = y.cols, H = y.rows;
  // The field's luma per cell of 32 x 32 pixels (vignetting and shade change it over the image):
  // the mean over the cell's field pixels, the frame's mean where a cell has few of them.
  constexpr int kCell = 32;
  const int CW = (W + kCell - 1) / kCell, CH = (H + kCell - 1) / kCell;
  s.cellY.assign(static_cast<std::size_t>(CW) * CH, 0);
  s.cellN.assign(static_cast<std::size_t>(CW) * CH, 0);
  for (int r = 0; r < H; ++r) {
    const std::uint8_t* py = y.ptr<std::uint8_t>(r);
    const std::uint8_t* pg = green.ptr<std::uint8_t>(r);
    const std::size_t row = static_cast<std::size_t>(r / kCell) * CW;
    for (int x0 = 0, cx = 0; x0 < W; x0 += kCell, ++cx) {
      int sum = 0, cnt = 0;  // integers: exact
      for (int c = x0, x1 = std::min(W, x0 + kCell); c < x1; ++c)
        if (pg[c]) {
          sum += py[c];
          ++cnt;
        }
      s.cellY[row + static_cast<std::size_t>(cx)] += sum;
      s.cellN[row + static_cast<std::size_t>(cx)] += cnt;
    }
  }
  for (std::size_t i = 0; i < s.cellY.size(); ++i)
    s.cellY[i] = s.cellN[i] >= kCell * kCell / 8 ? s.cellY[i] / s.cellN[i] : fieldY;
  auto fieldAt = [&](int c, int r) { return s.cellY[static_cast<std::size_t>(r / kCell) * CW + c / kCell]; };
  // Field: the field's colour and within `fieldLuma` of the local field luma (the ball's white may
  // fall into the colour class when the ball is in shade, never into the local field luma).
  auto isField = [&](int c, int r) {
    return green.at<std::uint8_t>(r, c) &&
           std::abs(y.at<std::uint8_t>(r, c) - fieldAt(c, r)) <= cfg.fieldLuma * fieldAt(c, r);
  };
  auto brightT = [&](int c, int r) { return std::min(cfg.brightOfField * fieldAt(c, r), 0.5 * (fieldAt(c, r) + 255)); };
  // Dark: luma below darkOfField times the cell's field luma, i.e. (for integer luma) below its
  // ceiling, one integer threshold per cell.
  s.darkT.resize(s.cellY.size());
  for (std::size_t i = 0; i < s.cellY.size(); ++i)
    s.darkT[i] = static_cast<int>(std::ceil(cfg.darkOfField * s.cellY[i]));
  s.dark.create(H, W, CV_8U);
  for (int r = 0; r < H; ++r) {
    const std::uint8_t* py = y.ptr<std::uint8_t>(r);
    std::uint8_t* pd = s.dark.ptr<std::uint8_t>(r);
    const std::size_t row = static_cast<std::size_t>(r / kCell) * CW;
    for (int x0 = 0, cx = 0; x0 < W; x0 += kCell, ++cx) {
      const int t = s.darkT[row + static_cast<std::size_t>(cx)];
      for (int c = x0, x1 = std::min(W, x0 + kCell); c < x1; ++c)
        pd[c] = r >= envelope[static_cast<std::size_t>(c)] && py[c] < t ? 255 : 0;
    }
  }
  // Labels only, then the statistics of the (sparse) dark components counted here, in OpenCV's
  // layout (area, box, centroid from integer sums: the same values, a fraction of the cost).
  const int n = cv::connectedComponents(s.dark, s.labels, 8, CV_32S);
  s.stats.create(n, cv::CC_STAT_MAX, CV_32S);
  s.centroids.create(n, 2, CV_64F);
  s.sums.assign(2 * static_cast<std::size_t>(n), 0);
  for (int k = 0; k < n; ++k) {
    int* st = s.stats.ptr<int>(k);
    st[cv::CC_STAT_LEFT] = W;
    st[cv::CC_STAT_TOP] = H;
    st[cv::CC_STAT_WIDTH] = -1;  // the right and bottom edges until the end
    st[cv::CC_STAT_HEIGHT] = -1;
    st[cv::CC_STAT_AREA] = 0;
  }
  for (int r = 0; r < H; ++r) {
    const int* pl = s.labels.ptr<int>(r);
    for (int c = 0; c < W; ++c) {
      const int k = pl[c];
      if (k == 0) continue;
      int* st = s.stats.ptr<int>(k);
      st[cv::CC_STAT_LEFT] = std::min(st[cv::CC_STAT_LEFT], c);
      st[cv::CC_STAT_TOP] = std::min(st[cv::CC_STAT_TOP], r);
      st[cv::CC_STAT_WIDTH] = std::max(st[cv::CC_STAT_WIDTH], c);
      st[cv::CC_STAT_HEIGHT] = std::max(st[cv::CC_STAT_HEIGHT], r);
      ++st[cv::CC_STAT_AREA];
      s.sums[2 * static_cast<std::size_t>(k)] += c;
      s.sums[2 * static_cast<std::size_t>(k) + 1] += r;
    }
  }
  for (int k = 1; k < n; ++k) {
    int* st = s.stats.ptr<int>(k);
    st[cv::CC_STAT_WIDTH] -= st[cv::CC_STAT_LEFT] - 1;
    st[cv::CC_STAT_HEIGHT] -= st[cv::CC_STAT_TOP] - 1;
    const double a = std::max(1, st[cv::CC_STAT_AREA]);
    s.centroids.at<double>(k, 0) = static_cast<double>(s.sums[2 * static_cast<std::size_t>(k)]) / a;
    s.centroids.at<double>(k, 1) = static_cast<double>(s.sums[2 * static_cast<std::size_t>(k) + 1]) / a;
  }
  const double maxP = cfg.patchOfBall * cfg.maxBallRadius;
  std::vector<Patch> patches;
  s.blobs.clear();
  for (int k = 1; k < n; ++k) {
    const int area = s.stats.at<int>(k, cv::CC_STAT_AREA);
    const int bx = s.stats.at<int>(k, cv::CC_STAT_LEFT), by = s.stats.at<int>(k, cv::CC_STAT_TOP);
    const int bw = s.stats.at<int>(k, cv::CC_STAT_WIDTH), bh = s.stats.at<int>(k, cv::CC_STAT_HEIGHT);
    if (area < 3 || area > kPi * maxP * maxP) continue;
    if (std::max(bw, bh) > 3 * std::min(bw, bh) || area < 0.4 * bw * bh) continue;  // a patch is compact
    const double p = std::sqrt(area / kPi);
    s.blobs.emplace_back(s.centroids.at<double>(k, 0), s.centroids.at<double>(k, 1), p);
    // The band around the patch: mostly the ball's white, hardly any field.
    // (beyond a gap of a third of the patch's radius: the blurred edge between black and white)
    const int gap = std::max(1, static_cast<int>(std::lround(0.3 * p)));
    const int g = gap + std::max(2, static_cast<int>(std::lround(0.6 * p)));
    const int x0 = std::max(0, bx - g), y0 = std::max(0, by - g), x1 = std::min(W - 1, bx + bw - 1 + g),
              y1 = std::min(H - 1, by + bh - 1 + g);
    long band = 0, bright = 0, field = 0;
    for (int r = y0; r <= y1; ++r) {
      const int* pl = s.labels.ptr<int>(r);
      const std::uint8_t* py = y.ptr<std::uint8_t>(r);
      const std::uint8_t* pg = green.ptr<std::uint8_t>(r);
      for (int c = x0; c <= x1; ++c) {
        if (pl[c] == k) continue;
        // Within g of the patch's box (Chebyshev, cheap): the band.
        const int dx = c < bx ? bx - c : (c >= bx + bw ? c - (bx + bw - 1) : 0);
        const int dy = r < by ? by - r : (r >= by + bh ? r - (by + bh - 1) : 0);
        if (std::max(dx, dy) > g || std::max(dx, dy) <= gap) continue;
        ++band;
        bright += py[c] > brightT(c, r);
        field += pg[c] && std::abs(py[c] - fieldAt(c, r)) <= cfg.fieldLuma * fieldAt(c, r);
      }
    }
    if (band == 0 || bright < 0.4 * band || field > 0.25 * band) continue;
    patches.push_back({s.centroids.at<double>(k, 0), s.centroids.at<double>(k, 1), p, area, false});
  }
  s.patches.clear();
  for (const Patch& q : patches) s.patches.emplace_back(q.x, q.y);
  std::stable_sort(patches.begin(), patches.end(), [](const Patch& a, const Patch& b) { return a.area > b.area; });
  int seeds = 0;
  std::vector<cv::Point2d> pts;
  std::vector<double> xs, ys;
  std::vector<double> angles;
  std::vector<std::size_t> inside;  // patches inside the fitted ring
  for (Patch& seed : patches) {
    if (seed.used) continue;
    if (++seeds > cfg.maxSeeds) break;
    const double R0 = seed.p / cfg.patchOfBall;
    PatchBall b;
    double sx = 0, sy = 0, sw = 0;
    for (Patch& q : patches) {
      if (q.used || std::hypot(q.x - seed.x, q.y - seed.y) > R0) continue;
      q.used = true;
      ++b.patches;
      sx += q.area * q.x;
      sy += q.area * q.y;
      sw += q.area;
    }
    const double cx0 = sx / sw, cy0 = sy / sw;
    // The ring test: rays to the field.
    pts.clear();
    angles.clear();
    b.rays = cfg.rays;
    const double tMax = 3 * R0 + 2;
    for (int i = 0; i < cfg.rays; ++i) {
      const double a = 2 * kPi * i / cfg.rays, dx = std::cos(a), dy = std::sin(a);
      int run = 0;
      for (double t = 1; t <= tMax; t += 1) {
        const int xx = static_cast<int>(std::lround(cx0 + t * dx)), yy = static_cast<int>(std::lround(cy0 + t * dy));
        if (xx < 0 || yy < 0 || xx >= W || yy >= H) break;
        if (isField(xx, yy)) {
          if (++run == 2) {
            pts.emplace_back(cx0 + (t - 1.5) * dx, cy0 + (t - 1.5) * dy);
            angles.push_back(a);
            break;
          }
        } else {
          run = 0;
        }
      }
    }
    double cx = 0, cy = 0, r = 0;
    bool ok = fitCircle(pts, xs, ys, cx, cy, r);
    const std::size_t found = pts.size();
    while (ok && static_cast<int>(pts.size()) * 3 >= cfg.rays && (found - pts.size()) * 4 < found) {
      std::size_t worst = 0;
      double wd = -1;
      for (std::size_t j = 0; j < pts.size(); ++j) {
        const double d = std::abs(std::hypot(pts[j].x - cx, pts[j].y - cy) - r);
        if (d > wd) {
          wd = d;
          worst = j;
        }
      }
      if (wd <= std::max(1.5, 0.12 * r)) break;
      pts.erase(pts.begin() + static_cast<std::ptrdiff_t>(worst));
      angles.erase(angles.begin() + static_cast<std::ptrdiff_t>(worst));
      ok = fitCircle(pts, xs, ys, cx, cy, r);
    }
    b.points = static_cast<int>(pts.size());
    b.x = ok ? cx : cx0;
    b.y = ok ? cy : cy0;
    b.r = ok ? r : R0;
    // The ball's patches: those inside the fitted ring (adjacent pentagons of a truncated icosahedron
    // are 63 degrees apart on the sphere, up to about 0.9 of the ball's radius apart in the image,
    // while R0 from a blurred or foreshortened patch underestimates the radius; the first group within
    // R0 only seeds the ring).
    inside.clear();
    if (ok)
      for (std::size_t j = 0; j < patches.size(); ++j)
        if (std::hypot(patches[j].x - cx, patches[j].y - cy) < r) inside.push_back(j);
    b.patches = std::max(b.patches, static_cast<int>(inside.size()));
    if (b.patches < cfg.minPatches) {
      b.rejected = "patches: a single dark patch (a robot's joint?)";
      out.push_back(b);
      continue;
    }
    if (!ok || b.points * 3 < cfg.rays) {
      b.rejected = "patches: too few ring points";
      out.push_back(b);
      continue;
    }
    double ss = 0;
    for (const auto& p : pts) {
      const double d = std::hypot(p.x - cx, p.y - cy) - r;
      ss += d * d;
    }
    b.rms = std::sqrt(ss / pts.size());
    std::sort(angles.begin(), angles.end());
    double gap = 2 * kPi - (angles.back() - angles.front());
    for (std::size_t j = 1; j < angles.size(); ++j) gap = std::max(gap, angles[j] - angles[j - 1]);
    if (gap > kPi) {
      b.rejected = "patches: ring points on less than half a turn";
    } else if (b.rms > std::max(1.0, 0.08 * r)) {
      b.rejected = "patches: ring not round";
    } else if (r < 0.4 * R0 || r > 3 * R0) {
      b.rejected = "patches: ring radius does not fit the patch size";
    } else {
      // Inside the disc.
      long in = 0, field = 0, dark = 0, bright = 0;
      const int r0 = std::max(0, static_cast<int>(cy - r)), r1 = std::min(H - 1, static_cast<int>(cy + r));
      for (int yy = r0; yy <= r1; ++yy) {
        const double h = std::sqrt(std::max(0.0, r * r - (yy - cy) * (yy - cy)));
        const int c0 = std::max(0, static_cast<int>(std::ceil(cx - h))), c1 = std::min(W - 1, static_cast<int>(cx + h));
        const std::uint8_t* py = y.ptr<std::uint8_t>(yy);
        const std::uint8_t* pg = green.ptr<std::uint8_t>(yy);
        for (int c = c0; c <= c1; ++c) {
          ++in;
          field += pg[c] && std::abs(py[c] - fieldAt(c, yy)) <= cfg.fieldLuma * fieldAt(c, yy);
          dark += py[c] < cfg.darkOfField * fieldAt(c, yy);
          bright += py[c] > brightT(c, yy);
        }
      }
      b.fieldInside = in ? static_cast<double>(field) / in : 1;
      b.dark = in ? static_cast<double>(dark) / in : 0;
      b.bright = in ? static_cast<double>(bright) / in : 0;
      if (b.fieldInside > 0.25)
        b.rejected = "patches: field colour inside the ring";
      else if (b.dark < 0.04 || b.dark > 0.6 || b.bright < 0.2)
        b.rejected = "patches: no black-and-white pattern in the ring";
    }
    if (!b.rejected)  // an accepted ball's patches seed no other ring
      for (std::size_t j : inside) patches[j].used = true;
    out.push_back(b);
  }
}

}  // namespace naovi::detect::anyball
