// White goal posts of the modern SPL fields (GoalConfig::white): vertical white bars that stand on the
// green field, found on the image itself, without a colour table or a camera pose.
//
// One frame (u right, v down, in the view's luma grid):
//  1. Field colour, calibrated on the frame: the peak of a 64 x 64 histogram of (U, V) over the lower
//     two thirds of the image among the greenish bins (V below 128, U below 160), holding at least
//     `minFieldShare` of the samples; refined over the pixels within `fieldChromaRadius` of the peak
//     to their mean chroma, its RMS spread, their median luma and its robust spread (1.4826 MAD); a
//     mean V less than `minFieldRedDeficit` below grey's 128 is "no field colour" (green is less red
//     than grey, whatever the light's cast).
//     Green: chroma within max(fieldChromaRadius, fieldSigmas spreads) of the mean, luma within
//     max(`minLumaBand`, `lumaSigmas` luma spreads) of the median.
//     White: not green, luma at least the field's median plus max(`minWhiteContrast`, `whiteSigmas`
//     luma spreads), and at most `minWhiteChroma` farther from grey (128, 128) than the field's mean
//     chroma (white takes the light's colour cast; coloured jerseys and walls are more saturated). Why
//     so loose: a post's vertical faces get less of the ceiling's light than the carpet, and they reflect
//     the green carpet, so a shaded post is only some 30-50 code values brighter than the field.
//  2. Field boundary per column: scanning up from the bottom, the highest run of `minGreenRun` green
//     rows reached across gaps of other colours of at most `boundaryGap` times the image height (16
//     rows at 480: lines, balls, robots' feet are crossed, walls are not; the image height when the
//     column has no green).
//  3. Per column, the tallest white run (gaps of up to `maxGap` rows bridged) whose lowest pixel has
//     green right below it (at least 2 of the next 4 rows green, after at most `maxGap` mixed rows):
//     a white structure standing on the field (runs shorter than 2 `minWidth` rows are ignored). Its
//     lowest white pixel is that column's base.
//  4. Adjacent such columns (one missing column bridged) whose bases differ by at most
//     max(`baseStep`, `baseStepPerHeight` times the shorter column's run) rows form a bar (a ragged or
//     shaded lower edge moves the base from column to column). Its base row is the columns' median
//     base, its top their median top; the field boundary beside it is the higher of the boundaries
//     just left and right of it (the bar hides the boundary behind it). A bar is a post when, in this
//     order (the first failed test is the candidate's `rejected` reason):
//      - its width w lies between max(`minWidth`, `minWidthPerRow` * (base - boundary)) and `maxWidth`
//        pixels. Why: a post is 0.10 m wide; the horizon lies above the field boundary (the far field
//        edge lies below it), so a post whose base is d rows below the boundary is at least about
//        0.10 / H * d pixels wide for a camera H metres high: 0.2 d for the V6 top camera at about
//        0.5 m, taken half (0.1 d) for the set-back of the boundary behind the goal and for pitch. The
//        farthest post on a 9 x 6 m field is 10.8 m away (the diagonal): fx * 0.10 / 10.8 = 5 pixels
//        (fx = 543 px: 640 px over the V6's 60.9 degree field of view); no post is nearer than about
//        0.3 m to a standing robot's camera, where it is fx * 0.10 / 0.3 = 181 pixels wide. Both
//        scale with the image width;
//      - it is tall: its height h (base to top) at least `minElongation` * w, or, when it leaves the
//        image at the top, at least `minElongationCut` * w (a post stands 0.8 m, eight widths, tall;
//        field lines lie on the ground and are seen flat);
//      - just above the base (rows base-1 .. base - max(3, 2 w + 2)): at most half of the rows are
//        wider than `maxWidthRatio` w + 2 (else it is part of a white wall or a robot's body), the white
//        share of the bar's columns there is at least `minDensity` (not speckle: carpet sheen), and at
//        least `minFieldRows` rows have field colour on both sides of the run (the field the post
//        stands on; the goal line under a post is a wide row and does not count);
//      - with a field boundary beside it, its top is above that boundary (it rises from the field;
//        a line lies on it) unless it leaves the image at the top; without one (the whole column is
//        field: a camera looking down into the goal), its upper half is at least `minTaper` times as
//        wide as its lower half (a line running away from the camera narrows with the distance).
//     Score: half the share of those rows with field on both sides, half the share of 8 rows between
//     base and top where the run through the centre is 0.5 .. `maxWidthRatio` w + 2 wide (a straight
//     bar). At most `maxPosts` posts, best score first, none overlapping a better one.
// The base point is the bar's centre column and its median base row (the lowest white pixel of the
// bar above green), where a localisation takes the post's foot. Empty results, never exceptions, for a
// frame without field colour; an invalid view throws std::invalid_argument.
#pragma once

