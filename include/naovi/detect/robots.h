// Robots: team-colour regions (red, robotblue) grown into robot candidates, their features, and the
// view (front, back, side) from a k-means clustering of those features.
//
// 1. Seeds: the scanline runs (both levels) of the two team classes, and runs along probe rows
//    between the goal-height limit and the field boundary, where the scanlines are sparse.
// 2. Candidates: seed boxes of one team are merged while their boxes, grown by `joinFactor` times
//    their size (plus `joinMargin_px`), overlap, so the markers of one robot join and those of two
//    robots apart do not.
// 3. Region: every pixel of the candidate's window (its box grown by `windowFactor`) is classified
//    with the frame's LUT (its row fast path); the team-colour runs of each row are joined into
//    8-connected components (union-find on the runs), and the components of at least
//    `minComponentPixels` form the candidate's marker region. Area, centroid and central moments come
//    from the runs' sums, the perimeter from tracing each kept component's outer border (the border
//    following of OpenCV's findContours, Suzuki and Abe 1985).
// 4. Body: from the region, the robot's white body is followed down to the first green (the foot
//    point, projected on the ground) and up to its top; the bounding box covers body and markers.
//    A region that reaches the image bottom with no green below is the camera robot's own body
//    (the 2009 log's red foot) and is dropped, as are candidates whose foot is not on the ground,
//    those whose markers come down to within their own height of the foot (markers are worn on the
//    torso and arms), and red regions with more orange around them than their own area. In the 2009
//    log the last two are the orange ball's shaded side, which the LUT calls red.
// 5. Features (RobotFeatures) of the marker region, in square units (the pixel aspect is taken out):
//    area, perimeter (outer borders), centroid, aspect of the bounding box, circularity 4 pi A / P^2,
//    density (area over box area), principal axis (central moments) and its elongation, the area
//    relative to the body height squared, the number of components, and the region's width and
//    height relative to the body height.
// 6. Views: RobotViewClassifier clusters feature vectors with k-means (cv::kmeans, fixed seed), names
//    each cluster by the majority of its training labels, and classifies by the nearest centre.
//
// Hot path: after the first frames (buffers grown to the largest window and run count seen) detect()
// allocates nothing. With a BitLut the window and probe rows are classified as class masks (the LUT's
// fastest row path) and stretches of pixels without the team colour's bit are skipped eight at a time;
// the class indices (the priority rule) are looked up only where a team bit is set. Other
// classifiers go through their class-index rows; both give the same candidates.
// Robot side: OpenCV core and imgproc only (the view classifier's k-means).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "naovi/color/lut.h"
#include "naovi/detect/context.h"
#include "naovi/detect/percepts.h"

namespace naovi::detect {

struct RobotConfig {
  int minSeedSamples = 2;      // a team-colour run shorter than this is noise
  double joinFactor = 1.0;     // seed boxes grow by this times their larger side before the overlap test
  int joinMargin_px = 6;       // ... plus this (at least the scanline spacing)
  double windowFactor = 0.75;  // the classified window: the candidate box grown by this times its size
  int windowMargin_px = 8;
  int minComponentPixels = 12;    // team-colour components below this are noise
  int minRegionPixels = 30;       // candidates with fewer marker pixels are dropped
  int maxWindowPixels = 160000;   // buffer size; larger windows are cropped around the region's centre
  int greenRun = 3;               // green samples that end the body at the foot
  int maxBodyGapPx = 3;           // rows of other classes allowed inside the white body
  double markerLiftFactor = 1.0;  // rows between a marker region and its foot: at least this times its height
  double ballSideOrangeRatio =
      1.0;  // red regions with this many times their pixels of orange around them are the ball (0: off)
  int maxCandidates = 16;
  int maxSeeds = 512;                    // seed boxes kept (runs beyond are ignored)
  int seedRowStep = 4, seedColStep = 2;  // probe rows above the field boundary (0 = none)
};

struct RobotFeatures {
  double area = 0;                     // marker pixels (square units: luma samples times pixel aspect)
  double perimeter = 0;                // of the marker components' outer contours, square units
  double cu = 0, cv = 0;               // centroid, image coordinates
  double aspect = 0;                   // bounding box width over height, square units
  double circularity = 0;              // 4 pi area / perimeter^2
  double density = 0;                  // area over bounding box area
  double axisAngle = 0;                // principal axis, radians from the image u axis, in (-pi/2, pi/2]
  double elongation = 0;               // sqrt of the central moments' eigenvalue ratio (major over minor), >= 1
  double relArea = 0;                  // area over the body height squared
  double relWidth = 0, relHeight = 0;  // region box over the body height
  int components = 0;
  // The vector k-means clusters: aspect (log), density, circularity, |sin axisAngle|, elongation (log),
  // relArea (log), relWidth, relHeight.
  static constexpr int kDims = 8;
  std::array<double, kDims> vector() const;
};

struct RobotCandidate {
  RobotPercept percept;
  RobotFeatures features;
  int regionUMin = 0, regionVMin = 0, regionUMax = 0, regionVMax = 0;  // marker region box
  bool footFound = false;
};

class RobotViewClassifier {
 public:
  // k-means with k clusters (at least 3) on the training vectors (z-scored with the training set's
  // mean and deviation), each cluster named by its training majority. Throws std::invalid_argument
  // for fewer samples than clusters, mismatched sizes, or a label that is Unknown.
  void train(const std::vector<RobotFeatures>& samples, const std::vector<RobotPercept::View>& labels, int k = 3,
             int attempts = 5, std::uint64_t seed = 1);
  bool trained() const { return !centres_.empty(); }
  RobotPercept::View classify(const RobotFeatures& f) const;  // Unknown when not trained
  int clusters() const { return static_cast<int>(centres_.size()); }
  // The centres as text (one line each: view, then the de-normalised feature vector).
  std::string describe() const;

