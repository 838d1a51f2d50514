// White goal posts of the modern SPL fields (GoalConfig::white): vertical bars that stand on the
// green field, found by their EDGES on the image itself, without a colour table, a camera pose or any
// global "white" luma threshold (a post's faces are lit differently in every hall; the same post is
// brighter than the carpet, darker than a window and as bright as a white wall).
//
// One frame (u right, v down, in the view's luma grid):
//  1. Field colour, calibrated on the frame: the peak of a 64 x 64 histogram of (U, V) over the lower
//     two thirds of the image among the greenish bins (V below 144, U below 160: a warm light or white
//     balance moves a green carpet's V up to grey's 128 and beyond), holding at least `minFieldShare`
//     of the samples; refined over the pixels within `fieldChromaRadius` of the peak to their mean
//     chroma, its RMS spread, their median luma and its robust spread (1.4826 MAD); a mean chroma
//     less than `minFieldGreySpreads` chroma spreads from grey (128, 128) is "no field colour" (such a
//     carpet cannot be told from white). Field: chroma within max(fieldChromaRadius, fieldSigmas
//     spreads) of the mean but at least `minFieldGreySpreads` spreads short of grey (a dim carpet is
//     little saturated, and the disk would take in white walls and posts), or of the field's hue
//     (direction from grey within `fieldHueTolerance`) with at least `minFieldSaturation` of its
//     saturation (shade, sheen and vignetting change the carpet's brightness and saturation much
//     more than its hue); luma from 16 (black) up to the median plus twice max(`minLumaBand`,
//     `lumaSigmas` luma spreads) (sheen).
//  2. Field boundary per column: scanning up from the bottom, the highest run of `minGreenRun` field
//     rows reached across gaps of other colours as tall as a 0.05 m field line can be at that row (at
//     least `boundaryGap` of the height; lines, balls and robots' feet are crossed, walls and posts are
//     not: at a post's columns the boundary stops at its base); replaced by the highest start of
//     boundaryGap rows at least 3/4 field when the rows between the two are 60 % field (a slanted line
//     or a near ball stops the first scan).
//  3. Edges: the horizontal luma gradient (3 x 3 Sobel, in 4 x code values), its local maxima along
//     each row of at least max(4 `minEdgeContrast`, `edgeNoiseSigmas` x the gradient's robust spread
//     on the field band of h / 8 rows below the boundary: the carpet's own texture where posts stand),
//     of either polarity (a post is brighter than the carpet, but may be darker than a window).
//  4. Edge chains: maxima linked from row to row (at most one column sideways, gaps of up to `maxGap`
//     rows), and cut where a point leaves the chain's straight line by more than `maxEdgeDeviation` px
//     (a post's edge is a straight line; a robot's leg or a person bends). Chains of at least 2
//     `minWidth` rows leaning at most `maxSlope` px per row (camera roll) are kept.
//  5. Bars (only pairs whose end columns can lie a post's width apart are examined, the chains
//     sorted by column): two chains a post's width apart that overlap in rows, at least one of which rises
//     `minRise` narrowest widths above the boundary at its column or reaches the image top (a post
//     does, see below; the carpet's texture, lines and feet never do: other pairs are not examined);
//     their width (at the overlap's top and bottom) must not change by more than max(2 px,
//     `maxWidthChange` of it) (parallel edges; a field line running away from the camera narrows, a
//     robot's leg changes width). With `weakPartners`, each such chain is also paired with the lines
//     parallel to it a post's width away on either side on which at least half of its rows have a
//     weak edge point (a local maximum of at least half the edge threshold) within one column (at
//     most 4 per side, nearest first, each a local maximum of that support): a white post in front
//     of a white wall or a window differs from it by a few code values, and where the background
//     changes behind it (a dark skirting) its edge vanishes or flips polarity, so one of its edges
//     is found only by its support along a straight line, not as a chain of strong points. The
//     base: from the overlap's bottom down the bar's centre to the last row before field colour
//     (the goal line under a post is crossed: at most 2 w + 2 maxGap + 4 rows). A bar is a post
//     when, in this order (the first failed test is the candidate's `rejected` reason):
//      - there is field below its base, within that walk; its width is at most `maxWidth`; it is
//        tall: the two edges run together over at least `minElongation` * w rows above the base, or
//        `minElongationCut` * w when the bar leaves the image at the top (a post stands 0.8 m, eight
//        widths, tall; the straight part of a robot's leg is about two). These first: most pairs
//        fail them, and they need no boundary;
//      - its width w is at least max(`minWidth`, `minWidthPerRow` * (base - boundary)) pixels. Why: a
//        post is 0.10 m wide; its base lies (H / 0.10) w rows below the horizon for a camera H metres
//        high, and the field boundary (the far carpet edge) lies below the horizon, so the base lies
//        at most 5.5 w rows below the boundary for a camera of at most 0.55 m: 0.18 px per row. The
//        farthest post on a 9 x 6 m field is 10.8 m away (the diagonal): fx * 0.10 / 10.8 = 5 pixels
//        (fx = 543 px: 640 px over the V6's 60.9 degree field of view); no post is nearer than about
//        0.3 m to a standing robot's camera, where it is fx * 0.10 / 0.3 = 181 pixels wide. Both
//        scale with the image width;
//      - its base is on the field: not above the boundary beside it (the median boundary of w + 4
//        columns on either side, the lower side's) by more than max(maxGap, w / 2) rows, or by up to
//        2 w rows when at least 60 % of the rows from the base down to that boundary are field below
//        its centre (the boundary beside it stopped at a line or a robot);
//      - its top is at least `minRise` widths above that boundary (unless it leaves the image): a post
//        is 0.8 m tall, at least 0.25 m (2.5 widths) above a camera of at most 0.55 m, so its top is
//        above the horizon, and the boundary is below the horizon; field lines lie on the ground and
//        never rise above it, robots' legs and bodies hardly reach the horizon;
//      - around the base (rows base+3 .. base - min(height, 2 w + 2)) field colour lies beside it on at
//        least one side (a quarter of that side's strip), the interior is brighter than that field by
//        `minEdgeContrast` / 2, or greyer (a shaded or backlit white face: at most half as saturated,
//        or less saturated by `minGreyerSpreads` spreads of the field's chroma, since a narrow post
//        takes chroma from the carpet beside it through blur and the halved chroma resolution) and
//        not darker than it (white paint reflects several times as much as the green carpet, even on
//        the shaded side; shadows, dark gaps and black robot parts are unsaturated but dark), and at most
//        `maxInteriorEdges` of the bar's rows have an edge inside it (a post is plain; robots and
//        people are textured).
//     Score: the elongation over 8 widths (at most 1; 1 for a bar cut by the image top), plus the share
//     of rows with both edges found, plus 1 when the base is below the boundary beside it.
//  6. The goal: its two posts stand `postSpacing` diameters apart (1.6 m / 0.10 m) on one ground, seen
//     by one camera. A post w pixels wide with its base at row b is fx d / w away (d the diameter),
//     and its base lies (H / d) w rows below the horizon: two posts of one goal give the same
//     horizon b - (H / d) w for one camera height H in [`minCameraHeight`, `maxCameraHeight`] (within
//     2 px plus `widthError` of each width), at least 2 and at most `postSpacing` widths of the wider
//     one apart. An accepted post with such a partner is `paired` and scores one point more.
//     At most `maxPosts` posts, best score first, none overlapping a better one.
// The base point is the bar's centre at its base row, where a localisation takes the post's foot.
// Empty results, never exceptions, for a frame without field colour; an invalid view throws
// std::invalid_argument. The buffers are kept between calls (no allocation once they have grown).
#pragma once

