// `naokit memory list | get | watch` against a live blackboard made by this test (the tool runs as
// another process and attaches read-only).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <atomic>
#include <cstdio>
#include <thread>

#include "memory_test_util.h"
#include "naokit/memory/memory.h"

using naokit::Memory;
using naokit::Value;
using testing::HasSubstr;

namespace {
struct Result {
  int code;
  std::string out;
};
Result run(const std::string& args) {
  std::string cmd = std::string(NAOKIT_TOOL) + " memory " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  Result r{-1, ""};
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}
}  // namespace

TEST(Tool, ListAndGetShowTheBlackboard) {
  auto m = naokit::test::makeMemory("tool");
  m->insertData("Device/SubDeviceList/HeadYaw/Position/Sensor/Value", 0.25f, "Dcm");
  m->insertData("Player/Role", "striker", "Behaviour");
  m->insertData("Vision/Frame", naokit::Binary{std::vector<std::uint8_t>(1000, 7)}, "Camera");
  Result r = run("list --instance " + m->instance());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("Device/SubDeviceList/HeadYaw/Position/Sensor/Value"));
  EXPECT_THAT(r.out, HasSubstr("Dcm"));
  EXPECT_THAT(r.out, HasSubstr("\"striker\""));
  EXPECT_THAT(r.out, HasSubstr("<binary 1000 bytes>"));
  EXPECT_THAT(r.out, HasSubstr("3 keys shown"));
  r = run("list Player --instance " + m->instance());
  EXPECT_THAT(r.out, HasSubstr("1 key shown"));
  r = run("get Player/Role --instance " + m->instance());
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out, "\"striker\"\n");
  r = run("get Nothing --instance " + m->instance());
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.out, HasSubstr("unknown key 'Nothing'"));
}

TEST(Tool, WatchPrintsEachNewSequenceNumber) {
  auto m = naokit::test::makeMemory("toolwatch");
  auto w = m->writer<std::int32_t>("Counter", "Test");
  w.write(0);
  std::atomic<bool> stop{false};
  std::thread t([&] {
    for (int i = 1; !stop; ++i) {
      w.write(i);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  Result r = run("watch Counter --count 3 --timeout 20 --instance " + m->instance());
  stop = true;
  t.join();
  EXPECT_EQ(r.code, 0) << r.out;
  // Three lines: "SEQUENCE TIMESTAMP VALUE", sequences increasing.
  unsigned long long s1 = 0, s2 = 0, s3 = 0;
  long long t1, t2, t3;
  int v1, v2, v3;
  ASSERT_EQ(std::sscanf(r.out.c_str(), "%llu %lld %d\n%llu %lld %d\n%llu %lld %d", &s1, &t1, &v1, &s2, &t2, &v2, &s3,
                        &t3, &v3),
            9)
      << r.out;
  EXPECT_LT(s1, s2);
  EXPECT_LT(s2, s3);
  EXPECT_EQ(static_cast<unsigned long long>(v3) + 1, s3);  // value i has sequence i + 1
  EXPECT_LE(t1, t2);
}

TEST(Tool, ClearMessagesWithoutABrokerAndForBadArguments) {
  std::string name = naokit::test::uniqueInstance("toolnone");
  Result r = run("list --instance " + name);
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.out, HasSubstr("no naokit broker instance '" + name + "' is running"));
  r = run("watch K --instance " + name);
  EXPECT_EQ(r.code, 1);
  r = run("frobnicate");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.out, HasSubstr("unknown subcommand 'frobnicate'"));
  r = run("watch K --count zero");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.out, HasSubstr("--count: 'zero' is not a positive whole number"));
  r = run("get");
  EXPECT_EQ(r.code, 2);
  r = run("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_THAT(r.out, HasSubstr("naokit memory watch KEY"));
}
