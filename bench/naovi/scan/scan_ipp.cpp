// Runs one stage of the scan benchmarks N times on the benchmark frame (scene.h), for callgrind's
// instruction counts per frame and per sample (docs/vision.md, Performance):
//   valgrind --tool=callgrind --toggle-collect='*stage_STAGE*' naovi_scan_ipp STAGE N [L U S F [BALL_M [BSF [LC
//   [MS]]]]]
// (toggle exactly one stage function: callgrind toggles collection at every nested match, so a
// pattern matching stage_pipeline and the stages it calls collects almost nothing; apipeline and
// asegment run stage_pipeline and stage_segment)
// STAGE: full (BitLut::classify of the whole frame), horizon, boundary (findFieldBoundary),
// segment (ScanlineSegmenter::segment on a boundary found once), pipeline (horizon + boundary +
// segment, as BM_ScanPipeline), reference (segmentReference); apipeline and asegment: the same with
// the camera-aware grid (ScanlineConfig::adaptive, the grid computed from the camera each frame; with
// LOWER .. FINE given, the adaptive grid's anchor spacing and upper scanlines; BALL_M sets the ball
// diameter, BSF the ball step fraction, LC the line columns, MS the largest step: ScanlineConfig).
// STAGE:POSE picks the frame of camera pose 0, 1 or 2 (scene.h; default 0), e.g.
//   valgrind --tool=callgrind --toggle-collect='*stage_pipeline*' naovi_scan_ipp apipeline:1 10
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "naovi/scan/scanlines.h"
#include "scene.h"

using namespace naovi;

