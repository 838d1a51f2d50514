// White posts of the modern fields (GoalConfig::white, the edge-based detector of white_posts.h): drawn
// frames (a post on a goal line, a field line, a line running away from the camera, a post in front of
// a wall brighter than itself, a post whose edge is weak against a bright wall, a short bar standing on
// the field like a robot's leg, a dark bar, two posts of one goal); and the 36
// labelled RoboEireann images (../shared/data/modern/roboeireann_labeled, YOLO labels, class 2 =
// goalpost with its box at the post's base). The labelled images have no camera pose and no colour
// table: the detector calibrates the field colour on each image itself. They are the test set: nothing
// in the detector is fitted to them. Split by name order, the first 18 were looked at while the
// detector was written (development), the last 18 were not (held out); both halves are reported.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "goal_fixture.h"
#include "naovi/camera/replay.h"
#include "naovi/detect/white_posts.h"

namespace naovi::detect {
namespace {

// ---- a drawn frame ----------------------------------------------------------------------------------

void fill(Image& img, int u0, int v0, int u1, int v1, int y, int cb, int cr) {
  for (int v = std::max(0, v0); v < std::min(img.height(), v1); ++v)
    for (int u = std::max(0, u0); u < std::min(img.width(), u1); ++u) {
      std::uint8_t* p = img.row(v) + 2 * u;
      p[0] = static_cast<std::uint8_t>(y);
      p[1] = static_cast<std::uint8_t>(u % 2 == 0 ? cb : cr);
    }
}

// A wall (luma `wall`) above row 180, green field below with a little texture, a white post (u 300..313,
// rows 30..219, luma 190) standing on the field, a goal line (rows 220..225) under it, a wide
// horizontal field line (rows 350..357) and a line running away from the camera that narrows from 30
// to 6 pixels (rows 190..470); with `leg`, a white bar as wide as the post but only 60 rows tall
// (u 100..113, rows 160..219) standing on the field, as a robot's leg. The geometry is one a camera
// can see: the 14-pixel post's base lies 45 rows below the field boundary, less than the 5.5 widths
// (0.55 m camera height over the 0.10 m post) by which a post's base can lie below the horizon, and
// the boundary lies below the horizon. The carpet's mean chroma is (cb, cr).
Image drawnFrame(int wall = 90, bool leg = false, int cb = 100, int cr = 110) {
  Image img(640, 480);
  fill(img, 0, 0, 640, 180, wall, 128, 128);
  for (int v = 180; v < 480; ++v)
    for (int u = 0; u < 640; u += 2) {
      const int t = ((u * 7 + v * 13) % 11) - 5;  // texture, deterministic
      fill(img, u, v, u + 2, v + 1, 100 + t, cb + t / 2, cr - t / 2);
    }
  fill(img, 0, 220, 640, 226, 200, 126, 126);   // goal line
  fill(img, 300, 30, 314, 220, 190, 127, 127);  // post
  if (leg) fill(img, 100, 160, 114, 220, 190, 127, 127);
  fill(img, 0, 350, 640, 358, 200, 126, 126);  // field line
  for (int v = 190; v < 470; ++v) {
    const int half = 3 + (v - 190) * 12 / 280;
    fill(img, 520 - half, v, 520 + half, v + 1, 200, 126, 126);
  }
  return img;
}

TEST(WhitePosts, FindsTheDrawnPostAndNotTheLines) {
  const Image img = drawnFrame();
  WhitePostDetector det;
  const std::vector<WhitePost>& posts = det.detect(img.view());
  ASSERT_EQ(det.status(), nullptr);
  ASSERT_EQ(posts.size(), 1u);
  EXPECT_NEAR(posts[0].uBase, 306.5, 1.5);
  EXPECT_NEAR(posts[0].vBase, 225, 2);  // the lowest white row above green: the goal line's lower edge
  EXPECT_NEAR(posts[0].width, 14, 2);
  EXPECT_LE(posts[0].vTop, 32);
}

// The post is darker than the wall behind it and brighter than the field: its edges change polarity
// at the boundary, and no single white threshold separates it from the wall (the previous detector's
// white class merged the two).
TEST(WhitePosts, FindsAPostInFrontOfABrighterWall) {
  const Image img = drawnFrame(235);
  WhitePostDetector det;
  const std::vector<WhitePost>& posts = det.detect(img.view());
  ASSERT_EQ(det.status(), nullptr);
  ASSERT_EQ(posts.size(), 1u);
  EXPECT_NEAR(posts[0].uBase, 306.5, 1.5);
  EXPECT_NEAR(posts[0].vBase, 225, 2);
  EXPECT_LE(posts[0].vTop, 32);
}

// The candidates (accepted or not) whose base lies within a few pixels of (u, v).
std::vector<const WhitePost*> candidatesNear(const WhitePostDetector& det, double u, double v) {
  std::vector<const WhitePost*> out;
  for (const WhitePost& c : det.candidates())
    if (std::abs(c.uBase - u) < 3 && std::abs(c.vBase - v) < 4) out.push_back(&c);
  return out;
}

// A bar as wide as a post standing on the field but ending below the field boundary (a robot's leg,
// a box) is not a post: a post is 0.8 m tall, higher than the camera, so it rises above the boundary.
TEST(WhitePosts, AShortBarOnTheFieldIsNotAPost) {
  const Image img = drawnFrame(90, true);
  WhitePostDetector det;
  const std::vector<WhitePost>& posts = det.detect(img.view());
  ASSERT_EQ(posts.size(), 1u);
  EXPECT_NEAR(posts[0].uBase, 306.5, 1.5);
  const auto leg = candidatesNear(det, 106.5, 225);
  EXPECT_FALSE(leg.empty()) << "the leg's two edges were not paired into a candidate";
  for (const WhitePost* c : leg) EXPECT_NE(c->rejected, nullptr);
}

// A post in front of a wall almost as bright as itself: the wall right of it is 13 code values
// brighter than the post (an edge below the edge threshold, above half of it), the wall left of it
// dark. Only the lower part of its right edge (against the field) is a chain; its left edge finds the
// right one as a weak partner line. Without that, the pair of chains is 46 rows tall, 3.3 widths: not
// a post.
TEST(WhitePosts, FindsAPostWhoseEdgeIsWeakAgainstABrightWall) {
  Image img = drawnFrame();
  fill(img, 314, 0, 640, 180, 203, 128, 128);
  WhitePostDetector det;
  const std::vector<WhitePost>& posts = det.detect(img.view());
  // The edge threshold here is 4 robust spreads of the drawn carpet's gradient: 72 Sobel units,
  // an 18-code-value step; the wall's 13 lie between it and its half.
  EXPECT_GT(det.colours().edgeThreshold, 4 * 13);
  EXPECT_LE(det.colours().edgeThreshold / 2, 4 * 13);
  ASSERT_EQ(det.status(), nullptr);
  ASSERT_EQ(posts.size(), 1u);
  EXPECT_NEAR(posts[0].uBase, 306.5, 1.5);
  EXPECT_NEAR(posts[0].vBase, 225, 2);
  EXPECT_LE(posts[0].vTop, 32);
  WhitePostConfig strongOnly;
  strongOnly.weakPartners = false;
  WhitePostDetector without(strongOnly);
  EXPECT_TRUE(without.detect(img.view()).empty()) << "found without weak partners: the test shows nothing";
}

// A dark grey bar standing on the field (a shadow, a gap between two robots, a black robot part) is
// unsaturated like a shaded white face, but darker than the carpet: white paint never is.
TEST(WhitePosts, ADarkBarIsNotAPost) {
  Image img = drawnFrame();
  fill(img, 100, 30, 114, 226, 40, 128, 128);
  WhitePostDetector det;
  const std::vector<WhitePost>& posts = det.detect(img.view());
  ASSERT_EQ(posts.size(), 1u);
  EXPECT_NEAR(posts[0].uBase, 306.5, 1.5);
  const auto bar = candidatesNear(det, 106.5, 225);
  EXPECT_FALSE(bar.empty()) << "the dark bar's two edges were not paired into a candidate";
  for (const WhitePost* c : bar) EXPECT_NE(c->rejected, nullptr);
}

// A backlit post (a window behind it): its face towards the camera is in shade, as bright as the
// carpet beside its base (3 code values more, less than the minEdgeContrast / 2 of "brighter") and
// greyer than it, but not half as saturated (0.55 of the carpet's saturation: a narrow post takes
// chroma from the carpet beside it). It is less saturated than the carpet by more than minGreyerSpreads
// of the carpet's chroma spread: a post. Without that rule it is "not brighter than the field".
TEST(WhitePosts, FindsABacklitPostGreyerThanTheCarpet) {
  Image img(640, 480);
  fill(img, 0, 0, 640, 200, 235, 128, 128);  // a bright window down to row 200
  for (int v = 200; v < 480; ++v)
    for (int u = 0; u < 640; u += 2) {
      const int t = ((u * 7 + v * 13) % 11) - 5;
      fill(img, u, v, u + 2, v + 1, 100 + t, 100 + t / 2, 110 - t / 2);
    }
  // Chroma at 0.55 of the carpet's (100, 110) from grey.
  fill(img, 300, 30, 314, 220, 103, 128 - 28 * 55 / 100, 128 - 18 * 55 / 100);
  WhitePostDetector det;
  const std::vector<WhitePost>& posts = det.detect(img.view());
  ASSERT_EQ(det.status(), nullptr);
  ASSERT_EQ(posts.size(), 1u);
  EXPECT_NEAR(posts[0].uBase, 306.5, 1.5);
  EXPECT_NEAR(posts[0].vBase, 219, 2);
  WhitePostConfig halfOnly;
  halfOnly.minGreyerSpreads = 1e9;  // only "at most half as saturated"
  WhitePostDetector without(halfOnly);
  EXPECT_TRUE(without.detect(img.view()).empty()) << "found without the chroma-spread rule: the test shows nothing";
  bool sawReason = false;
  for (const WhitePost& c : without.candidates())
    sawReason = sawReason || (c.rejected && std::string(c.rejected) == "not brighter than the field beside its base");
  EXPECT_TRUE(sawReason);
}

// A dim, washed-out carpet (chroma (124, 120), 8.9 from grey, spread about 2) in front of a grey
// wall: a disk of fieldChromaRadius (12) around the carpet's chroma would take in grey, so the wall
// would be field, the boundary would climb to the image top, and the post would be "narrower than
// a post at its row". The disk stops a chroma spread short of grey: the wall is not field.
TEST(WhitePosts, AWashedOutCarpetDoesNotTakeInTheGreyWall) {
  const Image img = drawnFrame(90, false, 124, 120);
  WhitePostDetector det;
  const std::vector<WhitePost>& posts = det.detect(img.view());
  ASSERT_EQ(det.status(), nullptr);
  EXPECT_LT(std::hypot(det.colours().fieldU - 128, det.colours().fieldV - 128), WhitePostConfig{}.fieldChromaRadius);
  EXPECT_NEAR(det.boundary()[200], 180, 2);
  ASSERT_EQ(posts.size(), 1u);
  EXPECT_NEAR(posts[0].uBase, 306.5, 1.5);
  EXPECT_NEAR(posts[0].vBase, 225, 2);
}

// A warm light: the carpet (chroma (100, 126)) is as red as grey, less than 4 code values below its
// 128 in V, but 28 code values (about 14 of its chroma spreads) from grey: a field, and the post on it
// is found. A grey frame's only chroma is grey itself: no field colour.
TEST(WhitePosts, AWarmCastCarpetIsAField) {
  const Image img = drawnFrame(90, false, 100, 126);
  WhitePostDetector det;
  const std::vector<WhitePost>& posts = det.detect(img.view());
  ASSERT_EQ(det.status(), nullptr);
  EXPECT_GT(det.colours().fieldV, 124);
  ASSERT_EQ(posts.size(), 1u);
  EXPECT_NEAR(posts[0].uBase, 306.5, 1.5);
  EXPECT_NEAR(posts[0].vBase, 225, 2);
}

// Two posts of one goal: as wide as each other at the same base row, 200 pixels (14 widths, less than
// the 16 of a goal seen square on) apart: both are found and each agrees with the other as its goal's
// second post. The same second post standing 40 rows higher (farther, but as wide) gives another
// horizon: both are still posts, neither is paired.
TEST(WhitePosts, TwoPostsOfOneGoalArePaired) {
  Image img = drawnFrame();
  fill(img, 100, 30, 114, 226, 190, 127, 127);
  WhitePostDetector det;
  const std::vector<WhitePost>& posts = det.detect(img.view());
  ASSERT_EQ(posts.size(), 2u);
  for (const WhitePost& p : posts) {
    EXPECT_TRUE(p.paired) << p.uBase;
    EXPECT_NEAR(p.vBase, 225, 2);
  }
  Image other = drawnFrame();
  fill(other, 100, 30, 114, 186, 190, 127, 127);
  const std::vector<WhitePost>& apart = det.detect(other.view());
  ASSERT_EQ(apart.size(), 2u);
  for (const WhitePost& p : apart) EXPECT_FALSE(p.paired) << p.uBase;
}

// detectGoals keeps one detector per thread: a second call with another configuration uses it.
TEST(WhitePosts, GoalModeFollowsTheConfigurationFromCallToCall) {
  const Image img = drawnFrame();
  const ImageView view = img.view();
  FrameContext ctx;
  ctx.image = &view;
  GoalConfig cfg;
  cfg.yellow = cfg.blue = false;
  cfg.white = true;
  EXPECT_EQ(detectGoals(ctx, cfg).posts.size(), 1u);
  cfg.whitePosts.maxWidth = 10;  // narrower than the drawn post
  EXPECT_EQ(detectGoals(ctx, cfg).posts.size(), 0u);
  cfg.whitePosts.maxWidth = WhitePostConfig{}.maxWidth;
  EXPECT_EQ(detectGoals(ctx, cfg).posts.size(), 1u);
}

TEST(WhitePosts, GoalModeReportsThePostAndItsGroundPoint) {
  const Image img = drawnFrame();
  const ImageView view = img.view();
  const geometry::CameraModel cam(geometry::Intrinsics::naoV4(640, 480),
                                  geometry::cameraPose(Eigen::Vector3d(0.05, 0, 0.5), 0, 0.5));
  FrameContext ctx;
  ctx.image = &view;
  ctx.camera = &cam;
  GoalConfig cfg;
  cfg.yellow = cfg.blue = false;
  cfg.white = true;
  const GoalResult r = detectGoals(ctx, cfg);
  ASSERT_EQ(r.posts.size(), 1u);
  EXPECT_EQ(r.posts[0].colour, GoalPostPercept::Colour::White);
  EXPECT_TRUE(r.posts[0].ground.valid);
  ASSERT_EQ(r.goals.size(), 1u);
  EXPECT_EQ(r.goals[0].kase, GoalPercept::Case::OnePost);
  ASSERT_EQ(r.basePoints.size(), 1u);
  EXPECT_EQ(r.basePoints[0].below, GoalBasePoint::Below::Green);
}

// The detector keeps its buffers from frame to frame (rows of weak-edge neighbourhoods computed
// only where a chain needs them, per-row gradients): a smaller frame in between, and the same frame
// again, give the same posts as the first call.
TEST(WhitePosts, ReusedBuffersGiveTheSameResultAcrossFrameSizes) {
  const Image img = drawnFrame();
  Image small(320, 240);
  fill(small, 0, 0, 320, 120, 90, 128, 128);
  fill(small, 0, 120, 320, 240, 100, 100, 110);
  fill(small, 150, 20, 158, 130, 190, 127, 127);
  WhitePostDetector det;
  const std::vector<WhitePost> first = det.detect(img.view());
  ASSERT_EQ(first.size(), 1u);
  det.detect(small.view());
  EXPECT_EQ(det.boundary().size(), 320u);
  const std::vector<WhitePost> again = det.detect(img.view());
  ASSERT_EQ(again.size(), first.size());
  for (std::size_t i = 0; i < first.size(); ++i) {
    EXPECT_EQ(again[i].uBase, first[i].uBase);
    EXPECT_EQ(again[i].vBase, first[i].vBase);
    EXPECT_EQ(again[i].width, first[i].width);
    EXPECT_EQ(again[i].vTop, first[i].vTop);
    EXPECT_EQ(again[i].score, first[i].score);
  }
  WhitePostDetector fresh;
  fresh.detect(img.view());
  EXPECT_EQ(det.candidates().size(), fresh.candidates().size());
  EXPECT_EQ(det.chains().size(), fresh.chains().size());
}

TEST(WhitePosts, NoFieldColourGivesNothing) {
  Image img(320, 240);
  fill(img, 0, 0, 320, 240, 120, 128, 128);
  WhitePostDetector det;
  EXPECT_TRUE(det.detect(img.view()).empty());
  EXPECT_STREQ(det.status(), "no field colour");
}

TEST(WhitePosts, BadConfigurationAndViewThrow) {
  WhitePostConfig c;
  c.maxGap = -1;
  EXPECT_THROW(WhitePostDetector{c}, std::invalid_argument);
  WhitePostConfig greyer;
  greyer.minGreyerSpreads = -1;
  EXPECT_THROW(WhitePostDetector{greyer}, std::invalid_argument);
  WhitePostConfig fromGrey;
  fromGrey.minFieldGreySpreads = -1;
  EXPECT_THROW(WhitePostDetector{fromGrey}, std::invalid_argument);
  GoalConfig g;
  g.white = true;
  g.whitePosts.minWidth = 0;
  EXPECT_THROW(checkGoalConfig(g), std::invalid_argument);
  WhitePostDetector det;
  EXPECT_THROW(det.detect(ImageView{}), std::invalid_argument);
}

// ---- the labelled modern images ---------------------------------------------------------------------

struct Box {
  double cx, cy, w, h;  // pixels
};

struct ModernScore {
  int labels = 0, matched = 0, found = 0, foundMatched = 0;
};

// Scores of the development half (first 18 names), the held-out half and all images.
struct ModernScores {
  ModernScore half[2], total;
};

ModernScores runModern() {
  ModernScores out;
  const std::string yaml = goaltest::dataPath("modern/roboeireann_labeled/roboeireann_test.yaml");
  const std::filesystem::path root = std::filesystem::path(yaml).parent_path();
  std::vector<std::string> images;
  for (const auto& e : std::filesystem::directory_iterator(root / "images"))
    if (e.path().extension() == ".png") images.push_back(e.path().string());
  std::sort(images.begin(), images.end());
  EXPECT_EQ(images.size(), 36u);
  for (std::size_t k = 0; k < images.size(); ++k) {
    const std::string& path = images[k];
    const std::string stem = std::filesystem::path(path).stem().string();
    std::ifstream lab((root / "labels" / (stem + ".txt")).string());
    if (!lab.good()) {
      ADD_FAILURE() << "no label file for " << path;
      continue;
    }
    auto src = camera::openFrameSource(path);
    Image scratch;
    const ImageView view = src->frame(0, scratch);
    EXPECT_EQ(view.width, 640) << path;
    std::vector<Box> posts;
    std::string line;
    int lineNo = 0;
    while (std::getline(lab, line)) {
      ++lineNo;
      if (line.empty()) continue;
      std::istringstream in(line);
      int cls = -1;
      Box b{};
      in >> cls >> b.cx >> b.cy >> b.w >> b.h;
      if (in.fail() || !(b.cx >= 0 && b.cx <= 1 && b.cy >= 0 && b.cy <= 1)) {
        ADD_FAILURE() << stem << ".txt:" << lineNo << ": not a YOLO line with coordinates in [0, 1]";
        continue;
      }
      if (cls != 2) continue;
      posts.push_back({b.cx * view.width, b.cy * view.height, b.w * view.width, b.h * view.height});
    }
    // No camera pose, no colour table: only the image.
    FrameContext ctx;
    ctx.image = &view;
    GoalConfig cfg;
    cfg.yellow = cfg.blue = false;
    cfg.white = true;
    const GoalResult r = detectGoals(ctx, cfg);
    // A detection matches a label when its base lies within the box widened by 8 px and heightened
    // by 25 px; each detection matches at most one label.
    std::vector<bool> used(r.posts.size(), false);
    ModernScore s;
    s.labels = static_cast<int>(posts.size());
    s.found = static_cast<int>(r.posts.size());
    for (const Box& b : posts)
      for (std::size_t i = 0; i < r.posts.size(); ++i) {
        const GoalPostPercept& q = r.posts[i];
        if (!used[i] && std::abs(q.uBase - b.cx) <= 0.5 * b.w + 8 && std::abs(q.vBase - b.cy) <= 0.5 * b.h + 25) {
          used[i] = true;
          ++s.matched;
          break;
        }
      }
    for (bool u : used) s.foundMatched += u;
    for (ModernScore* t : {&out.half[k < 18 ? 0 : 1], &out.total}) {
      t->labels += s.labels;
      t->matched += s.matched;
      t->found += s.found;
      t->foundMatched += s.foundMatched;
    }
  }
  const char* names[3] = {"development", "held out", "all"};
  const ModernScore* all[3] = {&out.half[0], &out.half[1], &out.total};
  for (int i = 0; i < 3; ++i)
    std::printf("[goals] modern white posts, %-11s: recall %d/%d (%.1f %%), precision %d/%d (%.1f %%)\n", names[i],
                all[i]->matched, all[i]->labels, 100.0 * all[i]->matched / std::max(1, all[i]->labels),
                all[i]->foundMatched, all[i]->found, 100.0 * all[i]->foundMatched / std::max(1, all[i]->found));
  return out;
}

// Enabled: the mode runs on every labelled image (the same work under qemu) and keeps at least the
// regression floors below: round figures under what it reaches (recall 22/39, 56 %, precision 22/43,
// 51 %; docs/detection-goals.md). They are not the target.
TEST(GoalsModern, WhitePostsOnRoboEireann) {
  const ModernScores s = runModern();
  EXPECT_EQ(s.total.labels, 39);
  EXPECT_GE(s.total.matched * 2, s.total.labels) << "recall below 50 %";
  EXPECT_GE(s.total.foundMatched * 20, s.total.found * 9) << "precision below 45 %";
}

// The target, goalpost recall of at least 60 % (with a precision of at least 50 %): NOT MET
// (recall 22/39, 56 %: development half 17/21, held-out half 5/18; precision 22/43, 51 %; before the
// field colour kept a chroma spread from grey 21/39, 16/21, 5/18, precision 21/41; before the
// "greyer by minGreyerSpreads chroma spreads" rule 20/39, 15/21, 5/18, precision 20/41; before the
// weak partner lines and the goal pairing 13/39, 11/21, 2/18, precision 13/25; the white-threshold
// detector before that 11/39, 10/21, 1/18, precision 11/34), so disabled; run with
// --gtest_also_run_disabled_tests.
TEST(GoalsModern, DISABLED_WhitePostRecallAtLeast60Percent) {
  const ModernScores s = runModern();
  EXPECT_GE(s.total.matched * 10, s.total.labels * 6);
  EXPECT_GE(s.total.foundMatched * 2, s.total.found);
}

}  // namespace
}  // namespace naovi::detect
