#include "naovi/detect/visual_sonar.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "naomo/kinematics/camera_matrix.h"
#include "naovi/geometry/inline_camera.h"

namespace naovi::detect {

namespace {
constexpr double kPi = 3.14159265358979323846;
double wrap(double a) {
  while (a > kPi) a -= 2 * kPi;
  while (a < -kPi) a += 2 * kPi;
  return a;
}
}  // namespace

VisualSonar::VisualSonar(VisualSonarConfig c) : cfg_(std::move(c)) {
  if (cfg_.rays < 1) throw std::invalid_argument("VisualSonarConfig.rays must be >= 1");
  if (!(cfg_.nearDistance > 0) || !(cfg_.farDistance > cfg_.nearDistance) || !std::isfinite(cfg_.farDistance))
    throw std::invalid_argument("VisualSonarConfig: need 0 < nearDistance < farDistance (finite)");
  if (!(cfg_.maxBearing_rad > 0) || !(cfg_.maxBearing_rad <= kPi))
    throw std::invalid_argument("VisualSonarConfig.maxBearing_rad must be in (0, pi]");
  if (cfg_.minObstacleRun < 1) throw std::invalid_argument("VisualSonarConfig.minObstacleRun must be >= 1");
  if (cfg_.samplesPerRay < 2) throw std::invalid_argument("VisualSonarConfig.samplesPerRay must be >= 2");
  if (!(cfg_.maxLineRun > 0)) throw std::invalid_argument("VisualSonarConfig.maxLineRun must be positive");
  if (cfg_.fieldClasses.empty()) throw std::invalid_argument("VisualSonarConfig.fieldClasses is empty");
  for (auto c2 : cfg_.lineClasses) kind_[c2] = 2;
  for (auto c2 : cfg_.fieldClasses) kind_[c2] = 1;
}

namespace {
VisualSonarConfig withLutClasses(VisualSonarConfig c, const color::Classifier& lut) {
  c.fieldClasses.clear();
  c.lineClasses.clear();
  const int green = lut.findClass("green"), white = lut.findClass("white");
  if (green <= 0) throw std::invalid_argument("VisualSonar: the LUT has no 'green' class");
  c.fieldClasses.push_back(static_cast<std::uint8_t>(green));
  if (white > 0) c.lineClasses.push_back(static_cast<std::uint8_t>(white));
  return c;
}
}  // namespace

VisualSonar::VisualSonar(VisualSonarConfig c, const color::Classifier& lut) : VisualSonar(withLutClasses(c, lut)) {}

void VisualSonar::checkImage(const ImageView& img, const geometry::CameraModel& cam) const {
  const geometry::Intrinsics& k = cam.intrinsics();
  if (!img.valid() || img.width != k.width || img.height != k.height)
    throw std::invalid_argument("VisualSonar::scan: image is " + std::to_string(img.width) + "x" +
                                std::to_string(img.height) + " but the camera model is " + std::to_string(k.width) +
                                "x" + std::to_string(k.height));
}

namespace {

// The bearings the image covers: ground points of the image border (relative to the camera's heading,
// so that a camera looking backwards does not wrap), limited to [-maxBearing, maxBearing]. False when
// no ground between near and far distance is in the image (b0, b1 are then the configured limits).
// Not inlined: every caller gets the same rounding (the x87 keeps excess precision in registers).
__attribute__((noinline)) bool bearingRange(const geometry::CameraModel& cam, const VisualSonarConfig& cfg, double& b0,
                                            double& b1) {
  const int W = cam.intrinsics().width, H = cam.intrinsics().height;
  const Eigen::Matrix3d& R = cam.cameraToRobot().linear();
  const double heading = std::atan2(R(1, 0), R(0, 0));
  double lo = 1e9, hi = -1e9;
  const geometry::InlineCamera fc(cam);
  auto consider = [&](double u, double v) {
    const auto g = fc.imageToGround(u, v);
    if (!g) return;
    const double d = g->norm();
    if (d < cfg.nearDistance || d > cfg.farDistance) return;
    const double b = wrap(std::atan2(g->y(), g->x()) - heading);
    lo = std::min(lo, b);
    hi = std::max(hi, b);
  };
  const int step = std::max(1, std::min(W, H) / 32);
  for (int u = 0; u <= W; u += step) {
    consider(u, H - 0.5);
    if (u == 0 || u + step > W)
      for (int v = 0; v <= H; v += step) consider(u == 0 ? 0.5 : W - 0.5, v);
  }
  for (int v = 0; v <= H; v += step) consider(W / 2.0, v);
  const bool anyGround = lo <= hi;
  b0 = -cfg.maxBearing_rad;
  b1 = cfg.maxBearing_rad;
  if (anyGround) {
    b0 = std::max(b0, wrap(heading + lo));
    b1 = std::min(b1, wrap(heading + hi));
    if (b0 > b1) std::swap(b0, b1);
  }
  return anyGround;
}

// Ray i's bearing: the centre of its bin. Not inlined, so that every caller rounds alike (x87).
__attribute__((noinline)) double rayBearing(double b0, double b1, int i, int rays) {
  return b0 + (b1 - b0) * (i + 0.5) / rays;
}

std::array<double, 29> cameraKey(const ImageView& img, const geometry::CameraModel& cam) {
  const geometry::Intrinsics& k = cam.intrinsics();
  std::array<double, 29> key{};
  key[27] = img.stride;
  key[28] = static_cast<double>(img.format);
  key[0] = k.width;
  key[1] = k.height;
  key[2] = k.fx;
  key[3] = k.fy;
  key[4] = k.cx;
  key[5] = k.cy;
  key[6] = k.distortion.k1;
  key[7] = k.distortion.k2;
  key[8] = k.distortion.k3;
  key[9] = k.distortion.p1;
  key[10] = k.distortion.p2;
  const Eigen::Matrix4d& m = cam.cameraToRobot().matrix();
  for (int i = 0; i < 16; ++i) key[11 + i] = m(i % 4, i / 4);
  return key;
}

}  // namespace

namespace {

// std::ceil and std::floor for values well inside the int range, as ints. Without excess precision
// through integer truncation (the same results; std::ceil and std::floor are library calls or long
// sequences on x86-64 without SSE4.1); with it (x87) the library functions, which round their
// argument to double first.
inline int ceilInt(double x) {
#if FLT_EVAL_METHOD == 0
  const int i = static_cast<int>(x);
  return i + (i < x);
#else
  return static_cast<int>(std::ceil(x));
#endif
}
inline int floorInt(double x) {
#if FLT_EVAL_METHOD == 0
  const int i = static_cast<int>(x);
  return i - (i > x);
#else
  return static_cast<int>(std::floor(x));
#endif
}

// The pixels of one ray in scanReference's order: chords between ground samples in a geometric
// progression, each pixel once (consecutive repeats dropped). Calls f(u, v, d) for each pixel (d: the
// ground distance of the chord's far sample) until f returns false. lastU, lastV: the last pixel
// passed to f (-1 before the first).
template <class F>
inline __attribute__((always_inline)) void stepRay(const geometry::InlineCamera& fc, int W, int H,
                                                   const VisualSonarConfig& cfg, double q, double bearing, int& lastU,
                                                   int& lastV, F&& f) {
  const Eigen::Vector2d dir(std::cos(bearing), std::sin(bearing));
  lastU = -1;
  lastV = -1;
  bool havePrev = false;
  Eigen::Vector2d prev(0, 0);
  double d = cfg.nearDistance;
  for (int s = 0; s < cfg.samplesPerRay; ++s, d *= q) {
    const Eigen::Vector2d g = d * dir;
    const auto p = fc.project(Eigen::Vector3d(g.x(), g.y(), 0));
    if (!p || !p->allFinite()) {
      havePrev = false;
      continue;
    }
    if (havePrev) {
      const Eigen::Vector2d a = prev, b = *p;
      // Only the steps near the part of the chord inside the image (most of a far chord lies outside):
      // the parameter range where a + (b - a) s is in [0, W) x [0, H), widened by two steps, so that the
      // in-image test below decides exactly as on every step.
      double lo = 0, hi = 1;
      for (int axis = 0; axis < 2; ++axis) {
        const double a0 = a[axis], dd = b[axis] - a[axis], size = axis == 0 ? W : H;
        if (dd == 0) {
          if (!(a0 >= 0 && a0 < size)) hi = -1;
          continue;
        }
        const double s0 = (0 - a0) / dd, s1 = (size - a0) / dd;
        lo = std::max(lo, std::min(s0, s1));
        hi = std::min(hi, std::max(s0, s1));
      }
#if FLT_EVAL_METHOD == 0
      // Far outside the image: the test below fails for any step count (4 / max(n, 1) <= 4).
      if (hi < lo - 4.0) {
        prev = *p;
        havePrev = true;
        continue;
      }
#endif
      const double len = std::max(std::abs(b.x() - a.x()), std::abs(b.y() - a.y()));
      const int n = ceilInt(std::min(len, 4.0 * (W + H)));
      if (hi >= lo - 4.0 / std::max(n, 1)) {
        // lo <= hi + 4 / n <= 5 and hi >= -4 / n here: lo * n and hi * n are small.
        const int tFirst = std::max(1, floorInt(lo * n) - 2);
        const int tLast = std::min(n, ceilInt(hi * n) + 2);
#if FLT_EVAL_METHOD == 0
        // c = a + (b - a) * (t / n) per coordinate, as scanReference's vector expression rounds it.
        // Each coordinate is monotonic in t (t / n, the product and the sum each round monotonically),
        // so the steps inside the image are one interval [tA, tB]: found from both ends, then stepped
        // without the test.
        const double ax = a.x(), ay = a.y(), dx = b.x() - a.x(), dy = b.y() - a.y(), nd = n, Wd = W, Hd = H;
        auto inside = [&](int t) {
          const double st = static_cast<double>(t) / nd;
          const double cx = ax + dx * st, cy = ay + dy * st;
          return cx >= 0 && cy >= 0 && cx < Wd && cy < Hd;
        };
        int tA = tFirst, tB = tLast;
        while (tA <= tB && !inside(tA)) ++tA;
        while (tB > tA && !inside(tB)) --tB;
        for (int t = tA; t <= tB; ++t) {
          const double st = static_cast<double>(t) / nd;
          const double cx = ax + dx * st, cy = ay + dy * st;
          const int u = static_cast<int>(cx), v = static_cast<int>(cy);
#else
        // Excess precision (x87): scanReference's own expression, so that it rounds alike.
        for (int t = tFirst; t <= tLast; ++t) {
          const Eigen::Vector2d c = a + (b - a) * (static_cast<double>(t) / n);
          if (!(c.x() >= 0 && c.y() >= 0 && c.x() < W && c.y() < H)) continue;
          const int u = static_cast<int>(c.x()), v = static_cast<int>(c.y());
#endif
          if (u == lastU && v == lastV) continue;
          lastU = u;
          lastV = v;
          if (!f(u, v, d)) return;
        }
      }
    }
    prev = *p;
    havePrev = true;
  }
}

// scanReference's decisions along one ray, pixel by pixel. ground(k) gives pixel k's ground point
// (x, y, distance; nullptr when its ray misses the ground).
struct RayState {
  int run = 0, runAt = 0, whiteAt = 0, last = -1;
  bool white = false;  // inside a white run
  double whiteStart = 0;
};

// Processes pixel k of kind (0 obstacle, 1 field, 2 line); returns true when the ray is done (an
// obstacle run: `ray` is filled).
template <class Ground>
bool walkPixel(RayState& st, int k, std::uint8_t kind, const VisualSonarConfig& cfg, Ground&& ground, SonarRay& ray) {
  st.last = k;
  if (kind == 1) {
    st.run = 0;
    st.white = false;
    return false;
  }
  if (kind == 2) {
    st.run = 0;
    const Eigen::Vector3d* g = ground(k);  // x, y, distance
    if (!st.white) {
      st.white = true;
      st.whiteAt = k;
      st.whiteStart = g ? g->z() : 0;
    }
    // Too long for a line: a white obstacle (a robot) from the run's start.
    if (g && g->z() - st.whiteStart > cfg.maxLineRun) {
      st.runAt = st.whiteAt;
      st.run = cfg.minObstacleRun;
    } else {
      return false;
    }
  } else if (st.run == 0) {
    // An obstacle pixel right after white: the obstacle starts where the white did.
    st.runAt = st.white ? st.whiteAt : k;
    ++st.run;
  } else {
    ++st.run;
  }
  if (st.run < cfg.minObstacleRun) return false;
  if (const Eigen::Vector3d* g = ground(st.runAt)) {
    ray.obstacle = true;
    ray.obstacleGround = g->head<2>();
    ray.obstacleDistance = g->z();
    ray.freeTo = ray.obstacleDistance;
  }
  return true;
}

}  // namespace

void VisualSonar::buildRays(const ImageView& img, const geometry::CameraModel& cam) const {
  ++builds_;
  const geometry::InlineCamera fc(cam);
  const int oy = img.format == PixelFormat::YUYV ? 0 : 1, ou = img.format == PixelFormat::YUYV ? 1 : 0;
  const int W = cam.intrinsics().width, H = cam.intrinsics().height;
  paths_.resize(static_cast<std::size_t>(cfg_.rays));
  pixels_.clear();
  double b0 = 0, b1 = 0;
  anyGround_ = bearingRange(cam, cfg_, b0, b1);
  const double q = std::pow(cfg_.farDistance / cfg_.nearDistance, 1.0 / (cfg_.samplesPerRay - 1));
  for (int i = 0; i < cfg_.rays; ++i) {
    RayPath& path = paths_[static_cast<std::size_t>(i)];
    path = RayPath{};
    path.bearing_rad = rayBearing(b0, b1, i, cfg_.rays);  // bin centres
    path.first = static_cast<int>(pixels_.size());
    if (!anyGround_) continue;
    int lastU = 0, lastV = 0;
    stepRay(fc, W, H, cfg_, q, path.bearing_rad, lastU, lastV, [&](int u, int v, double d) {
      if (path.count == 0) {
        const auto g = fc.imageToGround(u + 0.5, v + 0.5);
        path.seenFrom = g ? g->norm() : d;
      }
      const std::int32_t rowOff = static_cast<std::int32_t>(v) * img.stride;
      const std::int32_t pair = static_cast<std::int32_t>(static_cast<unsigned>(u) >> 1);  // u >= 0
      pixels_.push_back(
          {rowOff + 2 * u + oy, rowOff + 4 * pair + ou, static_cast<std::int16_t>(u), static_cast<std::int16_t>(v)});
      ++path.count;
      return true;
    });
  }
  // The pixels' ground points, computed when first needed.
  groundState_.assign(pixels_.size(), 0);
  ground_.resize(pixels_.size());
}

void VisualSonar::scan(const ImageView& img, const color::Classifier& lut, const geometry::CameraModel& cam,
                       VisualSonarScan& out) const {
  checkImage(img, cam);
  const std::array<double, 29> key = cameraKey(img, cam);
  if (!haveKey_ || key != key_) {
    // A new camera model: walk the rays directly (a moving camera changes it every frame); the ray
    // pixels are kept only when the next frame has the same camera model.
    key_ = key;
    haveKey_ = true;
    cached_ = false;
    ++rebuilds_;
  } else if (!cached_) {
    buildRays(img, cam);
    cached_ = true;
  }
  out.timestamp_us = img.timestamp_us;
  out.rays.resize(static_cast<std::size_t>(cfg_.rays));
  // The classification inline for the concrete tables (a virtual call per pixel otherwise).
  if (const auto* bit = dynamic_cast<const color::BitLut*>(&lut))
    cached_ ? walkRays(img, *bit, cam, out) : walkDirect(img, *bit, cam, out);
  else if (const auto* cube = dynamic_cast<const color::CubeLut*>(&lut))
    cached_ ? walkRays(img, *cube, cam, out) : walkDirect(img, *cube, cam, out);
  else
    cached_ ? walkRays(img, lut, cam, out) : walkDirect(img, lut, cam, out);
}

template <class Lut>
void VisualSonar::walkRays(const ImageView& img, const Lut& lut, const geometry::CameraModel& cam,
                           VisualSonarScan& out) const {
  const geometry::InlineCamera fc(cam);
  const std::uint8_t* data = img.data;
  for (int i = 0; i < cfg_.rays; ++i) {
    const RayPath& path = paths_[static_cast<std::size_t>(i)];
    SonarRay& ray = out.rays[static_cast<std::size_t>(i)];
    ray = SonarRay{};
    ray.bearing_rad = path.bearing_rad;
    if (!anyGround_ || path.count == 0) continue;
    ray.seen = true;
    ray.seenFrom = path.seenFrom;
    const RayPixel* px = pixels_.data() + path.first;
    std::uint8_t* state = groundState_.data() + path.first;
    Eigen::Vector3d* gp = ground_.data() + path.first;
    // Pixel k's ground point (x, y, distance), computed once per camera model.
    auto ground = [&](int k) -> const Eigen::Vector3d* {
      if (state[k] == 0) {
        const auto g = fc.imageToGround(px[k].u + 0.5, px[k].v + 0.5);
        state[k] = g ? 1 : 2;
        if (g) gp[k] = Eigen::Vector3d(g->x(), g->y(), g->norm());
      }
      return state[k] == 1 ? &gp[k] : nullptr;
    };
    RayState st;
    auto kindAt = [&](int k) {
      const RayPixel& p = px[k];
      return kind_[lut.classIndex(data[p.yOff], data[p.cOff], data[p.cOff + 2])];
    };
    for (int k = 0; k < path.count; ++k) {
      std::uint8_t kind = kindAt(k);
      if (kind == 1 && !st.white && st.run == 0) {
        // Field after field: nothing changes; the field pixels that follow in one tight loop.
        while (k + 1 < path.count && (kind = kindAt(k + 1)) == 1) ++k;
        st.last = k;
        if (k + 1 >= path.count) break;
        ++k;  // not field: decided below
      }
      if (walkPixel(st, k, kind, cfg_, ground, ray)) break;
    }
    if (ray.obstacle) {
      ray.obstaclePixel = Eigen::Vector2d(px[st.runAt].u + 0.5, px[st.runAt].v + 0.5);
    } else {
      const Eigen::Vector3d* g = ground(st.last);
      ray.freeTo = g ? std::min(g->z(), cfg_.farDistance) : ray.seenFrom;
    }
  }
}

template <class Lut>
void VisualSonar::walkDirect(const ImageView& img, const Lut& lut, const geometry::CameraModel& cam,
                             VisualSonarScan& out) const {
  const geometry::InlineCamera fc(cam);
  const int W = cam.intrinsics().width, H = cam.intrinsics().height;
  const int oy = img.format == PixelFormat::YUYV ? 0 : 1, ou = img.format == PixelFormat::YUYV ? 1 : 0;
  const std::uint8_t* data = img.data;
  const int stride = img.stride;
  double b0 = 0, b1 = 0;
  const bool anyGround = bearingRange(cam, cfg_, b0, b1);
  const double q = std::pow(cfg_.farDistance / cfg_.nearDistance, 1.0 / (cfg_.samplesPerRay - 1));
  // The pixels the decisions may come back to: the current one, the white run's first and the
  // obstacle run's first, each with its ground point once computed.
  struct Px {
    int u = 0, v = 0;
    std::uint8_t state = 0;  // 0 not computed, 1 valid, 2 misses the ground
    Eigen::Vector3d g{0, 0, 0};
  };
  for (int i = 0; i < cfg_.rays; ++i) {
    SonarRay& ray = out.rays[static_cast<std::size_t>(i)];
    ray = SonarRay{};
    ray.bearing_rad = rayBearing(b0, b1, i, cfg_.rays);  // bin centres
    if (!anyGround) continue;
    Px cur, white, start;
    auto groundOf = [&](Px& p) -> const Eigen::Vector3d* {
      if (p.state == 0) {
        const auto g = fc.imageToGround(p.u + 0.5, p.v + 0.5);
        p.state = g ? 1 : 2;
        if (g) p.g = Eigen::Vector3d(g->x(), g->y(), g->norm());
      }
      return p.state == 1 ? &p.g : nullptr;
    };
    RayState st;
    int k = 0;
    auto ground = [&](int j) -> const Eigen::Vector3d* {
      return groundOf(j == k ? cur : j == st.whiteAt ? white : start);
    };
    bool done = false, calm = true;  // calm: no white run, no obstacle run (st.white, st.run)
    int lastU = 0, lastV = 0;
    stepRay(
        fc, W, H, cfg_, q, ray.bearing_rad, lastU, lastV, [&](int u, int v, double d) __attribute__((always_inline)) {
          const int rowOff = v * stride;
          const int cOff = rowOff + 4 * static_cast<int>(static_cast<unsigned>(u) >> 1) + ou;
          const std::uint8_t kind = kind_[lut.classIndex(data[rowOff + 2 * u + oy], data[cOff], data[cOff + 2])];
          if (k == 0) {
            ray.seen = true;
            cur = Px{u, v, 0, {0, 0, 0}};
            const Eigen::Vector3d* g = groundOf(cur);
            ray.seenFrom = g ? g->z() : d;
          }
          if (kind == 1 && calm) {  // field after field: nothing changes (st.last is not used here)
            ++k;
            return true;
          }
          if (k != 0) cur = Px{u, v, 0, {0, 0, 0}};
          done = walkPixel(st, k, kind, cfg_, ground, ray);
          calm = !st.white && st.run == 0;
          if (st.whiteAt == k) white = cur;  // a white run starts here
          if (st.runAt == k) start = cur;    // an obstacle run starts here
          ++k;
          return !done;
        });
    if (!ray.seen) continue;
    if (cur.u != lastU || cur.v != lastV) cur = Px{lastU, lastV, 0, {0, 0, 0}};  // the last pixel (field)
    if (ray.obstacle) {
      const Px& r = st.runAt == k - 1 ? cur : st.runAt == st.whiteAt ? white : start;
      ray.obstaclePixel = Eigen::Vector2d(r.u + 0.5, r.v + 0.5);
    } else {
      const Eigen::Vector3d* g = groundOf(cur);  // the last pixel
      ray.freeTo = g ? std::min(g->z(), cfg_.farDistance) : ray.seenFrom;
    }
  }
}

void VisualSonar::scanReference(const ImageView& img, const color::Classifier& lut, const geometry::CameraModel& cam,
                                VisualSonarScan& out) const {
  checkImage(img, cam);
  const geometry::Intrinsics& k = cam.intrinsics();
  out.timestamp_us = img.timestamp_us;
  out.rays.resize(static_cast<std::size_t>(cfg_.rays));
  const int W = k.width, H = k.height;

  double b0 = 0, b1 = 0;
  const bool anyGround = bearingRange(cam, cfg_, b0, b1);
  const double q = std::pow(cfg_.farDistance / cfg_.nearDistance, 1.0 / (cfg_.samplesPerRay - 1));
  for (int i = 0; i < cfg_.rays; ++i) {
    SonarRay& ray = out.rays[static_cast<std::size_t>(i)];
    ray = SonarRay{};
    ray.bearing_rad = rayBearing(b0, b1, i, cfg_.rays);  // bin centres
    if (!anyGround) continue;
    const Eigen::Vector2d dir(std::cos(ray.bearing_rad), std::sin(ray.bearing_rad));
    int run = 0, lastU = -1, lastV = -1;
    double runU = 0, runV = 0, lastInU = 0, lastInV = 0;
    bool white = false;  // inside a white run
    double whiteU = 0, whiteV = 0, whiteStart = 0;
    bool done = false;
    bool havePrev = false;
    Eigen::Vector2d prev(0, 0);
    double d = cfg_.nearDistance;
    for (int s = 0; s < cfg_.samplesPerRay && !done; ++s, d *= q) {
      const Eigen::Vector2d g = d * dir;
      const auto p = cam.project(Eigen::Vector3d(g.x(), g.y(), 0));
      if (!p || !p->allFinite()) {
        havePrev = false;
        continue;
      }
      if (havePrev) {
        const Eigen::Vector2d a = prev, b = *p;
        const double len = std::max(std::abs(b.x() - a.x()), std::abs(b.y() - a.y()));
        const int n = static_cast<int>(std::ceil(std::min(len, 4.0 * (W + H))));
        for (int t = 1; t <= n && !done; ++t) {
          const Eigen::Vector2d c = a + (b - a) * (static_cast<double>(t) / n);
          if (!(c.x() >= 0 && c.y() >= 0 && c.x() < W && c.y() < H)) continue;
          const int u = static_cast<int>(c.x()), v = static_cast<int>(c.y());
          if (u == lastU && v == lastV) continue;
          lastU = u;
          lastV = v;
          if (!ray.seen) {
            ray.seen = true;
            const auto gg = cam.imageToGround(u + 0.5, v + 0.5);
            ray.seenFrom = gg ? gg->norm() : d;
          }
          lastInU = u + 0.5;
          lastInV = v + 0.5;
          const std::uint8_t kind = kind_[lut.classIndex(img.y(u, v), img.cb(u, v), img.cr(u, v))];
          if (kind == 1) {
            run = 0;
            white = false;
            continue;
          }
          if (kind == 2) {
            run = 0;
            if (!white) {
              white = true;
              whiteU = u + 0.5;
              whiteV = v + 0.5;
              const auto gw = cam.imageToGround(whiteU, whiteV);
              whiteStart = gw ? gw->norm() : 0;
            }
            const auto gc = cam.imageToGround(u + 0.5, v + 0.5);
            // Too long for a line: a white obstacle (a robot) from the run's start.
            if (gc && gc->norm() - whiteStart > cfg_.maxLineRun) {
              runU = whiteU;
              runV = whiteV;
              run = cfg_.minObstacleRun;
            } else {
              continue;
            }
          } else if (run == 0) {
            // An obstacle pixel right after white: the obstacle starts where the white did.
            runU = white ? whiteU : u + 0.5;
            runV = white ? whiteV : v + 0.5;
            ++run;
          } else {
            ++run;
          }
          if (run >= cfg_.minObstacleRun) {
            const auto gg = cam.imageToGround(runU, runV);
            if (gg) {
              ray.obstacle = true;
              ray.obstacleGround = *gg;
              ray.obstacleDistance = gg->norm();
              ray.obstaclePixel = Eigen::Vector2d(runU, runV);
              ray.freeTo = ray.obstacleDistance;
            }
            done = true;
          }
        }
      }
      prev = *p;
      havePrev = true;
    }
    if (ray.seen && !ray.obstacle) {
      const auto gg = cam.imageToGround(lastInU, lastInV);
      ray.freeTo = gg ? std::min(gg->norm(), cfg_.farDistance) : ray.seenFrom;
    }
  }
}

geometry::CameraModel cameraFromKinematics(const naomo::Kinematics& kin, const std::array<float, 26>& joints,
                                           const geometry::Intrinsics& intrinsics, int cameraId, bool supportLeft) {
  naomo::CameraMatrixOptions o;
  o.torsoSource = naomo::TorsoSource::SupportFoot;
  o.support = supportLeft ? naomo::SupportFoot::Left : naomo::SupportFoot::Right;
  if (cameraId != 0 && cameraId != 1)
    throw std::invalid_argument("cameraFromKinematics: camera id " + std::to_string(cameraId) + " is not 0 or 1");
  const Eigen::Isometry3d pose =
      naomo::cameraToRobot(kin, joints, naomo::ImuAngles{}, naomo::Calibration{},
                           cameraId == 0 ? naomo::CameraId::Top : naomo::CameraId::Bottom, o);
  return geometry::CameraModel(intrinsics, pose);
}

ObstacleMemory::ObstacleMemory(ObstacleMemoryConfig c) : cfg_(c) {
  if (cfg_.capacity < 1) throw std::invalid_argument("ObstacleMemoryConfig.capacity must be >= 1");
  if (!(cfg_.decayTime_s > 0)) throw std::invalid_argument("ObstacleMemoryConfig.decayTime_s must be positive");
  points_.reserve(static_cast<std::size_t>(cfg_.capacity));
}

void ObstacleMemory::predict(const Eigen::Vector3d& o, double dt) {
  if (!o.allFinite() || !std::isfinite(dt) || dt < 0)
    throw std::invalid_argument("ObstacleMemory::predict: odometry and dt must be finite, dt >= 0");
  const double c = std::cos(o.z()), s = std::sin(o.z());
  const double decay = std::exp(-dt / cfg_.decayTime_s);
  for (Point& p : points_) {
    const Eigen::Vector2d r = p.position - o.head<2>();
    p.position = Eigen::Vector2d(c * r.x() + s * r.y(), -s * r.x() + c * r.y());
    p.confidence *= decay;
  }
  points_.erase(
      std::remove_if(points_.begin(), points_.end(), [&](const Point& p) { return p.confidence < cfg_.minConfidence; }),
      points_.end());
}

void ObstacleMemory::update(const VisualSonarScan& scan, double halfWidth) {
  // Each point's distance and bearing once, then the rays (the same products in the same order).
  for (Point& p : points_) {
    const double d = p.position.norm(), b = std::atan2(p.position.y(), p.position.x());
    for (const SonarRay& r : scan.rays) {
      if (!r.seen) continue;
      const double db = std::abs(wrap(b - r.bearing_rad));
      if (db <= halfWidth && d >= r.seenFrom && d + cfg_.clearMargin < r.freeTo) p.confidence *= cfg_.clearFactor;
    }
  }
  for (const SonarRay& r : scan.rays) {
    if (!r.obstacle) continue;
    Point* best = nullptr;
    double bestD = cfg_.mergeDistance;
    for (Point& p : points_) {
      const double d = (p.position - r.obstacleGround).norm();
      if (d <= bestD) {
        bestD = d;
        best = &p;
      }
    }
    if (best) {
      const double w = 1.0 / (1.0 + best->confidence);
      best->position = (1 - w) * best->position + w * r.obstacleGround;
      best->confidence = std::min(1.0, best->confidence + 0.5);
    } else if (static_cast<int>(points_.size()) < cfg_.capacity) {
      points_.push_back({r.obstacleGround, 1.0});
    } else {
      auto weakest = std::min_element(points_.begin(), points_.end(),
                                      [](const Point& a, const Point& b) { return a.confidence < b.confidence; });
      *weakest = {r.obstacleGround, 1.0};
    }
  }
  points_.erase(
      std::remove_if(points_.begin(), points_.end(), [&](const Point& p) { return p.confidence < cfg_.minConfidence; }),
      points_.end());
}

void ObstacleMemory::fill(ObstacleMap& map, int bins, double minAngle, double width) const {
  if (bins < 1 || !(width > 0) || !std::isfinite(minAngle))
    throw std::invalid_argument("ObstacleMemory::fill: need bins >= 1 and a positive bin width");
  map.binWidth_rad = width;
  map.minAngle_rad = minAngle;
  map.distance.assign(static_cast<std::size_t>(bins), ObstacleMap::kFree);
  for (const Point& p : points_) {
    const double b = std::atan2(p.position.y(), p.position.x());
    // The bin index of b, also when the bins span the wrap at +-pi.
    double rel = b - minAngle;
    rel -= 2 * kPi * std::floor(rel / (2 * kPi));
    const int i = static_cast<int>(std::floor(rel / width));
    if (i < 0 || i >= bins) continue;
    double& d = map.distance[static_cast<std::size_t>(i)];
    const double dist = p.position.norm();
    if (d == ObstacleMap::kFree || dist < d) d = dist;
  }
}

}  // namespace naovi::detect
