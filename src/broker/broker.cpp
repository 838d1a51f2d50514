#include "naokit/broker/broker.h"

#include <dlfcn.h>
#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "control_wire.h"
#include "module_access.h"
#include "naokit/broker/control.h"
#include "naokit/broker/order.h"
#include "naokit/broker/scheduler.h"
#include "naokit/clock.h"
#include "naokit/memory/memory.h"

namespace naokit {

namespace {

struct Worker;

enum class State { Loaded, Configured, Inited, Started, Failed, Stopped };

struct Task {
  ModuleConfig cfg;
  std::string libPath;
  void* handle = nullptr;
  const ModuleDescriptor* desc = nullptr;
  Module* module = nullptr;
  Worker* worker = nullptr;
  State state = State::Loaded;
  std::atomic<bool> active{true};  // part of its thread's cycle
  TimingStats stats{1024};
  std::uint64_t misses = 0;
  std::string keyBase;  // Broker/Tasks/<name>/
  std::string label() const { return "module " + cfg.name + " (" + libPath + ")"; }
};

struct CallState {
  std::mutex m;
  std::condition_variable cv;
  bool done = false;
  bool failed = false;
  Value result;
  std::string error;
  void finish(Value v, bool fail, std::string err) {
    std::lock_guard<std::mutex> l(m);
    result = std::move(v);
    failed = fail;
    error = std::move(err);
    done = true;
    cv.notify_all();
  }
};

struct CallRequest {
  Task* task;
  std::string method;
  Value::List args;
  std::shared_ptr<CallState> st;
};

struct Worker {
  ThreadConfig cfg;
  bool isMotion = false;
  std::int64_t stallLimitUs = 0;
  std::string trigger;  // pseudo subscriber name of an event thread ("thread:<name>")
  std::vector<Task*> tasks;
  std::thread th;
  std::mutex m;
  std::condition_variable cv;
  bool wake = false;
  std::deque<CallRequest> calls;
  std::atomic<int> callsPending{0};
  std::atomic<bool> eventsPending{false};
  // Read by the watchdog thread.
  std::atomic<std::int64_t> busySince{0};  // start of the running task, 0 when idle
  std::atomic<Task*> current{nullptr};
  std::atomic<bool> inCycle{false};
  std::atomic<std::int64_t> deadline{0};  // of the cycle in progress
  std::atomic<int> consecutiveMisses{0};
  // Only the worker's own thread.
  TimingStats cycleStats{2048}, wakeStats{2048};
  std::uint64_t misses = 0;
  std::string keyBase;  // Broker/Threads/<name>/

  void notify() {
    {
      std::lock_guard<std::mutex> l(m);
      wake = true;
    }
    cv.notify_one();
  }
};

thread_local Worker* tlsWorker = nullptr;

bool typeOk(ValueType want, const Value& v) {
  return want == ValueType::None || v.type() == want || (want == ValueType::Float && v.type() == ValueType::Int);
}

std::string typeName(ValueType t) { return t == ValueType::None ? "any" : toString(t); }

bool fileExists(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::vector<std::string> splitPath(const char* s) {
  std::vector<std::string> out;
  if (!s) return out;
  std::string cur;
  for (const char* p = s;; ++p) {
    if (*p == ':' || *p == '\0') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
      if (!*p) break;
    } else {
      cur += *p;
    }
  }
  return out;
}

std::string shorten(std::string s) {
  if (s.size() > 200) s = s.substr(0, 197) + "...";
  return s;
}

}  // namespace

struct Broker::Impl {
  Broker* self = nullptr;
  Options opt;
  std::unique_ptr<Memory> memory;
  std::vector<std::unique_ptr<Task>> tasks;  // config order
  std::map<std::string, Task*> byName;
  std::vector<Task*> lifecycle;
  std::vector<std::unique_ptr<Worker>> workers;
  mutable std::mutex regMutex;  // Task::state and Task::module for callers on other threads
  std::atomic<bool> threadsRunning{false}, stopping{false};

  std::mutex stopM;
  std::condition_variable stopCv;
  bool stopRequested = false;
  int exitCode = 0;
  std::string stopReason;

  std::mutex postM;
  std::map<CallId, std::shared_ptr<CallState>> posted;
  CallId nextId = 1;

  std::mutex safeM;
  std::function<void(const std::string&)> safePose;

  std::thread watchdog;
  std::mutex wdM;
  std::condition_variable wdCv;
  std::deque<std::string> failedEvents;  // raised by the watchdog thread (one writer of the key)

  std::thread control;
  int listenFd = -1;
  int wakePipe[2] = {-1, -1};
  std::string socketPath;

  mutable std::mutex repM;
  std::vector<std::string> reports;

  bool loaded = false, started = false, shut = false;

  void report(const std::string& msg) {
    {
      std::lock_guard<std::mutex> l(repM);
      reports.push_back(msg);
    }
    if (opt.report)
      opt.report(msg);
    else
      std::fprintf(stderr, "naokit-broker: %s\n", msg.c_str());
  }

  // ---- loading ------------------------------------------------------------------------------
  std::string findLibrary(const std::string& lib, std::string* searched) const {
    if (lib.find('/') != std::string::npos) return lib;
    std::vector<std::string> dirs = opt.modulePath;
    dirs.insert(dirs.end(), self->config_.modulePath.begin(), self->config_.modulePath.end());
    for (const auto& d : splitPath(std::getenv("NAOKIT_MODULE_PATH"))) dirs.push_back(d);
    for (const auto& d : dirs) {
      for (const std::string& cand : {d + "/lib" + lib + ".so", d + "/" + lib + ".so", d + "/" + lib})
        if (fileExists(cand)) return cand;
      *searched += (searched->empty() ? "" : ", ") + d;
    }
    return lib;  // left to the dynamic loader's own search
  }

