// A configurable module for the broker tests. Parameters (all optional):
//   log = FILE          append "NAME PHASE" for configure/init/start/stop/exit
//   reads = k1,k2       declared reads;  writes = k1,k2   declared writes (the first is the counter)
//   depends = m1,m2     declared dependencies
//   fail_in = PHASE     configure | init | start | cycle | pre: throw "boom from NAME in PHASE"
//   fail_at_cycle = N   with fail_in = cycle: throw in the Nth cycle (default 1)
//   fail_with = local   throw an exception class defined in this library instead of std::runtime_error
//   stall_ms = MS       sleep that long in cycle number stall_at_cycle (default 1; 0 = every cycle)
//   subscribe = EVENT   subscribe onEvent to EVENT in init; subscribe_bad = EVENT: onBadEvent (throws)
//   trace = true        record pre/cycle/post of every cycle in a trace shared by all instances
#include <chrono>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "naokit/memory/memory.h"
#include "naokit/module.h"

namespace {
// Its vtable and type information live in this library only: the broker must not unload the
// library while such an exception is still alive.
class LocalError : public std::runtime_error {
 public:
  explicit LocalError(const std::string& m) : std::runtime_error(m) {}
  ~LocalError() override;
};
LocalError::~LocalError() = default;
}  // namespace

namespace {

std::mutex gTraceMutex;
std::string gTrace;

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

class TestModule : public naokit::Module {
 public:
  void configure() override {
    log_ = params().getString("log", "");
    failIn_ = params().getString("fail_in", "");
    failLocal_ = params().getString("fail_with", "") == "local";
    failAt_ = params().getInt("fail_at_cycle", 1);
    stallMs_ = params().getInt("stall_ms", 0);
    stallAt_ = params().getInt("stall_at_cycle", 1);
    trace_ = params().getBool("trace", false);
    for (const auto& k : split(params().getString("reads", ""))) reads(k);
    writeKeys_ = split(params().getString("writes", ""));
    for (const auto& k : writeKeys_) writes(k);
    for (const auto& d : split(params().getString("depends", ""))) dependsOn(d);
    record("configure");
    maybeFail("configure");

    using naokit::Value;
    using naokit::ValueType;
    bindMethod("add", "a + b", [](const Value::List& a) { return Value(a[0].asInt() + a[1].asInt()); })
        .param("a", ValueType::Int, "first")
        .param("b", ValueType::Int, "second")
        .returns(ValueType::Int, "the sum");
    bindMethod("scale", "v * f", [](const Value::List& a) { return Value(a[0].asFloat() * a[1].asFloat()); })
        .param("v", ValueType::Float, "value")
        .param("f", ValueType::Float, "factor")
        .returns(ValueType::Float, "the product");
    bindMethod("echo", "returns its argument", [](const Value::List& a) { return a[0]; })
        .param("x", ValueType::None, "anything")
        .returns(ValueType::None, "x");
    bindMethod("fail", "always throws",
               [this](const Value::List&) -> Value { throw std::runtime_error("fail called on " + name()); });
    bindMethod("sleep", "sleeps ms milliseconds", [](const Value::List& a) {
      std::this_thread::sleep_for(std::chrono::milliseconds(a[0].asInt()));
      return Value();
    }).param("ms", ValueType::Int, "milliseconds");
    bindMethod("onCycleThread", "true when called on the thread that runs cycle()", [this](const Value::List&) {
      return Value(cycles_ > 0 && std::this_thread::get_id() == cycleThread_);
    }).returns(ValueType::Bool, "same thread");
    bindMethod("cycles", "cycles so far", [this](const Value::List&) {
      return Value(cycles_);
    }).returns(ValueType::Int, "count");
    bindMethod("onEvent", "event callback",
               [this](const Value::List& a) {
                 ++events_;
                 lastEvent_ = a[0].asString() + "=" + a[1].toString();
                 return Value();
               })
        .param("event", ValueType::String, "name")
        .param("value", ValueType::None, "value");
    bindMethod("onBadEvent", "event callback that throws",
               [](const Value::List&) -> Value { throw std::runtime_error("bad callback"); })
        .param("event", ValueType::String, "name")
        .param("value", ValueType::None, "value");
    bindMethod("events", "events received", [this](const Value::List&) { return Value(events_); });
    bindMethod("lastEvent", "the last event", [this](const Value::List&) { return Value(lastEvent_); });
    bindMethod("trace", "the shared trace (cleared)", [](const Value::List&) {
      std::lock_guard<std::mutex> l(gTraceMutex);
      std::string t = gTrace;
      gTrace.clear();
      return Value(t);
    });
  }

  void init() override {
    record("init");
    maybeFail("init");
    if (!writeKeys_.empty()) out_ = memory().writer<std::int32_t>(writeKeys_[0], name());
    std::string ev = params().getString("subscribe", "");
    if (!ev.empty()) {
      memory().declareEvent(ev);
      memory().subscribeToEvent(ev, name(), "onEvent");
    }
    ev = params().getString("subscribe_bad", "");
    if (!ev.empty()) {
      memory().declareEvent(ev);
      memory().subscribeToEvent(ev, name(), "onBadEvent");
    }
  }
  void start() override {
    record("start");
    maybeFail("start");
  }
  void stop() override { record("stop"); }
  void exit() override { record("exit"); }
  void atPreProcess() override {
    if (trace_) addTrace(name() + ".pre");
    maybeFail("pre");
  }
  void atPostProcess() override {
    if (trace_) addTrace(name() + ".post");
  }
  void cycle() override {
    ++cycles_;
    cycleThread_ = std::this_thread::get_id();
    if (trace_) addTrace(name() + ".cycle");
    if (failIn_ == "cycle" && cycles_ == failAt_) throw std::runtime_error("boom from " + name() + " in cycle");
    if (stallMs_ > 0 && (stallAt_ == 0 || cycles_ == stallAt_))
      std::this_thread::sleep_for(std::chrono::milliseconds(stallMs_));
    if (out_) out_.write(cycles_);
  }

 private:
  void record(const char* phase) {
    if (log_.empty()) return;
    std::ofstream f(log_, std::ios::app);
    f << name() << " " << phase << "\n";
  }
  void maybeFail(const char* phase) {
    if (failIn_ != phase) return;
    if (failLocal_) throw LocalError("boom from " + name() + " in " + phase);
    throw std::runtime_error("boom from " + name() + " in " + phase);
  }
  static void addTrace(const std::string& s) {
    std::lock_guard<std::mutex> l(gTraceMutex);
    gTrace += s + " ";
  }
  std::string log_, failIn_;
  bool failLocal_ = false;
  int failAt_ = 1, stallMs_ = 0, stallAt_ = 1;
  bool trace_ = false;
  std::vector<std::string> writeKeys_;
  naokit::Writer<std::int32_t> out_;
  std::int32_t cycles_ = 0, events_ = 0;
  std::string lastEvent_;
  std::thread::id cycleThread_;
};

}  // namespace

extern "C" NAOKIT_MODULE_EXPORT const naokit::ModuleDescriptor* naokit_module_entry() {
  return naokit::describeModule<TestModule>("TestModule");
}
