// naovi train-views: the robot view classifier (k-means over robot features, the thesis's experiment)
// trained on rendered robots and tested on others, written as a model file for `naovi detect --views`
// and the NaoVi module.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "cli.h"
#include "naovi/detect/robots.h"
#include "naovi/render/robot_view_samples.h"

namespace {

using naovi::detect::RobotFeatures;
using naovi::detect::RobotPercept;
using naovi::detect::RobotViewClassifier;
using naovi::render::RobotViewSample;

int usage(FILE* f) {
  std::fprintf(f,
               "usage: naovi train-views --out MODEL [--frames N] [--test-frames M] [--k K] [--seed S] [--quiet]\n"
               "Renders N frames (default 200) with one posed robot each (render/robot_views.h: box robots whose\n"
               "team markers differ by side), detects the robots, and clusters their features with k-means into K\n"
               "clusters (default 6), each named by its training majority (front, back, lateral). Then renders\n"
               "M other frames (default 150; seed S + 1000000) and prints the confusion table and the rate per\n"
               "view. MODEL is read by `naovi detect --views MODEL`. The markers are this project's own layout:\n"
               "a model from rendered robots says nothing about real robots' shells.\n");
  return f == stdout ? 0 : 2;
}

void bar(const char* what, int done, int total) {
  const int n = total ? 30 * done / total : 30;
  if (done != total && n == (total ? 30 * (done - 1) / total : 30)) return;  // redraw when the bar grows
  std::fprintf(stderr, "\r%-9s [%.*s%*s] %d/%d", what, n, "==============================", 30 - n, "", done, total);
  if (done == total) std::fputc('\n', stderr);
}

std::vector<RobotViewSample> labelled(std::vector<RobotViewSample> v) {
  std::vector<RobotViewSample> out;
  for (auto& s : v)
    if (s.view != RobotPercept::View::Unknown) out.push_back(s);
  return out;
}

int run(int argc, char** argv) {
  try {
    std::string out;
    int frames = 200, testFrames = 150, k = 6;
    long seed = 1001;
    bool quiet = false;
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto value = [&] { return naokit::cli::optionValue(argc, argv, i); };
      if (a == "--help") return usage(stdout);
      if (a == "--out")
        out = value();
      else if (a == "--frames")
        frames = std::stoi(value());
      else if (a == "--test-frames")
        testFrames = std::stoi(value());
      else if (a == "--k")
        k = std::stoi(value());
      else if (a == "--seed")
        seed = std::stol(value());
      else if (a == "--quiet")
        quiet = true;
      else
        throw std::invalid_argument("unknown option '" + a + "'");
    }
    if (out.empty()) return usage(stderr);
    if (frames <= 0 || testFrames < 0 || k < 3 || seed < 0)
      throw std::invalid_argument("need --frames > 0, --test-frames >= 0, --k >= 3 and --seed >= 0");
    auto progress = [&](const char* what, int total) {
      return [=](int done) {
        if (!quiet) bar(what, done, total);
      };
    };
    naovi::render::RobotViewSampleCounts n;
    const auto train = labelled(naovi::render::renderRobotViewSamples(static_cast<std::uint32_t>(seed), frames, &n,
                                                                      progress("training", frames)));
    std::fprintf(stderr, "training: %d frames, %d robots visible, %d detected, %zu with a view label\n", n.frames,
                 n.visible, n.detected, train.size());
    std::vector<RobotFeatures> f;
    std::vector<RobotPercept::View> l;
    for (const auto& s : train) {
      f.push_back(s.features);
      l.push_back(s.view);
    }
    RobotViewClassifier c;
    c.train(f, l, k);
    if (testFrames > 0) {
      const auto test = labelled(naovi::render::renderRobotViewSamples(
          static_cast<std::uint32_t>(seed + 1000000), testFrames, &n, progress("testing", testFrames)));
      int confusion[4][4] = {};
      for (const auto& s : test) ++confusion[static_cast<int>(s.view)][static_cast<int>(c.classify(s.features))];
      std::printf("%zu training and %zu test samples, k = %d; rows truth, columns result:\n", train.size(), test.size(),
                  k);
      std::printf("%10s %8s %8s %8s %8s\n", "", "unknown", "front", "back", "lateral");
      int correct = 0, total = 0;
      for (int t = 1; t < 4; ++t) {
        int row = 0;
        for (int r = 0; r < 4; ++r) row += confusion[t][r];
        std::printf("%10s %8d %8d %8d %8d   rate %.0f %%\n",
                    naovi::detect::toString(static_cast<RobotPercept::View>(t)), confusion[t][0], confusion[t][1],
                    confusion[t][2], confusion[t][3], row ? 100.0 * confusion[t][t] / row : 0.0);
        correct += confusion[t][t];
        total += row;
      }
      std::printf("overall %.0f %%\n", total ? 100.0 * correct / total : 0.0);
    }
    c.save(out);
    std::fprintf(stderr, "wrote %s (%d clusters)\n", out.c_str(), c.clusters());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "naovi train-views: %s\n", e.what());
    return 1;
  }
}

}  // namespace

NAOKIT_COMMAND({"train-views", "robot view classifier (k-means) from rendered robots, as a model file", &run});