  void unloadTask(Task& t) {
    if (t.module) {
      Module* m = t.module;
      {
        std::lock_guard<std::mutex> l(regMutex);
        t.module = nullptr;
      }
      try {
        t.desc->destroy(m);
      } catch (const std::exception& e) {
        report(t.label() + ": destructor threw: " + e.what());
      }
    }
    if (t.handle) {
      ::dlclose(t.handle);
      t.handle = nullptr;
    }
  }

  // Loads, creates and configures one module; throws BrokerError.
  void loadTask(Task& t) {
    std::string searched;
    t.libPath = findLibrary(t.cfg.library, &searched);
    std::string where = t.cfg.file.empty() ? "" : " (" + t.cfg.file + ":" + std::to_string(t.cfg.line) + ")";
    ::dlerror();
    t.handle = ::dlopen(t.libPath.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!t.handle) {
      const char* e = ::dlerror();
      throw BrokerError("module " + t.cfg.name + where + ": cannot load library '" + t.cfg.library +
                        "': " + (e ? e : "unknown error") +
                        (searched.empty() ? "" : " (searched " + searched + " and the loader's path)"));
    }
    ::dlerror();
    void* sym = ::dlsym(t.handle, NAOKIT_MODULE_ENTRY_SYMBOL);
    if (!sym)
      throw BrokerError("module " + t.cfg.name + where + ": library '" + t.libPath + "' has no entry point '" +
                        NAOKIT_MODULE_ENTRY_SYMBOL + "' (export it as extern \"C\", see docs/modules.md)");
    auto entry = reinterpret_cast<naokit_module_entry_fn>(sym);
    const ModuleDescriptor* d = nullptr;
    try {
      d = entry();
    } catch (const std::exception& e) {
      throw BrokerError("module " + t.cfg.name + where + ": entry point of '" + t.libPath + "' threw: " + e.what());
    }
    if (!d) throw BrokerError("module " + t.cfg.name + where + ": entry point of '" + t.libPath + "' returned null");
    if (d->abiVersion != kModuleAbiVersion || d->descriptorSize != sizeof(ModuleDescriptor))
      throw BrokerError("module " + t.cfg.name + where + ": library '" + t.libPath + "' was built for module ABI " +
                        std::to_string(d->abiVersion) + " (descriptor " + std::to_string(d->descriptorSize) +
                        " bytes), this broker has ABI " + std::to_string(kModuleAbiVersion) + " (" +
                        std::to_string(sizeof(ModuleDescriptor)) + " bytes): rebuild it against this naokit");
    if (!d->create || !d->destroy)
      throw BrokerError("module " + t.cfg.name + where + ": descriptor of '" + t.libPath + "' lacks create/destroy");
    t.desc = d;
    try {
      t.module = d->create();
    } catch (const std::exception& e) {
      throw BrokerError(t.label() + ": constructor threw: " + e.what());
    }
    if (!t.module) throw BrokerError(t.label() + ": create() returned null");
    detail::ModuleAccess::setup(*t.module, t.cfg.name, t.cfg.thread, t.cfg.params, self);
    try {
      t.module->configure();
    } catch (const std::exception& e) {
      throw BrokerError(t.label() + ": configure failed: " + e.what());
    }
    t.state = State::Configured;
  }

  // ---- calls --------------------------------------------------------------------------------
  Task* findTask(const std::string& module, const std::string& method) const {
    auto it = byName.find(module);
    if (it == byName.end())
      throw CallError(module + "." + method + ": unknown module '" + module + "' (see `naokit call --list`)");
    return it->second;
  }

  MethodInfo lookup(const std::string& module, const std::string& method, Task** out) const {
    Task* t = findTask(module, method);
    std::lock_guard<std::mutex> l(regMutex);
    if (!t->module || t->state == State::Failed || t->state == State::Stopped)
      throw CallError(module + "." + method + ": module '" + module + "' is not running");
    const MethodInfo* info = nullptr;
    if (!detail::ModuleAccess::find(*t->module, method, &info)) {
      std::string known;
      for (const auto& m : t->module->methods()) known += (known.empty() ? "" : ", ") + m.name;
      throw CallError(module + "." + method + ": module '" + module + "' has no method '" + method +
                      "' (methods: " + (known.empty() ? "none" : known) + ")");
    }
    *out = t;
    return *info;
  }

  static void validate(const MethodInfo& info, const Value::List& args) {
    std::string id = info.module + "." + info.name;
    if (args.size() != info.params.size()) {
      std::string ps;
      for (const auto& p : info.params) ps += (ps.empty() ? "" : ", ") + p.name + ": " + typeName(p.type);
      throw CallError(id + ": expects " + std::to_string(info.params.size()) + " argument(s) (" + ps + "), got " +
                      std::to_string(args.size()));
    }
    for (std::size_t i = 0; i < args.size(); ++i)
      if (!typeOk(info.params[i].type, args[i]))
        throw CallError(id + ": argument " + std::to_string(i + 1) + " '" + info.params[i].name + "' must be " +
                        typeName(info.params[i].type) + ", got " + toString(args[i].type()) + " " +
                        shorten(args[i].toString()));
  }

  // Runs a method on the calling thread (the module's own, or before the threads run).
  void execute(Task* t, const std::string& method, const Value::List& args, CallState& st) {
    std::string id = t->cfg.name + "." + method;
    if (!t->module || t->state == State::Failed || t->state == State::Stopped) {
      st.finish(Value(), true, id + ": module '" + t->cfg.name + "' is not running");
      return;
    }
    const MethodInfo* info = nullptr;
    const MethodFn* fn = detail::ModuleAccess::find(*t->module, method, &info);
    if (!fn) {
      st.finish(Value(), true, id + ": no such method");
      return;
    }
    try {
      st.finish((*fn)(args), false, "");
    } catch (const std::exception& e) {
      st.finish(Value(), true, id + " failed: " + e.what());
    } catch (...) {
      st.finish(Value(), true, id + " failed: unknown exception");
    }
  }

