// The any-colour ball (the 2009 "Any Ball" challenge), also the modern black-and-white ball.
//
// On a working copy of the frame (downsampled so that it is at most `maxWidth` wide and its pixels
// square: the 2009 frames' 640 x 240 become 320 x 240, the modern 640 x 480 stay, 1280 x 960 become
// 640 x 480):
//   1. the field colour, calibrated on the frame itself: the LUT's green class when the context has one,
//      else the dominant chroma of the lower two thirds of the image (a 64 x 64 histogram of U, V over
//      pixels that are neither dark nor saturated; its 3 x 3-smoothed peak among the bins less red than
//      grey, V below 128, and not strongly blue, U below 160, holding at least 10 % of the pixels),
//      refined over the pixels within greenChromaRadius of that peak to their mean chroma and RMS
//      spread and their median luma and robust spread (1.4826 MAD): field colour is chroma within
//      max(greenChromaRadius, greenSigmas chroma spreads) of the mean and luma within greenSigmas luma
//      spreads of the median; a refined mean V of 127 or more is "no field colour";
//   2. the field: below a field boundary. With `hullBoundary` (default): per column the row that best
//      splits it into other colours above and field colour below (the most field minus other pixels
//      below it), then the lower convex hull of those rows over the columns (the field is a convex
//      polygon on the ground, so its image's upper edge is a convex function of u, v down; robots,
//      the ball and legs on the field only push the observed rows down, a field-coloured band on a
//      wall cannot outweigh the field under it). Without: the first `minGreenRun` green pixels from
//      the top, then the upper envelope over `boundarySmooth` columns;
//   2b. (no LUT, `localFieldColour`) the field colour near each pixel: per 32 x 32 cell the chroma sums
//      of the field pixels below the boundary, the local mean that of the 3 x 3 cells around (trimmed
//      once to the pixels within the local radius), the local radius greenSigmas times the pooled
//      within-cell RMS chroma spread (at least `localChromaRadius`); a field pixel beyond it from its
//      neighbourhood's mean is not field (the carpet's chroma drifts over the frame, so the global
//      radius is wide, and a ball's white in shade lies inside it but not near its own carpet);
//   3. "not field colour on the field", opened with a small disc (radius `openRadius`, OpenCV imgproc
//      morphology) to drop single-pixel noise; enclosed field-coloured holes of at most a quarter of
//      the largest ball's area are filled (the modern ball's black patches and its shaded side);
//   4. ball candidates at every scale: the local maxima of the distance transform of that mask (the
//      centre and radius r of the largest disc of non-field colour there; a field line at the ball's
//      distance is half the ball's diameter wide, so a line gives a disc of half the ball's radius);
//      kept when field colour surrounds the disc (share of field colour on two rings at 1.3 r and
//      1.7 r at least `minDiscFieldAround`: a line leaves about half of such a ring, a ball lying on a line
//      three quarters);
//   5. each remaining candidate (at most `maxRegions`, largest first), in a window of 3 r around it, is opened again
//   (erode, then dilate)
//      with an elliptic kernel of radius `scaleOpen` * r, which removes the lines and the thin parts
//      that touch the ball and keeps the ball (a large window is first reduced by an integer factor so
//      that the kernel radius stays at most 4); the region (connected component) under the centre is
//      classified by area, aspect, circularity (4 pi A / P^2 from the OpenCV contour) and density
//      (area over bounding-box area), the field colour on the rings around it (`minFieldAround`) and
//      its size (below); with `darkPatches` also by the modern ball's pattern: the share
//      of dark pixels (luma below `darkLevel` times the region's bright level, its 90th percentile)
//      and of bright ones (above `brightLevel` times it), and the bright level above the field's mean
//      luma; a region with too few dark pixels still shows the pattern with `minBlurredPatches`
//      compact dark blobs on it (step 6's dark components before their band test, each at most half
//      the region's radius: motion blur greys the patches and smears their white rim, their cores
//      stay darker than the field); without it (the white ball) the region before the opening must
//      be compact too (a painted mark with lines attached is round only after it). A region touching
//      the image border may be a cut ball: its aspect is not checked.
//   6. with `darkPatches`, also candidates from the modern ball's black patches (src/naovi/detect/
//      any_ball_patches.h): dark blobs (below 0.75 of the local field luma) ringed by white (above 1.35
//      of it), grouped (a patch's equivalent radius is about 0.3 of the ball's), and a circle fitted to
//      the points where rays from the group's centre reach the field (at least a third of 24 rays,
//      spanning more than half a turn, RMS within 8 % of the radius), with at least two patches and the
//      pattern inside the circle. They reach balls that are one region with a robot or cut and merged;
//      they score half a region's score, and a region confirmed by such a ring gets the ring's score
//      added. A region with no such patch on it scores half (its dark share may be the grey
//      shading of a robot's foot, not the ball's black), and is rejected when the band directly
//      above it is mostly not field colour (`maxStructureAbove`: a robot's foot under its shin).
// Size for the row: with a camera in the context, the radius must lie within a factor `sizeTolerance`
// of the radius a 0.10 m ball has at that image point (pinhole model); without one (the labelled modern
// images have no camera pose), the field boundary bounds the horizon from below (the horizon lies above
// the far field edge), and a ball whose centre lies d rows below the boundary has a radius of at least
// about R / (H - R) * d rows for a camera at height H (R ball radius): radius >= `minRadiusPerRow` * d.
// The best-scoring region is the ball: its centre and radius (from the area; from the bounding box's
// longer side when cut), in the input frame's luma grid; balls() lists all accepted regions.
// Empty results, never exceptions: no field colour (no greenish chroma peak), a frame without any region
// that passes.
#pragma once

