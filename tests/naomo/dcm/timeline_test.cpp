// The DCM's timed commands: interpolation, update modes and the 512 limit.
#include <gtest/gtest.h>

#include <vector>

#include "naomo/dcm/timeline.h"

using namespace naomo::dcm;

namespace {
std::vector<std::int64_t> times(const Timeline& t) {
  std::vector<std::int64_t> v;
  for (std::size_t i = 0; i < t.pending(); ++i) v.push_back(t.command(i).time_us);
  return v;
}
}  // namespace

TEST(DcmTimeline, InterpolatesLinearlyFromTheLastValueThenBetweenCommandsThenHolds) {
  Timeline t;
  t.reset(0, 1.0f);
  const TimedCommand c[] = {{100, 3.0f}, {300, -1.0f}};
  t.apply(UpdateMode::ClearAll, c, 2, "HeadYaw");
  EXPECT_FLOAT_EQ(t.peek(0), 1.0f);
  EXPECT_FLOAT_EQ(t.peek(50), 2.0f);  // halfway from (0, 1) to (100, 3)
  EXPECT_FLOAT_EQ(t.peek(100), 3.0f);
  EXPECT_FLOAT_EQ(t.peek(200), 1.0f);  // halfway from 3 to -1
  EXPECT_FLOAT_EQ(t.peek(1000), -1.0f);
  // Evaluating consumes commands but keeps the same line.
  EXPECT_FLOAT_EQ(t.evaluate(25), 1.5f);
  EXPECT_EQ(t.pending(), 2u);
  EXPECT_FLOAT_EQ(t.evaluate(75), 2.5f);
  EXPECT_FLOAT_EQ(t.evaluate(150), 2.0f);
  EXPECT_EQ(t.pending(), 1u);
  EXPECT_FLOAT_EQ(t.evaluate(300), -1.0f);
  EXPECT_EQ(t.pending(), 0u);
  EXPECT_FLOAT_EQ(t.evaluate(400), -1.0f);
}

TEST(DcmTimeline, ACommandInThePastJumpsToItsValue) {
  Timeline t;
  t.reset(1000, 0.0f);
  const TimedCommand c{500, 2.0f};
  t.apply(UpdateMode::ClearAll, &c, 1, "x");
  EXPECT_FLOAT_EQ(t.evaluate(1000), 2.0f);
}

TEST(DcmTimeline, ClearAllDropsEverythingPending) {
  Timeline t;
  t.reset(0, 0);
  const TimedCommand a[] = {{10, 1}, {20, 2}, {30, 3}};
  t.apply(UpdateMode::Merge, a, 3, "x");
  const TimedCommand b[] = {{25, 9}};
  t.apply(UpdateMode::ClearAll, b, 1, "x");
  EXPECT_EQ(times(t), (std::vector<std::int64_t>{25}));
}

TEST(DcmTimeline, ClearAfterKeepsOnlyWhatComesBeforeTheFirstNewCommand) {
  Timeline t;
  t.reset(0, 0);
  const TimedCommand a[] = {{10, 1}, {20, 2}, {30, 3}, {40, 4}};
  t.apply(UpdateMode::Merge, a, 4, "x");
  const TimedCommand b[] = {{20, 7}, {50, 8}};
  t.apply(UpdateMode::ClearAfter, b, 2, "x");
  EXPECT_EQ(times(t), (std::vector<std::int64_t>{10, 20, 50}));
  EXPECT_FLOAT_EQ(t.command(1).value, 7);
}

TEST(DcmTimeline, MergeInterleavesAndANewCommandReplacesOneAtTheSameTime) {
  Timeline t;
  t.reset(0, 0);
  const TimedCommand a[] = {{10, 1}, {30, 3}, {50, 5}};
  t.apply(UpdateMode::Merge, a, 3, "x");
  const TimedCommand b[] = {{5, 0.5f}, {30, 33}, {40, 4}, {60, 6}};
  t.apply(UpdateMode::Merge, b, 4, "x");
  EXPECT_EQ(times(t), (std::vector<std::int64_t>{5, 10, 30, 40, 50, 60}));
  EXPECT_FLOAT_EQ(t.command(2).value, 33);
  EXPECT_FLOAT_EQ(t.command(1).value, 1);
}

TEST(DcmTimeline, AtMost512PendingAndARefusedCallChangesNothing) {
  Timeline t;
  t.reset(0, 0);
  std::vector<TimedCommand> c(512);
  for (std::size_t i = 0; i < c.size(); ++i) c[i] = {static_cast<std::int64_t>(10 * (i + 1)), 1.0f};
  t.apply(UpdateMode::Merge, c.data(), c.size(), "LKneePitch");
  EXPECT_EQ(t.pending(), 512u);
  const TimedCommand more{100000, 2};
  try {
    t.apply(UpdateMode::Merge, &more, 1, "LKneePitch");
    FAIL();
  } catch (const CommandError& e) {
    EXPECT_NE(std::string(e.what()).find("LKneePitch"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("513"), std::string::npos) << e.what();
  }
  EXPECT_EQ(t.pending(), 512u);
  // A replacement at an existing time does not grow the queue, so it is accepted.
  const TimedCommand same{50, 5};
  t.apply(UpdateMode::Merge, &same, 1, "x");
  EXPECT_EQ(t.pending(), 512u);
  // ClearAfter frees room first.
  const TimedCommand late{2000, 3};
  t.apply(UpdateMode::ClearAfter, &late, 1, "x");
  EXPECT_EQ(t.pending(), 200u);
  std::vector<TimedCommand> tooMany(513, TimedCommand{1, 0});
  EXPECT_THROW(t.apply(UpdateMode::ClearAll, tooMany.data(), tooMany.size(), "x"), CommandError);
  EXPECT_EQ(t.pending(), 200u);
}

TEST(DcmTimeline, MalformedCommandsAreRefused) {
  Timeline t;
  t.reset(0, 0);
  const TimedCommand backwards[] = {{20, 1}, {10, 2}};
  EXPECT_THROW(t.apply(UpdateMode::Merge, backwards, 2, "x"), CommandError);
  const TimedCommand nan{10, std::numeric_limits<float>::quiet_NaN()};
  EXPECT_THROW(t.apply(UpdateMode::Merge, &nan, 1, "x"), CommandError);
  EXPECT_EQ(t.pending(), 0u);
}
