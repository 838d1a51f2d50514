// Where the calibrated LUT and B-Human's 2009 table disagree on orange (issue 6 of naokit): calibrates
// from all 160 frames of the B-Human 2009 log (step 4, as docs/calibration.md's shipped LUTs) with the
// current calibrate(), then breaks the orange misses down by frame range, by the class our table gives,
// and by Y/U/V against the clusters. Built as build/<dir>/tools/analysis/naovi_orange_misses:
//   naovi_orange_misses [DATA_DIR [LIGHT_SPREAD [MAX_MAHALANOBIS]]]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "naovi/color/calibrate.h"
#include "naovi/color/lut.h"

using namespace naovi;
using namespace naovi::color;

namespace {

std::vector<Image> loadFrames(const std::string& dir) {
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  std::vector<Image> out;
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    std::vector<char> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (b.size() != 307200) continue;
    Image img(640, 240);
    std::copy(b.begin(), b.end(), reinterpret_cast<char*>(img.data()));
    out.push_back(std::move(img));
  }
  return out;
}

// Sums of Y, U, V, chroma and the Y / chroma ratio of a set of pixels, with a coarse Y histogram.
struct Stats {
  long n = 0;
  double y = 0, u = 0, v = 0, c = 0;
  long yh[8] = {};
  void add(int py, int pu, int pv) {
    ++n;
    y += py, u += pu, v += pv;
    c += std::hypot(pu - 128.0, pv - 128.0);
    ++yh[std::min(7, py / 32)];
  }
  void print(const char* what) const {
    if (!n) {
      std::printf("  %-28s      0\n", what);
      return;
    }
    std::printf("  %-28s %6ld  Y %5.1f U %5.1f V %5.1f chroma %5.1f  Y/32:", what, n, y / n, u / n, v / n, c / n);
    for (long h : yh) std::printf(" %5.1f", 100.0 * h / n);
    std::printf("\n");
  }
};

