// Goal detection (the 2009 thesis's chapter 8): posts and crossbars of the yellow and blue goals, found
// between the goal-height limit and the field boundary; and, with GoalConfig::white, the white posts of
// the modern fields by their own detector (white_posts.h: the steps below are for the coloured goals).
//
// One frame, per goal colour (yellow, blue):
//  1. Seeds: runs of the goal class on the upper-level scanlines (FrameContext::scan, level 1, from the
//     goal-height limit down to the field boundary), at least `minSeedRun` rows long; and runs of it on
//     one row that follows the boundary `boundarySeedRows` above it: every post stands on the field in
//     front of the carpet edge, so it crosses that row however narrow it is between the scanlines
//     (one sample every `boundarySeedStep` columns). Other front ends
//     (the grid and run-length baselines of the thesis's table 8.1) hand their own seeds to
//     detectGoalsFromSeeds.
//  2. Regions: from each seed not inside an earlier region, a horizontal scan of the seed's row gives
//     the region's width, a vertical scan at its centre its top and bottom (through the boundary down to
//     the post's foot), gaps of up to `maxGap` samples bridged. The widths at five rows give the
//     straightness; the class below the foot gives the goal-base
//     feature point (goal colour to green, or to white: the goal line).
//  3. Features of each region (GoalFeatures), independent of the image size: elongation, density,
//     straightness, where the foot lies against the boundary, and the width against the width a post
//     would have at the foot's distance (with a camera).
//  4. A decider labels each region post, crossbar or clutter:
//      - Fuzzy: trapezoidal membership functions on the features, rules combined with min (and),
//        a label wins when its rule reaches 0.5;
//      - Automaton: a finite-state machine over the features in a fixed order (shape, fill, straightness,
//        foot), each transition a crisp threshold, every rejection its own final state;
//      - Statistical: minimum distance to the class means of standardised features, the means learned
//        from rendered scenes with known truth (trainGoalModel).
//  5. The goal: posts and a crossbar that touches a post's top give the post's side (crossbar to its
//     right: the left post); two posts are the left and the right one. The thesis's five cases: Nothing,
//     OnePost, CrossbarOnly, PostAndCrossbar, WholeGoal (both posts, with the crossbar in view or cut
//     off by the image's top edge).
//
// Empty results (documented, no exception): no LUT class for a colour, a frame without a field or with
// the camera at the sky (the boundary's status is not Found: the upper scanlines are empty), a missing
// scan or boundary in the context. Ground coordinates only with a camera and a foot in the image.
// Wrong input throws std::invalid_argument: a bad configuration (the field is named), a statistical
// decider without a trained model, an image that does not match the segmenter.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "naovi/detect/context.h"
#include "naovi/detect/percepts.h"
#include "naovi/detect/white_posts.h"