namespace {
int gPose = 0;
const geometry::CameraModel* gCamera = nullptr;  // the camera for the adaptive grid, null for the fixed one
auto& S() { return benchscene::scene(gPose); }

__attribute__((noinline)) unsigned stage_full(std::uint8_t* out) {
  S().lut.classify(S().image.view(), out, 320);
  return out[1000];
}
__attribute__((noinline)) unsigned stage_horizon() {
  const geometry::Horizon h = S().camera.horizon();
  return static_cast<unsigned>(h.line.vLeft);
}
__attribute__((noinline)) scan::FieldBoundary stage_boundary() {
  return scan::findFieldBoundary(S().image.view(), S().camera, scan::lutClassifier(S().lut));
}
__attribute__((noinline)) unsigned stage_segment(scan::ScanlineSegmenter& seg, const scan::FieldBoundary& fb) {
  seg.segment(S().image.view(), fb, scan::lutClassifier(S().lut), gCamera);
  return static_cast<unsigned>(seg.runCount());
}
__attribute__((noinline)) unsigned stage_reference(scan::ScanlineSegmenter& seg, const scan::FieldBoundary& fb) {
  seg.segmentReference(S().image.view(), fb, scan::lutClassifier(S().lut), gCamera);
  return static_cast<unsigned>(seg.runCount());
}
__attribute__((noinline)) unsigned stage_pipeline(scan::ScanlineSegmenter& seg) {
  const unsigned h = stage_horizon();
  const scan::FieldBoundary fb = stage_boundary();
  return h + stage_segment(seg, fb);
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr,
                 "usage: naovi_scan_ipp full|horizon|boundary|segment|pipeline|reference|asegment|apipeline[:POSE] "
                 "[N [L U S F [BALL_M [BSF [LC [MS]]]]]]\n");
    return 2;
  }
  char stage[64];
  std::snprintf(stage, sizeof stage, "%s", argv[1]);
  if (char* colon = std::strchr(stage, ':')) {
    *colon = 0;
    gPose = std::atoi(colon + 1);
    if (gPose < 0 || gPose >= benchscene::kPoseCount) {
      std::fprintf(stderr, "naovi_scan_ipp: pose %d out of range 0..%d\n", gPose, benchscene::kPoseCount - 1);
      return 2;
    }
  }
  const bool adaptive = stage[0] == 'a' && (!std::strcmp(stage, "asegment") || !std::strcmp(stage, "apipeline"));
  const char* st = adaptive ? stage + 1 : stage;
  const int n = argc > 2 ? std::atoi(argv[2]) : 10;
  scan::ScanlineConfig cfg;
  if (argc > 6) {
    cfg.lowerSpacing = std::atoi(argv[3]);
    cfg.upperSpacing = std::atoi(argv[4]);
    cfg.step = std::atoi(argv[5]);
    cfg.fineRows = std::atoi(argv[6]);
  }
  cfg.adaptive = adaptive;
  if (argc > 7) cfg.ballDiameter = std::atof(argv[7]);
  if (argc > 8) cfg.ballStepFraction = std::atof(argv[8]);
  if (argc > 9) cfg.lineColumns = std::atoi(argv[9]);
  if (argc > 10) cfg.maxStep = std::atoi(argv[10]);
  if (adaptive) gCamera = &S().camera;
  S();  // renders the frame (outside the collected stages)
  scan::ScanlineSegmenter seg(320, 240, cfg);
  std::vector<std::uint8_t> out(320 * 240);
  const scan::FieldBoundary fb = stage_boundary();
  unsigned sum = 0;
  for (int i = 0; i < n; ++i) {
    if (!std::strcmp(st, "full"))
      sum += stage_full(out.data());
    else if (!std::strcmp(st, "horizon"))
      sum += stage_horizon();
    else if (!std::strcmp(st, "boundary"))
      sum += static_cast<unsigned>(stage_boundary().found);
    else if (!std::strcmp(st, "segment"))
      sum += stage_segment(seg, fb);
    else if (!std::strcmp(st, "reference"))
      sum += stage_reference(seg, fb);
    else if (!std::strcmp(st, "pipeline"))
      sum += stage_pipeline(seg);
    else
      return 2;
  }
  if (seg.adaptiveActive()) {  // the grid of this frame: per band, rows, spacing / step, ball width, line extent
    for (std::size_t b = 0; b < seg.bands().size(); ++b) {
      const auto& band = seg.bands()[b];
      const int r0 = static_cast<int>(b) * cfg.bandRows, r1 = r0 + cfg.bandRows;
      long ballSamples = 0, lineSamples = 0;  // grid samples of this band's rows on ball / line columns
      for (const scan::Scanline& s : seg.scanlines())
        if (s.level == 0) (s.lineColumn ? lineSamples : ballSamples) += seg.samplesIn(s, r0, r1);
      std::printf(
          "band %3d: spacing %2d step %d line step %d (ball %.1f x %.1f px, line %.1f px), samples %ld ball "
          "+ %ld line\n",
          r0, band.spacing, band.step, band.lineStep, band.ballWidth_px, band.ballHeight_px, band.lineExtent_px,
          ballSamples, lineSamples);
    }
  }
  std::printf("%s (pose %d) x %d: runs %d, samples %ld, checksum %u\n", argv[1], gPose, n, seg.runCount(),
              seg.samples(), sum);
  // A digest of the last frame's runs, scanline bounds and boundary (FNV-1a over their fields): equal
  // digests before and after a speed-up show the same output, not only the same counts.
  std::uint64_t dg = 1469598103934665603ull;
  const auto mix = [&dg](long long x) {
    for (int b = 0; b < 8; ++b, x >>= 8) dg = (dg ^ static_cast<std::uint8_t>(x)) * 1099511628211ull;
  };
  for (int i = 0; i < seg.runCount(); ++i) {
    const scan::Run& r = seg.runs()[i];
    mix(r.u), mix(r.start), mix(r.end), mix(r.cls), mix(r.level);
  }
  for (const scan::Scanline& s : seg.scanlines())
    mix(s.u), mix(s.vTop), mix(s.vBottom), mix(s.firstRun), mix(s.runCount);
  mix(static_cast<int>(fb.status)), mix(fb.found);
  for (int i = 0; i < fb.scanlines; ++i) mix(fb.u[i]), mix(fb.v[i]), mix(fb.inlier[i]);
  for (double x : {fb.ransac.vLeft, fb.ransac.vRight, fb.regression.vLeft, fb.regression.vRight, fb.limit.vLeft,
                   fb.limit.vRight}) {
    long long bits;
    std::memcpy(&bits, &x, sizeof bits);
    mix(bits);
  }
  std::printf("digest %016llx\n", static_cast<unsigned long long>(dg));
  return 0;
}
