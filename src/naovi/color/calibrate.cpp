// Automatic colour calibration: k-means (cv::kmeans, OpenCV core) seeded from field-colour knowledge.
#include "naovi/color/calibrate.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <opencv2/core.hpp>
#include <sstream>

namespace naovi::color {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Yuvf {
  double y, u, v;
};

// Full-range BT.601, the inverse of yuvToRgb's formulas.
Yuvf rgbToYuv(Rgb c) {
  const double r = c.r, g = c.g, b = c.b;
  return {0.299 * r + 0.587 * g + 0.114 * b, 128.0 - 0.168736 * r - 0.331264 * g + 0.5 * b,
          128.0 + 0.5 * r - 0.418688 * g - 0.081312 * b};
}

double angleDiff(double a, double b) {
  double d = std::fabs(a - b);
  while (d > 2 * kPi) d -= 2 * kPi;
  return d > kPi ? 2 * kPi - d : d;
}

float clampF(double x, double lo, double hi) { return static_cast<float>(x < lo ? lo : (x > hi ? hi : x)); }

int classIndexByName(const std::vector<ColorClass>& classes, const std::string& name) {
  for (std::size_t i = 0; i < classes.size(); ++i)
    if (classes[i].name == name) return static_cast<int>(i) + 1;
  return -1;
}

// Zeroth, first and second moments of pixels in YUV.
struct Moments {
  double n = 0, s[3] = {0, 0, 0}, ss[6] = {0, 0, 0, 0, 0, 0};  // ss: yy yu yv uu uv vv
  void add(const std::array<std::uint8_t, 3>& p) {
    const double x[3] = {static_cast<double>(p[0]), static_cast<double>(p[1]), static_cast<double>(p[2])};
    n += 1;
    for (int a = 0, i = 0; a < 3; ++a) {
      s[a] += x[a];
      for (int b = a; b < 3; ++b) ss[i++] += x[a] * x[b];
    }
  }
};

struct Gauss {
  double m[3] = {0, 0, 0};
  double cov[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};  // with minVariance on the diagonal
  double inv[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  double logPrior = -1e300;
  double logNorm = -1e300;  // logPrior - 0.5 log det
  double d2(const double* x) const {
    const double d[3] = {x[0] - m[0], x[1] - m[1], x[2] - m[2]};
    double r = 0;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) r += d[a] * inv[a * 3 + b] * d[b];
    return r;
  }
};

void setCovariance(Gauss& g, const cv::Matx33d& c) {
  const cv::Matx33d inv = c.inv(cv::DECOMP_CHOLESKY);
  for (int a = 0; a < 9; ++a) g.cov[a] = c.val[a], g.inv[a] = inv.val[a];
  g.logNorm = g.logPrior - 0.5 * std::log(std::max(1e-12, cv::determinant(c)));
}

// The Gaussian of a cluster from its moments; its prior is its share of the `total` pixels.
Gauss toGauss(const Moments& mo, double total, double minVariance) {
  Gauss g;
  const double n = std::max(1e-9, mo.n);
  for (int a = 0; a < 3; ++a) g.m[a] = mo.s[a] / n;
  cv::Matx33d c;
  for (int a = 0, i = 0; a < 3; ++a)
    for (int b = a; b < 3; ++b, ++i) c(a, b) = c(b, a) = mo.ss[i] / n - g.m[a] * g.m[b];
  for (int a = 0; a < 3; ++a) c(a, a) += minVariance;
  g.logPrior = std::log(std::max(1.0, mo.n) / total);
  setCovariance(g, c);
  return g;
}

// A surface under less (or more) light keeps its hue and its ratio of chroma to luminance: its colour
// is s * (Y, U - 128, V - 128) for a light factor s around 1. So the ball's shaded side is the ball's
// colour scaled towards black, not another colour; k-means, which cuts clusters at the midplane to
// their neighbours, hands it to whatever cluster is nearer (red, none). Each class cluster's variance
// along its direction from black is raised to at least spread^2 |m|^2 (s with standard deviation
// spread), the light's variation measured on the ground (lightSpread). Raised to, not added: where
// k-means kept a cluster's shading, its pixels already show it.
void widenForShading(Gauss& g, double spread) {
  const double v[3] = {g.m[0], g.m[1] - 128.0, g.m[2] - 128.0};
  const double len2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  if (spread <= 0 || len2 <= 0) return;
  double along = 0;  // the variance along v/|v| now
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) along += v[a] * g.cov[a * 3 + b] * v[b] / len2;
  const double extra = spread * spread * len2 - along;
  if (extra <= 0) return;
  cv::Matx33d c;
  for (int a = 0; a < 9; ++a) c.val[a] = g.cov[a] + extra * v[a / 3] * v[a % 3] / len2;
  setCovariance(g, c);
}

