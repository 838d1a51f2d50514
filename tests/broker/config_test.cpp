#include <gtest/gtest.h>

#include <string>

#include "naokit/broker/config.h"

using naokit::Config;
using naokit::ConfigError;
using naokit::parseConfig;

namespace {

// The message of the ConfigError that parsing `text` throws ("" if it does not throw).
std::string errorOf(const std::string& text) {
  try {
    parseConfig(text, "/cfg/test.conf");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(BrokerConfig, ParsesAFullFile) {
  Config c = parseConfig(R"(
# comment
; another comment
[broker]
instance = robot1
module_path = lib:/opt/naokit/modules
motion_miss_limit = 5
control_socket = false
call_timeout_s = 2.5

[thread motion]   # the DCM cycle
period_ms = 12    # ms; a trailing comment
realtime = true
priority = 60
stall_limit_ms = 50

[thread vision]
event = Camera/NewFrame

[module walk]
library = modules/libwalk.so
thread = motion
param.gain = 0.5
param.name = "with spaces # not a comment "

[module vision]
library = naovi_module
thread = vision
optional = true
)",
                         "/cfg/robot.conf");
  EXPECT_EQ(c.instance, "robot1");
  ASSERT_EQ(c.modulePath.size(), 2u);
  EXPECT_EQ(c.modulePath[0], "/cfg/lib");
  EXPECT_EQ(c.modulePath[1], "/opt/naokit/modules");
  EXPECT_EQ(c.motionMissLimit, 5);
  EXPECT_FALSE(c.controlSocket);
  EXPECT_DOUBLE_EQ(c.callTimeoutS, 2.5);
  const naokit::ThreadConfig* m = c.thread("motion");
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->periodUs, 12000);
  EXPECT_TRUE(m->realtime);
  EXPECT_EQ(m->priority, 60);
  EXPECT_EQ(m->stallLimitMs, 50);
  const naokit::ThreadConfig* v = c.thread("vision");
  ASSERT_NE(v, nullptr);
  EXPECT_EQ(v->periodUs, 0);
  EXPECT_EQ(v->event, "Camera/NewFrame");
  ASSERT_NE(c.thread("main"), nullptr);  // built in
  ASSERT_EQ(c.modules.size(), 2u);
  EXPECT_EQ(c.modules[0].name, "walk");
  EXPECT_EQ(c.modules[0].library, "/cfg/modules/libwalk.so");  // relative to the config file
  EXPECT_EQ(c.modules[0].thread, "motion");
  EXPECT_TRUE(c.modules[0].required);
  EXPECT_DOUBLE_EQ(c.modules[0].params.getDouble("gain"), 0.5);
  EXPECT_EQ(c.modules[0].params.getString("name"), "with spaces # not a comment ");
  EXPECT_EQ(c.modules[1].library, "naovi_module");  // bare name: searched on the module path
  EXPECT_FALSE(c.modules[1].required);
  EXPECT_EQ(c.modules[1].line, 26);
}

TEST(BrokerConfig, DefaultsWithoutSections) {
  Config c = parseConfig("[module a]\nlibrary = x\n", "t.conf");
  EXPECT_EQ(c.instance, "default");
  EXPECT_EQ(c.thread("motion")->periodUs, 20000);  // 20 ms motion thread by default
  EXPECT_FALSE(c.thread("motion")->realtime);      // never real-time unless configured
  EXPECT_EQ(c.modules[0].thread, "main");
}

TEST(BrokerConfig, ErrorsNameFileLineAndKey) {
  EXPECT_EQ(errorOf("[module a]\nlibrary = x\nbogus = 1\n"),
            "/cfg/test.conf:3: unknown key 'bogus' in [module a] (known: library, thread, required, optional, "
            "param.NAME)");
  EXPECT_NE(errorOf("[broker]\ncolour = red\n").find("test.conf:2: unknown key 'colour' in [broker]"),
            std::string::npos);
  EXPECT_NE(errorOf("[thread t]\nperiod = 20\n").find("test.conf:2: unknown key 'period' in [thread t]"),
            std::string::npos);
  EXPECT_NE(errorOf("[module a]\nlibrary x\n").find("test.conf:2: malformed line 'library x' (expected KEY = VALUE)"),
            std::string::npos);
  EXPECT_NE(errorOf("[module a]\n= x\n").find("test.conf:2: malformed line"), std::string::npos);
  EXPECT_NE(errorOf("[module a]\nlib rary = x\n").find("test.conf:2: malformed key 'lib rary'"), std::string::npos);
  EXPECT_NE(errorOf("library = x\n").find("test.conf:1: key 'library' outside a section"), std::string::npos);
  EXPECT_NE(errorOf("[module a\n").find("test.conf:1: malformed section header"), std::string::npos);
  EXPECT_NE(errorOf("[modul a]\n").find("test.conf:1: unknown section [modul a]"), std::string::npos);
  EXPECT_NE(errorOf("[module]\n").find("test.conf:1: section [module] needs a name"), std::string::npos);
  EXPECT_NE(errorOf("[module a b]\n").find("test.conf:1: malformed section header [module a b]"), std::string::npos);
  EXPECT_NE(errorOf("[broker]\n[broker]\n").find("test.conf:2: duplicate section [broker]"), std::string::npos);
  EXPECT_NE(
      errorOf("[module a]\nlibrary = x\nlibrary = y\n").find("test.conf:3: duplicate key 'library' in [module a]"),
      std::string::npos);
}

TEST(BrokerConfig, DuplicateNames) {
  EXPECT_EQ(errorOf("[module a]\nlibrary = x\n\n[module a]\nlibrary = y\n"),
            "/cfg/test.conf:4: duplicate module name 'a' (first at /cfg/test.conf:1)");
  EXPECT_NE(errorOf("[thread t]\n[thread t]\n").find("test.conf:2: duplicate thread name 't'"), std::string::npos);
}

TEST(BrokerConfig, MalformedValues) {
  EXPECT_NE(
      errorOf("[thread t]\nperiod_ms = fast\n").find("test.conf:2: key 'period_ms' in [thread t]: expected a number"),
      std::string::npos);
  EXPECT_NE(errorOf("[thread t]\nperiod_ms = 0\n").find("key 'period_ms'"), std::string::npos);
  EXPECT_NE(errorOf("[thread t]\nperiod_ms = 1e9\n").find("expected a number in [1, 10000], got '1e9'"),
            std::string::npos);
  EXPECT_NE(errorOf("[thread t]\npriority = 100\n")
                .find("test.conf:2: key 'priority' in [thread t]: expected an integer in [1, 99], got '100'"),
            std::string::npos);
  EXPECT_NE(errorOf("[thread t]\nrealtime = maybe\n")
                .find("key 'realtime' in [thread t]: expected true or false, got 'maybe'"),
            std::string::npos);
  EXPECT_NE(errorOf("[module a]\nrequired = 2\n").find("test.conf:2: key 'required'"), std::string::npos);
  EXPECT_NE(errorOf("[broker]\ninstance = a b\n").find("test.conf:2: key 'instance'"), std::string::npos);
  EXPECT_NE(
      errorOf("[thread t]\nperiod_ms = 10\nevent = E\n").find("test.conf:3: thread 't' has both period_ms and event"),
      std::string::npos);
  EXPECT_NE(errorOf("[broker]\nmotion_miss_limit = -1\n").find("key 'motion_miss_limit'"), std::string::npos);
}

TEST(BrokerConfig, WholeFileChecks) {
  EXPECT_EQ(errorOf("[module a]\nthread = main\n"), "/cfg/test.conf:1: module 'a' has no 'library' key");
  EXPECT_NE(errorOf("[module a]\nlibrary = x\nthread = vision\n")
                .find("test.conf:1: module 'a' uses unknown thread 'vision'"),
            std::string::npos);
}

TEST(BrokerConfig, MissingFile) {
  try {
    naokit::loadConfig("/nonexistent/broker.conf");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/broker.conf: cannot open"), std::string::npos);
  }
}

TEST(BrokerConfig, ParameterGettersNameModuleAndLine) {
  Config c = parseConfig("[module m]\nlibrary = x\nparam.n = 12x\nparam.b = yes\nparam.f = 1e3\n", "p.conf");
  const naokit::Parameters& p = c.modules[0].params;
  EXPECT_TRUE(p.getBool("b"));
  EXPECT_DOUBLE_EQ(p.getDouble("f"), 1000.0);
  EXPECT_EQ(p.getInt("absent", 7), 7);
  try {
    p.getInt("n");
    FAIL() << "no error";
  } catch (const naokit::ModuleError& e) {
    EXPECT_STREQ(e.what(), "p.conf:3: module m: parameter 'param.n' must be an integer, got '12x'");
  }
  try {
    p.getString("missing");
    FAIL() << "no error";
  } catch (const naokit::ModuleError& e) {
    EXPECT_STREQ(e.what(), "module m: missing parameter 'param.missing'");
  }
  EXPECT_THROW(p.getBool("n"), naokit::ModuleError);
}