#include <cstdint>
#include <vector>

#include "naovi/image.h"

namespace naovi::detect {

struct WhitePostConfig {
  double minFieldShare = 0.10;      // of the histogram's samples at the field-colour peak
  double minFieldGreySpreads = 1;   // the field's mean chroma this many of its chroma spreads from grey, at least
  double fieldChromaRadius = 12;    // U, V code values
  double fieldSigmas = 3;           // field colour: within this many spreads (chroma and luma)
  double minLumaBand = 24;          // luma code values: the narrowest field luma band (half width)
  double lumaSigmas = 2;            // field luma band: this many luma spreads
  double fieldHueTolerance = 30;    // degrees: chroma direction from grey within this of the field's
  double minFieldSaturation = 0.6;  // of the field's mean saturation (distance from grey), at least
  int minGreenRun = 4;              // rows
  double boundaryGap = 1.0 / 30;    // of the image height: other colours crossed by the boundary scan
  double minEdgeContrast = 10;      // luma code values across an edge, at least
  double edgeNoiseSigmas = 4;       // or this many robust spreads of the field's gradient, if more
  int maxGap = 2;                   // rows without an edge point bridged in a chain
  double maxEdgeDeviation = 1.5;    // px: a chain is cut where a point leaves its line by more
  double maxSlope = 0.35;           // px per row: a post leans at most about 19 degrees in the image
  double maxWidthChange = 0.25;     // of the width, between the top and the bottom of the pair
  int minWidth = 5;                 // pixels (640-wide image): a post 10.8 m away (the 9 x 6 m field's diagonal)
  double minWidthPerRow = 0.18;     // pixels of width per row of the base below the boundary (0.10 / 0.55)
  int maxWidth = 181;               // pixels (640-wide image; scaled with the image width)
  double minElongation = 5;         // height over width, whole post in view (a post: 8)
  double minElongationCut = 1.2;    // the same for a post that leaves the image at the top
  double minRise = 2.5;             // widths: the top at least this far above the boundary beside it
  double maxInteriorEdges = 0.3;    // share of the bar's rows with an edge inside it
  double minGreyerSpreads = 2;      // a shaded face: less saturated than the carpet by this many chroma spreads
  int maxPosts = 2;                 // one goal in view (the other is behind the camera)
  bool weakPartners = true;         // step 5: also pair each chain with weak parallel partner lines
  // The goal (step 6): SPL goal, posts 0.10 m thick, 1.6 m apart centre to centre (B-Human's
  // FieldDimensions: yPosLeftGoal 800 mm, goalPostRadius 50 mm).
  double postDiameter = 0.10;     // m
  double postSpacing = 16;        // post diameters, centre to centre
  double minCameraHeight = 0.35;  // m: a crouching or walking Nao's top camera, at least
  double maxCameraHeight = 0.55;  // m: a standing Nao V6's top camera, at most
  double widthError = 0.15;       // of a post's measured width (blur, compression)
};

struct WhitePost {
  double uBase = 0, vBase = 0;     // base point (the bar's centre at its lowest row above the field)
  int uLeft = 0, uRight = 0;       // columns at the base (inclusive)
  int vTop = 0;                    // highest row of the bar's edges
  int width = 0;                   // pixels, at the base
  bool topCut = false;             // the bar leaves the image at the top
  double boundary = 0;             // field boundary row next to the bar
  double score = 0;                // see steps 5 and 6 of the header's description (at most 4)
  bool paired = false;             // another accepted post agrees with it as the goal's second post
  const char* rejected = nullptr;  // candidates only: why it is not a post (null: accepted)
};

// The colour statistics of the last frame.
struct WhitePostColours {
  double fieldU = 0, fieldV = 0, fieldY = 0;  // field mean chroma, median luma
  double chromaSigma = 0, lumaSigma = 0;      // their spreads
  double edgeThreshold = 0;                   // Sobel units (4 x code values)
};

// Throws std::invalid_argument naming the bad field ("WhitePostConfig: maxGap must ...").
void checkWhitePostConfig(const WhitePostConfig& cfg);

class WhitePostDetector {
 public:
  // Throws std::invalid_argument for a bad configuration (checkWhitePostConfig).
  explicit WhitePostDetector(const WhitePostConfig& cfg = {});
  // Replaces the configuration, keeping the buffers (throws as the constructor; unchanged on error).
  void setConfig(const WhitePostConfig& cfg);
  // The posts of one frame, best score first. Throws std::invalid_argument for an invalid view.
  const std::vector<WhitePost>& detect(const ImageView& img);
  const std::vector<WhitePost>& posts() const { return posts_; }
  // Every bar examined in the last frame, with the reason it was rejected (for tools and tests).
  const std::vector<WhitePost>& candidates() const { return candidates_; }
  // Per pixel of the last frame (row-major, width * height): bit 0 field colour, bit 1 an edge point,
  // bit 2 a weak edge point (at least half the edge threshold; every edge point is one).
  const std::vector<std::uint8_t>& classes() const { return cls_; }
  const std::vector<int>& boundary() const { return boundary_; }  // per column
  const char* status() const { return status_; }                  // "no field colour", or null
  const WhitePostConfig& config() const { return cfg_; }
  const WhitePostColours& colours() const { return colours_; }