  std::shared_ptr<CallState> dispatch(Task* t, const std::string& method, const Value::List& args, bool* inlineDone) {
    auto st = std::make_shared<CallState>();
    if (!threadsRunning.load() || tlsWorker == t->worker) {
      execute(t, method, args, *st);
      *inlineDone = true;
      return st;
    }
    *inlineDone = false;
    Worker* w = t->worker;
    {
      std::lock_guard<std::mutex> l(w->m);
      if (stopping.load()) {
        st->finish(Value(), true, t->cfg.name + "." + method + ": the broker is shutting down");
        return st;
      }
      w->calls.push_back(CallRequest{t, method, args, st});
      w->callsPending.fetch_add(1);
      w->wake = true;
    }
    w->cv.notify_one();
    return st;
  }

  static Value result(CallState& st) {
    if (st.failed) throw CallError(st.error);
    return st.result;
  }

  Value waitState(CallState& st, double timeoutS, const std::string& id, const std::string& thread) {
    std::unique_lock<std::mutex> l(st.m);
    bool ok = st.cv.wait_for(l, std::chrono::duration<double>(timeoutS), [&] { return st.done; });
    if (!ok)
      throw CallError(id + ": no answer within " + std::to_string(timeoutS) + " s (thread '" + thread +
                      "' is busy or stalled)");
    return result(st);
  }

  void drainCalls(Worker& w) {
    if (w.callsPending.load(std::memory_order_acquire) == 0) return;
    std::deque<CallRequest> q;
    {
      std::lock_guard<std::mutex> l(w.m);
      q.swap(w.calls);
      w.callsPending.store(0);
    }
    for (auto& r : q) {
      w.busySince.store(monotonicMicros());
      w.current.store(r.task);
      execute(r.task, r.method, r.args, *r.st);
      w.busySince.store(0);
    }
  }

  void failAll(Worker& w) {
    std::deque<CallRequest> q;
    {
      std::lock_guard<std::mutex> l(w.m);
      q.swap(w.calls);
      w.callsPending.store(0);
    }
    for (auto& r : q) r.st->finish(Value(), true, r.task->cfg.name + "." + r.method + ": the broker is shutting down");
  }

  void deliverEvents(Worker& w, bool* triggered) {
    if (!w.eventsPending.exchange(false)) return;
    if (!w.trigger.empty() && !memory->takeEvents(w.trigger).empty()) *triggered = true;
    for (Task* t : w.tasks) {
      if (!t->active.load()) continue;
      for (auto& d : memory->takeEvents(t->cfg.name)) {
        std::string id = t->cfg.name + "." + d.method;
        try {
          Task* tt = nullptr;
          MethodInfo info = lookup(t->cfg.name, d.method, &tt);
          Value::List args{Value(d.event), d.value};
          validate(info, args);
          CallState st;
          w.busySince.store(monotonicMicros());
          w.current.store(t);
          execute(t, d.method, args, st);
          w.busySince.store(0);
          result(st);
        } catch (const std::exception& e) {
          w.busySince.store(0);
          report("event '" + d.event + "' callback " + id + " failed: " + e.what() + " (not fatal)");
        }
      }
    }
  }

  // ---- failures -----------------------------------------------------------------------------
  void failTask(Task& t, const std::string& phase, const std::string& msg) {
    t.active.store(false);
    std::string text = t.label() + ": " + phase + " failed: " + msg;
    {
      std::lock_guard<std::mutex> l(wdM);
      failedEvents.push_back(shorten(t.cfg.name + ": " + phase + ": " + msg));
    }
    wdCv.notify_all();
    if (t.cfg.required) {
      report(text + " (required module: stopping the broker)");
      requestStop("required module " + t.cfg.name + " failed in " + phase + ": " + msg, 1);
      return;
    }
    report(text + " (optional module: unloaded, the broker runs on)");
    // On the module's own thread: nothing else runs it now.
    if (t.state == State::Started) safely(t, "stop", [&] { t.module->stop(); });
    if (t.state == State::Started || t.state == State::Inited) safely(t, "exit", [&] { t.module->exit(); });
    {
      std::lock_guard<std::mutex> l(regMutex);
      t.state = State::Failed;
    }
    unloadTask(t);
  }

  template <class F>
  bool safely(Task& t, const char* phase, F&& f) {
    try {
      f();
      return true;
    } catch (const std::exception& e) {
      report(t.label() + ": " + phase + " threw: " + e.what());
    } catch (...) {
      report(t.label() + ": " + phase + " threw an unknown exception");
    }
    return false;
  }

  void requestStop(const std::string& reason, int code) {
    {
      std::lock_guard<std::mutex> l(stopM);
      if (!stopRequested) {
        stopRequested = true;
        stopReason = reason;
        exitCode = code;
      } else if (code > exitCode) {
        exitCode = code;
      }
    }
    stopCv.notify_all();
  }

  // ---- threads ------------------------------------------------------------------------------
  enum class Phase { Pre, Cycle, Post };

  void runPhase(Worker& w, Phase ph, std::int64_t deadline, std::vector<double>& acc) {
    for (std::size_t i = 0; i < w.tasks.size(); ++i) {
      Task* t = w.tasks[i];
      if (!t->active.load()) continue;
      std::int64_t t0 = monotonicMicros();
      w.current.store(t);
      w.busySince.store(t0);
      const char* name = ph == Phase::Pre ? "atPreProcess" : ph == Phase::Post ? "atPostProcess" : "cycle";
      try {
        if (ph == Phase::Pre)
          t->module->atPreProcess();
        else if (ph == Phase::Post)
          t->module->atPostProcess();
        else
          t->module->cycle();
      } catch (const std::exception& e) {
        w.busySince.store(0);
        failTask(*t, name, e.what());
        continue;
      } catch (...) {
        w.busySince.store(0);
        failTask(*t, name, "unknown exception");
        continue;
      }
      std::int64_t t1 = monotonicMicros();
      w.busySince.store(0);
      acc[i] += static_cast<double>(t1 - t0);
      if (deadline > 0 && t1 > deadline && t0 <= deadline) ++t->misses;
    }
  }