namespace naovi::detect {

enum class GoalDecider : std::uint8_t { Fuzzy, Automaton, Statistical };
const char* toString(GoalDecider d);  // "fuzzy", "automaton", "statistical"

// What a region is taken for.
enum class GoalPart : std::uint8_t { Clutter, Post, Crossbar };
const char* toString(GoalPart p);

// The features of one region, in this order in toArray() (the statistical decider's vector).
struct GoalFeatures {
  static constexpr int kCount = 5;
  double elongation = 0;    // log2(height * pixelAspect / width): posts > 0, crossbars < 0
  double density = 0;       // goal-class samples on the central column (rows) or row (crossbars), 0..1
  double straightness = 0;  // min over max of the widths at 1/6 .. 5/6 of the height (thickness), 0..1
  double footOffset = 0;    // (bottom - boundary at the centre) / height, clamped to [-1, 1]
  double widthRatio = 0;    // log2(width / expected post width at the foot's distance), [-2, 2]; 0 unknown
  std::array<double, kCount> toArray() const { return {elongation, density, straightness, footOffset, widthRatio}; }
};

// One region found from the seeds.
struct GoalRegion {
  GoalPostPercept::Colour colour = GoalPostPercept::Colour::Yellow;
  scan::ClassIndex cls = 0;
  int uLeft = 0, uRight = 0;  // horizontal extent on the seed row (inclusive)
  int vTop = 0, vBottom = 0;  // vertical extent on the centre column (inclusive)
  double uCentre = 0;         // continuous
  int width = 0;              // pixels (the median of the three widths for vertical regions)
  bool topCut = false, bottomCut = false, leftCut = false, rightCut = false;  // touches that image edge
  scan::ClassIndex below = 0;                                                 // class under the foot (0 unknown)
  // Vertical regions: goal-class samples beyond the left and right edge just below the top (a crossbar).
  int barLeft = 0, barRight = 0;
  GoalFeatures features;
  GoalPart part = GoalPart::Clutter;
  double score = 0;  // the decider's confidence in `part` (fuzzy degree, 1 - normalised distance, 1 crisp)
};

// A goal-base feature point: where the goal colour gives way to green or to white (the goal line) at a
// post's foot.
struct GoalBasePoint {
  GoalPostPercept::Colour colour = GoalPostPercept::Colour::Yellow;
  enum class Below : std::uint8_t { Green, White } below = Below::Green;
  double u = 0, v = 0;
  GroundPoint ground;
};

// The minimum-distance classifier's model: per label the mean of the standardised features.
struct GoalModel {
  std::array<double, GoalFeatures::kCount> offset{}, scale{};      // standardisation: (x - offset) / scale
  std::array<std::array<double, GoalFeatures::kCount>, 3> mean{};  // indexed by GoalPart
  std::array<int, 3> count{};                                      // training samples per label
  // Nearer than this (standardised units) to the nearest mean, else clutter: 1.5 times the farthest
  // training sample from its own mean, at least sqrt(kCount) (so an unseen kind of region is not forced
  // into a class).
  double rejectDistance = 0;
  bool trained() const { return count[1] > 0; }
};

struct GoalSample {
  GoalFeatures features;
  GoalPart truth = GoalPart::Clutter;
};
// Learns the model from labelled samples. Throws std::invalid_argument when there is no post sample.
GoalModel trainGoalModel(const std::vector<GoalSample>& samples);
// The label of the nearest mean (clutter when the model has no such class) and the distance ratio
// score (1 - nearest / second nearest).
GoalPart classifyStatistical(const GoalModel& model, const GoalFeatures& f, double* score = nullptr);
// The fuzzy and automaton labels on their own (for tests and tools).
GoalPart classifyFuzzy(const GoalFeatures& f, double* score = nullptr);
GoalPart classifyAutomaton(const GoalFeatures& f);

struct GoalConfig {
  GoalDecider decider = GoalDecider::Automaton;
  bool yellow = true, blue = true;
  // White posts (modern fields). Off by default: on the 2009 field white is the lines, robots and walls.
  // They have their own detector (white_posts.h: vertical white bars standing on the field, found on
  // the image without the colour table, the scanlines or the deciders), configured by whitePosts.
  bool white = false;
  WhitePostConfig whitePosts;
  int minSeedRun = 3;            // rows of goal colour on an upper scanline to seed a region
  int boundarySeedRows = 3;      // the seed row along the boundary, rows above it; negative: no such row
  int boundarySeedStep = 1;      // columns between its samples
  int maxGap = 3;                // unclassified samples bridged inside a region
  int minWidth = 2;              // pixels; narrower regions are dropped
  int maxRegions = 16;           // per colour and frame
  int footSearchRows = 0;        // rows below the boundary searched for the foot; 0: the image height
  double postDiameter = 0.1;     // metres (2009 SPL posts), for GoalFeatures::widthRatio
  double groundSigmaRows = 1.5;  // foot-row uncertainty for the ground point's sigma
  GoalModel model;               // needed by GoalDecider::Statistical
};

// Throws std::invalid_argument naming the bad field (also of whitePosts, when white is set).
void checkGoalConfig(const GoalConfig& cfg);

// Everything detectGoals finds, for tests, tools and the benchmarks.
struct GoalResult {
  std::vector<GoalRegion> regions;  // all colours, in seed order
  std::vector<GoalPostPercept> posts;
  std::vector<GoalPercept> goals;  // one per enabled colour with a class in the LUT
  std::vector<GoalBasePoint> basePoints;
};

// A seed for detectGoalsFromSeeds: a sample of a goal class.
struct GoalSeed {
  int u = 0, v = 0;
  scan::ClassIndex cls = 0;
};

// The entry point: seeds from ctx.scan's upper scanlines. Appends to percepts.goalPosts and
// percepts.goals (one GoalPercept per enabled colour whose class the LUT has).
void detectGoals(const FrameContext& ctx, const GoalConfig& cfg, Percepts& percepts);
GoalResult detectGoals(const FrameContext& ctx, const GoalConfig& cfg);
// The same from given seeds (ctx.scan may then be null; ctx.image, ctx.lut and ctx.boundary are needed).
GoalResult detectGoalsFromSeeds(const FrameContext& ctx, const GoalConfig& cfg, const std::vector<GoalSeed>& seeds);
// The seeds detectGoals uses (appended to out).
void goalSeedsFromScanlines(const FrameContext& ctx, const GoalConfig& cfg, std::vector<GoalSeed>& out);

// ---- internals shared by the goal sources (goals_features.cpp, goals_deciders.cpp) ----
namespace goals_detail {
// Extracts a region from a seed (features filled, part not decided). False when the region is too small.
bool growRegion(const FrameContext& ctx, const GoalConfig& cfg, const GoalSeed& seed, GoalRegion& out);
// Labels a region with the configured decider.
void decide(const GoalConfig& cfg, GoalRegion& r);
// Posts, goal case and base points of one colour's decided regions.
void assemble(const FrameContext& ctx, const GoalConfig& cfg, GoalPostPercept::Colour colour,
              std::vector<GoalRegion*>& regions, GoalResult& out);
}  // namespace goals_detail

}  // namespace naovi::detect