  // A trained classifier as text and back (docs/detection-lines-robots.md, "View model files"):
  // "naokit-robot-views 1", then "features 8", "mean" and "scale" lines of 8 numbers, and one
  // "centre VIEW" line of 8 z-scored numbers per cluster; '#' starts a comment. Reading checks the
  // version, the feature count, every number (finite; scales positive) and the view names, and
  // throws std::runtime_error naming the file and line. Saving an untrained classifier throws
  // std::logic_error.
  std::string toText() const;
  static RobotViewClassifier fromText(const std::string& text, const std::string& name);
  void save(const std::string& path) const;
  static RobotViewClassifier load(const std::string& path);

 private:
  std::array<double, RobotFeatures::kDims> mean_{}, scale_{};
  std::vector<std::array<double, RobotFeatures::kDims>> centres_;
  std::vector<RobotPercept::View> names_;
};

class RobotDetector {
 public:
  explicit RobotDetector(const RobotConfig& cfg = {});
  // Fills out.robots (replacing what was there); with a trained classifier, their views. Without a LUT
  // in the context nothing is found. Throws std::invalid_argument when the context has no image or no
  // scanline segmentation.
  void detect(const FrameContext& ctx, Percepts& out, const RobotViewClassifier* views = nullptr);
  const std::vector<RobotCandidate>& candidates() const { return cands_; }

 private:
  struct Box {
    int u0, v0, u1, v1;
    scan::ClassIndex cls;
  };
  struct WinRun {
    int row, start, end;  // window coordinates, end inclusive
    int parent;           // union-find
  };
  struct Comp {
    int area;
    int firstRun;  // its first run in scan order (the start of its outer border)
  };
  // bit: the frame's LUT when it is a BitLut (rows classified as masks: the fast path), else null.
  bool grow(const FrameContext& ctx, const color::BitLut* bit, const Box& b, RobotCandidate& out);
  template <bool kMask>
  void rowRuns(const std::uint8_t* c, int ww, int v, const color::Classifier& lut, scan::ClassIndex cls, int& prevFirst,
               int& prevEnd);
  int find(int i);
  RobotConfig cfg_;
  std::vector<Box> boxes_;
  std::vector<std::uint8_t> window_;   // the kept components' mask, with a 1-pixel border of zeros
  std::vector<std::uint8_t> row_;      // one classified row (the probe rows)
  std::vector<std::uint8_t> classes_;  // the candidate window's classified rows
  std::vector<WinRun> runs_;
  std::vector<Comp> comps_;
  std::vector<int> compOf_;  // root run -> component index
  std::vector<double> bnd_;  // the field boundary at the probed columns
  std::vector<RobotCandidate> cands_;
};

// The length of the outer border of one 8-connected component of a mask (non-zero pixels, rows
// `stride` bytes apart, the first and last row and column of the buffer zero), followed as OpenCV's
// findContours does (Suzuki and Abe 1985) from the component's first pixel in scan order (u, v), the
// steps measured in square units (a vertical step is `pixelAspect` long). A one-pixel component has
// length 0. The same as cv::arcLength(closed) of its findContours(CHAIN_APPROX_NONE) contour.
double outerBorderLength(const std::uint8_t* mask, int stride, int u, int v, double pixelAspect);

void detectRobots(const FrameContext& ctx, const RobotConfig& cfg, Percepts& out,
                  const RobotViewClassifier* views = nullptr);

}  // namespace naovi::detect