  void runCycle(Worker& w, std::int64_t deadline, std::vector<double>& acc) {
    std::fill(acc.begin(), acc.end(), 0.0);
    if (w.isMotion) runPhase(w, Phase::Pre, deadline, acc);
    runPhase(w, Phase::Cycle, deadline, acc);
    if (w.isMotion) runPhase(w, Phase::Post, deadline, acc);
    for (std::size_t i = 0; i < w.tasks.size(); ++i)
      if (w.tasks[i]->active.load()) w.tasks[i]->stats.add(acc[i]);
  }

  void publish(Worker& w) {
    try {
      const std::string& b = w.keyBase;
      // Each group's Cycles key is written last, so that a reader which sees it sees the group's other keys.
      memory->insertData(b + "PeriodUs", Value(w.cfg.periodUs), "broker");
      memory->insertData(b + "CycleMeanUs", Value(w.cycleStats.mean()), "broker");
      memory->insertData(b + "CycleP99Us", Value(w.cycleStats.percentile(0.99)), "broker");
      memory->insertData(b + "CycleMaxUs", Value(w.cycleStats.max()), "broker");
      memory->insertData(b + "DeadlineMisses", Value(static_cast<int>(w.misses)), "broker");
      if (w.cfg.periodUs > 0) {
        memory->insertData(b + "WakeLatencyMeanUs", Value(w.wakeStats.mean()), "broker");
        memory->insertData(b + "WakeLatencyP99Us", Value(w.wakeStats.percentile(0.99)), "broker");
        memory->insertData(b + "WakeLatencyMaxUs", Value(w.wakeStats.max()), "broker");
      }
      memory->insertData(b + "Cycles", Value(static_cast<int>(w.cycleStats.count())), "broker");
      for (Task* t : w.tasks) {
        if (!t->active.load()) continue;
        memory->insertData(t->keyBase + "MeanUs", Value(t->stats.mean()), "broker");
        memory->insertData(t->keyBase + "P99Us", Value(t->stats.percentile(0.99)), "broker");
        memory->insertData(t->keyBase + "MaxUs", Value(t->stats.max()), "broker");
        memory->insertData(t->keyBase + "DeadlineMisses", Value(static_cast<int>(t->misses)), "broker");
        memory->insertData(t->keyBase + "Cycles", Value(static_cast<int>(t->stats.count())), "broker");
      }
    } catch (const std::exception& e) {
      report("thread " + w.cfg.name + ": publishing timing failed: " + e.what());
    }
  }

  void workerMain(Worker& w) {
    tlsWorker = &w;
    if (w.cfg.realtime) {
      std::string why;
      if (!setRealtimePriority(w.cfg.priority, &why))
        report("warning: thread " + w.cfg.name + ": " + why + "; running at normal priority");
    }
    std::vector<double> acc(w.tasks.size(), 0.0);
    std::int64_t statsEvery = static_cast<std::int64_t>(opt.statsPeriodS * 1e6);
    std::int64_t nextStats = monotonicMicros() + statsEvery;
    if (w.cfg.periodUs > 0) {
      PeriodicTimer timer(w.cfg.periodUs);
      while (!stopping.load()) {
        std::int64_t late = timer.waitNext();
        if (stopping.load()) break;
        std::int64_t deadline = timer.deadlineUs();
        w.deadline.store(deadline);
        w.inCycle.store(true);
        std::int64_t start = monotonicMicros();
        w.wakeStats.add(static_cast<double>(late));
        bool triggered = false;
        drainCalls(w);
        deliverEvents(w, &triggered);
        runCycle(w, deadline, acc);
        std::int64_t end = monotonicMicros();
        w.inCycle.store(false);
        w.cycleStats.add(static_cast<double>(end - start));
        int missed = end > deadline ? static_cast<int>(1 + (end - deadline) / w.cfg.periodUs) : 0;
        w.misses += static_cast<std::uint64_t>(missed);
        w.consecutiveMisses.store(missed ? w.consecutiveMisses.load() + missed : 0);
        if (end >= nextStats) {
          publish(w);
          nextStats = end + statsEvery;
        }
      }
    } else {
      while (true) {
        {
          std::unique_lock<std::mutex> l(w.m);
          w.cv.wait_for(l, std::chrono::microseconds(statsEvery), [&] { return w.wake || stopping.load(); });
          w.wake = false;
        }
        if (stopping.load()) break;
        bool triggered = false;
        drainCalls(w);
        deliverEvents(w, &triggered);
        std::int64_t start = monotonicMicros();
        if (triggered) {
          runCycle(w, 0, acc);
          w.cycleStats.add(static_cast<double>(monotonicMicros() - start));
        }
        if (start >= nextStats) {
          publish(w);
          nextStats = start + statsEvery;
        }
      }
    }
    failAll(w);
    tlsWorker = nullptr;
  }

