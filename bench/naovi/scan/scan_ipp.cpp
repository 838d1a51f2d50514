// Runs one stage of the scan benchmarks N times on the benchmark frame (scene.h), for callgrind's
// instruction counts per frame and per sample (docs/vision.md, Performance):
//   valgrind --tool=callgrind --toggle-collect='stage_*' naovi_scan_ipp STAGE N [LOWER UPPER STEP FINE]
// STAGE: full (BitLut::classify of the whole frame), horizon, boundary (findFieldBoundary),
// segment (ScanlineSegmenter::segment on a boundary found once), pipeline (horizon + boundary +
// segment, as BM_ScanPipeline), reference (segmentReference).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "naovi/scan/scanlines.h"
#include "scene.h"

using namespace naovi;

namespace {
auto& S() { return benchscene::scene(); }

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
  seg.segment(S().image.view(), fb, scan::lutClassifier(S().lut));
  return static_cast<unsigned>(seg.runCount());
}
__attribute__((noinline)) unsigned stage_reference(scan::ScanlineSegmenter& seg, const scan::FieldBoundary& fb) {
  seg.segmentReference(S().image.view(), fb, scan::lutClassifier(S().lut));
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
    std::fprintf(stderr, "usage: naovi_scan_ipp full|horizon|boundary|segment|pipeline|reference [N [L U S F]]\n");
    return 2;
  }
  const int n = argc > 2 ? std::atoi(argv[2]) : 10;
  scan::ScanlineConfig cfg;
  if (argc > 6) {
    cfg.lowerSpacing = std::atoi(argv[3]);
    cfg.upperSpacing = std::atoi(argv[4]);
    cfg.step = std::atoi(argv[5]);
    cfg.fineRows = std::atoi(argv[6]);
  }
  S();  // renders the frame (outside the collected stages)
  scan::ScanlineSegmenter seg(320, 240, cfg);
  std::vector<std::uint8_t> out(320 * 240);
  const scan::FieldBoundary fb = stage_boundary();
  const char* st = argv[1];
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
  std::printf("%s x %d: runs %d, samples %ld, checksum %u\n", st, n, seg.runCount(), seg.samples(), sum);
  return 0;
}