void analyse(const char* name, const Classifier& ours, const CubeLut& ref, const std::vector<Image>& frames) {
  const int refOrange = ref.findClass("orange"), ourOrange = ours.findClass("orange"), ourRed = ours.findClass("red");
  std::printf("\n=== %s ===\n", name);
  Agreement ag;
  for (const auto& f : frames) accumulateAgreement(ref, ours, f.view(), ag);
  for (const char* c : {"green", "white", "orange", "blue"})
    std::printf("%s %.1f %% (precision %.1f %%)  ", c, 100 * ag.recall(ag.find(c)), 100 * ag.precision(ag.find(c)));
  std::printf("\n");
  std::printf("frames   B-H orange  agree   ours:red  ours:none ours:other   ours-orange-not-BH  our red px\n");
  long tRef = 0, tAgree = 0, tTest = 0;
  Stats hit, missRed, missNone, missOther, falsePos, lowRedMiss;
  long lowRedRef = 0, lowRedAgree = 0, lowRedFrames = 0;
  std::vector<long> fpByRef(ref.classCount() + 1, 0), missByOurs(ours.classCount() + 1, 0);
  for (std::size_t f0 = 0; f0 < frames.size(); f0 += 10) {
    long r = 0, a = 0, mr = 0, mn = 0, mo = 0, fp = 0, red = 0;
    for (std::size_t f = f0; f < std::min(frames.size(), f0 + 10); ++f) {
      const ImageView v = frames[f].view();
      long fr = 0, fa = 0, fred = 0;
      const ClassImage rc = ref.classify(v), tc = ours.classify(v);
      for (int row = 0; row < v.height; ++row)
        for (int x = 0; x < v.width; ++x) fred += tc.data[row * v.width + x] == ourRed;
      const bool lowRed = fred < 0.005 * v.width * v.height;
      lowRedFrames += lowRed;
      for (int row = 0; row < v.height; ++row)
        for (int x = 0; x < v.width; ++x) {
          const int ri = rc.data[row * v.width + x], ti = tc.data[row * v.width + x];
          const int py = v.y(x, row), pu = v.cb(x, row), pv = v.cr(x, row);
          if (ti == ourOrange) ++tTest;
          if (ti == ourOrange && ri != refOrange) ++fp, ++fpByRef[ri], falsePos.add(py, pu, pv);
          if (ri != refOrange) continue;
          ++fr;
          if (ti == ourOrange) {
            ++fa;
            hit.add(py, pu, pv);
            continue;
          }
          ++missByOurs[ti];
          if (lowRed) lowRedMiss.add(py, pu, pv);
          if (ti == ourRed)
            ++mr, missRed.add(py, pu, pv);
          else if (ti == 0)
            ++mn, missNone.add(py, pu, pv);
          else
            ++mo, missOther.add(py, pu, pv);
        }
      red += fred;
      r += fr, a += fa;
      if (lowRed) lowRedRef += fr, lowRedAgree += fa;
    }
    tRef += r, tAgree += a;
    std::printf("%3zu-%3zu %10ld %6.1f%% %9ld %9ld %9ld %18ld %12ld\n", f0, f0 + 9, r, r ? 100.0 * a / r : 0.0, mr, mn,
                mo, fp, red);
  }
  std::printf(
      "orange recall %.1f %% (%ld / %ld), precision %.1f %%; frames with under 0.5 %% red (%ld): recall %.1f %%\n",
      100.0 * tAgree / tRef, tAgree, tRef, 100.0 * tAgree / std::max(1L, tTest), lowRedFrames,
      100.0 * lowRedAgree / std::max(1L, lowRedRef));
  std::printf("misses by our class:");
  for (int k = 0; k <= ours.classCount(); ++k)
    if (missByOurs[k]) std::printf(" %s %ld", k ? ours.classes()[k - 1].name.c_str() : "none", missByOurs[k]);
  std::printf("\nour orange where B-Human says:");
  for (int k = 0; k <= ref.classCount(); ++k)
    if (fpByRef[k]) std::printf(" %s %ld", k ? ref.classes()[k - 1].name.c_str() : "none", fpByRef[k]);
  std::printf("\nY/U/V of B-Human-orange pixels (Y histogram in 32-wide bins, %%):\n");
  hit.print("agreed");
  missRed.print("missed, ours red");
  missNone.print("missed, ours none");
  missOther.print("missed, ours other");
  lowRedMiss.print("missed on low-red frames");
  falsePos.print("ours orange, B-Human not");
}

}  // namespace

int main(int argc, char** argv) {
  const std::string data = argc > 1 ? argv[1] : "../shared/data";
  const std::vector<Image> frames = loadFrames(data + "/bhuman2009/yuyv_640x240");
  const CubeLut ref = importBHumanColTable(data + "/bhuman2009/config/Locations/Default/coltable.c64");
  std::vector<ImageView> views;
  for (const auto& f : frames) views.push_back(f.view());
  CalibrationOptions opt;
  opt.sampleStep = 4;
  if (argc > 2) opt.lightSpread = static_cast<float>(std::atof(argv[2]));
  if (argc > 3) opt.maxMahalanobis = static_cast<float>(std::atof(argv[3]));
  const CalibrationResult r = calibrate(views, opt);
  std::printf("%zu frames, %ld pixels, %.2f s, light spread %.3f\n", frames.size(), r.pixels, r.seconds, r.lightSpread);
  for (const auto& n : r.notes) std::printf("note: %s\n", n.c_str());
  std::printf("%s", formatCentroids(r.centroids, opt.classes).c_str());
  // B-Human's own orange cells, for comparison with the clusters.
  Stats refCells;
  for (std::size_t i = 0; i < CubeLut::kCells; ++i)
    if (ref.cells()[i] == ref.findClass("orange"))
      refCells.add(4 * static_cast<int>(i >> 12) + 2, 4 * static_cast<int>((i >> 6) & 63) + 2,
                   4 * static_cast<int>(i & 63) + 2);
  refCells.print("B-Human orange cells");
  analyse("calibrated 64^3", r.cube, ref, frames);
  analyse("calibrated 3x256", r.bits, ref, frames);
  return 0;
}