  void watchdogMain() {
    Worker* motion = nullptr;
    for (auto& w : workers)
      if (w->isMotion) motion = w.get();
    std::vector<std::int64_t> reported(workers.size(), 0);
    bool episode = false;
    int limit = self->config_.motionMissLimit;
    while (true) {
      std::deque<std::string> failed;
      {
        std::unique_lock<std::mutex> l(wdM);
        wdCv.wait_for(l, std::chrono::milliseconds(5), [&] { return stopping.load() || !failedEvents.empty(); });
        failed.swap(failedEvents);
      }
      for (const auto& f : failed) raise(brokerkeys::kModuleFailedEvent, f);
      if (stopping.load()) break;
      std::int64_t now = monotonicMicros();
      for (std::size_t i = 0; i < workers.size(); ++i) {
        Worker& w = *workers[i];
        std::int64_t busy = w.busySince.load();
        if (busy != 0 && now - busy > w.stallLimitUs && reported[i] != busy) {
          reported[i] = busy;
          Task* t = w.current.load();
          std::string msg = "thread " + w.cfg.name + ": module " + (t ? t->cfg.name : "?") + " busy for " +
                            std::to_string((now - busy) / 1000) + " ms (stall limit " +
                            std::to_string(w.stallLimitUs / 1000) + " ms)";
          report("watchdog: " + msg);
          raise(brokerkeys::kStallEvent, msg);
        }
      }
      if (motion) {
        int misses = motion->consecutiveMisses.load();
        std::int64_t dl = motion->deadline.load();
        if (motion->inCycle.load() && now > dl) misses += static_cast<int>(1 + (now - dl) / motion->cfg.periodUs);
        if (misses > limit && !episode) {
          episode = true;
          Task* t = motion->current.load();
          std::string msg = "motion thread " + motion->cfg.name + " missed " + std::to_string(misses) +
                            " deadlines in a row (limit " + std::to_string(limit) + ", period " +
                            std::to_string(motion->cfg.periodUs / 1000) + " ms" +
                            (t && motion->busySince.load() ? ", running " + t->cfg.name : std::string()) + ")";
          report("watchdog: " + msg + ": safe pose");
          raise(brokerkeys::kMotionMissEvent, msg);
          std::function<void(const std::string&)> h;
          {
            std::lock_guard<std::mutex> l(safeM);
            h = safePose;
          }
          if (h) {
            try {
              h(msg);
            } catch (const std::exception& e) {
              report(std::string("watchdog: the safe-pose handler threw: ") + e.what());
            }
          } else {
            report("watchdog: no safe-pose handler registered");
          }
        } else if (misses == 0) {
          episode = false;
        }
      }
    }
  }

  void raise(const char* event, const std::string& msg) {
    try {
      memory->raiseEvent(event, Value(shorten(msg)));
    } catch (const std::exception& e) {
      report(std::string("raising ") + event + " failed: " + e.what());
    }
  }

  // ---- control socket -----------------------------------------------------------------------
  void openControl() {
    socketPath = controlSocketPath(self->instance());
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    if (socketPath.size() >= sizeof(addr.sun_path)) throw BrokerError("control socket path too long: " + socketPath);
    std::memcpy(addr.sun_path, socketPath.c_str(), socketPath.size() + 1);
    int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd < 0) throw BrokerError(std::string("control socket: ") + std::strerror(errno));
    if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0) {
      ::close(fd);
      throw BrokerError("control socket " + socketPath + " is served by another live broker");
    }
    ::close(fd);
    ::unlink(socketPath.c_str());  // stale, left by a broker that died
    fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0 || ::listen(fd, 8) != 0) {
      int e = errno;
      if (fd >= 0) ::close(fd);
      throw BrokerError("control socket " + socketPath + ": " + std::strerror(e));
    }
    listenFd = fd;
    if (::pipe2(wakePipe, O_CLOEXEC) != 0) throw BrokerError(std::string("pipe: ") + std::strerror(errno));
  }

  void closeControl() {
    if (wakePipe[1] >= 0) {
      char c = 1;
      ssize_t n = ::write(wakePipe[1], &c, 1);
      (void)n;
    }
    if (control.joinable()) control.join();
    if (listenFd >= 0) {
      ::close(listenFd);
      ::unlink(socketPath.c_str());
      listenFd = -1;
    }
    for (int& p : wakePipe)
      if (p >= 0) {
        ::close(p);
        p = -1;
      }
  }

  Value handleRequest(const std::vector<std::uint8_t>& req) {
    if (req.size() < 3 || req[0] != control::kMagic) throw ControlError("control request: not a naokit message");
    if (req[1] != control::kVersion)
      throw ControlError("control request: protocol version " + std::to_string(req[1]) + ", this broker speaks " +
                         std::to_string(control::kVersion));
    std::size_t off = 3;
    Value fields = decodeValue(req, off);
    const Value::List& f = fields.asList();
    auto str = [&](std::size_t i) -> const std::string& {
      if (i >= f.size()) throw ControlError("control request: missing field " + std::to_string(i));
      return f[i].asString();
    };
    switch (req[2]) {
      case control::ListModules: {
        Value::List out;
        for (const auto& m : self->listModules()) out.push_back(Value(m));
        return Value(std::move(out));
      }
      case control::ListMethods: {
        Value::List out;
        for (const auto& m : self->listMethods(str(0))) out.push_back(Value(m.signature()));
        return Value(std::move(out));
      }
      case control::Help:
        return Value(self->methodHelp(str(0), str(1)));
      case control::CallText: {
        if (f.size() < 3) throw ControlError("control request: missing arguments");
        std::vector<std::string> args;
        for (const auto& a : f[2].asList()) args.push_back(a.asString());
        return self->callText(str(0), str(1), args);
      }
      case control::Call:
        if (f.size() < 3) throw ControlError("control request: missing arguments");
        return self->call(str(0), str(1), f[2].asList());
    }
    throw ControlError("control request: unknown operation " + std::to_string(req[2]));
  }

  void controlMain() {
    while (true) {
      pollfd p[2] = {{listenFd, POLLIN, 0}, {wakePipe[0], POLLIN, 0}};
      if (::poll(p, 2, -1) < 0) {
        if (errno == EINTR) continue;
        break;
      }
      if (p[1].revents) break;
      if (!(p[0].revents & POLLIN)) continue;
      int c = ::accept4(listenFd, nullptr, nullptr, SOCK_CLOEXEC);
      if (c < 0) continue;
      std::int64_t deadline = monotonicMicros() + 10000000;
      try {
        std::vector<std::uint8_t> req = control::readFrame(c, deadline);
        std::vector<std::uint8_t> resp;
        try {
          Value v = handleRequest(req);
          resp.push_back(0);
          encodeValue(v, resp);
        } catch (const std::exception& e) {
          resp.assign(1, 1);
          encodeValue(Value(std::string(e.what())), resp);
        }
        control::writeFrame(c, resp, deadline + 10000000);
      } catch (const std::exception& e) {
        report(std::string("control socket: ") + e.what());
      }
      ::close(c);
    }
  }
};