// The light's variation over the frames: the robust standard deviation (interquartile range / 1.349)
// of s = (x . m) / (m . m) over the ground class's pixels x, m their mean (both from black, chroma
// about 128): the ground is the one surface seen everywhere, in every light of the scene.
double lightSpread(const std::vector<std::array<std::uint8_t, 3>>& px, const cv::Mat& labels,
                   const std::vector<Centroid>& cents, int groundIdx) {
  const int K = static_cast<int>(cents.size());
  auto isGround = [&](std::size_t i) {
    return cents[K == 1 ? 0 : labels.at<int>(static_cast<int>(i))].cls == groundIdx;
  };
  double m[3] = {0, 0, 0};
  long cnt = 0;
  for (std::size_t i = 0; i < px.size(); ++i)
    if (isGround(i)) {
      ++cnt;
      for (int a = 0; a < 3; ++a) m[a] += px[i][a] - (a ? 128.0 : 0.0);
    }
  if (cnt < 4) return 0;
  for (double& x : m) x /= static_cast<double>(cnt);
  const double mm = m[0] * m[0] + m[1] * m[1] + m[2] * m[2];
  if (mm <= 0) return 0;
  std::vector<double> s;
  s.reserve(static_cast<std::size_t>(cnt));
  for (std::size_t i = 0; i < px.size(); ++i)
    if (isGround(i)) s.push_back((px[i][0] * m[0] + (px[i][1] - 128.0) * m[1] + (px[i][2] - 128.0) * m[2]) / mm);
  std::sort(s.begin(), s.end());
  return (s[s.size() * 3 / 4] - s[s.size() / 4]) / 1.349;
}

}  // namespace

std::vector<NominalColour> CalibrationOptions::nominal2009() {
  // Paint and object colours as a human would pick them in sRGB (not measured in any log):
  // field carpet green, line white, ball orange, goal yellow, goal sky blue, team markers red and
  // dark blue; and colours that belong to no class: black (robot joints, shadows), mid grey
  // (robots, walls in shadow).
  return {{"green", {40, 120, 50}},    {"white", {235, 235, 235}}, {"orange", {255, 120, 0}},
          {"yellow", {240, 220, 0}},   {"blue", {0, 140, 220}},    {"red", {200, 0, 20}},
          {"robotblue", {0, 40, 160}}, {"", {20, 20, 20}},         {"", {110, 110, 110}}};
}

int Agreement::find(const std::string& name) const {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  return -1;
}

void accumulateAgreement(const Classifier& reference, const Classifier& tested, const ImageView& frame, Agreement& a) {
  if (a.names.empty()) {
    for (const auto& c : reference.classes()) a.names.push_back(c.name);
    a.agree.assign(a.names.size(), 0);
    a.refCount.assign(a.names.size(), 0);
    a.testCount.assign(a.names.size(), 0);
  }
  // Tested index -> reference index (by name), 0 when the reference has no such class.
  std::vector<int> map(static_cast<std::size_t>(tested.classCount()) + 1, 0);
  for (int i = 1; i <= tested.classCount(); ++i) map[i] = reference.findClass(tested.classes()[i - 1].name);
  const ClassImage r = reference.classify(frame), t = tested.classify(frame);
  for (std::size_t i = 0; i < r.data.size(); ++i) {
    const int ri = r.data[i], ti = map[t.data[i]];
    if (ri) ++a.refCount[ri - 1];
    if (ti) ++a.testCount[ti - 1];
    if (ri && ri == ti) ++a.agree[ri - 1];
  }
}

