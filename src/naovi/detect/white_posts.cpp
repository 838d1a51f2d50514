// White goal posts of the modern fields (include/naovi/detect/white_posts.h).
#include "naovi/detect/white_posts.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace naovi::detect {

namespace {
constexpr std::uint8_t kOther = 0, kGreen = 1, kWhite = 2;

int medianOf(std::vector<int>& v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}
}  // namespace

void checkWhitePostConfig(const WhitePostConfig& c) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("WhitePostConfig: " + what); };
  auto positive = [&](double x, const char* name) {
    if (!(x > 0)) bad(std::string(name) + " must be positive, is " + std::to_string(x));
  };
  auto fraction = [&](double x, const char* name) {
    if (!(x >= 0 && x <= 1)) bad(std::string(name) + " must be in [0, 1], is " + std::to_string(x));
  };
  fraction(c.minFieldShare, "minFieldShare");
  fraction(c.boundaryGap, "boundaryGap");
  fraction(c.minDensity, "minDensity");
  fraction(c.minTaper, "minTaper");
  positive(c.fieldChromaRadius, "fieldChromaRadius");
  positive(c.fieldSigmas, "fieldSigmas");
  positive(c.lumaSigmas, "lumaSigmas");
  positive(c.maxWidthRatio, "maxWidthRatio");
  if (!(c.minLumaBand >= 0)) bad("minLumaBand must not be negative");
  if (!(c.minWhiteContrast >= 0)) bad("minWhiteContrast must not be negative");
  if (!(c.whiteSigmas >= 0)) bad("whiteSigmas must not be negative");
  if (!(c.minWhiteChroma >= 0)) bad("minWhiteChroma must not be negative");
  if (!(c.minWidthPerRow >= 0)) bad("minWidthPerRow must not be negative");
  if (!(c.minElongation >= 0) || !(c.minElongationCut >= 0)) bad("minElongation(Cut) must not be negative");
  if (c.minGreenRun < 1) bad("minGreenRun must be at least 1, is " + std::to_string(c.minGreenRun));
  if (c.maxGap < 0 || c.maxGap > 16) bad("maxGap must be in [0, 16], is " + std::to_string(c.maxGap));
  if (c.baseStep < 0) bad("baseStep must not be negative, is " + std::to_string(c.baseStep));
  if (c.minWidth < 1) bad("minWidth must be at least 1, is " + std::to_string(c.minWidth));
  if (c.maxWidth < c.minWidth) bad("maxWidth must be at least minWidth, is " + std::to_string(c.maxWidth));
  if (c.maxPosts < 1) bad("maxPosts must be at least 1, is " + std::to_string(c.maxPosts));
}

WhitePostDetector::WhitePostDetector(const WhitePostConfig& cfg) : cfg_(cfg) { checkWhitePostConfig(cfg_); }