// ---- Broker -----------------------------------------------------------------------------------

Broker::Broker(Config config) : Broker(std::move(config), Options{}) {}

Broker::Broker(Config config, Options options) : config_(std::move(config)), impl_(std::make_unique<Impl>()) {
  impl_->self = this;
  impl_->opt = std::move(options);
  if (!impl_->opt.instance.empty()) config_.instance = impl_->opt.instance;
}

Broker::~Broker() {
  try {
    shutdown();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "naokit-broker: shutdown: %s\n", e.what());
  }
}

const std::string& Broker::instance() const { return config_.instance; }

Memory& Broker::memory() {
  if (!impl_->memory) throw BrokerError("broker: the blackboard exists only after load()");
  return *impl_->memory;
}

void Broker::load() {
  Impl& I = *impl_;
  if (I.loaded) throw BrokerError("broker: load() called twice");
  I.loaded = true;
  Memory::Options mo;
  mo.instance = config_.instance;
  I.memory = Memory::create(mo);
  for (const char* e : {brokerkeys::kStallEvent, brokerkeys::kMotionMissEvent, brokerkeys::kModuleFailedEvent})
    I.memory->declareEvent(e);

  for (const auto& mc : config_.modules) {
    auto t = std::make_unique<Task>();
    t->cfg = mc;
    t->keyBase = std::string(brokerkeys::kTaskPrefix) + mc.name + "/";
    try {
      I.loadTask(*t);
    } catch (const std::exception& e) {
      I.unloadTask(*t);
      if (mc.required) throw BrokerError(e.what());
      I.report(std::string(e.what()) + " (optional module: left out)");
      continue;
    }
    I.byName[mc.name] = t.get();
    I.tasks.push_back(std::move(t));
  }

  // Order: within each thread strictly (cycles refused), across all modules leniently (lifecycle).
  auto declOf = [](const Task& t) {
    return TaskDecl{t.cfg.name, t.module->readKeys(), t.module->writeKeys(), t.module->dependencies()};
  };
  std::vector<TaskDecl> all;
  for (const auto& t : I.tasks) all.push_back(declOf(*t));
  for (const auto& t : I.tasks)
    for (const auto& d : t->module->dependencies())
      if (!I.byName.count(d))
        I.report("warning: module " + t->cfg.name + " depends on '" + d + "', which is not loaded");
  for (std::size_t i : orderTasksLenient(all, "broker")) I.lifecycle.push_back(I.tasks[i].get());
  for (const auto& tc : config_.threads) {
    std::vector<Task*> mine;
    std::vector<TaskDecl> decls;
    for (const auto& t : I.tasks)
      if (t->cfg.thread == tc.name) {
        mine.push_back(t.get());
        decls.push_back(declOf(*t));
      }
    if (mine.empty()) continue;
    auto w = std::make_unique<Worker>();
    w->cfg = tc;
    w->isMotion = tc.name == config_.motionThread && tc.periodUs > 0;
    w->stallLimitUs = tc.stallLimitMs > 0
                          ? std::int64_t(tc.stallLimitMs) * 1000
                          : (tc.periodUs > 0 ? std::max<std::int64_t>(10 * tc.periodUs, 100000) : 1000000);
    w->keyBase = std::string(brokerkeys::kThreadPrefix) + tc.name + "/";
    for (std::size_t i : orderTasks(decls, "thread " + tc.name)) {
      w->tasks.push_back(mine[i]);
      mine[i]->worker = w.get();
    }
    if (!tc.event.empty()) w->trigger = "thread:" + tc.name;
    I.workers.push_back(std::move(w));
  }
}

void Broker::start() {
  Impl& I = *impl_;
  if (!I.loaded) throw BrokerError("broker: start() before load()");
  if (I.started) throw BrokerError("broker: start() called twice");
  I.started = true;
  auto phase = [&](const char* name, State from, State to, void (Module::*fn)()) {
    for (Task* t : I.lifecycle) {
      if (t->state != from) continue;
      // The failure is handled after the catch block: the exception object may be of a class the
      // module's library defines, so the library must stay loaded until the exception is destroyed.
      std::optional<std::string> failure;
      try {
        if (to == State::Inited) detail::ModuleAccess::setMemory(*t->module, I.memory.get());
        (t->module->*fn)();
        std::lock_guard<std::mutex> l(I.regMutex);
        t->state = to;
      } catch (const std::exception& e) {
        failure = t->label() + ": " + name + " failed: " + e.what();
      } catch (...) {
        failure = t->label() + ": " + name + " failed: an unknown exception";
      }
      if (!failure) continue;
      const std::string& msg = *failure;
      if (t->cfg.required) {
        I.report(msg + " (required module: stopping)");
        {
          std::lock_guard<std::mutex> l(I.regMutex);
          t->state = State::Failed;
        }
        if (to == State::Started) I.safely(*t, "exit", [&] { t->module->exit(); });
        shutdown();
        throw BrokerError(msg);
      }
      I.report(msg + " (optional module: unloaded, the broker runs on)");
      if (to == State::Started) I.safely(*t, "exit", [&] { t->module->exit(); });
      {
        std::lock_guard<std::mutex> l(I.regMutex);
        t->state = State::Failed;
      }
      t->active.store(false);
      I.unloadTask(*t);
    }
  };
  phase("init", State::Configured, State::Inited, &Module::init);
  phase("start", State::Inited, State::Started, &Module::start);

  for (auto& w : I.workers) {
    Worker* wp = w.get();
    for (Task* t : w->tasks)
      if (t->module)
        I.memory->setEventNotifier(t->cfg.name, [wp] {
          wp->eventsPending.store(true);
          wp->notify();
        });
    if (!w->trigger.empty()) {
      I.memory->declareEvent(w->cfg.event);
      I.memory->setEventNotifier(w->trigger, [wp] {
        wp->eventsPending.store(true);
        wp->notify();
      });
      I.memory->subscribeToEvent(w->cfg.event, w->trigger, "cycle");
    }
  }
  if (config_.controlSocket && I.opt.controlSocket) {
    try {
      I.openControl();
    } catch (...) {
      shutdown();
      throw;
    }
  }
  I.threadsRunning.store(true);
  for (auto& w : I.workers) {
    Worker* wp = w.get();
    w->th = std::thread([&I, wp] { I.workerMain(*wp); });
  }
  I.watchdog = std::thread([&I] { I.watchdogMain(); });
  if (I.listenFd >= 0) I.control = std::thread([&I] { I.controlMain(); });
}