  // A straight edge chain (for tools and tests): u = a + b v over rows v0..v1, n points.
  struct Chain {
    int v0 = 0, v1 = 0, n = 0;
    double su = 0, sv = 0, suv = 0, svv = 0;
    double a = 0, b = 0;  // fit, valid once n >= 2
    double at(double v) const { return a + b * v; }
  };
  const std::vector<Chain>& chains() const { return chains_; }  // the kept ones

 private:
  WhitePostConfig cfg_;
  int width_ = 0, height_ = 0;
  std::vector<std::uint8_t> cls_, chromaField_;
  std::vector<int> boundary_, hist_, noise_, side_, support_, colSum_, mag_, edgeU_, rowStart_, weakU_, weakStart_;
  std::vector<int> lastChain_, lastRow_, pointChain_, order_, window_, fieldPre_;
  std::vector<double> lo_, hi_;
  std::vector<char> rising_;
  std::vector<Chain> all_, chains_;
  std::vector<WhitePost> posts_, candidates_, kept_;
  const char* status_ = nullptr;
  WhitePostColours colours_;
  bool classify(const ImageView& img);
  void findChains(const ImageView& img);
  bool field(int u, int v) const { return cls_[static_cast<std::size_t>(v) * width_ + u] & 1; }
  bool edge(int u, int v) const { return cls_[static_cast<std::size_t>(v) * width_ + u] & 2; }
};

}  // namespace naovi::detect