CalibrationResult calibrate(const std::vector<ImageView>& frames, const CalibrationOptions& opt,
                            const std::vector<Centroid>& previous, const Progress& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  auto report = [&](double f, const char* stage) {
    if (progress) progress(f, stage);
  };
#if defined(__i386__)
  cv::setNumThreads(0);  // Debian's i386 OpenCV thread pool uses SSE (SIGILL on the Geode model)
#endif
  if (frames.empty()) throw std::invalid_argument("calibrate: no frames");
  if (opt.sampleStep < 1) throw std::invalid_argument("calibrate: sampleStep must be at least 1");
  const int nClasses = static_cast<int>(opt.classes.size());
  if (nClasses < 1 || nClasses > kMaxClasses) throw std::invalid_argument("calibrate: 1 to 8 classes");
  for (std::size_t i = 0; i < frames.size(); ++i)
    if (!frames[i].valid())
      throw std::invalid_argument("calibrate: frame " + std::to_string(i) + " is not a valid view");

  // 1. Samples.
  report(0.0, "sampling");
  std::vector<std::array<std::uint8_t, 3>> px;
  for (const auto& f : frames)
    for (int r = 0; r < f.height; r += opt.sampleStep)
      for (int x = 0; x < f.width; x += opt.sampleStep) px.push_back({f.y(x, r), f.cb(x, r), f.cr(x, r)});
  const std::size_t n = px.size();
  const float w = opt.chromaWeight;
  CalibrationResult res;
  res.pixels = static_cast<long>(n);

  // 2. Seeds. First the ground colour is measured in the frames (it anchors everything else):
  // the peak of the chroma histogram of the pixels in its hue sector, and the median Y there.
  report(0.05, "seeding");
  const NominalColour* ground = nullptr;
  for (const auto& nc : opt.nominal)
    if (nc.className == opt.groundClass) ground = &nc;
  if (!ground)
    throw std::invalid_argument("calibrate: no nominal colour for the ground class '" + opt.groundClass + "'");
  const int groundIdx = classIndexByName(opt.classes, opt.groundClass);
  if (groundIdx < 1)
    throw std::invalid_argument("calibrate: the ground class '" + opt.groundClass + "' is not among the classes");
  const Yuvf g = rgbToYuv(ground->rgb);
  const double gAngle = std::atan2(g.v - 128.0, g.u - 128.0), gChroma = std::hypot(g.u - 128.0, g.v - 128.0);
  std::vector<int> hist(256 * 256, 0);
  long inSector = 0;
  for (const auto& p : px) {
    const double du = p[1] - 128.0, dv = p[2] - 128.0;
    // Too dark (Y < 16) to tell a colour; then chroma at least 2 and within 45 degrees of the hue.
    if (p[0] < 16 || std::hypot(du, dv) < 2.0 || angleDiff(std::atan2(dv, du), gAngle) > kPi / 4) continue;
    ++hist[p[1] * 256 + p[2]];
    ++inSector;
  }
  if (static_cast<double>(inSector) < opt.minGroundFraction * static_cast<double>(n))
    throw std::invalid_argument("calibrate: no " + opt.groundClass + " in the frames (" + std::to_string(inSector) +
                                " of " + std::to_string(n) + " pixels in its hue sector, need " +
                                std::to_string(static_cast<int>(opt.minGroundFraction * 100)) + " %)");
  int bu = 128, bv = 128;
  long best = -1;
  for (int u = 2; u < 254; ++u)
    for (int v = 2; v < 254; ++v) {
      long sum = 0;
      for (int du = -2; du <= 2; ++du)
        for (int dv = -2; dv <= 2; ++dv) sum += hist[(u + du) * 256 + v + dv];
      if (sum > best) best = sum, bu = u, bv = v;
    }
  auto median = [](std::vector<int>& xs) {
    std::nth_element(xs.begin(), xs.begin() + xs.size() / 2, xs.end());
    return static_cast<double>(xs[xs.size() / 2]);
  };
  std::vector<int> ys;
  for (const auto& p : px)
    if (std::abs(p[1] - bu) <= 3 && std::abs(p[2] - bv) <= 3) ys.push_back(p[0]);
  const double gy = median(ys);
  const double gcMeasured = std::hypot(bu - 128.0, bv - 128.0);
  std::vector<Centroid> seeds;
  if (!previous.empty()) {
    // Previous centroids, moved by the change of the ground colour since (Y by the ratio of the
    // ground's Y, chroma by the ratio of its distance from grey).
    const Centroid* pg = nullptr;
    for (const auto& c : previous) {
      if (c.cls < 0 || c.cls > nClasses)
        throw std::invalid_argument("calibrate: previous centroid of class " + std::to_string(c.cls));
      if (c.cls == groundIdx && (!pg || c.count > pg->count)) pg = &c;
    }
    if (!pg) throw std::invalid_argument("calibrate: the previous centroids have none of class " + opt.groundClass);
    const double sy = gy / std::max(1.0f, pg->y);
    const double sc = gcMeasured / std::max(1.0, std::hypot(pg->u - 128.0, pg->v - 128.0));
    for (Centroid c : previous) {
      c.y = clampF(c.y * sy, 0, 255);
      c.u = clampF(128.0 + (c.u - 128.0) * sc, 0, 255);
      c.v = clampF(128.0 + (c.v - 128.0) * sc, 0, 255);
      seeds.push_back(c);
    }
  } else {
    // Nominal colours mapped to this camera: chroma scaled by measured / nominal ground chroma; Y by
    // the line through two anchors, the ground (nominal -> measured) and white (the median Y of the
    // low-chroma pixels brighter than 1.5 times the ground's; nominal 235), or through 0 and the
    // ground when there are hardly any such pixels (under 0.5 %).
    const double scaleC = std::max(0.05, gcMeasured / gChroma);
    double whiteNominal = -1, whiteMeasured = -1;
    for (const auto& nc : opt.nominal)
      if (nc.className == "white") whiteNominal = rgbToYuv(nc.rgb).y;
    if (whiteNominal > g.y) {
      std::vector<int> wy;
      for (const auto& p : px)
        if (p[0] >= 1.5 * gy && std::hypot(p[1] - 128.0, p[2] - 128.0) <= std::max(6.0, gcMeasured)) wy.push_back(p[0]);
      if (wy.size() * 200 >= n) whiteMeasured = median(wy);
    }
    auto mapY = [&](double y) {
      if (whiteMeasured > gy && y >= g.y) return gy + (y - g.y) * (whiteMeasured - gy) / (whiteNominal - g.y);
      return y * gy / std::max(1.0, g.y);
    };
    for (const auto& nc : opt.nominal) {
      Centroid sd;
      sd.cls = nc.className.empty() ? 0 : classIndexByName(opt.classes, nc.className);
      if (sd.cls < 0) continue;  // a nominal colour for a class this LUT does not have
      if (nc.className == opt.groundClass) {
        sd.y = static_cast<float>(gy), sd.u = static_cast<float>(bu), sd.v = static_cast<float>(bv);
      } else {
        const Yuvf c = rgbToYuv(nc.rgb);
        sd.y = clampF(mapY(c.y), 0, 255);
        sd.u = clampF(128.0 + (c.u - 128.0) * scaleC, 0, 255);
        sd.v = clampF(128.0 + (c.v - 128.0) * scaleC, 0, 255);
      }
      seeds.push_back(sd);
    }
  }
  res.seeds = seeds;

  // 3. k-means in (Y, w U, w V), the initial labels from the nearest seed. Seeds no pixel is
  // nearest to are dropped (cv::kmeans would move an empty cluster to an arbitrary pixel).
  report(0.1, "k-means");
  auto dist2 = [w](const Centroid& c, double y, double u, double v) {
    const double dy = y - c.y, du = w * (u - c.u), dv = w * (v - c.v);
    return dy * dy + du * du + dv * dv;
  };
  std::vector<int> nearest(n);
  std::vector<long> seedCount(seeds.size(), 0);
  for (std::size_t i = 0; i < n; ++i) {
    int bi = 0;
    double bd = 1e300;
    for (std::size_t k = 0; k < seeds.size(); ++k) {
      const double d = dist2(seeds[k], px[i][0], px[i][1], px[i][2]);
      if (d < bd) bd = d, bi = static_cast<int>(k);
    }
    nearest[i] = bi;
    ++seedCount[bi];
  }
  std::vector<int> keep, remap(seeds.size(), -1);
  for (std::size_t k = 0; k < seeds.size(); ++k)
    if (seedCount[k] > 0) {
      remap[k] = static_cast<int>(keep.size());
      keep.push_back(static_cast<int>(k));
    } else if (seeds[k].cls > 0) {
      res.notes.push_back("class " + opt.classes[seeds[k].cls - 1].name + ": no pixel near its seed, left empty");
    }
  const int K = static_cast<int>(keep.size());
  cv::Mat data(static_cast<int>(n), 3, CV_32F), labels(static_cast<int>(n), 1, CV_32S), centers;
  for (std::size_t i = 0; i < n; ++i) {
    float* row = data.ptr<float>(static_cast<int>(i));
    row[0] = px[i][0];
    row[1] = w * px[i][1];
    row[2] = w * px[i][2];
    labels.at<int>(static_cast<int>(i)) = remap[nearest[i]];
  }
  std::vector<Centroid> cents;
  if (K == 1) {
    cv::reduce(data, centers, 0, cv::REDUCE_AVG);
  } else {
    cv::kmeans(data, K, labels,
               cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, opt.maxIterations, opt.epsilon), 1,
               cv::KMEANS_USE_INITIAL_LABELS, centers);
  }
  res.iterations = opt.maxIterations;
  report(0.6, "clusters");
  for (int k = 0; k < K; ++k) {
    Centroid c = seeds[keep[k]];
    c.y = centers.at<float>(K == 1 ? 0 : k, 0);
    c.u = centers.at<float>(K == 1 ? 0 : k, 1) / w;
    c.v = centers.at<float>(K == 1 ? 0 : k, 2) / w;
    c.count = 0;
    c.radius = 0;
    cents.push_back(c);
  }
  std::vector<double> sq(K, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const int k = K == 1 ? 0 : labels.at<int>(static_cast<int>(i));
    ++cents[k].count;
    sq[k] += dist2(cents[k], px[i][0], px[i][1], px[i][2]);
  }
  for (int k = 0; k < K; ++k) {
    cents[k].radius = cents[k].count ? static_cast<float>(std::sqrt(sq[k] / cents[k].count)) : 0.0f;
    // Each cluster takes the class of the seed nearest to its centroid (k-means may split one colour
    // over several clusters, whose seeds were other colours).
    int si = 0;
    double sd = 1e300;
    for (int j = 0; j < K; ++j) {
      const double d = dist2(seeds[keep[j]], cents[k].y, cents[k].u, cents[k].v);
      if (d < sd) sd = d, si = j;
    }
    cents[k].cls = seeds[keep[si]].cls;
    // A class cluster whose hue is more than 60 degrees away from its seed's (or which lost two thirds of its
    // chroma) has found another colour: it becomes a none cluster.
    const Centroid& s = seeds[keep[si]];
    const double sc = std::hypot(s.u - 128.0, s.v - 128.0), cc = std::hypot(cents[k].u - 128.0, cents[k].v - 128.0);
    if (cents[k].cls > 0 && sc >= 6.0 &&
        (cc < sc / 3 || angleDiff(std::atan2(s.v - 128.0, s.u - 128.0),
                                  std::atan2(cents[k].v - 128.0, cents[k].u - 128.0)) > kPi / 3)) {
      res.notes.push_back("class " + opt.classes[cents[k].cls - 1].name +
                          ": cluster drifted from its seed, left empty");
      cents[k].cls = 0;
    }
  }

  // 4. The mixture. Each cluster is modelled as a Gaussian: its k-means pixels' mean and covariance
  // in YUV, widened by minVariance on the diagonal for the cells' width and noise, and widened along
  // its shading direction to the light's variation (see widenForShading).
  report(0.65, "mixture");
  std::vector<Gauss> gs(K);
  std::vector<Moments> mom(K);
  for (std::size_t i = 0; i < n; ++i) mom[K == 1 ? 0 : labels.at<int>(static_cast<int>(i))].add(px[i]);
  for (int k = 0; k < K; ++k) gs[k] = toGauss(mom[k], static_cast<double>(n), opt.minVariance);
  res.lightSpread = opt.lightSpread >= 0 ? opt.lightSpread : lightSpread(px, labels, cents, groundIdx);
  for (int k = 0; k < K; ++k)
    if (cents[k].cls > 0) widenForShading(gs[k], res.lightSpread);
  res.centroids = cents;

  // 5. The cube: every cell takes the class of the cluster under which it is most likely (log prior +
  // log density, the classification step of a Gaussian mixture), and none when its Mahalanobis
  // distance from that cluster is above maxMahalanobis.
  report(0.7, "table");
  const double maxD2 = static_cast<double>(opt.maxMahalanobis) * opt.maxMahalanobis;
  std::vector<std::uint8_t> cells(CubeLut::kCells, 0);
  for (int yc = 0; yc < CubeLut::kSide; ++yc)
    for (int uc = 0; uc < CubeLut::kSide; ++uc)
      for (int vc = 0; vc < CubeLut::kSide; ++vc) {
        const double x[3] = {4 * yc + 1.5, 4 * uc + 1.5, 4 * vc + 1.5};
        int bi = -1;
        double bs = -1e300, bd2 = 0;
        for (int k = 0; k < K; ++k) {
          const double d2 = gs[k].d2(x);
          const double sc = gs[k].logNorm - 0.5 * d2;
          if (sc > bs) bs = sc, bi = k, bd2 = d2;
        }
        if (bd2 <= maxD2)
          cells[(static_cast<std::size_t>(yc) << 12) | (uc << 6) | vc] = static_cast<std::uint8_t>(cents[bi].cls);
      }
  res.cube = CubeLut(opt.classes);
  res.cube.setCells(std::move(cells));

  // 6. The 3x256 fit, weighted by the pixels seen per cell (plus half a pixel everywhere, so that
  // colours not in these frames still count a little).
  report(0.85, "3x256 fit");
  FitOptions fo;
  fo.weights.assign(CubeLut::kCells, 0.5);
  for (const auto& p : px) fo.weights[CubeLut::cellOf(p[0], p[1], p[2])] += 1.0;
  res.bits = fitBitLut(res.cube, fo);
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  report(1.0, "done");
  return res;
}