void Broker::shutdown() {
  Impl& I = *impl_;
  if (I.shut || !I.loaded) return;
  I.shut = true;
  I.stopping.store(true);
  for (auto& w : I.workers) w->notify();
  I.wdCv.notify_all();
  for (auto& w : I.workers)
    if (w->th.joinable()) w->th.join();
  if (I.watchdog.joinable()) I.watchdog.join();
  I.closeControl();
  I.threadsRunning.store(false);
  for (auto& w : I.workers) I.failAll(*w);
  if (I.memory)
    for (auto& w : I.workers)
      if (!w->trigger.empty()) {
        try {
          I.memory->unsubscribeToEvent(w->cfg.event, w->trigger);
        } catch (const std::exception&) {
        }
      }
  for (auto it = I.lifecycle.rbegin(); it != I.lifecycle.rend(); ++it)
    if ((*it)->state == State::Started && (*it)->module) I.safely(**it, "stop", [&] { (*it)->module->stop(); });
  for (auto it = I.lifecycle.rbegin(); it != I.lifecycle.rend(); ++it) {
    Task& t = **it;
    if ((t.state == State::Started || t.state == State::Inited) && t.module)
      I.safely(t, "exit", [&] { t.module->exit(); });
    if (t.state != State::Failed) {
      std::lock_guard<std::mutex> l(I.regMutex);
      t.state = State::Stopped;
    }
  }
  for (auto it = I.lifecycle.rbegin(); it != I.lifecycle.rend(); ++it) I.unloadTask(**it);
  for (auto it = I.tasks.rbegin(); it != I.tasks.rend(); ++it) I.unloadTask(**it);  // load() threw before ordering
  {
    std::lock_guard<std::mutex> l(I.postM);
    I.posted.clear();
  }
}

void Broker::requestStop(const std::string& reason, int exitCode) { impl_->requestStop(reason, exitCode); }

bool Broker::waitForStop(double timeoutS) {
  std::unique_lock<std::mutex> l(impl_->stopM);
  if (timeoutS < 0) {
    impl_->stopCv.wait(l, [&] { return impl_->stopRequested; });
    return true;
  }
  return impl_->stopCv.wait_for(l, std::chrono::duration<double>(timeoutS), [&] { return impl_->stopRequested; });
}

int Broker::exitCode() const {
  std::lock_guard<std::mutex> l(impl_->stopM);
  return impl_->exitCode;
}

std::string Broker::stopReason() const {
  std::lock_guard<std::mutex> l(impl_->stopM);
  return impl_->stopReason;
}

Value Broker::call(const std::string& module, const std::string& method, const Value::List& args) {
  Task* t = nullptr;
  MethodInfo info = impl_->lookup(module, method, &t);
  Impl::validate(info, args);
  bool done = false;
  auto st = impl_->dispatch(t, method, args, &done);
  return impl_->waitState(*st, config_.callTimeoutS, module + "." + method, t->cfg.thread);
}

CallId Broker::post(const std::string& module, const std::string& method, const Value::List& args) {
  Task* t = nullptr;
  MethodInfo info = impl_->lookup(module, method, &t);
  Impl::validate(info, args);
  bool done = false;
  auto st = impl_->dispatch(t, method, args, &done);
  std::lock_guard<std::mutex> l(impl_->postM);
  CallId id = impl_->nextId++;
  impl_->posted[id] = st;
  return id;
}

Value Broker::wait(CallId id, double timeoutS) {
  std::shared_ptr<CallState> st;
  {
    std::lock_guard<std::mutex> l(impl_->postM);
    auto it = impl_->posted.find(id);
    if (it == impl_->posted.end())
      throw CallError("wait: unknown call id " + std::to_string(id) + " (never posted, or already waited for)");
    st = it->second;
  }
  std::unique_lock<std::mutex> l(st->m);
  if (!st->cv.wait_for(l, std::chrono::duration<double>(timeoutS), [&] { return st->done; }))
    throw CallError("wait: call " + std::to_string(id) + " not finished within " + std::to_string(timeoutS) + " s");
  l.unlock();
  {
    std::lock_guard<std::mutex> g(impl_->postM);
    impl_->posted.erase(id);
  }
  return Impl::result(*st);
}

