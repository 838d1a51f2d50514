#include "naovi/detect/pipeline.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>

// The other detectors join the pipeline when their headers exist (each is owned by its own area).
#if __has_include("naovi/detect/goals.h")
#include "naovi/detect/goals.h"
#define NAOVI_PIPELINE_GOALS 1
#endif
#if __has_include("naovi/detect/lines.h")
#include "naovi/detect/lines.h"
#define NAOVI_PIPELINE_LINES 1
#endif
#include "naovi/detect/robots.h"
#include "naovi/detect/visual_sonar.h"

namespace naovi::detect {

const char* toString(Stage s) {
  switch (s) {
    case Stage::Horizon:
      return "horizon";
    case Stage::Boundary:
      return "boundary";
    case Stage::Scanlines:
      return "scanlines";
    case Stage::Blobs:
      return "blobs";
    case Stage::Ball:
      return "ball";
    case Stage::Goals:
      return "goals";
    case Stage::Lines:
      return "lines";
    case Stage::Robots:
      return "robots";
    case Stage::Sonar:
      return "sonar";
  }
  return "?";
}

struct Pipeline::Others {
#ifdef NAOVI_PIPELINE_GOALS
  GoalConfig goals;
#endif
#ifdef NAOVI_PIPELINE_LINES
  LineDetector lines;  // keeps its buffers from frame to frame
#endif
  RobotDetector robots;
  // The visual sonar: one scan per frame into a memory of obstacle points. The pipeline has no
  // odometry, so the memory only decays with the frames' time; the NaoVi module, which knows the
  // walk's odometry, can keep its own ObstacleMemory.
  std::unique_ptr<VisualSonar> sonar;
  VisualSonarScan sonarScan;
  ObstacleMemory memory;
  std::int64_t lastSonar_us = -1;
};

namespace {

geometry::CameraModel downwardCamera(int width, int height) {
  // Looking straight down from 0.5 m: every pixel is ground, the horizon is above the image.
  return geometry::CameraModel(geometry::Intrinsics::naoV3(width, height),
                               geometry::cameraPose(Eigen::Vector3d(0, 0, 0.5), 0, 1.5));
}

}  // namespace

Pipeline::Pipeline(int width, int height, const color::Classifier& lut, const PipelineConfig& cfg)
    : width_(width),
      height_(height),
      lut_(lut),
      bit_(dynamic_cast<const color::BitLut*>(&lut)),
      cube_(dynamic_cast<const color::CubeLut*>(&lut)),
      cfg_(cfg),
      ids_(ClassIds::fromLut(lut)),
      seg_(width, height, cfg.scan),
      blobs_(static_cast<int>(seg_.maxRuns())),
      ball_(cfg.ball),
      fallbackCamera_(downwardCamera(width, height)),
      others_(std::make_unique<Others>()) {
  if (ids_.green == 0) throw std::invalid_argument("Pipeline: the LUT has no class named 'green'");
  cfg_.boundary.greenClass = ids_.green;
  scan::checkConfig(cfg_.boundary);
  ctx_.lut = &lut_;
  ctx_.ids = ids_;
  ctx_.boundary = &boundary_;
  ctx_.scan = &seg_;
}

Pipeline::~Pipeline() = default;

template <class F>
void Pipeline::stage(Stage s, F&& f) {
  if (hook_) hook_->begin(s);
  const auto t0 = std::chrono::steady_clock::now();
  f();
  const auto t1 = std::chrono::steady_clock::now();
  if (hook_) hook_->end(s);
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count();
  times_.last_ns[static_cast<int>(s)] = ns;
  times_.total_ns[static_cast<int>(s)] += ns;
}

const Percepts& Pipeline::process(const ImageView& img, const geometry::CameraModel* camera) {
  scan::checkSegmenterSize(img, width_, height_, "Pipeline");
  if (camera && (camera->intrinsics().width != width_ || camera->intrinsics().height != height_))
    throw std::invalid_argument("Pipeline: camera model is " + std::to_string(camera->intrinsics().width) + "x" +
                                std::to_string(camera->intrinsics().height) + ", frame " + std::to_string(width_) +
                                "x" + std::to_string(height_));
  image_ = &img;
  camera_ = camera;
  ctx_.image = &img;
  ctx_.camera = camera;
  percepts_.clear();
  percepts_.timestamp_us = img.timestamp_us;
  percepts_.cameraId = static_cast<std::uint8_t>(img.camera);
  stage(Stage::Horizon, [this] { runHorizon(); });
  stage(Stage::Boundary, [this] { runBoundary(); });
  stage(Stage::Scanlines, [this] { runScanlines(); });
  stage(Stage::Blobs, [this] { runBlobs(); });
  stage(Stage::Ball, [this] { runBall(); });
  if (cfg_.goals) stage(Stage::Goals, [this] { runGoals(); });
  if (cfg_.lines) stage(Stage::Lines, [this] { runLines(); });
  if (cfg_.robots) stage(Stage::Robots, [this] { runRobots(); });
  if (cfg_.sonar) stage(Stage::Sonar, [this] { runSonar(); });
  ++times_.frames;
  return percepts_;
}

__attribute__((noinline)) void Pipeline::runHorizon() {
  if (camera_) {
    horizon_ = camera_->horizon();
  } else {
    horizon_ = geometry::Horizon{};
    horizon_.kase = geometry::Horizon::Case::AboveImage;
  }
}

__attribute__((noinline)) void Pipeline::runBoundary() {
  const geometry::CameraModel& cam = camera_ ? *camera_ : fallbackCamera_;
  if (cube_)
    boundary_ = scan::findFieldBoundary(*image_, cam, scan::lutClassifier(*cube_), cfg_.boundary);
  else if (bit_)
    boundary_ = scan::findFieldBoundary(*image_, cam, scan::lutClassifier(*bit_), cfg_.boundary);
  else
    boundary_ = scan::findFieldBoundary(*image_, cam, scan::lutClassifier(lut_), cfg_.boundary);
}

__attribute__((noinline)) void Pipeline::runScanlines() {
  if (cube_)
    seg_.segment(*image_, boundary_, scan::lutClassifier(*cube_), camera_);
  else if (bit_)
    seg_.segment(*image_, boundary_, scan::lutClassifier(*bit_), camera_);
  else
    seg_.segment(*image_, boundary_, scan::lutClassifier(lut_), camera_);
}

__attribute__((noinline)) void Pipeline::runBlobs() {
  blobs_.form(seg_, ids_.orange, cfg_.ball.blobs, image_->pixelAspect);
}

__attribute__((noinline)) void Pipeline::runBall() { ball_.detect(ctx_, blobs_, percepts_); }

__attribute__((noinline)) void Pipeline::runGoals() {
#ifdef NAOVI_PIPELINE_GOALS
  detectGoals(ctx_, others_->goals, percepts_);
#endif
}

__attribute__((noinline)) void Pipeline::runLines() {
#ifdef NAOVI_PIPELINE_LINES
  others_->lines.detect(ctx_, percepts_);
#endif
}

__attribute__((noinline)) void Pipeline::runRobots() { others_->robots.detect(ctx_, percepts_, cfg_.robotViews.get()); }

__attribute__((noinline)) void Pipeline::runSonar() {
  // 36 bins of 5 degrees over the camera's +-90 degrees around the robot's x axis.
  constexpr int kBins = 36;
  constexpr double kBin = 3.14159265358979323846 / kBins;
  if (!ctx_.camera || ids_.white == 0) {
    percepts_.obstacles.distance.clear();
    return;
  }
  Others& o = *others_;
  if (!o.sonar) o.sonar = std::make_unique<VisualSonar>(VisualSonarConfig{}, lut_);
  o.sonar->scan(*image_, lut_, *ctx_.camera, o.sonarScan);
  const std::int64_t t = image_->timestamp_us;
  const double dt = o.lastSonar_us < 0 || t < o.lastSonar_us ? 0.0 : static_cast<double>(t - o.lastSonar_us) * 1e-6;
  o.lastSonar_us = t;
  o.memory.predict(Eigen::Vector3d::Zero(), dt);
  const int rays = std::max(1, static_cast<int>(o.sonarScan.rays.size()));
  o.memory.update(o.sonarScan, o.sonar->config().maxBearing_rad / rays);
  o.memory.fill(percepts_.obstacles, kBins, -kBins / 2 * kBin, kBin);
}

geometry::CameraModel cameraFromBHuman2009(const bhuman2009::CameraMatrix& m) {
  if (!m.isValid) throw std::invalid_argument("cameraFromBHuman2009: the camera matrix is flagged invalid");
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) pose.linear()(r, c) = m.rotation[r][c];
  pose.translation() = Eigen::Vector3d(m.translation_mm[0], m.translation_mm[1], m.translation_mm[2]) * 0.001;
  return geometry::CameraModel(geometry::Intrinsics::bhuman2009(), pose);
}

}  // namespace naovi::detect
