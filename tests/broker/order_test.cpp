#include <gtest/gtest.h>

#include <string>

#include "naokit/broker/order.h"

using naokit::OrderError;
using naokit::orderTasks;
using naokit::TaskDecl;

namespace {
std::vector<std::string> names(const std::vector<TaskDecl>& t, const std::vector<std::size_t>& idx) {
  std::vector<std::string> out;
  for (auto i : idx) out.push_back(t[i].module);
  return out;
}
std::string cycleError(const std::vector<TaskDecl>& t) {
  try {
    orderTasks(t, "thread motion");
  } catch (const OrderError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(BrokerOrder, WritersRunBeforeReaders) {
  // Declared in reverse: player reads percepts, vision writes them and reads the camera matrix.
  std::vector<TaskDecl> t = {
      {"player", {"Percepts", "RobotPose"}, {"MotionRequest"}, {}},
      {"vision", {"CameraMatrix", "Image"}, {"Percepts"}, {}},
      {"kinematics", {"Joints"}, {"CameraMatrix"}, {}},
  };
  EXPECT_EQ(names(t, orderTasks(t, "t")), (std::vector<std::string>{"kinematics", "vision", "player"}));
}

TEST(BrokerOrder, StableForIndependentTasks) {
  std::vector<TaskDecl> t = {{"c", {}, {"z"}, {}}, {"a", {}, {"x"}, {}}, {"b", {"x"}, {}, {}}};
  EXPECT_EQ(names(t, orderTasks(t, "t")), (std::vector<std::string>{"c", "a", "b"}));
}

TEST(BrokerOrder, DeclaredDependencies) {
  std::vector<TaskDecl> t = {{"user", {}, {}, {"service"}}, {"service", {}, {}, {}}};
  EXPECT_EQ(names(t, orderTasks(t, "t")), (std::vector<std::string>{"service", "user"}));
}

TEST(BrokerOrder, ReadingOwnKeyIsNoCycle) {
  std::vector<TaskDecl> t = {{"filter", {"State"}, {"State"}, {}}};
  EXPECT_EQ(orderTasks(t, "t").size(), 1u);
}

TEST(BrokerOrder, TwoModuleCycleNamesModulesAndKeys) {
  std::vector<TaskDecl> t = {{"a", {"y"}, {"x"}, {}}, {"b", {"x"}, {"y"}, {}}};
  EXPECT_EQ(cycleError(t), "thread motion: dependency cycle: a writes 'x' read by b; b writes 'y' read by a");
}

TEST(BrokerOrder, ThreeModuleCycleAmongOthers) {
  std::vector<TaskDecl> t = {
      {"free", {}, {"f"}, {}},     {"p", {"r", "f"}, {"p_out"}, {}}, {"q", {"p_out"}, {"q_out"}, {}},
      {"r", {"q_out"}, {"r"}, {}}, {"tail", {"r"}, {}, {}},
  };
  std::string e = cycleError(t);
  EXPECT_NE(e.find("dependency cycle:"), std::string::npos) << e;
  EXPECT_NE(e.find("p writes 'p_out' read by q"), std::string::npos) << e;
  EXPECT_NE(e.find("q writes 'q_out' read by r"), std::string::npos) << e;
  EXPECT_NE(e.find("r writes 'r' read by p"), std::string::npos) << e;
  EXPECT_EQ(e.find("free"), std::string::npos) << e;
  EXPECT_EQ(e.find("tail"), std::string::npos) << e;
}

TEST(BrokerOrder, CycleThroughDependency) {
  std::vector<TaskDecl> t = {{"a", {}, {"x"}, {"b"}}, {"b", {"x"}, {}, {}}};
  EXPECT_EQ(cycleError(t), "thread motion: dependency cycle: a writes 'x' read by b; a depends on b");
}

TEST(BrokerOrder, TwoWritersRefused) {
  std::vector<TaskDecl> t = {{"a", {}, {"x"}, {}}, {"b", {}, {"x"}, {}}};
  EXPECT_EQ(cycleError(t), "thread motion: key 'x' has two writers, a and b (one writer per key)");
}

TEST(BrokerOrder, LenientBreaksCyclesAtTheFirstTask) {
  std::vector<TaskDecl> t = {{"z", {}, {}, {}}, {"a", {"y"}, {"x"}, {}}, {"b", {"x"}, {"y"}, {}}};
  EXPECT_EQ(names(t, naokit::orderTasksLenient(t, "t")), (std::vector<std::string>{"z", "a", "b"}));
  std::vector<TaskDecl> two = {{"a", {}, {"x"}, {}}, {"b", {}, {"x"}, {}}};
  EXPECT_THROW(naokit::orderTasksLenient(two, "t"), OrderError);
}