std::string formatCentroids(const std::vector<Centroid>& cs, const std::vector<ColorClass>& classes) {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(2);
  for (const auto& c : cs)
    o << "centroid " << (c.cls > 0 ? classes.at(c.cls - 1).name : std::string("-")) << " " << c.y << " " << c.u << " "
      << c.v << " " << c.radius << " " << c.count << "\n";
  return o.str();
}

std::vector<Centroid> loadCentroids(const std::string& path, const std::vector<ColorClass>& classes) {
  std::ifstream in(path);
  if (!in) throw LutError(path + ": cannot open");
  std::vector<Centroid> out;
  std::string line;
  int no = 0;
  while (std::getline(in, line)) {
    ++no;
    std::istringstream ss(line);
    std::string key, name;
    if (!(ss >> key) || key != "centroid") continue;
    auto fail = [&](const std::string& field, const std::string& what) {
      throw LutError(path + ":" + std::to_string(no) + ": field '" + field + "': " + what);
    };
    Centroid c;
    if (!(ss >> name)) fail("centroid", "expected 'centroid <class|-> y u v radius count'");
    if (name == "-") {
      c.cls = 0;
    } else {
      c.cls = classIndexByName(classes, name);
      if (c.cls < 1) fail("class", "unknown class '" + name + "'");
    }
    if (!(ss >> c.y >> c.u >> c.v >> c.radius >> c.count))
      fail("centroid", "expected 'centroid <class|-> y u v radius count'");
    for (float x : {c.y, c.u, c.v})
      if (!(x >= 0 && x <= 255)) fail("centroid", "value outside 0..255");
    if (!(c.radius >= 0) || c.count < 0) fail("centroid", "negative radius or count");
    out.push_back(c);
  }
  return out;
}

}  // namespace naovi::color
