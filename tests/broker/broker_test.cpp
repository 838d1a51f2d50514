#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <string>

#include "broker_test_util.h"
#include "naokit/broker/broker.h"
#include "naokit/broker/order.h"
#include "naokit/memory/memory.h"

using namespace brokertest;
using naokit::Broker;
using naokit::BrokerError;
using naokit::CallError;
using naokit::Value;

namespace {

std::string callError(Broker& b, const std::string& m, const std::string& f, const Value::List& args) {
  try {
    b.call(m, f, args);
  } catch (const CallError& e) {
    return e.what();
  }
  return "";
}

std::string loadError(const std::string& body) {
  Broker b(config(body, uniqueInstance("load")), quiet());
  try {
    b.load();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

// The key's sequence number (0: absent or never written).
std::uint64_t seq(Broker& b, const std::string& key) {
  auto i = b.memory().info(key);
  return i ? i->sequence : 0;
}

}  // namespace

TEST(BrokerLoader, MissingLibrary) {
  std::string e = loadError("[module cam]\nlibrary = /nonexistent/libcam.so\n");
  EXPECT_NE(e.find("module cam (test.conf:4): cannot load library '/nonexistent/libcam.so'"), std::string::npos) << e;
}

TEST(BrokerLoader, MissingBareNameListsSearchedFolders) {
  Broker::Options o = quiet();
  o.modulePath = {"/nonexistent/modules"};
  Broker b(config("[module cam]\nlibrary = nosuchmodule\n", uniqueInstance("bare")), o);
  try {
    b.load();
    FAIL() << "no error";
  } catch (const BrokerError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot load library 'nosuchmodule'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("searched /nonexistent/modules"), std::string::npos) << e.what();
  }
}

TEST(BrokerLoader, MissingEntryPoint) {
  std::string e = loadError("[module x]\nlibrary = " BROKER_NO_ENTRY_MODULE "\n");
  EXPECT_NE(
      e.find("module x (test.conf:4): library '" BROKER_NO_ENTRY_MODULE "' has no entry point 'naokit_module_entry'"),
      std::string::npos)
      << e;
}

TEST(BrokerLoader, AbiMismatch) {
  std::string e = loadError("[module x]\nlibrary = " BROKER_BAD_ABI_MODULE "\n");
  EXPECT_NE(e.find("was built for module ABI 999"), std::string::npos) << e;
  EXPECT_NE(e.find("this broker has ABI " + std::to_string(naokit::kModuleAbiVersion)), std::string::npos) << e;
}

TEST(BrokerLoader, OptionalModuleThatFailsToLoadIsLeftOut) {
  std::vector<std::string> reports;
  Broker b(
      config("[module gone]\nlibrary = /nonexistent/x.so\noptional = true\n" + module("a", ""), uniqueInstance("opt")),
      quiet());
  b.load();
  b.start();
  EXPECT_EQ(b.listModules(), (std::vector<std::string>{"a"}));
  EXPECT_TRUE(anyContains(b.reports(), "module gone", "optional module: left out"));
  EXPECT_EQ(b.call("a", "add", {2, 3}).asInt(), 5);
}

TEST(BrokerLoader, BadParameterInConfigureNamesModuleAndLine) {
  std::string e = loadError(module("a", "param.stall_ms = soon"));
  EXPECT_NE(
      e.find("configure failed: test.conf:6: module a: parameter 'param.stall_ms' must be an integer, got 'soon'"),
      std::string::npos)
      << e;
}

TEST(BrokerLoader, SameLibraryTwiceAndTheExampleModule) {
  Broker b(config(module("one", "") + module("two", "") +
                      "[module hello]\nlibrary = " BROKER_HELLO_MODULE "\nthread = motion\nparam.greeting = Hi\n",
                  uniqueInstance("twice")),
           quiet());
  b.load();
  b.start();
  EXPECT_EQ(b.call("one", "add", {1, 1}).asInt(), 2);
  EXPECT_EQ(b.call("two", "add", {2, 2}).asInt(), 4);
  EXPECT_EQ(b.call("hello", "greet", {"Nao"}).asString(), "Hi, Nao");
  ASSERT_TRUE(eventually([&] { return b.call("hello", "getCounter", {}).asInt() >= 3; }));
  EXPECT_GE(b.memory().getData("Hello/hello/Counter").asInt(), 1);
}

TEST(BrokerLoader, CycleInOneThreadIsRefusedAtLoad) {
  std::string e = loadError(module("a", "thread = motion\nreads = y\nwrites = x") +
                            module("b", "thread = motion\nreads = x\nwrites = y"));
  EXPECT_EQ(e, "thread motion: dependency cycle: a writes 'x' read by b; b writes 'y' read by a");
}

TEST(BrokerLoader, CycleAcrossThreadsIsAllowed) {
  Broker b(config(module("a", "thread = motion\nreads = y\nwrites = x") + module("b", "reads = x\nwrites = y"),
                  uniqueInstance("xthread")),
           quiet());
  b.load();
  b.start();
  EXPECT_EQ(b.listModules().size(), 2u);
}

TEST(BrokerLoader, TwoWritersRefused) {
  std::string e = loadError(module("a", "writes = x") + module("b", "thread = motion\nwrites = x"));
  EXPECT_EQ(e, "broker: key 'x' has two writers, a and b (one writer per key)");
}

TEST(BrokerLifecycle, DependencyOrderAndReverseStop) {
  std::string log = tempFile("lifecycle");
  std::string l = "param.log = " + log + "\n";
  {
    // Declared c, b, a; data flows a -> b -> c (b and c on another thread than a).
    Broker b(config(module("c", l + "reads = y") + module("b", l + "thread = motion\nreads = x\nwrites = y") +
                        module("a", l + "thread = motion\nwrites = x"),
                    uniqueInstance("life")),
             quiet());
    b.load();
    EXPECT_EQ(b.threadOrder("motion"), (std::vector<std::string>{"a", "b"}));
    b.start();
    EXPECT_EQ(b.listModules(), (std::vector<std::string>{"a", "b", "c"}));
    b.shutdown();
  }
  std::vector<std::string> want = {"c configure", "b configure", "a configure", "a init",  "b init",
                                   "c init",      "a start",     "b start",     "c start", "c stop",
                                   "b stop",      "a stop",      "c exit",      "b exit",  "a exit"};
  EXPECT_EQ(readLines(log), want);
  std::remove(log.c_str());
}

TEST(BrokerLifecycle, PreCyclePostHooksOnTheMotionThread) {
  Broker b(config(module("q", "thread = motion\nreads = k\ntrace = true") +
                      module("p", "thread = motion\nwrites = k\ntrace = true"),
                  uniqueInstance("hooks")),
           quiet());
  b.load();
  b.start();
  b.call("p", "trace", {});  // clear
  std::string t;
  ASSERT_TRUE(eventually([&] {
    t += b.call("p", "trace", {}).asString();
    return t.find("p.pre q.pre p.cycle q.cycle p.post q.post") != std::string::npos;
  })) << t;
}

TEST(BrokerCalls, SyncCallsAndIntrospection) {
  Broker b(config(module("a", "thread = motion"), uniqueInstance("calls")), quiet());
  b.load();
  EXPECT_EQ(b.call("a", "add", {20, 22}).asInt(), 42);  // before start: inline on the caller
  b.start();
  EXPECT_EQ(b.call("a", "add", {2, 3}).asInt(), 5);
  EXPECT_NEAR(b.call("a", "scale", {2, 1.5f}).asFloat(), 3.0f, 1e-6);  // an int passes for a float
  EXPECT_EQ(b.call("a", "echo", {Value(std::vector<float>{1, 2})}), Value(std::vector<float>{1, 2}));
  ASSERT_TRUE(eventually([&] { return b.call("a", "cycles", {}).asInt() > 0; }));
  EXPECT_TRUE(b.call("a", "onCycleThread", {}).asBool());  // methods run on the module's thread
  std::vector<naokit::MethodInfo> ms = b.listMethods("a");
  ASSERT_FALSE(ms.empty());
  EXPECT_EQ(ms[0].signature(), "add(a: int, b: int) -> int");
  std::string h = b.methodHelp("a", "add");
  EXPECT_NE(h.find("a.add(a: int, b: int) -> int"), std::string::npos) << h;
  EXPECT_NE(h.find("returns: the sum"), std::string::npos) << h;
  naokit::Proxy p(b, "a");
  EXPECT_EQ(p.call("add", {1, 2}).asInt(), 3);
}

TEST(BrokerCalls, ErrorsNameModuleAndMethod) {
  Broker b(config(module("a", "thread = motion"), uniqueInstance("errs")), quiet());
  b.load();
  b.start();
  EXPECT_EQ(callError(b, "a", "add", {1}), "a.add: expects 2 argument(s) (a: int, b: int), got 1");
  EXPECT_EQ(callError(b, "a", "add", {1, "two"}), "a.add: argument 2 'b' must be int, got string \"two\"");
  std::string e = callError(b, "a", "nope", {});
  EXPECT_NE(e.find("a.nope: module 'a' has no method 'nope' (methods: add, scale"), std::string::npos) << e;
  EXPECT_NE(callError(b, "zz", "add", {}).find("zz.add: unknown module 'zz'"), std::string::npos);
  EXPECT_EQ(callError(b, "a", "fail", {}), "a.fail failed: fail called on a");
  EXPECT_THROW(b.listMethods("zz"), CallError);
  EXPECT_THROW(b.methodHelp("a", "zz"), CallError);
  EXPECT_EQ(b.call("a", "add", {1, 1}).asInt(), 2);  // the broker runs on
}

TEST(BrokerCalls, PostedCalls) {
  Broker b(config(module("a", "thread = motion") + module("s", ""), uniqueInstance("post")), quiet());
  b.load();
  b.start();
  naokit::CallId slow = b.post("s", "sleep", {100});
  naokit::CallId sum = b.post("a", "add", {4, 5});
  naokit::CallId bad = b.post("a", "fail", {});
  EXPECT_NE(slow, sum);
  EXPECT_EQ(b.wait(sum).asInt(), 9);
  EXPECT_TRUE(b.wait(slow, 10).isNone());
  try {
    b.wait(bad);
    FAIL() << "no error";
  } catch (const CallError& e) {
    EXPECT_STREQ(e.what(), "a.fail failed: fail called on a");
  }
  EXPECT_THROW(b.wait(sum), CallError);              // already waited for
  EXPECT_THROW(b.post("a", "add", {1}), CallError);  // argument errors are immediate
  naokit::CallId longer = b.post("s", "sleep", {400});
  EXPECT_THROW(b.wait(longer, 0.01), CallError);  // not finished yet: the id stays valid
  EXPECT_TRUE(b.wait(longer, 10).isNone());
}

TEST(BrokerCalls, TextArguments) {
  Broker b(config(module("a", ""), uniqueInstance("text")), quiet());
  b.load();
  b.start();
  EXPECT_EQ(b.callText("a", "add", {"2", "40"}).asInt(), 42);
  EXPECT_NEAR(b.callText("a", "scale", {"0.5", "4"}).asFloat(), 2.0f, 1e-6);
  EXPECT_EQ(b.callText("a", "echo", {"hello"}).asString(), "hello");
  EXPECT_EQ(b.callText("a", "echo", {"7"}).asInt(), 7);
  try {
    b.callText("a", "add", {"2", "x"});
    FAIL() << "no error";
  } catch (const CallError& e) {
    EXPECT_STREQ(e.what(), "a.add: argument 2 'b' must be an integer, got 'x'");
  }
  EXPECT_THROW(b.callText("a", "add", {"2"}), CallError);
}

TEST(BrokerFailures, OptionalModuleThrowingFromInitIsUnloaded) {
  Broker b(config(module("bad", "optional = true\nfail_in = init") + module("good", "thread = motion"),
                  uniqueInstance("optinit")),
           quiet());
  b.load();
  b.start();
  EXPECT_EQ(b.listModules(), (std::vector<std::string>{"good"}));
  EXPECT_TRUE(anyContains(b.reports(), "module bad (" BROKER_TEST_MODULE "): init failed: boom from bad in init",
                          "optional module: unloaded"));
  EXPECT_NE(callError(b, "bad", "add", {1, 2}).find("bad.add: module 'bad' is not running"), std::string::npos);
  ASSERT_TRUE(eventually([&] { return b.call("good", "cycles", {}).asInt() > 2; }));
}

// The exception's class is defined in the module's library, which the broker unloads on the failure.
TEST(BrokerFailures, AnExceptionClassOfTheModulesOwnLibraryDoesNotOutliveIt) {
  {
    Broker b(
        config(module("bad", "optional = true\nfail_in = init\nfail_with = local") + module("good", "thread = motion"),
               uniqueInstance("localopt")),
        quiet());
    b.load();
    b.start();
    EXPECT_EQ(b.listModules(), (std::vector<std::string>{"good"}));
    EXPECT_TRUE(anyContains(b.reports(), "init failed: boom from bad in init", "optional module: unloaded"));
  }
  Broker b(config(module("bad", "fail_in = init\nfail_with = local"), uniqueInstance("localreq")), quiet());
  b.load();
  try {
    b.start();
    FAIL() << "no error";
  } catch (const BrokerError& e) {
    EXPECT_NE(std::string(e.what()).find("init failed: boom from bad in init"), std::string::npos) << e.what();
  }
}

TEST(BrokerFailures, RequiredModuleThrowingFromStartStopsCleanly) {
  std::string log = tempFile("reqstart");
  std::string l = "param.log = " + log + "\n";
  Broker b(config(module("first", l + "writes = x") + module("bad", l + "reads = x\nfail_in = start"),
                  uniqueInstance("reqstart")),
           quiet());
  b.load();
  try {
    b.start();
    FAIL() << "no error";
  } catch (const BrokerError& e) {
    EXPECT_NE(std::string(e.what()).find("module bad (" BROKER_TEST_MODULE "): start failed: boom from bad in start"),
              std::string::npos)
        << e.what();
  }
  std::vector<std::string> want = {"first configure", "bad configure", "first init", "bad init",  "first start",
                                   "bad start",       "bad exit",      "first stop", "first exit"};
  EXPECT_EQ(readLines(log), want);
  std::remove(log.c_str());
}

TEST(BrokerFailures, OptionalModuleThrowingFromCycleIsUnloadedAndTheBrokerRunsOn) {
  std::string log = tempFile("optcycle");
  Broker b(
      config(module("bad", "thread = motion\noptional = true\nfail_in = cycle\nfail_at_cycle = 3\nparam.log = " + log) +
                 module("good", "thread = motion"),
             uniqueInstance("optcycle")),
      quiet());
  b.load();
  b.start();
  ASSERT_TRUE(eventually([&] { return b.listModules().size() == 1; }));
  EXPECT_EQ(b.listModules(), (std::vector<std::string>{"good"}));
  EXPECT_TRUE(anyContains(b.reports(), "module bad (", "cycle failed: boom from bad in cycle"));
  int before = b.call("good", "cycles", {}).asInt();
  ASSERT_TRUE(eventually([&] { return b.call("good", "cycles", {}).asInt() > before + 2; }));
  EXPECT_FALSE(b.waitForStop(0));
  ASSERT_TRUE(eventually([&] {
    return b.memory().getDataList(naokit::brokerkeys::kModuleFailedEvent).size() == 1 &&
           b.memory().getData(naokit::brokerkeys::kModuleFailedEvent).asString().find("bad: cycle") == 0;
  }));
  b.shutdown();
  std::vector<std::string> lines = readLines(log);
  ASSERT_GE(lines.size(), 2u);
  EXPECT_EQ(lines[lines.size() - 2], "bad stop");  // stopped and exited once, when unloaded
  EXPECT_EQ(lines.back(), "bad exit");
  std::remove(log.c_str());
}

TEST(BrokerFailures, RequiredModuleThrowingFromCycleStopsTheBroker) {
  Broker b(config(module("bad", "thread = motion\nfail_in = cycle\nfail_at_cycle = 2"), uniqueInstance("reqcycle")),
           quiet());
  b.load();
  b.start();
  ASSERT_TRUE(b.waitForStop(10));
  EXPECT_EQ(b.exitCode(), 1);
  EXPECT_NE(b.stopReason().find("required module bad failed in cycle: boom from bad in cycle"), std::string::npos)
      << b.stopReason();
  b.shutdown();
}

TEST(BrokerFailures, ThrowingEventCallbackIsReportedNotFatal) {
  Broker b(config(module("a", "param.subscribe = Test/Ping\nparam.subscribe_bad = Test/Bad"), uniqueInstance("cb")),
           quiet());
  b.load();
  b.start();
  b.memory().raiseEvent("Test/Bad", Value(1));
  ASSERT_TRUE(eventually([&] {
    return anyContains(b.reports(), "event 'Test/Bad' callback a.onBadEvent failed: a.onBadEvent failed: bad callback");
  }));
  b.memory().raiseEvent("Test/Ping", Value(5));
  ASSERT_TRUE(eventually([&] { return b.call("a", "events", {}).asInt() == 1; }));
  EXPECT_EQ(b.call("a", "lastEvent", {}).asString(), "Test/Ping=5");
}

TEST(BrokerThreads, EventDrivenThreadRunsOnEvents) {
  Broker b(config("[thread vision]\nevent = Test/NewFrame\n" + module("v", "thread = vision\nwrites = Test/Count"),
                  uniqueInstance("event")),
           quiet());
  b.load();
  b.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(b.call("v", "cycles", {}).asInt(), 0);  // nothing happens without the event
  b.memory().raiseEvent("Test/NewFrame", Value(1));
  ASSERT_TRUE(eventually([&] { return b.call("v", "cycles", {}).asInt() == 1; }));
  b.memory().raiseEvent("Test/NewFrame", Value(2));
  ASSERT_TRUE(eventually([&] { return b.call("v", "cycles", {}).asInt() == 2; }));
  EXPECT_EQ(b.memory().getData("Test/Count").asInt(), 2);
}

TEST(BrokerThreads, TimingIsPublished) {
  Broker b(config(module("a", "thread = motion") + "[thread ev]\nevent = Test/Tick\n" + module("e", "thread = ev"),
                  uniqueInstance("timing")),
           quiet());
  b.load();
  b.start();
  b.memory().raiseEvent("Test/Tick", Value(1));
  naokit::Memory& m = b.memory();
  ASSERT_TRUE(
      eventually([&] { return m.info("Broker/Tasks/a/Cycles") && m.getData("Broker/Tasks/a/Cycles").asInt() > 3; }));
  for (const char* k : {"Broker/Tasks/a/MeanUs", "Broker/Tasks/a/P99Us", "Broker/Tasks/a/MaxUs",
                        "Broker/Threads/motion/WakeLatencyP99Us", "Broker/Threads/motion/CycleMaxUs"}) {
    ASSERT_TRUE(m.info(k)) << k;
    EXPECT_GE(m.getData(k).asFloat(), 0.0f) << k;
  }
  EXPECT_LE(m.getData("Broker/Tasks/a/MeanUs").asFloat(), m.getData("Broker/Tasks/a/MaxUs").asFloat());
  EXPECT_GE(m.getData("Broker/Tasks/a/DeadlineMisses").asInt(), 0);
  EXPECT_EQ(m.getData("Broker/Threads/motion/PeriodUs").asInt(), 20000);
  ASSERT_TRUE(eventually([&] { return m.info("Broker/Tasks/e/Cycles").has_value(); }));
}

TEST(BrokerWatchdog, StalledTaskRaisesAnEventAndMotionKeepsItsPeriod) {
  Broker b(config("[thread slow]\nperiod_ms = 20\nstall_limit_ms = 50\n" +
                      module("staller", "thread = slow\nstall_ms = 600\nstall_at_cycle = 2") +
                      module("ticker", "thread = motion"),
                  uniqueInstance("stall")),
           quiet());
  b.load();
  b.start();
  ASSERT_TRUE(eventually([&] { return seq(b, naokit::brokerkeys::kStallEvent) > 0; }));
  // While the slow thread sleeps inside its module, the motion thread keeps cycling.
  int before = b.call("ticker", "cycles", {}).asInt();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  int after = b.call("ticker", "cycles", {}).asInt();
  EXPECT_GE(after - before, 3);  // 10 expected at 20 ms; loose on noisy machines
  std::string msg = b.memory().getData(naokit::brokerkeys::kStallEvent).asString();
  EXPECT_NE(msg.find("thread slow: module staller busy for"), std::string::npos) << msg;
  EXPECT_NE(msg.find("stall limit 50 ms"), std::string::npos) << msg;
  EXPECT_TRUE(anyContains(b.reports(), "watchdog: thread slow: module staller"));
}

TEST(BrokerWatchdog, MotionMissingDeadlinesCallsTheSafePoseHandler) {
  Broker b(config(module("stuck", "thread = motion\nstall_ms = 300\nstall_at_cycle = 3"), uniqueInstance("safe")),
           quiet());
  std::atomic<int> calls{0};
  std::string reason;
  std::mutex m;
  b.setSafePoseHandler([&](const std::string& r) {
    std::lock_guard<std::mutex> l(m);
    reason = r;
    ++calls;
  });
  b.load();
  b.start();
  ASSERT_TRUE(eventually([&] { return calls.load() > 0; }));
  {
    std::lock_guard<std::mutex> l(m);
    EXPECT_NE(reason.find("motion thread motion missed"), std::string::npos) << reason;
    EXPECT_NE(reason.find("running stuck"), std::string::npos) << reason;
  }
  EXPECT_GT(seq(b, naokit::brokerkeys::kMotionMissEvent), 0u);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(calls.load(), 1);  // once per episode
}

TEST(BrokerWatchdog, NoSafePoseWhileMotionKeepsUp) {
  Broker b(config(module("fine", "thread = motion"), uniqueInstance("fine")), quiet());
  std::atomic<int> calls{0};
  b.setSafePoseHandler([&](const std::string&) { ++calls; });
  b.load();
  b.start();
  ASSERT_TRUE(eventually([&] { return b.call("fine", "cycles", {}).asInt() > 10; }));
  EXPECT_EQ(calls.load(), 0);
}

TEST(BrokerThreads, RealtimeRequestWithoutPermissionWarnsAndRuns) {
  Broker b(config("[thread motion]\nperiod_ms = 10\nrealtime = true\npriority = 5\n" + module("a", "thread = motion"),
                  uniqueInstance("rt")),
           quiet());
  b.load();
  b.start();
  ASSERT_TRUE(eventually([&] { return b.call("a", "cycles", {}).asInt() > 3; }));
  for (const auto& r : b.reports()) {
    if (r.find("SCHED_FIFO") != std::string::npos) {
      EXPECT_NE(r.find("warning: thread motion: SCHED_FIFO priority 5 refused"), std::string::npos) << r;
    }
  }
}

TEST(BrokerProcess, SigtermStopsInReverseOrder) {
  std::string log = tempFile("sigterm");
  std::string inst = uniqueInstance("sig");
  std::string l = "param.log = " + log + "\n";
  naokit::Config c = config(module("a", l + "thread = motion\nwrites = x") + module("b", l + "reads = x"), inst);
  pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    Broker::Options o = quiet();
    int rc = naokit::runBrokerProcess(c, o, 0);
    ::_exit(rc);
  }
  ASSERT_TRUE(eventually([&] { return readLines(log).size() >= 6; }));  // both started
  ::kill(pid, SIGTERM);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << status;
  EXPECT_EQ(WEXITSTATUS(status), 0);
  std::vector<std::string> want = {"a configure", "b configure", "a init", "b init", "a start",
                                   "b start",     "b stop",      "a stop", "b exit", "a exit"};
  EXPECT_EQ(readLines(log), want);
  EXPECT_FALSE(naokit::Memory::running(inst));  // the segment went with the broker
  std::remove(log.c_str());
}
