// Field lines, their intersections and the centre circle.
//
// 1. Line points: on every lower scanline (below the field boundary) a white run with green on both
//    sides (green-white-green, at most `maxGapSamples` samples of other classes between) is one point at
//    its centre. A white run that is long on the ground (a line running along the scanline, away from
//    the camera) gives a point every `alongStep` rows instead. Each point is projected on the ground
//    with its 1-pixel uncertainty.
// 2. Centre circle: a deterministic RANSAC over pairs of ground points with the known radius; accepted
//    only when the inliers cover an arc of at least `circleMinSpan_rad` densely (so that the corner of
//    two straight lines is not taken for an arc) and are clearly not collinear; refined by Gauss-Newton
//    on the centre. Its inliers are removed before the straight lines are searched.
// 3. Straight lines: OpenCV's Hough transform on the point set (cv::HoughLinesPointSet, ground
//    coordinates in metres; image coordinates when there is no camera model), candidates in the order
//    of their votes; each takes the unused points within `inlierTolerance_m` (plus each point's
//    uncertainty), is refitted by least squares (principal axis), split where the points leave a gap,
//    and every piece with enough points and length becomes a segment. Segment ends on the ground and in
//    the image; an end at the image border or the field boundary is "cut" (not a real end).
// 4. Intersections: for every pair of segments at least `minIntersectionAngle_rad` apart, the
//    intersection of the two ground lines (the thesis's equation 8.6, the determinant form) is
//    classified on the ground: L when it is at an end of both segments, T when at the end of one and
//    inside the other, X when inside both. An intersection that depends on a cut end is not reported
//    (its type is not known).
//
// Without a camera model (FrameContext::camera null) the lines are found in the image only: no ground
// coordinates, no circle, no intersections. Frames without a field (no green, camera at the sky) give
// empty results. Robot side: OpenCV imgproc only; on i386 cv::setNumThreads(0) is called once first.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "naovi/detect/context.h"
#include "naovi/detect/percepts.h"

