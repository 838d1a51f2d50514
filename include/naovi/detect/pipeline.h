// The NaoVi per-frame pipeline: one camera frame in, the Percepts out.
//
//   horizon    the camera model's horizon (no camera: the whole image is taken as ground)
//   boundary   the field boundary and goal-height limit (scan/field_boundary.h)
//   scanlines  classification on the two-level scanlines only (scan/scanlines.h)
//   blobs      orange blobs from the runs (detect/blobs.h)
//   ball       the orange ball (detect/ball.h); optionally the any-colour ball (detect/any_ball.h)
//   goals      posts and crossbars (detect/goals.h)
//   lines      field lines, intersections, centre circle (detect/lines.h)
//   robots     robot candidates (detect/robots.h)            -- see the marked place in pipeline.cpp
//   sonar      the visual sonar's obstacle map (detect/visual_sonar.h) -- see the marked place
//
// Accounting: each stage is its own non-inlined function (so callgrind's inclusive costs split the
// frame by stage), its wall time is kept per frame and summed, and an optional StageHook is called
// before and after each stage (e.g. to toggle callgrind's collection or to count cycles).
//
// Hot path: every buffer is sized in the constructor for the frame size; process() allocates nothing
// in the horizon, boundary, scanline, blob and ball stages (the other detectors own their buffers).
#pragma once

#include <array>
#include <cstdint>
#include <memory>

#include "naovi/camera/bhuman_log.h"
#include "naovi/color/lut.h"
#include "naovi/detect/ball.h"
#include "naovi/detect/blobs.h"
#include "naovi/detect/context.h"
#include "naovi/detect/percepts.h"
#include "naovi/geometry/camera_model.h"
#include "naovi/scan/field_boundary.h"
#include "naovi/scan/scanlines.h"

namespace naovi::detect {

class RobotViewClassifier;  // detect/robots.h

enum class Stage : std::uint8_t { Horizon, Boundary, Scanlines, Blobs, Ball, Goals, Lines, Robots, Sonar };
inline constexpr int kStageCount = 9;
const char* toString(Stage s);  // "horizon", "boundary", ...

class StageHook {
 public:
  virtual ~StageHook() = default;
  virtual void begin(Stage) {}
  virtual void end(Stage) {}
};

struct PipelineConfig {
  scan::ScanlineConfig scan;
  scan::FieldBoundaryConfig boundary;  // greenClass is set from the LUT
  BallConfig ball;
  bool goals = true, lines = true, robots = true, sonar = true;  // stages of the other detectors
  // A trained view model (RobotViewClassifier::load); null: every robot's view is Unknown.
  std::shared_ptr<const RobotViewClassifier> robotViews;
};

struct StageTimes {
  std::array<std::int64_t, kStageCount> last_ns{};   // the last frame
  std::array<std::int64_t, kStageCount> total_ns{};  // since construction / reset()
  std::int64_t frames = 0;
  void reset() { *this = StageTimes{}; }
};

class Pipeline {
 public:
  // lut must outlive the pipeline. Throws std::invalid_argument for a bad size or configuration and
  // when the LUT has no green class (no field boundary without it).
  Pipeline(int width, int height, const color::Classifier& lut, const PipelineConfig& cfg = {});
  ~Pipeline();
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  // Runs every stage on img (its size must be the pipeline's). camera: the frame's camera model, or
  // null (then no horizon, no ground coordinates, no size checks). Returns the percepts (valid until
  // the next call). Throws std::invalid_argument for a frame of the wrong size or an invalid view.
  const Percepts& process(const ImageView& img, const geometry::CameraModel* camera);

  const Percepts& percepts() const { return percepts_; }
  const FrameContext& context() const { return ctx_; }
  const scan::FieldBoundary& boundary() const { return boundary_; }
  const scan::ScanlineSegmenter& segmenter() const { return seg_; }
  const BallDetector& ball() const { return ball_; }
  const BlobFormer& orangeBlobs() const { return blobs_; }
  const geometry::Horizon& horizon() const { return horizon_; }
  const StageTimes& times() const { return times_; }
  StageTimes& times() { return times_; }
  void setHook(StageHook* hook) { hook_ = hook; }
  const ClassIds& classIds() const { return ids_; }

 private:
  void runHorizon();
  void runBoundary();
  void runScanlines();
  void runBlobs();
  void runBall();
  void runGoals();
  void runLines();
  void runRobots();
  void runSonar();
  template <class F>
  void stage(Stage s, F&& f);

  int width_, height_;
  const color::Classifier& lut_;
  const color::BitLut* bit_;
  const color::CubeLut* cube_;
  PipelineConfig cfg_;
  ClassIds ids_;
  scan::ScanlineSegmenter seg_;
  BlobFormer blobs_;
  BallDetector ball_;
  geometry::CameraModel fallbackCamera_;  // no camera: looks straight down, the horizon above the image
  const geometry::CameraModel* camera_ = nullptr;
  const ImageView* image_ = nullptr;
  geometry::Horizon horizon_;
  scan::FieldBoundary boundary_;
  FrameContext ctx_;
  Percepts percepts_;
  StageTimes times_;
  StageHook* hook_ = nullptr;
  struct Others;  // the other detectors' configurations and state (pipeline.cpp)
  std::unique_ptr<Others> others_;
};

// The camera model of a B-Human 2009 log frame: their camera matrix (camera-to-robot, millimetres;
// their camera frame is ours: x forward, y left, z up) with Intrinsics::bhuman2009(). Throws
// std::invalid_argument when the matrix is flagged invalid.
geometry::CameraModel cameraFromBHuman2009(const bhuman2009::CameraMatrix& m);

}  // namespace naovi::detect
