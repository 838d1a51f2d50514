#include "naokit/value.h"

#include <gtest/gtest.h>

using naokit::Value;
using naokit::ValueType;

TEST(Value, HoldsEachTypeAndReportsIt) {
  EXPECT_EQ(Value().type(), ValueType::None);
  EXPECT_EQ(Value(true).type(), ValueType::Bool);
  EXPECT_EQ(Value(7).asInt(), 7);
  EXPECT_FLOAT_EQ(Value(2.5f).asFloat(), 2.5f);
  EXPECT_EQ(Value("knee").asString(), "knee");
  EXPECT_EQ(Value(std::vector<float>{1, 2}).asFloatVector().size(), 2u);
  EXPECT_EQ(Value(naokit::Binary{{1, 2, 3}}).asBinary().bytes.size(), 3u);
  EXPECT_EQ(Value(Value::List{Value(1), Value("a")}).asList().size(), 2u);
}

TEST(Value, IntWidensToFloatButNotTheOtherWay) {
  EXPECT_FLOAT_EQ(Value(3).asFloat(), 3.0f);
  EXPECT_THROW(Value(3.0f).asInt(), naokit::TypeError);
}

TEST(Value, WrongTypeNamesBothTypes) {
  try {
    (void)Value("x").asFloatVector();
    FAIL() << "no exception";
  } catch (const naokit::TypeError& e) {
    EXPECT_STREQ(e.what(), "value is string, not float vector");
  }
}

TEST(Value, RendersReadably) {
  EXPECT_EQ(Value(Value::List{Value(1), Value(true), Value("a\"b"), Value()}).toString(),
            "[1, true, \"a\\\"b\", null]");
  EXPECT_EQ(Value(naokit::Binary{{1, 2}}).toString(), "<binary 2 bytes>");
  EXPECT_EQ(Value(std::vector<float>{0.5f}).toString(), "[0.5]");
}