namespace naovi::detect {

struct LineConfig {
  // Line points.
  int maxGapSamples = 3;        // samples of other classes allowed between green and white
  double alongLength_m = 0.25;  // a white run longer than this on the ground is a line along the scanline
  double maxRunLength_m = 2.5;  // longer white runs are not lines (robots, the goal's net)
  int alongStep = 2;            // rows between points along such a run
  double maxDistance_m = 7.0;   // points farther away are not used
  int maxPoints = 4096;         // buffer size (points beyond are dropped; `LineDebug::truncated`)
  // Hough transform and segments.
  double rhoStep_m = 0.05;
  double thetaStep_rad = 0.05235987755982988;  // 3 degrees
  int houghThreshold = 5;                      // votes
  int maxHoughLines = 32;
  double inlierTolerance_m = 0.04;  // plus each point's own 1-pixel uncertainty
  int minPoints = 6;
  double minLength_m = 0.3;
  double maxGap_m = 0.15;  // a gap between neighbouring points along a line wider than this
  double gapSigmas = 6;    // ... plus this many times the two points' 1-pixel uncertainties splits it
  // The same in pixels, used when there is no camera model.
  double rhoStep_px = 2, inlierTolerance_px = 2, minLength_px = 20, maxGap_px = 24;
  double cutMargin_px = 3;  // an end this close to the image border or the field boundary is cut
  // Centre circle.
  bool findCircle = true;
  double circleRadius_m = 0.6;  // 2009 SPL (field.cfg centerCircleRadius); 0.75 since 2012
  double circleTolerance_m = 0.05;
  int circleMinPoints = 12;
  double circleMinSpan_rad = 0.9;
  double circleMinFill = 0.7;  // share of 10-degree bins between the extreme inliers that hold a point
  int circleHypotheses = 48;
  double circleMaxTangentDeviation_rad = 0.12;  // median angle of the local point direction from the tangent
  // Intersections.
  double minIntersectionAngle_rad = 0.87;  // 50 degrees
  double endTolerance_m = 0.2;             // an intersection this close to an end is at that end
  double maxExtension_m = 0.25;            // ... and may lie this far beyond it
};

// A segment with what the detector knows beyond the percept.
struct LineSegmentInfo {
  LinePercept percept;
  bool cut0 = false, cut1 = false;  // the end is at the image border or the field boundary
  int points = 0;                   // supporting line points
  double residual = 0;              // RMS distance of the points from the line (metres or pixels)
};

struct LineDebug {
  struct Point {
    float u = 0, v = 0;       // image
    Eigen::Vector2d g{0, 0};  // ground (valid when hasGround)
    float sigma = 0;          // ground uncertainty of a 1-pixel error, metres
    bool hasGround = false;
    std::uint8_t use = 0;  // 0 free, 1 circle, 2 line
  };
  std::vector<Point> points;
  std::vector<LineSegmentInfo> segments;
  int circleInliers = 0;
  bool truncated = false;
};

// The intersection of the lines through (a0, a1) and (b0, b1): the thesis's equation 8.6. False when
// they are parallel (|determinant| below 1e-12 times the lengths squared).
bool intersectLines(const Eigen::Vector2d& a0, const Eigen::Vector2d& a1, const Eigen::Vector2d& b0,
                    const Eigen::Vector2d& b1, Eigen::Vector2d& out);

// Classifies the intersection of two ground segments (ends a0-a1 and b0-b1, with cut flags). Returns
// false when the lines do not meet within the segments (plus maxExtension), meet at less than the
// minimum angle, or when the type would depend on a cut end.
bool classifyIntersection(const Eigen::Vector2d& a0, const Eigen::Vector2d& a1, bool aCut0, bool aCut1,
                          const Eigen::Vector2d& b0, const Eigen::Vector2d& b1, bool bCut0, bool bCut1,
                          const LineConfig& cfg, IntersectionPercept::Type& type, Eigen::Vector2d& point);

// The Hough transform on a point set, the same as cv::HoughLinesPointSet (OpenCV 4.6: float trig
// tables, votes above `threshold`, local maxima over the four neighbours, sorted by votes then cell
// index): the lines (votes, rho, theta) strongest first, at most lineMax. Only the cells whose count
// passes the threshold are examined for maxima (OpenCV scans the whole accumulator), so the result is
// the same at a fraction of the cost. Exposed for the test against OpenCV.
struct HoughLineResult {
  int votes;
  double rho, theta;
};
std::vector<HoughLineResult> houghLinesPointSet(const std::vector<float>& xy, int lineMax, int threshold, double minRho,
                                                double maxRho, double rhoStep, double minTheta, double maxTheta,
                                                double thetaStep);

// Keeps its buffers between frames (sized at the first frame, then only reused). Not thread-safe.
class LineDetector {
 public:
  explicit LineDetector(const LineConfig& cfg = {});
  // Fills out.lines, out.intersections and out.centreCircle (replacing what was there). Throws
  // std::invalid_argument when the context has no image or no scanline segmentation.
  void detect(const FrameContext& ctx, Percepts& out);
  const LineDebug& debug() const { return dbg_; }
  const LineConfig& config() const { return cfg_; }

 private:
  void collectPoints(const FrameContext& ctx);
  void findCircle(Percepts& out);
  void findSegments(const FrameContext& ctx, bool ground);
  void findIntersections(const FrameContext& ctx, Percepts& out);
  LineConfig cfg_;
  LineDebug dbg_;
  std::vector<int> idx_;
  std::vector<double> t_;
  std::vector<float> pts_;   // the Hough transform's input, x y pairs
  std::vector<double> dev_;  // the circle's tangent check
  std::vector<int> order_;   // the circle hypotheses' points sorted by x, and their coordinates
  std::vector<double> gx_, gy_;
  std::vector<double> moments_;  // the circle's inliers' moments, prefix sums
  std::vector<int> free_;        // findSegments: the points no segment has taken yet
  std::vector<double> tol_;      // ... and each point's inlier tolerance
  // The Hough transform's buffers (houghLines): accumulator, trig tables, cells above the threshold.
  std::vector<std::uint16_t> acc_;
  std::vector<float> sin_, cos_;
  std::vector<int> cells_;
  std::vector<HoughLineResult> hough_;
};

// One-shot form (allocates its buffers each call; the pipeline keeps a LineDetector instead).
void detectLines(const FrameContext& ctx, const LineConfig& cfg, Percepts& out);

}  // namespace naovi::detect