bool WhitePostDetector::classify(const ImageView& img) {
  const int w = img.width, h = img.height;
  // 1. Field colour: the greenish chroma peak of the lower two thirds.
  std::vector<int> hist(64 * 64, 0);
  int samples = 0;
  for (int v = h / 3; v < h; v += 2)
    for (int u = 0; u < w; u += 2) {
      const int y = img.y(u, v);
      if (y < 24 || y > 240) continue;
      ++hist[(img.cb(u, v) >> 2) * 64 + (img.cr(u, v) >> 2)];
      ++samples;
    }
  int best = -1, bestCount = 0;
  for (int bu = 1; bu < 40; ++bu)
    for (int bv = 1; bv < 32; ++bv) {
      int s = 0;
      for (int du = -1; du <= 1; ++du)
        for (int dv = -1; dv <= 1; ++dv) s += hist[(bu + du) * 64 + bv + dv];
      if (s > bestCount) {
        bestCount = s;
        best = bu * 64 + bv;
      }
    }
  if (best < 0 || bestCount < cfg_.minFieldShare * samples) return false;
  const double pu = (best / 64) * 4 + 2, pv = (best % 64) * 4 + 2;
  const double r2 = cfg_.fieldChromaRadius * cfg_.fieldChromaRadius;
  double su = 0, sv = 0, n = 0;
  std::array<int, 256> lumaHist{};
  for (int v = h / 3; v < h; v += 2)
    for (int u = 0; u < w; u += 2) {
      const double du = img.cb(u, v) - pu, dv = img.cr(u, v) - pv;
      if (du * du + dv * dv > r2) continue;
      su += img.cb(u, v);
      sv += img.cr(u, v);
      n += 1;
      ++lumaHist[img.y(u, v)];
    }
  if (n < 1) return false;
  const double mu = su / n, mv = sv / n;
  if (mv > 128 - cfg_.minFieldRedDeficit) return false;  // grey or reddish: not a field
  double ss = 0;
  for (int v = h / 3; v < h; v += 2)
    for (int u = 0; u < w; u += 2) {
      const double du = img.cb(u, v) - pu, dv = img.cr(u, v) - pv;
      if (du * du + dv * dv > r2) continue;
      const double eu = img.cb(u, v) - mu, ev = img.cr(u, v) - mv;
      ss += eu * eu + ev * ev;
    }
  const double chromaSigma = std::sqrt(ss / n);
  auto quantile = [&](const std::array<int, 256>& hst, double q) {
    const double target = q * n;
    double acc = 0;
    for (int i = 0; i < 256; ++i) {
      acc += hst[i];
      if (acc >= target) return i;
    }
    return 255;
  };
  const int medY = quantile(lumaHist, 0.5);
  std::array<int, 256> devHist{};
  for (int i = 0; i < 256; ++i) devHist[std::abs(i - medY)] += lumaHist[i];
  const double lumaSigma = 1.4826 * quantile(devHist, 0.5);
  const double fieldR = std::max(cfg_.fieldChromaRadius, cfg_.fieldSigmas * chromaSigma);
  const double fieldR2 = fieldR * fieldR;
  const double lumaBand = std::max(cfg_.minLumaBand, cfg_.lumaSigmas * lumaSigma);
  const double whiteY = medY + std::max(cfg_.minWhiteContrast, cfg_.whiteSigmas * lumaSigma);
  // White may be at most minWhiteChroma more coloured than the field (white takes the light's cast).
  const double whiteR = std::hypot(mu - 128, mv - 128) + cfg_.minWhiteChroma;
  const double white2 = whiteR * whiteR;
  colours_ = {mu, mv, static_cast<double>(medY), chromaSigma, lumaSigma, whiteY, whiteR};
  cls_.assign(static_cast<std::size_t>(w) * h, kOther);
  for (int v = 0; v < h; ++v) {
    std::uint8_t* out = cls_.data() + static_cast<std::size_t>(v) * w;
    for (int u = 0; u < w; ++u) {
      const int y = img.y(u, v), cb = img.cb(u, v), cr = img.cr(u, v);
      const double du = cb - mu, dv = cr - mv;
      if (du * du + dv * dv <= fieldR2 && std::abs(y - medY) <= lumaBand) {
        out[u] = kGreen;
      } else if (y >= whiteY) {
        const double gu = cb - 128, gv = cr - 128;
        if (gu * gu + gv * gv <= white2) out[u] = kWhite;
      }
    }
  }
  return true;
}

int WhitePostDetector::runWidth(int u, int v, int* left, int* right) const {
  const std::uint8_t* row = cls_.data() + static_cast<std::size_t>(v) * width_;
  if (row[u] != kWhite) {
    // The centre may miss a narrow bar by a pixel.
    if (u > 0 && row[u - 1] == kWhite)
      --u;
    else if (u + 1 < width_ && row[u + 1] == kWhite)
      ++u;
    else
      return 0;
  }
  int l = u, r = u;
  for (int x = u - 1, gap = 0; x >= 0; --x) {
    if (row[x] == kWhite) {
      l = x;
      gap = 0;
    } else if (++gap > cfg_.maxGap) {
      break;
    }
  }
  for (int x = u + 1, gap = 0; x < width_; ++x) {
    if (row[x] == kWhite) {
      r = x;
      gap = 0;
    } else if (++gap > cfg_.maxGap) {
      break;
    }
  }
  if (left) *left = l;
  if (right) *right = r;
  return r - l + 1;
}