namespace {
Value fromText(const std::string& id, const ParamInfo& p, std::size_t i, const std::string& s) {
  auto bad = [&](const char* what) {
    return CallError(id + ": argument " + std::to_string(i + 1) + " '" + p.name + "' must be " + what + ", got '" + s +
                     "'");
  };
  auto toFloat = [&](const std::string& x, float* out) {
    errno = 0;
    char* end = nullptr;
    double d = std::strtod(x.c_str(), &end);
    if (x.empty() || *end != '\0' || errno == ERANGE) return false;
    *out = static_cast<float>(d);
    return true;
  };
  auto toInt = [&](const std::string& x, int* out) {
    errno = 0;
    char* end = nullptr;
    long v = std::strtol(x.c_str(), &end, 10);
    if (x.empty() || *end != '\0' || errno == ERANGE || v < -2147483647L - 1 || v > 2147483647L) return false;
    *out = static_cast<int>(v);
    return true;
  };
  switch (p.type) {
    case ValueType::Bool:
      if (s == "true" || s == "1") return Value(true);
      if (s == "false" || s == "0") return Value(false);
      throw bad("true or false");
    case ValueType::Int: {
      int v;
      if (!toInt(s, &v)) throw bad("an integer");
      return Value(v);
    }
    case ValueType::Float: {
      float f;
      if (!toFloat(s, &f)) throw bad("a number");
      return Value(f);
    }
    case ValueType::String:
      return Value(s);
    case ValueType::FloatVector: {
      std::string body = s;
      if (body.size() >= 2 && body.front() == '[' && body.back() == ']') body = body.substr(1, body.size() - 2);
      std::vector<float> v;
      std::stringstream ss(body);
      std::string item;
      while (std::getline(ss, item, ',')) {
        std::size_t b = item.find_first_not_of(' '), e = item.find_last_not_of(' ');
        float f;
        if (b == std::string::npos || !toFloat(item.substr(b, e - b + 1), &f)) throw bad("a float vector like 0.1,0.2");
        v.push_back(f);
      }
      return Value(std::move(v));
    }
    case ValueType::None: {
      int iv;
      float f;
      if (toInt(s, &iv)) return Value(iv);
      if (toFloat(s, &f)) return Value(f);
      if (s == "true") return Value(true);
      if (s == "false") return Value(false);
      return Value(s);
    }
    case ValueType::Binary:
    case ValueType::List:
      break;
  }
  throw bad((std::string(toString(p.type)) + " (not expressible as text: call it from code)").c_str());
}
}  // namespace

Value Broker::callText(const std::string& module, const std::string& method, const std::vector<std::string>& args) {
  Task* t = nullptr;
  MethodInfo info = impl_->lookup(module, method, &t);
  Value::List vals;
  if (args.size() == info.params.size())
    for (std::size_t i = 0; i < args.size(); ++i)
      vals.push_back(fromText(module + "." + method, info.params[i], i, args[i]));
  else
    for (const auto& a : args) vals.push_back(Value(a));  // validate() reports the count
  return call(module, method, vals);
}

std::vector<std::string> Broker::listModules() const {
  std::vector<std::string> out;
  std::lock_guard<std::mutex> l(impl_->regMutex);
  for (Task* t : impl_->lifecycle)
    if (t->module && (t->state == State::Inited || t->state == State::Started || t->state == State::Configured))
      out.push_back(t->cfg.name);
  return out;
}

std::vector<MethodInfo> Broker::listMethods(const std::string& module) const {
  Task* t = impl_->findTask(module, "*");
  std::lock_guard<std::mutex> l(impl_->regMutex);
  if (!t->module) throw CallError(module + ": module '" + module + "' is not running");
  return t->module->methods();
}

std::string Broker::methodHelp(const std::string& module, const std::string& method) const {
  Task* t = nullptr;
  return impl_->lookup(module, method, &t).help();
}

std::vector<std::string> Broker::threadOrder(const std::string& thread) const {
  std::vector<std::string> out;
  for (const auto& w : impl_->workers)
    if (w->cfg.name == thread)
      for (Task* t : w->tasks) out.push_back(t->cfg.name);
  return out;
}

void Broker::setSafePoseHandler(std::function<void(const std::string&)> handler) {
  std::lock_guard<std::mutex> l(impl_->safeM);
  impl_->safePose = std::move(handler);
}

std::vector<std::string> Broker::reports() const {
  std::lock_guard<std::mutex> l(impl_->repM);
  return impl_->reports;
}

Value Proxy::call(const std::string& method, const Value::List& args) const {
  return broker_->call(module_, method, args);
}
CallId Proxy::post(const std::string& method, const Value::List& args) const {
  return broker_->post(module_, method, args);
}
Value Proxy::wait(CallId id, double timeoutS) const { return broker_->wait(id, timeoutS); }
std::vector<MethodInfo> Proxy::methods() const { return broker_->listMethods(module_); }
std::string Proxy::help(const std::string& method) const { return broker_->methodHelp(module_, method); }

int runBrokerProcess(Config config, Broker::Options options, double runForS) {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);  // every thread started below inherits the mask
  int code = 0;
  try {
    Broker b(std::move(config), std::move(options));
    b.load();
    b.start();
    std::string mods;
    for (const auto& m : b.listModules()) mods += " " + m;
    std::fprintf(stderr, "naokit-broker: instance '%s' running, modules:%s (SIGINT or SIGTERM stops it)\n",
                 b.instance().c_str(), mods.empty() ? " none" : mods.c_str());
    std::int64_t until = runForS > 0 ? monotonicMicros() + static_cast<std::int64_t>(runForS * 1e6) : 0;
    while (true) {
      timespec ts{0, 100 * 1000 * 1000};
      siginfo_t info;
      int sig = sigtimedwait(&set, &info, &ts);
      if (sig == SIGINT || sig == SIGTERM) {
        b.requestStop(sig == SIGINT ? "SIGINT received" : "SIGTERM received", 0);
      }
      if (b.waitForStop(0)) break;
      if (until && monotonicMicros() >= until) {
        b.requestStop("run time of " + std::to_string(runForS) + " s over", 0);
        break;
      }
    }
    std::fprintf(stderr, "naokit-broker: stopping: %s\n", b.stopReason().c_str());
    code = b.exitCode();
    std::vector<std::string> running = b.listModules();
    b.shutdown();
    std::string order;
    for (auto it = running.rbegin(); it != running.rend(); ++it) order += (order.empty() ? "" : ", ") + *it;
    std::fprintf(stderr, "naokit-broker: stopped cleanly: stop and exit called in reverse order (%s)\n",
                 order.empty() ? "no modules" : order.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "naokit-broker: %s\n", e.what());
    code = 1;
  }
  return code;
}

}  // namespace naokit
