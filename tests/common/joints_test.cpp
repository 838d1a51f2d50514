#include "naomo/joints.h"

#include <gtest/gtest.h>

#include <set>

TEST(Joints, NamesAreUniqueAndRoundTrip) {
  std::set<std::string_view> seen;
  for (std::size_t i = 0; i < naomo::kJointCount; ++i) {
    const auto j = naomo::jointFromName(naomo::kJointNames[i]);
    ASSERT_TRUE(j.has_value()) << naomo::kJointNames[i];
    EXPECT_EQ(naomo::index(*j), i);
    EXPECT_TRUE(seen.insert(naomo::kJointNames[i]).second);
  }
  EXPECT_FALSE(naomo::jointFromName("LKnee").has_value());
}

TEST(Joints, AldebaranOrder) {
  EXPECT_EQ(naomo::name(naomo::Joint::HeadYaw), "HeadYaw");
  EXPECT_EQ(naomo::index(naomo::Joint::LHipYawPitch), 8u);
  EXPECT_EQ(naomo::index(naomo::Joint::RHipYawPitch), 14u);
  EXPECT_EQ(naomo::name(naomo::Joint::RHand), "RHand");
}
