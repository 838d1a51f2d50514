// Private to the any-colour ball detector (any_ball.cpp): ball candidates from the modern ball's black
// patches, for balls that the region path cannot isolate (touching a robot, cut by the image edge and
// merged with something bright, or with a shaded side in the field's colour).
//
// The field's luma is taken per cell of 32 x 32 pixels (the mean over the cell's field-colour pixels;
// vignetting and shade change it over the image), "local field luma" below.
// 1. Dark patches: connected components of pixels darker than `darkOfField` times the local field
//    luma, of a plausible size (3 px up to the patch of the largest ball) and compact (aspect <= 3,
//    >= 40 % of the box), whose band (beyond a gap of a third of the patch's radius, the blurred edge)
//    is at least 40 % brighter than `brightOfField` times the local field luma (the ball's white) and
//    at most 25 % field. The factors come from the reflectances: black about 0.05, the green carpet
//    about 0.18, white about 0.8; after the camera's gamma (about 1 / 2.2) black is about 0.56 and
//    white about 2 times the field's luma, and the thresholds sit between them (blur and glare move
//    all three together).
// 2. The ball's size from a patch: the classic pattern (a truncated icosahedron) has pentagons of an
//    equivalent radius of about 0.3 of the ball's radius; the largest patch of a group (the least
//    foreshortened one) gives the first radius R0, the patches within R0 of it the first centre
//    (area-weighted), which seeds the ring (3.). The ball's patches are then those inside the fitted
//    ring: adjacent pentagons are 63 degrees apart on the sphere, up to about 0.9 of the ball's radius
//    apart in the image, and a blurred or foreshortened seed patch makes R0 too small to group them.
//    One patch inside the ring is not a ball (a robot's dark joint in white plastic).
// 3. The ring test: from that centre, `rays` rays out to 3 R0 each stop at the first two field pixels
//    in a row (field colour within `fieldLuma` of the local field luma: the ball's silhouette against
//    the field); rays that reach the image border or 3 R0 (the ball touches a robot or a line there)
//    give no point. A circle fitted to the points (algebraic least squares, the worst point dropped
//    while it lies off by more than 12 % of the radius, at most a quarter of them) must keep at least
//    a third of the rays, span more than half a turn, and fit within 8 % of its radius RMS; its radius
//    within [0.4 R0, 3 R0].
// 4. Inside the fitted disc: at most 25 % field, 4-60 % dark and at least 20 % bright pixels.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace naovi::detect::anyball {

struct PatchBall {
  double x = 0, y = 0, r = 0;  // working grid
  int patches = 0, points = 0, rays = 0;
  double rms = 0, fieldInside = 0, dark = 0, bright = 0;
  const char* rejected = nullptr;
};

struct PatchConfig {
  double darkOfField = 0.75, brightOfField = 1.35;
  double fieldLuma = 0.2;     // field: the field colour within this share of the local field luma
  double patchOfBall = 0.3;   // a black patch's equivalent radius over the ball's radius
  double maxBallRadius = 80;  // working pixels
  int rays = 24;
  int minPatches = 2;  // a ball shows at least two of its twelve patches from any side
  int maxSeeds = 24;
};

struct PatchScratch {
  std::vector<cv::Point2d> patches;  // out: the centroids of the patches that passed step 1 (working grid)
  // out: every compact dark blob of step 1 before its band test (centroid, equivalent radius): under
  // motion blur or defocus a patch's core stays darker than the field while the white around it is
  // smeared below the band's brightness.
  std::vector<cv::Point3d> blobs;
  cv::Mat dark, labels, stats, centroids;
  std::vector<double> cellY;
  std::vector<int> cellN, darkT;
  std::vector<std::int64_t> sums;  // per dark component: the sums of its columns and rows
};

// y: luma, green: 255 where field colour, envelope: the field boundary per column (rows above it are not
// searched), fieldY: the field's mean luma. Appends every examined candidate (accepted ones have
// rejected == nullptr) to out.
void findPatchBalls(const cv::Mat& y, const cv::Mat& green, const std::vector<int>& envelope, double fieldY,
                    const PatchConfig& cfg, PatchScratch& s, std::vector<PatchBall>& out);

}  // namespace naovi::detect::anyball
