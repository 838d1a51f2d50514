// Scoring detections against labels: YOLO boxes (one text file per image: "class cx cy w h", the
// box centre and size normalised to the image) and the project's ball labels of the B-Human 2009 log
// (tests/naovi/labels/bhuman2009_ball.csv: "index,u,v,radius,kind", kind full | cut | none).
//
// Matching: per frame and class, each label takes at most one detection and each detection at most
// one label, greedily by centre distance. A YOLO label matches a detection of its class whose centre
// lies inside its box (grown by `margin` times its size on each side); a ball circle label matches a
// detection whose centre lies within the circle (metric-shaped: rows count pixelAspect times, so
// the labelled ellipse of the 2009 frames is a circle). Precision = TP / (TP + FP), recall =
// TP / (TP + FN), centre errors in pixels of the frame's grid (Euclidean in u and v) for matches.
#pragma once

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace naovi::detect {

class LabelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct YoloBox {
  int cls = 0;
  double cx = 0, cy = 0, w = 0, h = 0;  // normalised to [0, 1]
};

// One label file; throws LabelError naming the file and line for a malformed line (not 5 fields,
// not numbers, a class below 0, values outside [0, 1]).
std::vector<YoloBox> readYoloLabels(const std::string& path);
std::vector<YoloBox> parseYoloLabels(const std::string& text, const std::string& name);

// Corrections to label files known to be wrong, per image stem: a class permutation (every class
// that is renamed is also the new name of one other, so no label is lost or doubled). Text form, one
// image a line, '#' starts a comment: "STEM FROM>TO FROM>TO ...". Throws LabelError naming the file
// and line for a malformed entry, a stem given twice, or a mapping that is not a permutation.
using LabelFixes = std::map<std::string, std::map<int, int>>;
LabelFixes readLabelFixes(const std::string& path);
LabelFixes parseLabelFixes(const std::string& text, const std::string& name);
// Renames the classes of `boxes` by the fix for `stem`, if there is one; true when there was.
bool applyLabelFixes(const LabelFixes& fixes, const std::string& stem, std::vector<YoloBox>& boxes);

struct BallLabel {
  int index = 0;
  bool visible = false;
  bool cut = false;
  double u = 0, v = 0, radius = 0;
};
// The ball CSV; lines starting with '#' are comments. Throws LabelError naming file and line.
std::vector<BallLabel> readBallLabels(const std::string& path);
std::vector<BallLabel> parseBallLabels(const std::string& text, const std::string& name);

struct PointDetection {
  int cls = 0;
  double u = 0, v = 0;  // pixels of the frame's grid
};

struct ClassScore {
  long tp = 0, fp = 0, fn = 0;
  std::vector<double> centreErrors;  // pixels, one per true positive
  double precision() const { return tp + fp ? static_cast<double>(tp) / (tp + fp) : 1.0; }
  double recall() const { return tp + fn ? static_cast<double>(tp) / (tp + fn) : 1.0; }
  double medianError() const;  // 0 when there is no match
};

// Scores one frame's detections against its YOLO boxes (width x height pixels) into scores[cls].
void scoreYoloFrame(const std::vector<YoloBox>& labels, const std::vector<PointDetection>& detections, int width,
                    int height, double margin, std::map<int, ClassScore>& scores);
// Scores one frame's ball detection (or none) against its circle label.
void scoreBallFrame(const BallLabel& label, const std::optional<PointDetection>& detection, double pixelAspect,
                    ClassScore& score);

}  // namespace naovi::detect