#include <vector>

#include "naovi/detect/context.h"
#include "naovi/detect/percepts.h"
#include "naovi/image.h"

namespace naovi::detect {

struct AnyBallConfig {
  int maxWidth = 640;                // working width (pixels)
  double greenChromaRadius = 12;     // U, V code values: the smallest field-colour radius (histogram mode)
  double greenSigmas = 3;            // field colour: within this many RMS chroma spreads of its mean
  int minGreenRun = 4;               // pixels (working grid)
  int boundarySmooth = 9;            // columns of the upper envelope (odd)
  bool hullBoundary = true;          // boundary: hull of the per-column best splits (step 2), else envelope
  bool localFieldColour = true;      // step 2b: field chroma also near its neighbourhood's (no LUT)
  double localChromaRadius = 4;      // U, V code values: the smallest local field-colour radius
  int openRadius = 1;                // pixels (working grid): noise opening
  double minRadius = 2;              // pixels (working grid): smallest ball disc
  double scaleOpen = 0.6;            // per-candidate opening radius over the candidate's radius
  double minArea = 12;               // pixels (working grid)
  double maxAreaFraction = 0.06;     // of the working image
  double maxAspect = 1.6;            // bounding box, longer over shorter side
  double minCircularity = 0.55;      // 4 pi A / P^2
  double minDensity = 0.55;          // area over bounding-box area
  double minDiscFieldAround = 0.45;  // field-colour share of the rings around a disc (pre-filter)
  double minFieldAround = 0.6;       // the same around the region
  bool darkPatches = false;          // the black-and-white ball: require its dark pattern
  double darkLevel = 0.5;            // dark: luma below this times the region's bright level
  double brightLevel = 0.75;         // bright: luma above this times it
  double minDarkShare = 0.04, maxDarkShare = 0.6, minBrightShare = 0.2;
  // With darkPatches: a region with fewer dark pixels still shows the pattern with at least this many
  // compact dark blobs on it (darker than the field; motion blur greys the patches; 0 = off).
  int minBlurredPatches = 2;
  // With darkPatches: a region without a black patch of its own is rejected when more than this share
  // of the band directly above it (its middle half wide, one to two radii above its centre) is not
  // field colour: a robot's foot under its leg (1 = off).
  double maxStructureAbove = 0.5;
  // Without a camera: minimum radius per row below the field boundary. R / (H - R) = 0.05 / 0.45 for a
  // V6 top camera at about 0.5 m, halved for the slack between boundary and horizon, pitch and blur.
  double minRadiusPerRow = 0.055;
  double sizeTolerance = 2;    // with a camera: radius within [expected / t, expected * t]
  int maxCandidates = 400;     // distance-transform maxima examined (largest first)
  int maxRegions = 24;         // candidates classified by their region (largest first)
  double ballRadius_m = 0.05;  // for the ground position and the expected size (modern ball: 10 cm)
};

struct AnyBallCandidate {
  double u = 0, v = 0, radius = 0;     // input frame's luma grid, radius in u pixels
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // bounding box in the working grid (inclusive)
  double discRadius = 0;               // distance-transform radius (working grid)
  double area = 0, aspect = 0, circularity = 0, density = 0, fieldAround = 0, dark = 0, bright = 0;
  bool cut = false;
  double score = 0;
  const char* rejected = nullptr;
};

class AnyBallDetector {
 public:
  explicit AnyBallDetector(const AnyBallConfig& cfg = {});
  ~AnyBallDetector();
  AnyBallDetector(const AnyBallDetector&) = delete;
  AnyBallDetector& operator=(const AnyBallDetector&) = delete;
  // Detects the ball in img; ctx (optional) gives the LUT's green class and the camera model for the
  // ground position and the expected size. Sets percepts.ball (source AnyColour) to the best region
  // when found, else leaves it untouched. Throws std::invalid_argument for an invalid view.
  bool detect(const ImageView& img, const FrameContext* ctx, Percepts& percepts);
  // Every candidate of the last frame (accepted ones have rejected == nullptr).
  const std::vector<AnyBallCandidate>& candidates() const { return candidates_; }
  // All accepted balls of the last frame, best first, none overlapping another.
  const std::vector<BallPercept>& balls() const { return balls_; }
  // Why the last frame gave no candidates at all ("no field colour", ...), or null.
  const char* status() const { return status_; }

 private:
  struct Work;  // OpenCV buffers (any_ball.cpp)
  AnyBallConfig cfg_;
  Work* work_;
  std::vector<AnyBallCandidate> candidates_;
  std::vector<BallPercept> balls_;
  const char* status_ = nullptr;
};

}  // namespace naovi::detect
