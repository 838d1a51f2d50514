#include <gtest/gtest.h>

#include <map>

#include "naovi/detect/eval.h"
#include "naovi/detect/json.h"

namespace naovi::detect {
namespace {

TEST(Json, PerceptsRoundTripWithTheDocumentedKeys) {
  Percepts p;
  p.timestamp_us = 486749123;
  BallPercept b;
  b.u = 343.5;
  b.v = 150.25;
  b.radius = 21;
  b.ground.valid = true;
  b.ground.position = Eigen::Vector2d(1.0, 1.0);
  p.ball = b;
  GoalPostPercept g;
  g.colour = GoalPostPercept::Colour::Blue;
  g.uBase = 10;
  p.goalPosts.push_back(g);
  p.obstacles.distance = {ObstacleMap::kFree, 1.5};
  JsonFrame f;
  f.index = 7;
  f.width = 640;
  f.height = 240;
  f.frame = "frame \"7\".yuyv";
  const JsonValue v = parseJson(perceptsToJson(p, f), "test");
  EXPECT_EQ(v.num("index"), 7);
  EXPECT_EQ(v.num("timestamp_ms"), 486749);
  EXPECT_EQ(v.at("frame").string, "frame \"7\".yuyv");
  EXPECT_DOUBLE_EQ(v.at("ball").num("u"), 343.5);
  EXPECT_DOUBLE_EQ(v.at("ball").num("v"), 150.25);
  EXPECT_DOUBLE_EQ(v.at("ball").num("radius"), 21);
  EXPECT_NEAR(v.at("ball").num("distance"), std::sqrt(2.0), 1e-3);
  EXPECT_NEAR(v.at("ball").num("bearing"), M_PI / 4, 1e-4);
  ASSERT_EQ(v.at("goal_posts").array.size(), 1u);
  EXPECT_EQ(v.at("goal_posts").array[0].at("colour").string, "blue");
  for (const char* k : {"lines", "intersections", "robots"}) EXPECT_EQ(v.at(k).type, JsonValue::Type::Array) << k;
  ASSERT_EQ(v.at("obstacles").at("distance").array.size(), 2u);
  EXPECT_TRUE(v.at("obstacles").at("distance").array[0].isNull());
  p.ball.reset();
  EXPECT_TRUE(parseJson(perceptsToJson(p, f), "test").at("ball").isNull());
  // Without a ground position: distance and bearing null.
  b.ground.valid = false;
  p.ball = b;
  EXPECT_TRUE(parseJson(perceptsToJson(p, f), "test").at("ball").at("distance").isNull());
}

TEST(Json, ReaderErrorsNameTheByte) {
  try {
    parseJson("{\"a\": [1, 2,}", "x.jsonl line 3");
    FAIL();
  } catch (const JsonError& e) {
    EXPECT_NE(std::string(e.what()).find("x.jsonl line 3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("byte"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parseJson("{} x", "t"), JsonError);
  EXPECT_THROW(parseJson("", "t"), JsonError);
  EXPECT_THROW(parseJson("{\"a\": 1}", "t").at("b"), JsonError);
}

TEST(Eval, YoloLabelsParseAndBadLinesAreNamed) {
  const auto b = parseYoloLabels("0 0.5 0.5 0.1 0.2\n\n2 0.1 0.9 0.01 0.03\n", "l.txt");
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[1].cls, 2);
  try {
    parseYoloLabels("0 0.5 0.5 0.1\n", "l.txt");
    FAIL();
  } catch (const LabelError& e) {
    EXPECT_NE(std::string(e.what()).find("l.txt line 1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parseYoloLabels("0 0.5 1.5 0.1 0.1\n", "l.txt"), LabelError);
  EXPECT_THROW(parseYoloLabels("x 0.5 0.5 0.1 0.1\n", "l.txt"), LabelError);
}

TEST(Eval, LabelFixesArePermutationsAndBadLinesAreNamed) {
  const auto fx = parseLabelFixes("# comment\nimg_a 0>1 1>0  # swapped\n\nimg_b 1>2 2>3 3>1\n", "f.txt");
  ASSERT_EQ(fx.size(), 2u);
  std::vector<YoloBox> b{{0, 0.5, 0.5, 0.1, 0.1}, {1, 0.2, 0.2, 0.1, 0.1}, {2, 0.3, 0.3, 0.1, 0.1}};
  EXPECT_TRUE(applyLabelFixes(fx, "img_a", b));
  EXPECT_EQ(b[0].cls, 1);
  EXPECT_EQ(b[1].cls, 0);
  EXPECT_EQ(b[2].cls, 2);
  EXPECT_FALSE(applyLabelFixes(fx, "img_c", b));
  EXPECT_EQ(b[0].cls, 1);
  EXPECT_TRUE(applyLabelFixes(fx, "img_b", b));
  EXPECT_EQ(b[0].cls, 2);
  EXPECT_EQ(b[2].cls, 3);
  try {
    parseLabelFixes("img_a 0>1 1>0\nimg_b 0>1\n", "f.txt");  // class 1 would get two classes' labels
    FAIL();
  } catch (const LabelError& e) {
    EXPECT_NE(std::string(e.what()).find("f.txt line 2: not a permutation"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parseLabelFixes("img_a\n", "f.txt"), LabelError);
  EXPECT_THROW(parseLabelFixes("img_a 0-1\n", "f.txt"), LabelError);
  EXPECT_THROW(parseLabelFixes("img_a 0>x\n", "f.txt"), LabelError);
  EXPECT_THROW(parseLabelFixes("img_a 0>1 0>2 1>0\n", "f.txt"), LabelError);
  EXPECT_THROW(parseLabelFixes("img_a 0>1 1>0\nimg_a 2>3 3>2\n", "f.txt"), LabelError);
  EXPECT_THROW(parseLabelFixes("img_a 0>1 1>1\n", "f.txt"), LabelError);
  EXPECT_THROW(readLabelFixes("/nonexistent/fixes.txt"), LabelError);
}

TEST(Eval, YoloMatchingCountsTpFpFn) {
  std::map<int, ClassScore> s;
  const std::vector<YoloBox> labels{{0, 0.5, 0.5, 0.1, 0.1}, {2, 0.2, 0.8, 0.02, 0.04}};
  // One good ball, one ball far away (false positive), no goalpost (miss).
  scoreYoloFrame(labels, {{0, 322, 242}, {0, 50, 50}}, 640, 480, 0.25, s);
  EXPECT_EQ(s[0].tp, 1);
  EXPECT_EQ(s[0].fp, 1);
  EXPECT_EQ(s[2].fn, 1);
  EXPECT_NEAR(s[0].medianError(), std::hypot(2.0, 2.0), 1e-9);
  EXPECT_DOUBLE_EQ(s[0].precision(), 0.5);
}

TEST(Eval, BallCirclesAndLabelFileErrors) {
  const auto l = parseBallLabels("# c\n0,100,50,20,full\n1,none,,,none\n2,630,120,30,cut\n", "b.csv");
  ASSERT_EQ(l.size(), 3u);
  EXPECT_TRUE(l[0].visible);
  EXPECT_FALSE(l[1].visible);
  EXPECT_TRUE(l[2].cut);
  ClassScore s;
  scoreBallFrame(l[0], PointDetection{0, 110, 54}, 2.0, s);  // metric distance hypot(10, 8) < 20
  scoreBallFrame(l[0], PointDetection{0, 100, 62}, 2.0, s);  // 12 rows = 24 metric pixels: outside
  scoreBallFrame(l[1], PointDetection{0, 1, 1}, 2.0, s);
  scoreBallFrame(l[1], std::nullopt, 2.0, s);
  scoreBallFrame(l[2], std::nullopt, 2.0, s);
  EXPECT_EQ(s.tp, 1);
  EXPECT_EQ(s.fp, 2);
  EXPECT_EQ(s.fn, 2);
  EXPECT_THROW(parseBallLabels("1,100,50,20,full\n", "b.csv"), LabelError);  // indices must start at 0
  EXPECT_THROW(parseBallLabels("0,100,50,20,round\n", "b.csv"), LabelError);
  EXPECT_THROW(parseBallLabels("0,100,50\n", "b.csv"), LabelError);
  EXPECT_THROW(readBallLabels("/nonexistent/labels.csv"), LabelError);
}

}  // namespace
}  // namespace naovi::detect
