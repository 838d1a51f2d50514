// The whole NaoVi pipeline on QVGA frames, with the split per stage, against a baseline in the same
// run: classifying every pixel and the run-length segmentation of the whole image (the thesis's
// table 8.1 baseline). Two stages also against their own baselines: the visual sonar's direct walk
// on the moving camera against VisualSonar::scanReference, and the robot detector's BitLut mask rows
// against the class-index rows of any other classifier.
//
// Scenes (rendered 2009 field, Nao V3 camera 0.5 m high, one LUT for all):
//   ball_robot    ball at 1.1 m, one cylinder robot at 2.1 m (the figure of the earlier versions)
//   near_robots   centre circle and penalty area, two posed robots 0.9 and 1.5 m away (noise 2, blur 1)
//   goal          the yellow goal (both posts and the crossbar), a blue robot at 2.4 m (noise 2, blur 1)
//   field         lines and a ball, no robot, no goal (noise 2)
//   moving        ball_robot with the camera pitch changing every frame (the visual sonar rebuilds its
//                 rays: the cost on a walking robot)
//
// Instruction counts (deterministic, the figure to track; docs/detection.md), one scene per run:
//   NAOVI_CALLGRIND_FRAMES=20 NAOVI_SCENE=near_robots valgrind --tool=callgrind --collect-atstart=no
//       --toggle-collect='*countedFrames*' build/.../naovi_detect_bench                (one line)
//   callgrind_annotate --inclusive=yes callgrind.out.* | grep Pipeline::run
// With NAOVI_CALLGRIND_FRAMES set the program processes two frames first (buffers sized), then that
// many frames inside countedFrames(), and no benchmarks: the counted instructions divided by the frame
// count are the steady-state cost per frame.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "naovi/detect/pipeline.h"
#include "naovi/detect/robots.h"
#include "naovi/detect/visual_sonar.h"
#include "naovi/render/renderer.h"
#include "naovi/render/robot_views.h"