#include <cstdint>
#include <vector>

#include "naovi/image.h"

namespace naovi::detect {

struct WhitePostConfig {
  double minFieldShare = 0.10;     // of the histogram's samples at the field-colour peak
  double minFieldRedDeficit = 4;   // the field's mean V at least this far below grey's 128
  double fieldChromaRadius = 12;   // U, V code values
  double fieldSigmas = 3;          // field colour: within this many spreads (chroma and luma)
  double minLumaBand = 24;         // luma code values: the narrowest field luma band (half width)
  double lumaSigmas = 2;           // field luma band: this many luma spreads
  double minWhiteContrast = 20;    // luma code values above the field's median
  double whiteSigmas = 1;          // or this many field luma spreads, whichever is more
  double minWhiteChroma = 12;      // white's chroma distance from grey beyond the field's
  int minGreenRun = 4;             // rows
  double boundaryGap = 1.0 / 30;   // of the image height: other colours crossed by the boundary scan
  double minDensity = 0.5;         // white share of the bar just above its base
  int minFieldRows = 1;            // rows just above the base with field colour on both sides
  int maxGap = 2;                  // rows (or columns) of other colour bridged inside a bar
  int baseStep = 3;                // rows between the bases of adjacent columns
  double baseStepPerHeight = 0.2;  // or this times the shorter column's white run, if more
  int minWidth = 5;                // pixels (640-wide image): a post 10.8 m away (the 9 x 6 m field's diagonal)
  double minWidthPerRow = 0.1;     // pixels of width per row of the base below the boundary
  int maxWidth = 181;              // pixels (640-wide image; scaled with the image width)
  double minElongation = 2.5;      // height over width, whole post in view
  double minElongationCut = 1.2;   // the same for a post that leaves the image at the top
  double maxWidthRatio = 1.8;      // rows above the base wider than this times w are not the bar
  double minTaper = 0.7;           // upper-half width over lower-half width
  int maxPosts = 2;                // one goal in view (the other is behind the camera)
};

struct WhitePost {
  double uBase = 0, vBase = 0;     // base point (centre column, lowest white row above green)
  int uLeft = 0, uRight = 0;       // columns (inclusive)
  int vTop = 0;                    // median top row of the bar's columns
  int width = 0;                   // pixels
  bool topCut = false;             // the bar leaves the image at the top
  double boundary = 0;             // field boundary row next to the bar
  double score = 0;                // share of the rows just above the base with field on both sides
  const char* rejected = nullptr;  // candidates only: why it is not a post (null: accepted)
};

// The colour statistics of the last frame.
struct WhitePostColours {
  double fieldU = 0, fieldV = 0, fieldY = 0;  // field mean chroma, median luma
  double chromaSigma = 0, lumaSigma = 0;      // their spreads
  double whiteY = 0, whiteChroma = 0;         // white: luma at least, chroma distance from grey at most
};

// Throws std::invalid_argument naming the bad field ("WhitePostConfig: maxGap must ...").
void checkWhitePostConfig(const WhitePostConfig& cfg);

class WhitePostDetector {
 public:
  // Throws std::invalid_argument for a bad configuration (checkWhitePostConfig).
  explicit WhitePostDetector(const WhitePostConfig& cfg = {});
  // The posts of one frame, best score first. Throws std::invalid_argument for an invalid view.
  const std::vector<WhitePost>& detect(const ImageView& img);
  const std::vector<WhitePost>& posts() const { return posts_; }
  // Every bar examined in the last frame, with the reason it was rejected (for tools and tests).
  const std::vector<WhitePost>& candidates() const { return candidates_; }
  // Per pixel of the last frame: 0 other, 1 field colour, 2 white (row-major, width * height).
  const std::vector<std::uint8_t>& classes() const { return cls_; }
  const std::vector<int>& boundary() const { return boundary_; }  // per column
  const char* status() const { return status_; }                  // "no field colour", or null
  const WhitePostConfig& config() const { return cfg_; }
  const WhitePostColours& colours() const { return colours_; }

 private:
  WhitePostConfig cfg_;
  int width_ = 0, height_ = 0;
  std::vector<std::uint8_t> cls_;
  std::vector<int> boundary_, base_, top_;
  std::vector<WhitePost> posts_, candidates_;
  const char* status_ = nullptr;
  WhitePostColours colours_;
  bool classify(const ImageView& img);
  // The white run along row v through column u (gaps bridged): its width, 0 when none; its ends.
  int runWidth(int u, int v, int* left = nullptr, int* right = nullptr) const;
};

}  // namespace naovi::detect
