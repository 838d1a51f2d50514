// naovi eval: precision, recall and centre error of `naovi detect` output against labels.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli.h"
#include "naovi/detect/eval.h"
#include "naovi/detect/json.h"

namespace {

namespace fs = std::filesystem;
using namespace naovi::detect;

int usage(FILE* f) {
  std::fprintf(f,
               "usage: naovi eval --detections OUT.jsonl --labels DIR|FILE.csv [--label-fixes FILE] [--margin M]\n"
               "                  [--pixel-aspect A]\n"
               "Scores `naovi detect --json` output. DIR: YOLO labels (DIR/labels/*.txt or DIR/*.txt, one file per\n"
               "image, 'class cx cy w h' normalised; classes 0 ball, 1 robot, 2 goalpost, 3 penalty spot), matched\n"
               "to the detections by the frame's file name; a detection counts when its centre lies in the label\n"
               "box grown by M (0.25) of its size on each side. FILE.csv: ball circles per frame index\n"
               "(tests/naovi/labels/bhuman2009_ball.csv); a detection counts when its centre lies within the\n"
               "circle (rows count A times, default 2, the B-Human 2009 frames). Prints per class: labels,\n"
               "true and false positives, misses, precision, recall, median centre error (pixels).\n"
               "--label-fixes FILE: class corrections for YOLO label files known to be wrong, one image a line,\n"
               "'STEM FROM>TO ...' (tests/naovi/labels/roboeireann_label_fixes.txt); each use is said on stderr.\n");
  return f == stdout ? 0 : 2;
}

struct DetFrame {
  int line = 0;
  long index = 0;
  std::string frame;
  int width = 0, height = 0;
  std::optional<PointDetection> ball;
  std::vector<PointDetection> all;  // YOLO classes: 0 ball, 1 robot, 2 goalpost
};

std::vector<DetFrame> readDetections(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::vector<DetFrame> out;
  std::string line;
  int no = 0;
  while (std::getline(in, line)) {
    ++no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = path + " line " + std::to_string(no);
    const JsonValue v = parseJson(line, where);
    DetFrame d;
    d.line = no;
    try {
      d.index = static_cast<long>(v.num("index"));
      if (v.has("frame") && v.at("frame").type == JsonValue::Type::String) d.frame = v.at("frame").string;
      if (v.has("width")) d.width = static_cast<int>(v.num("width"));
      if (v.has("height")) d.height = static_cast<int>(v.num("height"));
      const JsonValue& b = v.at("ball");
      if (!b.isNull()) {
        d.ball = PointDetection{0, b.num("u"), b.num("v")};
        d.all.push_back(*d.ball);
      }
      for (const JsonValue& g : v.at("goal_posts").array) d.all.push_back({2, g.num("u_base"), g.num("v_base")});
      for (const JsonValue& r : v.at("robots").array)
        d.all.push_back({1, 0.5 * (r.num("u_min") + r.num("u_max") + 1), 0.5 * (r.num("v_min") + r.num("v_max") + 1)});
    } catch (const JsonError& e) {
      throw std::runtime_error(where + ": " + e.what());
    }
    out.push_back(std::move(d));
  }
  if (out.empty()) throw std::runtime_error(path + ": no detections (empty file)");
  return out;
}

std::string stem(const std::string& name) { return fs::path(name).stem().string(); }

const char* className(int c) {
  switch (c) {
    case 0:
      return "ball";
    case 1:
      return "robot";
    case 2:
      return "goalpost";
    case 3:
      return "penalty_spot";
  }
  return "other";
}

void print(const std::map<int, ClassScore>& scores, const std::map<int, long>& labels) {
  std::printf("%-13s %7s %6s %6s %6s %9s %7s %12s\n", "class", "labels", "tp", "fp", "fn", "precision", "recall",
              "median_px");
  std::set<int> classes;
  for (const auto& [c, s] : scores) classes.insert(c);
  for (const auto& [c, n] : labels) classes.insert(c);
  for (int c : classes) {
    const auto it = scores.find(c);
    const ClassScore s = it == scores.end() ? ClassScore{} : it->second;
    const auto lt = labels.find(c);
    std::printf("%-13s %7ld %6ld %6ld %6ld %9.3f %7.3f %12.2f\n", className(c), lt == labels.end() ? 0L : lt->second,
                s.tp, s.fp, s.fn, s.precision(), s.recall(), s.medianError());
  }
}

int run(int argc, char** argv) {
  try {
    std::string detPath, labelPath, fixesPath;
    double margin = 0.25, aspect = 2.0;
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      auto value = [&] { return naokit::cli::optionValue(argc, argv, i); };
      if (a == "--help") return usage(stdout);
      if (a == "--detections")
        detPath = value();
      else if (a == "--labels")
        labelPath = value();
      else if (a == "--label-fixes")
        fixesPath = value();
      else if (a == "--margin")
        margin = std::stod(value());
      else if (a == "--pixel-aspect")
        aspect = std::stod(value());
      else
        throw std::invalid_argument("unknown option '" + a + "'");
    }
    if (detPath.empty() || labelPath.empty()) return usage(stderr);
    const std::vector<DetFrame> dets = readDetections(detPath);
    std::map<int, ClassScore> scores;
    std::map<int, long> labelCounts;
    const LabelFixes fixes = fixesPath.empty() ? LabelFixes{} : readLabelFixes(fixesPath);
    if (!fixes.empty() && !fs::is_directory(labelPath))
      throw std::invalid_argument("--label-fixes applies to YOLO label directories, not to " + labelPath);
    if (fs::is_directory(labelPath)) {
      const fs::path dir =
          fs::is_directory(fs::path(labelPath) / "labels") ? fs::path(labelPath) / "labels" : fs::path(labelPath);
      std::map<std::string, fs::path> files;
      for (const auto& e : fs::directory_iterator(dir))
        if (e.is_regular_file() && e.path().extension() == ".txt") files[e.path().stem().string()] = e.path();
      if (files.empty()) throw std::runtime_error(dir.string() + ": no label files (*.txt)");
      std::set<std::string> seen;
      for (const DetFrame& d : dets) {
        if (d.frame.empty())
          throw std::runtime_error(detPath + " line " + std::to_string(d.line) +
                                   ": no \"frame\" name to match against the label files");
        if (d.width <= 0 || d.height <= 0)
          throw std::runtime_error(detPath + " line " + std::to_string(d.line) + ": no image size (width, height)");
        const auto it = files.find(stem(d.frame));
        if (it == files.end())
          throw std::runtime_error("labels do not match the images: frame '" + d.frame + "' (" + detPath + " line " +
                                   std::to_string(d.line) + ") has no label file " + stem(d.frame) + ".txt in " +
                                   dir.string());
        seen.insert(it->first);
        auto boxes = readYoloLabels(it->second.string());
        if (applyLabelFixes(fixes, it->first, boxes))
          std::fprintf(stderr, "label fix applied: %s\n", it->first.c_str());
        for (const auto& b : boxes) ++labelCounts[b.cls];
        scoreYoloFrame(boxes, d.all, d.width, d.height, margin, scores);
      }
      for (const auto& [s, f] : fixes)
        if (!files.count(s))
          throw std::runtime_error(fixesPath + ": image '" + s + "' has no label file in " + dir.string());
      for (const auto& [s, p] : files)
        if (!seen.count(s))
          throw std::runtime_error("labels do not match the images: label file " + p.string() + " has no frame in " +
                                   detPath);
    } else {
      const auto labels = readBallLabels(labelPath);
      if (labels.size() != dets.size())
        throw std::runtime_error("labels do not match the images: " + labelPath + " has " +
                                 std::to_string(labels.size()) + " frames, " + detPath + " " +
                                 std::to_string(dets.size()));
      ClassScore& s = scores[0];
      for (const DetFrame& d : dets) {
        if (d.index < 0 || d.index >= static_cast<long>(labels.size()))
          throw std::runtime_error(detPath + " line " + std::to_string(d.line) + ": index " + std::to_string(d.index) +
                                   " has no label in " + labelPath);
        const BallLabel& l = labels[static_cast<std::size_t>(d.index)];
        labelCounts[0] += l.visible;
        scoreBallFrame(l, d.ball, aspect, s);
      }
    }
    print(scores, labelCounts);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "naovi eval: %s\n", e.what());
    return 1;
  }
}

}  // namespace

NAOKIT_COMMAND({"eval", "precision, recall and centre error of detections against labels", &run});