namespace {

using namespace naovi;

color::BitLut renderLut() {
  color::BitLut lut;
  lut.setBox(lut.findClass("green"), 40, 160, 80, 120, 65, 105);
  lut.setBox(lut.findClass("white"), 170, 255, 110, 150, 105, 150);
  lut.setBox(lut.findClass("orange"), 60, 230, 0, 80, 170, 255);
  lut.setBox(lut.findClass("yellow"), 150, 240, 0, 70, 120, 169);
  lut.setBox(lut.findClass("blue"), 40, 130, 170, 230, 70, 115);
  lut.setBox(lut.findClass("red"), 40, 130, 90, 125, 190, 240);
  lut.setBox(lut.findClass("robotblue"), 40, 110, 150, 169, 100, 125);
  return lut;
}

constexpr const char* kScenes[] = {"ball_robot", "near_robots", "goal", "field", "moving"};
constexpr int kSceneCount = 5;

struct Scene {
  std::string name;
  std::vector<geometry::CameraModel> cams;  // one per frame, cycled (moving: several poses)
  Image img;
};

Scene makeScene(const std::string& name) {
  Scene sc;
  sc.name = name;
  render::Scene s;
  render::Truth truth;
  geometry::CameraModel cam(geometry::Intrinsics::naoV3(320, 240),
                            geometry::cameraPose(Eigen::Vector3d(0.05, 0, 0.5), 0.1, 0.3));
  if (name == "ball_robot" || name == "moving") {
    s.observer = Eigen::Vector3d(0.5, -0.3, 0.2);
    s.ball = Eigen::Vector2d(1.6, 0.1);
    s.robots.push_back(render::RobotSpec{Eigen::Vector2d(2.5, 0.6), render::Red});
    s.effects.noiseSigma = 2;
    render::renderScene(s, cam, sc.img, truth);
    if (name == "moving") {
      for (int k = 0; k < 4; ++k)
        sc.cams.emplace_back(geometry::Intrinsics::naoV3(320, 240),
                             geometry::cameraPose(Eigen::Vector3d(0.05, 0, 0.5), 0.1, 0.3 + 0.002 * k));
    }
  } else if (name == "near_robots") {
    cam = geometry::CameraModel(geometry::Intrinsics::naoV3(320, 240),
                                geometry::cameraPose(Eigen::Vector3d(0.05, 0, 0.5), 0.0, 0.3));
    s.observer = Eigen::Vector3d(-0.9, 0.3, 0.0);
    s.hasBall = false;
    s.effects.noiseSigma = 2;
    s.effects.blurPasses = 1;
    render::renderScene(s, cam, sc.img, truth);
    render::paintRobots({{{0.6, 0.5}, 3.0, render::Red}, {{1.2, -0.4}, 1.6, render::RobotBlue}}, s, cam, sc.img, truth);
  } else if (name == "goal") {
    cam = geometry::CameraModel(geometry::Intrinsics::naoV3(320, 240),
                                geometry::cameraPose(Eigen::Vector3d(0.05, 0, 0.5), 0, 0.12));
    s.observer = Eigen::Vector3d(0.3, 0.1, 0.05);
    s.effects.noiseSigma = 2;
    s.effects.blurPasses = 1;
    s.robots.push_back({Eigen::Vector2d(2.7, 0.1), render::RobotBlue});
    render::renderScene(s, cam, sc.img, truth);
  } else if (name == "field") {
    s.observer = Eigen::Vector3d(-1.2, 1.0, -0.6);
    s.ball = Eigen::Vector2d(-0.4, 0.2);
    s.showGoals = false;
    s.effects.noiseSigma = 2;
    render::renderScene(s, cam, sc.img, truth);
  } else {
    std::fprintf(stderr, "unknown scene '%s' (ball_robot, near_robots, goal, field, moving)\n", name.c_str());
    std::exit(2);
  }
  if (sc.cams.empty()) sc.cams.push_back(cam);
  return sc;
}

const color::BitLut& lut() {
  static const color::BitLut l = renderLut();
  return l;
}

const Scene& scene(int k) {
  static std::vector<Scene> all = [] {
    std::vector<Scene> v;
    for (const char* n : kScenes) v.push_back(makeScene(n));
    return v;
  }();
  return all[static_cast<std::size_t>(k)];
}

void BM_Pipeline(benchmark::State& state) {
  const Scene& sc = scene(static_cast<int>(state.range(0)));
  state.SetLabel(sc.name);
  detect::Pipeline pl(320, 240, lut());
  const ImageView v = sc.img.view();
  std::size_t f = 0;
  for (auto _ : state) benchmark::DoNotOptimize(pl.process(v, &sc.cams[f++ % sc.cams.size()]).ball);
  const auto& t = pl.times();
  for (int k = 0; k < detect::kStageCount; ++k)
    state.counters[std::string(detect::toString(static_cast<detect::Stage>(k))) + "_us"] =
        benchmark::Counter(t.total_ns[k] * 1e-3 / static_cast<double>(t.frames));
}
BENCHMARK(BM_Pipeline)->DenseRange(0, kSceneCount - 1);

// Baseline: every pixel classified, then CMVision-style run-length regions of the whole image.
void BM_BaselineWholeImageRunLength(benchmark::State& state) {
  const Scene& sc = scene(0);
  std::vector<std::uint8_t> classes(320 * 240);
  scan::RunLengthSegmenter rl(320, 240);
  for (auto _ : state) {
    lut().classify(sc.img.view(), classes.data(), 320);
    rl.segment(classes.data());
    rl.makeBlobs(1);
    benchmark::DoNotOptimize(rl.blobCount());
  }
}
BENCHMARK(BM_BaselineWholeImageRunLength);

// The visual sonar on the moving camera (a new camera model every frame: the direct walk) against
// its plain reference (the camera model's own functions, every ray pixel projected), same frames.
void sonarMoving(benchmark::State& state, bool reference) {
  const Scene& sc = scene(4);  // moving
  const detect::VisualSonar sonar(detect::VisualSonarConfig{}, lut());
  detect::VisualSonarScan out;
  const ImageView v = sc.img.view();
  std::size_t f = 0;
  for (auto _ : state) {
    const geometry::CameraModel& cam = sc.cams[f++ % sc.cams.size()];
    reference ? sonar.scanReference(v, lut(), cam, out) : sonar.scan(v, lut(), cam, out);
    benchmark::DoNotOptimize(out.rays.data());
  }
}
void BM_SonarMovingDirect(benchmark::State& state) { sonarMoving(state, false); }
void BM_SonarMovingReference(benchmark::State& state) { sonarMoving(state, true); }
BENCHMARK(BM_SonarMovingDirect);
BENCHMARK(BM_SonarMovingReference);

// The robot detector with the BitLut (window and probe rows as class masks, team-free stretches
// skipped) against the class-index rows that every other classifier gets (the detector's path before
// the mask fast path; this classifier answers as the BitLut through its index rows), same frame.
class IndexRowsLut final : public color::Classifier {
 public:
  explicit IndexRowsLut(const color::BitLut& l) : l_(l) { setClasses(l.classes(), l.priorityOrder()); }
  color::ClassMask mask(std::uint8_t y, std::uint8_t u, std::uint8_t v) const override { return l_.mask(y, u, v); }
  std::uint8_t classIndex(std::uint8_t y, std::uint8_t u, std::uint8_t v) const override {
    return l_.classIndex(y, u, v);
  }
  void classifyRow(const std::uint8_t* row, int width, PixelFormat format, std::uint8_t* out,
                   color::ClassOutput what = color::ClassOutput::Index) const override {
    l_.classifyRow(row, width, format, out, what);
  }

