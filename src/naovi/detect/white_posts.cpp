// White goal posts of the modern fields, found by their edges (include/naovi/detect/white_posts.h).
#include "naovi/detect/white_posts.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace naovi::detect {

namespace {
constexpr std::uint8_t kField = 1, kEdge = 2, kWeak = 4;
constexpr int kMaxSobel = 1020;  // |3 x 3 Sobel| of 8-bit luma

// Nearest integer (halves up), without the library call of std::lround in the per-row loops.
inline int roundi(double x) { return static_cast<int>(std::floor(x + 0.5)); }

// The smallest value whose cumulative count reaches q of the total.
int quantile(const std::vector<int>& hist, double q, double total) {
  double acc = 0;
  for (std::size_t i = 0; i < hist.size(); ++i) {
    acc += hist[i];
    if (acc >= q * total) return static_cast<int>(i);
  }
  return static_cast<int>(hist.size()) - 1;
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
  if (!(c.minFieldGreySpreads >= 0)) bad("minFieldGreySpreads must not be negative");
  fraction(c.boundaryGap, "boundaryGap");
  fraction(c.maxInteriorEdges, "maxInteriorEdges");
  fraction(c.maxWidthChange, "maxWidthChange");
  positive(c.fieldChromaRadius, "fieldChromaRadius");
  positive(c.fieldSigmas, "fieldSigmas");
  positive(c.lumaSigmas, "lumaSigmas");
  fraction(c.minFieldSaturation, "minFieldSaturation");
  if (!(c.fieldHueTolerance >= 0 && c.fieldHueTolerance <= 90)) bad("fieldHueTolerance must be in [0, 90] degrees");
  positive(c.maxEdgeDeviation, "maxEdgeDeviation");
  positive(c.minEdgeContrast, "minEdgeContrast");
  if (!(c.maxSlope >= 0 && c.maxSlope <= 1))
    bad("maxSlope must be in [0, 1] px per row, is " + std::to_string(c.maxSlope));
  if (!(c.minLumaBand >= 0)) bad("minLumaBand must not be negative");
  if (!(c.edgeNoiseSigmas >= 0)) bad("edgeNoiseSigmas must not be negative");
  if (!(c.minWidthPerRow >= 0)) bad("minWidthPerRow must not be negative");
  if (!(c.minGreyerSpreads >= 0)) bad("minGreyerSpreads must not be negative");
  if (!(c.minElongation >= 0) || !(c.minElongationCut >= 0)) bad("minElongation(Cut) must not be negative");
  if (c.minGreenRun < 1) bad("minGreenRun must be at least 1, is " + std::to_string(c.minGreenRun));
  if (c.maxGap < 0 || c.maxGap > 16) bad("maxGap must be in [0, 16], is " + std::to_string(c.maxGap));
  if (c.minWidth < 1) bad("minWidth must be at least 1, is " + std::to_string(c.minWidth));
  if (c.maxWidth < c.minWidth) bad("maxWidth must be at least minWidth, is " + std::to_string(c.maxWidth));
  if (c.maxPosts < 1) bad("maxPosts must be at least 1, is " + std::to_string(c.maxPosts));
}

WhitePostDetector::WhitePostDetector(const WhitePostConfig& cfg) : cfg_(cfg) { checkWhitePostConfig(cfg_); }

void WhitePostDetector::setConfig(const WhitePostConfig& cfg) {
  checkWhitePostConfig(cfg);
  cfg_ = cfg;
}

bool WhitePostDetector::classify(const ImageView& img) {
  const int w = img.width, h = img.height;
  // 1. Field colour: the greenish chroma peak of the lower two thirds.
  // Every other macropixel of every other row, its first luma sample (bytes in the view's order).
  const bool yuyv = img.format == PixelFormat::YUYV;
  const int iy0 = yuyv ? 0 : 1, iy1 = yuyv ? 2 : 3, iu = yuyv ? 1 : 0, iv = yuyv ? 3 : 2;
  hist_.assign(64 * 64, 0);
  int samples = 0;
  for (int v = h / 3; v < h; v += 2) {
    const std::uint8_t* in = img.row(v);
    for (int u = 0; u < w; u += 2, in += 4) {
      const int y = in[iy0];
      if (y < 24 || y > 240) continue;
      ++hist_[(in[iu] >> 2) * 64 + (in[iv] >> 2)];
      ++samples;
    }
  }
  int best = -1, bestCount = 0;
  // Greenish bins only bound the search (U below 160, V below 144): a warm light or white balance
  // moves a green carpet's V up to grey's 128 and past it; whether the peak is a field at all is
  // decided by its distance from grey below.
  for (int bu = 1; bu < 40; ++bu)
    for (int bv = 1; bv < 36; ++bv) {
      int s = 0;
      for (int du = -1; du <= 1; ++du)
        for (int dv = -1; dv <= 1; ++dv) s += hist_[(bu + du) * 64 + bv + dv];
      if (s > bestCount) {
        bestCount = s;
        best = bu * 64 + bv;
      }
    }
  if (best < 0 || bestCount < cfg_.minFieldShare * samples) return false;
  const int pu = (best / 64) * 4 + 2, pv = (best % 64) * 4 + 2;
  const double r2 = cfg_.fieldChromaRadius * cfg_.fieldChromaRadius;
  double su = 0, sv = 0, suu = 0, svv = 0, n = 0;
  hist_.assign(256, 0);  // luma of the field samples
  for (int v = h / 3; v < h; v += 2) {
    const std::uint8_t* in = img.row(v);
    for (int u = 0; u < w; u += 2, in += 4) {
      const int cb = in[iu], cr = in[iv];
      if ((cb - pu) * (cb - pu) + (cr - pv) * (cr - pv) > r2) continue;
      su += cb;
      sv += cr;
      suu += cb * cb;
      svv += cr * cr;
      n += 1;
      ++hist_[in[iy0]];
    }
  }
  if (n < 1) return false;
  const double mu = su / n, mv = sv / n;
  const double chromaSigma = std::sqrt(std::max(0.0, (suu + svv) / n - mu * mu - mv * mv));
  // A carpet that lies within minFieldGreySpreads of its own chroma spreads of grey cannot be told
  // from white lines, posts and walls: no field colour (a grey wall or floor fails here too).
  const double fieldSat = std::hypot(mu - 128, mv - 128);
  if (fieldSat <= cfg_.minFieldGreySpreads * chromaSigma) return false;
  const int medY = quantile(hist_, 0.5, n);
  std::vector<int>& dev = noise_;
  dev.assign(256, 0);
  for (int i = 0; i < 256; ++i) dev[std::abs(i - medY)] += hist_[i];
  const double lumaSigma = 1.4826 * quantile(dev, 0.5, n);
  const double lumaBand = std::max(cfg_.minLumaBand, cfg_.lumaSigmas * lumaSigma);
  colours_ = {mu, mv, static_cast<double>(medY), chromaSigma, lumaSigma, 0};
  // The field's chroma as a table (U, V halved): one lookup per pixel. Field: near the mean chroma,
  // or of the field's hue (its direction from grey) and at least minFieldSaturation of its
  // saturation: shade, sheen and the camera's vignetting change the carpet's brightness and
  // saturation across the image much more than its hue.
  const double fieldHue = std::atan2(mv - 128, mu - 128);
  // The disk of chroma near the field's stops minFieldGreySpreads chroma spreads short of grey: a
  // dim or washed-out carpet is little saturated, and a disk of fieldSigmas spreads around it would
  // take in white (the walls, the posts themselves) as field.
  const double fieldR = std::min(std::max(cfg_.fieldChromaRadius, cfg_.fieldSigmas * chromaSigma),
                                 fieldSat - cfg_.minFieldGreySpreads * chromaSigma);
  const double cosTol = std::cos(cfg_.fieldHueTolerance * 3.14159265358979 / 180);
  const double minSat = std::max(4.0, cfg_.minFieldSaturation * fieldSat);
  const double hueU = std::cos(fieldHue), hueV = std::sin(fieldHue);
  chromaField_.assign(128 * 128, 0);
  for (int a = 0; a < 128; ++a)
    for (int b = 0; b < 128; ++b) {
      const double du = 2 * a + 1 - mu, dv = 2 * b + 1 - mv;
      const double gu = 2 * a + 1 - 128, gv = 2 * b + 1 - 128, sat = std::sqrt(gu * gu + gv * gv);
      const bool near = du * du + dv * dv <= fieldR * fieldR;
      const bool hue = sat >= minSat && (gu * hueU + gv * hueV) >= cosTol * sat;
      chromaField_[a * 128 + b] = near || hue;
    }
  // Shade darkens the carpet: no lower luma bound but black; sheen brightens it: twice the band up.
  const int yLow = 16, yHigh = static_cast<int>(std::ceil(medY + 2 * lumaBand));
  cls_.resize(static_cast<std::size_t>(w) * h);
  // One chroma lookup per macropixel (two luma samples share U and V).
  std::array<std::uint8_t, 256> lumaField{};
  for (int y = yLow; y <= std::min(255, yHigh); ++y) lumaField[static_cast<std::size_t>(y)] = kField;
  for (int v = 0; v < h; ++v) {
    const std::uint8_t* in = img.row(v);
    std::uint8_t* out = cls_.data() + static_cast<std::size_t>(v) * w;
    for (int u = 0; u + 1 < w; u += 2, in += 4) {
      const std::uint8_t chroma = chromaField_[(in[iu] >> 1) * 128 + (in[iv] >> 1)];
      out[u] = chroma & lumaField[in[iy0]];
      out[u + 1] = chroma & lumaField[in[iy1]];
    }
  }
  return true;
}

void WhitePostDetector::findChains(const ImageView& img) {
  const int w = width_, h = height_;
  const int off = img.format == PixelFormat::YUYV ? 0 : 1;
  // 3. Horizontal Sobel gradient (row by row, never stored for the whole image).
  auto sobel = [&](int u, int v) {
    const std::uint8_t* r0 = img.row(v - 1) + off;
    const std::uint8_t* r1 = img.row(v) + off;
    const std::uint8_t* r2 = img.row(v + 1) + off;
    return (r0[2 * u + 2] + 2 * r1[2 * u + 2] + r2[2 * u + 2]) - (r0[2 * u - 2] + 2 * r1[2 * u - 2] + r2[2 * u - 2]);
  };
  // The field's own texture where the posts stand: the robust spread of the gradient on the field
  // pixels of the band of h / 8 rows below the boundary (the carpet's texture grows towards the camera).
  noise_.assign(kMaxSobel + 1, 0);
  double count = 0;
  const int band = std::max(4, h / 8);
  for (int u = 1; u + 1 < w; u += 2)
    for (int v = std::max(1, boundary_[u]); v + 1 < h && v < boundary_[u] + band; v += 2)
      if (field(u, v)) {
        ++noise_[std::abs(sobel(u, v))];
        count += 1;
      }
  const double sigma = count > 0 ? 1.4826 * quantile(noise_, 0.5, count) : 0;
  const int thr = static_cast<int>(std::ceil(std::max(4 * cfg_.minEdgeContrast, cfg_.edgeNoiseSigmas * sigma)));
  colours_.edgeThreshold = thr;
  const int thrWeak = (thr + 1) / 2;  // a partner edge's points (see detect)
  // Edge points: local maxima of |gradient| along the row. Per row, the vertical (1, 2, 1) sums of
  // each column once, then the magnitudes of their differences two columns apart.
  colSum_.resize(static_cast<std::size_t>(w));
  mag_.assign(static_cast<std::size_t>(w), 0);
  edgeU_.clear();
  weakU_.clear();
  rowStart_.assign(static_cast<std::size_t>(h) + 1, 0);
  weakStart_.assign(static_cast<std::size_t>(h) + 1, 0);
  for (int v = 1; v + 1 < h; ++v) {
    const std::uint8_t* r0 = img.row(v - 1) + off;
    const std::uint8_t* r1 = img.row(v) + off;
    const std::uint8_t* r2 = img.row(v + 1) + off;
    int* cs = colSum_.data();
    int* m = mag_.data();
    for (int u = 0; u < w; ++u) cs[u] = r0[2 * u] + 2 * r1[2 * u] + r2[2 * u];
    for (int u = 1; u + 1 < w; ++u) m[u] = std::abs(cs[u + 1] - cs[u - 1]);
    std::uint8_t* c = cls_.data() + static_cast<std::size_t>(v) * w;
    rowStart_[static_cast<std::size_t>(v)] = static_cast<int>(edgeU_.size());
    weakStart_[static_cast<std::size_t>(v)] = static_cast<int>(weakU_.size());
    for (int u = 2; u + 2 < w; ++u)
      if (m[u] >= thrWeak && m[u] >= m[u - 1] && m[u] > m[u + 1]) {
        weakU_.push_back(u);  // every weak point (strong ones too), for the partner lines
        if (m[u] >= thr) {
          c[u] |= kEdge | kWeak;
          edgeU_.push_back(u);  // the strong points of each row, left to right, for the chains
        } else {
          c[u] |= kWeak;
        }
      }
  }
  rowStart_[static_cast<std::size_t>(h - 1)] = static_cast<int>(edgeU_.size());
  weakStart_[static_cast<std::size_t>(h - 1)] = static_cast<int>(weakU_.size());
  // 4. Chains: link edge points from row to row.
  all_.clear();
  lastChain_.assign(w, -1);
  lastRow_.assign(w, -1000);
  for (int v = 1; v + 1 < h; ++v) {
    for (int k = rowStart_[static_cast<std::size_t>(v)]; k < rowStart_[static_cast<std::size_t>(v) + 1]; ++k) {
      const int u = edgeU_[static_cast<std::size_t>(k)];
      int best = -1, bestCol = -1, bestRow = -1000;
      for (int du : {0, -1, 1}) {
        const int x = u + du, id = lastChain_[x];
        if (id < 0 || lastRow_[x] < v - 1 - cfg_.maxGap || lastRow_[x] >= v) continue;
        const Chain& ch = all_[id];
        if (ch.v1 >= v) continue;
        if (ch.n >= 4 && std::abs(u - ch.at(v)) > cfg_.maxEdgeDeviation) continue;
        if (lastRow_[x] > bestRow) {
          best = id;
          bestCol = x;
          bestRow = lastRow_[x];
        }
      }
      if (best < 0) {
        best = static_cast<int>(all_.size());
        all_.push_back(Chain{});
        all_.back().v0 = v;
      } else if (lastChain_[bestCol] == best) {
        lastChain_[bestCol] = -1;
      }
      Chain& ch = all_[best];
      ch.v1 = v;
      ++ch.n;
      ch.su += u;
      ch.sv += v;
      ch.suv += static_cast<double>(u) * v;
      ch.svv += static_cast<double>(v) * v;
      const double den = ch.n * ch.svv - ch.sv * ch.sv;
      ch.b = den > 0 ? (ch.n * ch.suv - ch.su * ch.sv) / den : 0;
      ch.a = (ch.su - ch.b * ch.sv) / ch.n;
      lastChain_[u] = best;
      lastRow_[u] = v;
    }
  }
  chains_.clear();
  const int minLen = 2 * cfg_.minWidth;
  for (const Chain& ch : all_) {
    const int len = ch.v1 - ch.v0 + 1;
    if (len >= minLen && 2 * ch.n >= len && std::abs(ch.b) <= cfg_.maxSlope) chains_.push_back(ch);
  }
}

const std::vector<WhitePost>& WhitePostDetector::detect(const ImageView& img) {
  if (!img.valid()) throw std::invalid_argument("WhitePostDetector: the image view is not valid");
  posts_.clear();
  candidates_.clear();
  chains_.clear();
  status_ = nullptr;
  width_ = img.width;
  height_ = img.height;
  const int w = width_, h = height_;
  if (!classify(img)) {
    status_ = "no field colour";
    colours_ = {};
    cls_.assign(static_cast<std::size_t>(w) * h, 0);
    boundary_.assign(w, h);
    return posts_;
  }
  // 2. Boundary per column: scanning up from the bottom, the highest run of minGreenRun field rows
  // reached across gaps of other colours. A gap may be as tall as a field line seen from the camera
  // (lines, balls, robots' feet are crossed; walls and posts are not): a 0.05 m line at depth D is
  // 0.05 fx H / D^2 rows tall for a camera H = 0.5 m high, and D = fx H / (v - horizon); the horizon
  // is not known here, so it is taken a quarter of the image above the top (a camera looking down):
  // 0.05 (v + h / 4)^2 / (fx H) rows, at least boundaryGap of the height.
  boundary_.assign(w, h);
  const int gapRows = std::max(cfg_.minGreenRun, static_cast<int>(std::lround(cfg_.boundaryGap * h)));
  const double fxH = 543.0 * (w / 640.0) * 0.5;
  for (int u = 0; u < w; ++u) {
    int run = 0, gap = 0, top = h, allowed = gapRows;
    for (int v = h - 1; v >= 0; --v) {
      if (field(u, v)) {
        if (++run >= cfg_.minGreenRun) top = v;
        gap = 0;
      } else {
        if (gap == 0) {
          const double d = v + 0.25 * h;
          allowed = std::max(gapRows, static_cast<int>(0.05 * d * d / fxH));
        }
        run = 0;
        if (++gap > allowed && top < h) break;
      }
    }
    // A slanted line or a ball near the camera can stop that scan early: the highest start of
    // gapRows rows at least three quarters field is taken instead when the rows between the two are
    // mostly (60 %) field.
    // (The window of rows v .. v + gapRows - 1 slides down from the top: the first that qualifies.)
    int inWindow = 0, high = h;
    for (int v = 0; v < std::min(h, gapRows); ++v) inWindow += field(u, v);
    for (int v = 0; v <= h - gapRows; ++v) {
      if (4 * inWindow >= 3 * gapRows && field(u, v)) {
        high = v;
        break;
      }
      if (v + gapRows < h) inWindow += field(u, v + gapRows) - field(u, v);
    }
    if (high < top && top < h) {
      int f = 0;
      for (int v = high; v < top; ++v) f += field(u, v);
      if (10 * f >= 6 * (top - high)) top = high;
    }
    boundary_[u] = top;
  }
  findChains(img);
  // Field pixels per row as prefix counts (fieldPre_[v (w + 1) + x]: columns 0 .. x - 1 of row v):
  // the base walk below counts field pixels in many short spans of the same rows.
  fieldPre_.resize(static_cast<std::size_t>(w + 1) * h);
  for (int v = 0; v < h; ++v) {
    const std::uint8_t* c = cls_.data() + static_cast<std::size_t>(v) * w;
    int* pre = fieldPre_.data() + static_cast<std::size_t>(v) * (w + 1);
    pre[0] = 0;
    for (int x = 0; x < w; ++x) pre[x + 1] = pre[x] + (c[x] & kField);
  }
  auto fieldIn = [&](int v, int x0, int x1) {  // field pixels in columns x0 .. x1 of row v
    const int* pre = fieldPre_.data() + static_cast<std::size_t>(v) * (w + 1);
    return x1 < x0 ? 0 : pre[x1 + 1] - pre[x0];
  };
  // 5. Bars: pairs of chains a post's width apart.
  const double scale = w / 640.0;
  const double minW = std::max(1.0, cfg_.minWidth * scale);
  const double maxW = std::max(minW, cfg_.maxWidth * scale);
  // A base above the boundary beside it stands on the field only if the field reaches down from it
  // (the boundary beside it stopped at a line or a robot): at least 60 % field below its centre.
  auto fieldDown = [&](double uc, double wd, int v0, int v1) {
    const int q = std::max(1, static_cast<int>(0.25 * wd)), x0 = std::max(0, static_cast<int>(uc) - q),
              x1 = std::min(w - 1, static_cast<int>(uc) + q);
    int f = 0, n = 0;
    for (int v = v0; v < std::min(v1, h); ++v)
      for (int x = x0; x <= x1; ++x) {
        f += field(x, v);
        ++n;
      }
    return 10 * f >= 6 * n;
  };
  // A post rises above the field boundary (step 5): at least one of its edges reaches minRise
  // narrowest widths above the boundary at its column, or the image top. The carpet's texture, lines
  // and feet below the boundary never do; pairs without such an edge are not examined.
  auto rises = [&](const Chain& ch) {
    if (ch.v0 <= cfg_.maxGap + 1) return true;
    const int col = std::min(w - 1, std::max(0, roundi(ch.at(ch.v0))));
    return ch.v0 <= boundary_[col] - cfg_.minRise * minW;
  };
  // One bar: chain A its left edge, B its right edge.
  auto pairUp = [&](const Chain& A, const Chain& B) {
    const int vt = std::max(A.v0, B.v0), vb = std::min(A.v1, B.v1);
    if (vb - vt + 1 < 2 * cfg_.minWidth) return;
    if (!rises(A) && !rises(B)) return;
    const double wB = B.at(vb) - A.at(vb), wT = B.at(vt) - A.at(vt);
    if (wB < minW || wT < minW || wB > maxW || wT > maxW) return;
    if (std::abs(wT - wB) > std::max(2.0, cfg_.maxWidthChange * std::max(wT, wB))) return;
    // The base walk below adds at most maxWalk rows: a pair that cannot become tall enough even so
    // (with a quarter of slack on its width) is not examined further.
    const int maxWalk = 2 * static_cast<int>(wB) + 2 * cfg_.maxGap + 4;
    const bool cut = std::min(A.v0, B.v0) <= cfg_.maxGap + 1;
    if (vb - vt + 1 + maxWalk < (cut ? cfg_.minElongationCut : cfg_.minElongation) * 0.75 * std::min(wB, wT)) return;
    WhitePost c;
    // The base: down the centre from the overlap's bottom to the last row before field colour.
    int base = -1;
    for (int r = vb + 1; r + 1 < h && r <= vb + maxWalk; ++r) {
      const int uc = roundi(0.5 * (A.at(r) + B.at(r)));
      const int q = std::max(1, static_cast<int>(0.25 * wB));
      const int x0 = std::max(0, uc - q), x1 = std::min(w - 1, uc + q);
      if (2 * fieldIn(r, x0, x1) > 2 * q + 1 && 2 * fieldIn(r + 1, x0, x1) > 2 * q + 1) {
        base = r - 1;
        break;
      }
    }
    const int vBase = base >= 0 ? base : vb;
    const double uL = A.at(vBase), uR = B.at(vBase);
    c.uLeft = static_cast<int>(std::lround(uL));
    c.uRight = static_cast<int>(std::lround(uR));
    c.width = c.uRight - c.uLeft + 1;
    c.uBase = 0.5 * (uL + uR);
    c.vBase = vBase;
    c.vTop = std::min(A.v0, B.v0);
    c.topCut = c.vTop <= cfg_.maxGap + 1;
    const int height = vBase - vt + 1;
    const double wd = uR - uL;
    // The cheap tests first (most pairs fail them), then those that need the boundary beside it.
    if (base < 0) {
      c.rejected = "no field below its base";
    } else if (wd > maxW) {
      c.rejected = "wider than a post can be";
    } else if (height < (c.topCut ? cfg_.minElongationCut : cfg_.minElongation) * wd) {
      c.rejected = "not tall enough";
    }
    if (c.rejected) {
      candidates_.push_back(c);
      return;
    }
    // The boundary beside the bar (the bar itself hides it): the lower of the two sides' medians.
    int sides[2] = {h, h};
    const int span = c.width + 4;
    for (int s = 0; s < 2; ++s) {
      side_.clear();
      const int x0 = s == 0 ? c.uLeft - span : c.uRight + 1, x1 = s == 0 ? c.uLeft - 1 : c.uRight + span;
      for (int x = std::max(0, x0); x <= std::min(w - 1, x1); ++x) side_.push_back(boundary_[x]);
      if (side_.empty()) continue;
      std::nth_element(side_.begin(), side_.begin() + static_cast<std::ptrdiff_t>(side_.size() / 2), side_.end());
      sides[s] = side_[side_.size() / 2];
    }
    c.boundary = std::max(c.uLeft > 0 ? sides[0] : sides[1], c.uRight < w - 1 ? sides[1] : sides[0]);
    c.score = (c.topCut ? 1.0 : std::min(1.0, height / std::max(1.0, wd) / 8)) +
              std::min(1.0, std::min(A.n, B.n) / static_cast<double>(vb - vt + 1)) + (vBase >= c.boundary ? 1 : 0);
    if (wd < std::max(minW, cfg_.minWidthPerRow * (vBase - c.boundary))) {
      c.rejected = "narrower than a post at its row";
    } else if (vBase < c.boundary - std::max<double>(cfg_.maxGap, 0.5 * wd) &&
               (vBase < c.boundary - 2 * wd || !fieldDown(c.uBase, wd, vBase + 1, static_cast<int>(c.boundary)))) {
      c.rejected = "base above the field boundary";
    } else if (!c.topCut && c.vTop > c.boundary - cfg_.minRise * wd) {
      c.rejected = "does not rise above the field boundary (on the ground)";
    } else {
      // Just above the base: a bright interior against the field on both sides, and a plain bar.
      const int rows = std::max(1, std::min(height - 1, 2 * static_cast<int>(wd) + 2));
      double in = 0, inU = 0, inV = 0, nIn = 0, side[2] = {0, 0}, nSide[2] = {0, 0}, all[2] = {0, 0};
      double sideU[2] = {0, 0}, sideV[2] = {0, 0};
      // Rows just above the base and (for the field beside and in front of the foot) 3 below it.
      // (Integer sums per row segment, read through row pointers: the same totals in any order.)
      const bool yuyv = img.format == PixelFormat::YUYV;
      const int oy = yuyv ? 0 : 1, ou = yuyv ? 1 : 0, ov = yuyv ? 3 : 2;
      for (int r = std::min(h - 1, vBase + 3); r > vBase - rows && r >= 0; --r) {
        const std::uint8_t* px = img.row(r);
        const std::uint8_t* cl = cls_.data() + static_cast<std::size_t>(r) * w;
        const double l = A.at(r), rr = B.at(r), m = std::max(1.0, 0.25 * (rr - l));
        if (r <= vBase) {
          const int x0 = std::max(0, static_cast<int>(std::ceil(l + m)));
          const int x1 = std::min(w - 1, static_cast<int>(std::floor(rr - m)));
          int sy = 0, su = 0, sv = 0;
          for (int x = x0; x <= x1; ++x) {
            sy += px[2 * x + oy];
            su += px[2 * (x & ~1) + ou];
            sv += px[2 * (x & ~1) + ov];
          }
          in += sy;
          inU += su;
          inV += sv;
          nIn += std::max(0, x1 - x0 + 1);
        }
        // The strips beside it: columns ul - 2 .. ul - 1 - half on the left, ur + 2 .. ur + 1 + half
        // on the right, those inside the image.
        const int half = std::max(2, static_cast<int>(0.5 * (rr - l)));
        const int ul = roundi(l), ur = roundi(rr);
        const int lo[2] = {std::max(0, ul - 1 - half), std::max(0, ur + 2)};
        const int hi[2] = {std::min(w - 1, ul - 2), std::min(w - 1, ur + 1 + half)};
        for (int s = 0; s < 2; ++s) {
          if (hi[s] < lo[s]) continue;
          all[s] += hi[s] - lo[s] + 1;
          int n = 0, sy = 0, su = 0, sv = 0;
          for (int x = lo[s]; x <= hi[s]; ++x) {
            if (!(cl[x] & kField)) continue;
            ++n;
            sy += px[2 * x + oy];
            su += px[2 * (x & ~1) + ou];
            sv += px[2 * (x & ~1) + ov];
          }
          nSide[s] += n;
          side[s] += sy;
          sideU[s] += su;
          sideV[s] += sv;
        }
      }
      // The rows with an edge inside the bar (read only when the tests before it pass).
      auto interiorRows = [&] {
        int interior = 0;
        for (int r = vt; r <= vBase; ++r) {
          const double l = A.at(r), rr = B.at(r), m = std::max(2.0, 0.25 * (rr - l));
          bool any = false;
          for (int x = static_cast<int>(std::ceil(l + m)); x <= static_cast<int>(std::floor(rr - m)) && !any; ++x)
            any = x >= 0 && x < w && edge(x, r);
          interior += any;
        }
        return interior;
      };
      const double inMean = nIn > 0 ? in / nIn : 0, inSat = nIn > 0 ? std::hypot(inU / nIn - 128, inV / nIn - 128) : 0;
      bool fieldSide = false, brighter = true;
      for (int s = 0; s < 2; ++s) {
        if (nSide[s] < 0.25 * all[s] || nSide[s] < 1) continue;
        fieldSide = true;
        // White: brighter than the carpet beside it, or (a shaded face) greyer than it: at most half
        // its saturation, or less saturated by minGreyerSpreads of the carpet's own chroma spread (a
        // narrow post takes chroma from the carpet beside it through blur and the camera's halved
        // chroma resolution, so half is not reached).
        const double sideSat = std::hypot(sideU[s] / nSide[s] - 128, sideV[s] / nSide[s] - 128);
        const bool greyer = inSat <= 0.5 * sideSat || inSat <= sideSat - cfg_.minGreyerSpreads * colours_.chromaSigma;
        // Never darker than it: white paint reflects several times as much light as the green carpet,
        // even on a post's shaded side; dark gaps, shadows and black robot parts are not posts.
        const double sideY = side[s] / nSide[s];
        brighter = brighter && (inMean >= sideY + 0.5 * cfg_.minEdgeContrast || (greyer && inMean >= sideY));
      }
      if (!fieldSide) {
        c.rejected = "no field beside its base";
      } else if (!brighter) {
        c.rejected = "not brighter than the field beside its base";
      } else if (interiorRows() > cfg_.maxInteriorEdges * (vBase - vt + 1)) {
        c.rejected = "textured inside (edges within the bar)";
      }
    }
    candidates_.push_back(c);
  };
  // Every pair of chains, A as the left edge, in the chains' order; only the pairs whose widths can
  // lie in [minW, maxW] somewhere on their rows and of which one chain rises are passed on (pairUp
  // rejects all others before it records anything, so this changes no result). A chain's column lies
  // between its end columns lo and hi; chains are sorted by lo, and those within reach are taken in
  // their own order.
  const std::size_t nc = chains_.size();
  lo_.resize(nc);
  hi_.resize(nc);
  rising_.resize(nc);
  order_.resize(nc);
  double maxSpan = 0;
  for (std::size_t i = 0; i < nc; ++i) {
    const Chain& c = chains_[i];
    lo_[i] = std::min(c.at(c.v0), c.at(c.v1));
    hi_[i] = std::max(c.at(c.v0), c.at(c.v1));
    maxSpan = std::max(maxSpan, hi_[i] - lo_[i]);
    rising_[i] = rises(c);
    order_[i] = static_cast<int>(i);
  }
  std::sort(order_.begin(), order_.end(), [&](int a, int b) { return lo_[a] < lo_[b]; });
  for (std::size_t i = 0; i < nc; ++i) {
    // B.hi - A.lo >= minW and B.lo - A.hi <= maxW; B.hi <= B.lo + maxSpan.
    const double from = lo_[i] + minW - maxSpan - 1e-9, to = hi_[i] + maxW + 1e-9;
    auto first = std::lower_bound(order_.begin(), order_.end(), from, [&](int k, double x) { return lo_[k] < x; });
    window_.clear();
    for (auto it = first; it != order_.end() && lo_[*it] <= to; ++it) {
      const int k = *it;
      if ((rising_[i] || rising_[k]) && hi_[k] - lo_[i] >= minW - 1e-9) window_.push_back(k);
    }
    std::sort(window_.begin(), window_.end());
    for (int k : window_) pairUp(chains_[i], chains_[static_cast<std::size_t>(k)]);
  }
  // A post's second edge may be weak over most of its height: a white post in front of a white wall
  // or a window differs from it by a few code values only, and where the background changes (a wall's
  // dark skirting, a door) the edge vanishes or changes polarity. A straight edge is found by its
  // support along a line, not per pixel: for each chain, the lines parallel to it a post's width
  // away on either side on which at least half of its rows have a weak edge point (a local maximum of
  // at least half the edge threshold) within one column are partners (at most 4 per side, nearest
  // first), and each is paired with it as above.
  for (const Chain& A : chains_) {
    if (!cfg_.weakPartners || !rises(A)) continue;
    const int dMin = static_cast<int>(std::ceil(minW)), dMax = static_cast<int>(maxW);
    const int rows = A.v1 - A.v0 + 1;
    for (int s : {1, -1}) {
      support_.assign(static_cast<std::size_t>(dMax) + 2, 0);
      for (int v = A.v0; v <= A.v1; ++v) {
        // Support at distance d: a weak point in columns x - 1 .. x + 1 of x = x0 + s d, for d
        // while 1 <= x <= w - 2. Read from the row's sorted weak points: each column x within one
        // of a weak point counts once.
        const int x0 = roundi(A.at(v));
        const int dEnd = std::min(dMax, s > 0 ? w - 2 - x0 : x0 - 1);
        if (dEnd < dMin || (s > 0 ? x0 + dMin < 1 : x0 - dMin > w - 2)) continue;
        const int lo = s > 0 ? x0 + dMin : x0 - dEnd, hi = s > 0 ? x0 + dEnd : x0 - dMin;
        const int* p1 = weakU_.data() + weakStart_[static_cast<std::size_t>(v) + 1];
        const int* p0 = weakU_.data() + weakStart_[static_cast<std::size_t>(v)];
        const int* p = std::lower_bound(p0, p1, lo - 1);
        int last = lo - 1;
        for (; p != p1 && *p <= hi + 1; ++p)
          for (int x = std::max(*p - 1, last + 1); x <= std::min(*p + 1, hi); ++x) {
            ++support_[static_cast<std::size_t>(s * (x - x0))];
            last = x;
          }
      }
      int taken = 0;
      for (int d = dMin; d <= dMax && taken < 4; ++d) {
        const int n = support_[d];
        if (2 * n < rows || n < support_[d - 1] || n <= support_[d + 1]) continue;
        Chain B = A;
        B.a = A.a + s * d;
        B.n = n;
        if (s > 0)
          pairUp(A, B);
        else
          pairUp(B, A);
        ++taken;
      }
    }
  }
  for (const WhitePost& c : candidates_)
    if (!c.rejected) posts_.push_back(c);
  // 6. The goal. Its two posts stand postSpacing diameters apart (centre to centre) on the same
  // ground, seen by one camera: a post of image width w whose base is at row b is D = fx d / w away
  // (d the diameter), and its base lies fx H / D = (H / d) w rows below the horizon for a camera H
  // high. So the two posts of a goal give the same horizon b - k w for one k = H / d in
  // [minCameraHeight, maxCameraHeight] / d (within widthError of each width), and lie at most
  // postSpacing widths of the nearer one apart. A post with such a partner scores one point more.
  auto horizonsAgree = [&](const WhitePost& a, const WhitePost& b) {
    const double wa = a.uRight - a.uLeft + 1.0, wb = b.uRight - b.uLeft + 1.0;
    if (std::abs(a.uBase - b.uBase) > cfg_.postSpacing * std::max(wa, wb)) return false;
    if (std::abs(a.uBase - b.uBase) < 2 * std::max(wa, wb)) return false;  // two edges of one bar
    for (double k = cfg_.minCameraHeight; k <= cfg_.maxCameraHeight + 1e-9; k += 0.01) {
      const double kd = k / cfg_.postDiameter;
      const double f = (a.vBase - kd * wa) - (b.vBase - kd * wb);
      if (std::abs(f) <= 2 + cfg_.widthError * kd * (wa + wb)) return true;
    }
    return false;
  };
  for (WhitePost& p : posts_)
    for (const WhitePost& q : posts_)
      if (&q != &p && horizonsAgree(p, q)) {
        p.paired = true;
        p.score += 1;
        break;
      }
  std::sort(posts_.begin(), posts_.end(), [](const WhitePost& a, const WhitePost& b) {
    return a.score != b.score ? a.score > b.score : a.width > b.width;
  });
  kept_.clear();
  for (const WhitePost& p : posts_) {
    bool overlaps = false;
    for (const WhitePost& q : kept_) overlaps = overlaps || (p.uLeft <= q.uRight + 2 && p.uRight >= q.uLeft - 2);
    if (!overlaps && static_cast<int>(kept_.size()) < cfg_.maxPosts) kept_.push_back(p);
  }
  posts_.swap(kept_);
  return posts_;
}

}  // namespace naovi::detect