const std::vector<WhitePost>& WhitePostDetector::detect(const ImageView& img) {
  if (!img.valid()) throw std::invalid_argument("WhitePostDetector: the image view is not valid");
  posts_.clear();
  candidates_.clear();
  status_ = nullptr;
  width_ = img.width;
  height_ = img.height;
  const int w = width_, h = height_;
  if (!classify(img)) {
    status_ = "no field colour";
    cls_.assign(static_cast<std::size_t>(w) * h, kOther);
    boundary_.assign(w, h);
    return posts_;
  }
  auto at = [&](int u, int v) { return cls_[static_cast<std::size_t>(v) * w + u]; };
  // 2. Boundary per column: from the bottom up, the highest field pixel reached across gaps of other
  // colours of at most boundaryGap rows (lines, balls and robot feet are crossed; walls are not).
  boundary_.assign(w, h);
  const int gapRows = std::max(cfg_.minGreenRun, static_cast<int>(std::lround(cfg_.boundaryGap * h)));
  for (int u = 0; u < w; ++u) {
    int run = 0, gap = 0, top = h;
    for (int v = h - 1; v >= 0; --v) {
      if (at(u, v) == kGreen) {
        if (++run >= cfg_.minGreenRun) top = v;
        gap = 0;
      } else {
        run = 0;
        if (++gap > gapRows && top < h) break;
      }
    }
    boundary_[u] = top;
  }
  // 3. Per column: the tallest white run standing on green.
  base_.assign(w, -1);
  top_.assign(w, -1);
  for (int u = 0; u < w; ++u) {
    int bestH = 0;
    for (int v = h - 2; v >= 0; --v) {
      if (at(u, v) != kWhite || at(u, v + 1) == kWhite) continue;
      // Green right below (after at most maxGap mixed rows): at least 2 of the next 4 rows.
      int k = v + 1, mixed = 0;
      while (k < h && at(u, k) == kOther && mixed < cfg_.maxGap) {
        ++k;
        ++mixed;
      }
      int green = 0;
      for (int j = k; j < std::min(h, k + 4); ++j) green += at(u, j) == kGreen;
      if (green < 2) continue;
      int t = v;
      for (int j = v - 1, gap = 0; j >= 0; --j) {
        if (at(u, j) == kWhite) {
          t = j;
          gap = 0;
        } else if (++gap > cfg_.maxGap) {
          break;
        }
      }
      if (v - t + 1 > bestH) {
        bestH = v - t + 1;
        base_[u] = v;
        top_[u] = t;
      }
      v = t;  // continue above this run
    }
  }
  // 4. Bars of adjacent columns.
  const double scale = w / 640.0;
  const int maxW = std::max(cfg_.minWidth, static_cast<int>(std::lround(cfg_.maxWidth * scale)));
  std::vector<int> bases, tops;
  int u = 0;
  while (u < w) {
    if (base_[u] < 0 || base_[u] - top_[u] + 1 < 2 * cfg_.minWidth) {
      ++u;
      continue;
    }
    int u1 = u, last = u;
    for (int x = u + 1; x < w && x <= last + 2; ++x) {
      if (base_[x] < 0 || base_[x] - top_[x] + 1 < 2 * cfg_.minWidth) continue;
      // A ragged or shaded lower edge moves the base from column to column: the tolerance grows with
      // the runs' height (a post's base is a short arc, its runs are tall).
      const int shorter = std::min(base_[x] - top_[x], base_[last] - top_[last]) + 1;
      const double tol = std::max<double>(cfg_.baseStep, cfg_.baseStepPerHeight * shorter);
      if (std::abs(base_[x] - base_[last]) > tol) break;
      last = x;
      u1 = x;
    }
    WhitePost c;
    c.uLeft = u;
    c.uRight = u1;
    c.width = u1 - u + 1;
    bases.clear();
    tops.clear();
    for (int x = u; x <= u1; ++x)
      if (base_[x] >= 0) {
        bases.push_back(base_[x]);
        tops.push_back(top_[x]);
      }
    const int vb = medianOf(bases);
    c.vTop = medianOf(tops);
    c.topCut = c.vTop <= cfg_.maxGap;
    c.uBase = 0.5 * (u + u1);
    c.vBase = vb;
    // The boundary beside the bar (the bar itself may hide it): the lower of the two sides' minima.
    int left = h, right = h;
    for (int x = std::max(0, u - c.width - 4); x < u; ++x) left = std::min(left, boundary_[x]);
    for (int x = u1 + 1; x <= std::min(w - 1, u1 + c.width + 4); ++x) right = std::min(right, boundary_[x]);
    c.boundary = std::min(vb, std::max(u > 0 ? left : right, u1 < w - 1 ? right : left));
    const int height = vb - c.vTop + 1;
    const double minW = std::max<double>(cfg_.minWidth, cfg_.minWidthPerRow * (vb - c.boundary));
    if (c.width < minW) {
      c.rejected = "narrower than a post at its row";
    } else if (c.width > maxW) {
      c.rejected = "wider than a post can be";
    } else if (height < (c.topCut ? cfg_.minElongationCut : cfg_.minElongation) * c.width) {
      c.rejected = "not tall enough";
    } else {
      // Stands on the field: just above the base, the bar (no wider than maxWidthRatio w) has field
      // colour on both sides (the goal area behind the post, or the field in front of the carpet edge).
      const int uc = static_cast<int>(std::lround(c.uBase));
      const int margin = std::max(2, c.width / 4);
      const int rows = std::max(3, std::min(height - 1, 2 * c.width + 2));
      int onField = 0, wideRows = 0;
      for (int v = vb - 1; v >= std::max(0, vb - rows); --v) {
        int l = 0, r = 0;
        const int rw = runWidth(uc, v, &l, &r);
        if (rw > cfg_.maxWidthRatio * c.width + 2) ++wideRows;
        if (rw == 0 || rw > cfg_.maxWidthRatio * c.width + 2) continue;
        int gl = 0, gr = 0;
        for (int k = 1; k <= margin; ++k) {
          gl += l - k >= 0 && at(l - k, v) == kGreen;
          gr += r + k < w && at(r + k, v) == kGreen;
        }
        onField += 2 * gl >= margin && 2 * gr >= margin;
      }
      // Straightness: the share of 8 rows between base and top where the run is the bar's width.
      int straight = 0;
      for (int i = 1; i <= 8; ++i) {
        const int rw = runWidth(uc, std::max(0, vb - i * (height - 1) / 9));
        straight += rw >= 0.5 * c.width && rw <= cfg_.maxWidthRatio * c.width + 2;
      }
      c.score = 0.5 * onField / rows + 0.5 * straight / 8.0;
      const bool wholeField = c.boundary <= cfg_.maxGap;  // no field edge beside it: all field
      int white = 0, all = 0;
      for (int v = std::max(0, vb - rows); v <= vb; ++v)
        for (int x = u; x <= u1; ++x) {
          white += at(x, v) == kWhite;
          ++all;
        }
      if (2 * wideRows > rows) {
        c.rejected = "inside a wider white area above its base";
      } else if (white < cfg_.minDensity * all) {
        c.rejected = "not solid white above its base";
      } else if (onField < cfg_.minFieldRows) {
        c.rejected = "no field on both sides above its base";
      } else if (!wholeField && !c.topCut && c.vTop >= c.boundary) {
        c.rejected = "does not rise above the field boundary (on the ground)";
      } else if (wholeField) {
        // Only the field around it: a line running away from the camera narrows towards its far end.
        int widths[4];
        for (int i = 0; i < 4; ++i) widths[i] = runWidth(uc, std::max(0, vb - (i + 1) * height / 5));
        const double lower = 0.5 * (widths[0] + widths[1]), upper = 0.5 * (widths[2] + widths[3]);
        if (upper < cfg_.minTaper * lower) c.rejected = "narrows upwards (a line on the ground)";
      }
    }
    candidates_.push_back(c);
    u = u1 + 1;
  }
  for (const WhitePost& c : candidates_)
    if (!c.rejected) posts_.push_back(c);
  std::sort(posts_.begin(), posts_.end(), [](const WhitePost& a, const WhitePost& b) {
    return a.score != b.score ? a.score > b.score : a.width > b.width;
  });
  std::vector<WhitePost> kept;
  for (const WhitePost& p : posts_) {
    bool overlaps = false;
    for (const WhitePost& q : kept) overlaps = overlaps || (p.uLeft <= q.uRight + 2 && p.uRight >= q.uLeft - 2);
    if (!overlaps && static_cast<int>(kept.size()) < cfg_.maxPosts) kept.push_back(p);
  }
  posts_.swap(kept);
  return posts_;
}

}  // namespace naovi::detect