 private:
  const color::BitLut& l_;
};
void robots(benchmark::State& state, bool indexRows) {
  const Scene& sc = scene(static_cast<int>(state.range(0)));
  state.SetLabel(sc.name);
  detect::Pipeline pl(320, 240, lut());
  const ImageView v = sc.img.view();
  pl.process(v, &sc.cams[0]);
  detect::FrameContext ctx = pl.context();
  ctx.image = &v;
  const IndexRowsLut rows(lut());
  if (indexRows) ctx.lut = &rows;
  detect::RobotDetector det;
  detect::Percepts p;
  for (auto _ : state) {
    det.detect(ctx, p);
    benchmark::DoNotOptimize(p.robots.data());
  }
}
void BM_RobotsBitLutMasks(benchmark::State& state) { robots(state, false); }
void BM_RobotsIndexRows(benchmark::State& state) { robots(state, true); }
BENCHMARK(BM_RobotsBitLutMasks)->Arg(0)->Arg(1);
BENCHMARK(BM_RobotsIndexRows)->Arg(0)->Arg(1);

// The frames callgrind counts (toggle-collect on this function).
__attribute__((noinline)) int countedFrames(detect::Pipeline& pl, const Scene& sc, int frames, int& robots) {
  int balls = 0;
  for (int i = 0; i < frames; ++i) {
    const detect::Percepts& p = pl.process(sc.img.view(), &sc.cams[static_cast<std::size_t>(i) % sc.cams.size()]);
    balls += p.ball.has_value();
    robots += static_cast<int>(p.robots.size());
  }
  return balls;
}

}  // namespace

int main(int argc, char** argv) {
  if (const char* n = std::getenv("NAOVI_CALLGRIND_FRAMES")) {
    const char* name = std::getenv("NAOVI_SCENE");
    const Scene sc = makeScene(name ? name : "ball_robot");
    detect::Pipeline pl(320, 240, lut());
    for (int i = 0; i < 2; ++i) pl.process(sc.img.view(), &sc.cams[static_cast<std::size_t>(i) % sc.cams.size()]);
    const int frames = std::atoi(n);
    int robots = 0;
    const int balls = countedFrames(pl, sc, frames, robots);
    const detect::Percepts& p = pl.percepts();
    std::printf(
        "scene %s: %d frames, %d with a ball, %d robots; last frame: %zu lines, %zu intersections, %s, %zu goal posts, "
        "%zu obstacle bins\n",
        sc.name.c_str(), frames, balls, robots, p.lines.size(), p.intersections.size(),
        p.centreCircle ? "circle" : "no circle", p.goalPosts.size(), p.obstacles.distance.size());
    return 0;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
