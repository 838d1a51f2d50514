// The broker: loads module libraries (dlopen), orders them from their declared data, runs their
// lifecycle, gives them threads (periodic or event-driven), routes method calls to them by name and
// guards the motion thread with a watchdog. See docs/broker.md for the design and docs/modules.md
// for the configuration.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "naokit/broker/config.h"
#include "naokit/module.h"
#include "naokit/value.h"

namespace naokit {

// Loading and lifecycle errors: names the module, its library and what failed.
class BrokerError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A failed method call: unknown module or method, wrong argument count or types, the method threw,
// the module is not running, a timeout. The message names "module.method".
class CallError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using CallId = std::uint64_t;

// Calls one module's methods by name (NAOqi's ALProxy).
class Proxy {
 public:
  Proxy(Broker& broker, std::string module) : broker_(&broker), module_(std::move(module)) {}
  const std::string& module() const { return module_; }
  Value call(const std::string& method, const Value::List& args = {}) const;
  CallId post(const std::string& method, const Value::List& args = {}) const;
  Value wait(CallId id, double timeoutS = 5.0) const;
  std::vector<MethodInfo> methods() const;
  std::string help(const std::string& method) const;

 private:
  Broker* broker_;
  std::string module_;
};

// Event names and key prefixes the broker publishes (documented in docs/broker.md).
namespace brokerkeys {
constexpr const char* kStallEvent = "Broker/Watchdog/Stall";                    // string: what stalled
constexpr const char* kMotionMissEvent = "Broker/Watchdog/MotionDeadlineMiss";  // string: the misses
constexpr const char* kModuleFailedEvent = "Broker/ModuleFailed";               // string: "module: message"
constexpr const char* kTaskPrefix = "Broker/Tasks/";                            // + module + "/MeanUs" etc.
constexpr const char* kThreadPrefix = "Broker/Threads/";                        // + thread + "/WakeLatencyP99Us" etc.
}  // namespace brokerkeys

class Broker {
 public:
  struct Options {
    std::vector<std::string> modulePath;  // searched before the config's module_path
    std::string instance;                 // overrides the config's instance when not empty
    bool controlSocket = true;            // AND-ed with the config's control_socket
    double statsPeriodS = 1.0;            // how often each thread publishes its timing keys
    // Where reports go (module failures, warnings); default: stderr. Also kept in reports().
    std::function<void(const std::string&)> report;
  };

  explicit Broker(Config config);
  Broker(Config config, Options options);
  ~Broker();  // shutdown() if still running
  Broker(const Broker&) = delete;
  Broker& operator=(const Broker&) = delete;

  // Creates the blackboard, loads every library, creates and configures the modules, computes the
  // order. Throws BrokerError / ConfigError / OrderError; an optional module that fails to load is
  // reported and left out.
  void load();
  // init and start in dependency order, then starts the threads, the watchdog and the control socket.
  // A required module failing here: everything started is stopped again and BrokerError is thrown.
  void start();
  // Stops the threads, then stop and exit in reverse order, unloads. Idempotent.
  void shutdown();

  // Thread-safe: asks whoever waits in waitForStop() to shut the broker down.
  void requestStop(const std::string& reason, int exitCode = 0);
  // Waits up to timeoutS (< 0: forever) for requestStop(); true when one came.
  bool waitForStop(double timeoutS);
  int exitCode() const;
  std::string stopReason() const;

  Memory& memory();
  const Config& config() const { return config_; }
  const std::string& instance() const;

  // Method calls by name. call() runs the method on the target module's thread and waits (inline when
  // called from that thread or before the threads run); post() returns at once with an id for wait().
  Value call(const std::string& module, const std::string& method, const Value::List& args);
  CallId post(const std::string& module, const std::string& method, const Value::List& args);
  Value wait(CallId id, double timeoutS = 5.0);
  // Converts text arguments to the declared parameter types (for `naokit call`), then call().
  Value callText(const std::string& module, const std::string& method, const std::vector<std::string>& args);

  std::vector<std::string> listModules() const;  // running modules, in lifecycle order
  std::vector<MethodInfo> listMethods(const std::string& module) const;
  std::string methodHelp(const std::string& module, const std::string& method) const;
  // Execution order of one thread's modules (after load()).
  std::vector<std::string> threadOrder(const std::string& thread) const;

  // Called (on the watchdog thread) when the motion cycle misses more than motion_miss_limit deadlines
  // in a row, once per episode. NaoMo registers the safe pose here.
  void setSafePoseHandler(std::function<void(const std::string& reason)> handler);

  std::vector<std::string> reports() const;

  struct Impl;

 private:
  Config config_;
  std::unique_ptr<Impl> impl_;
};

// The whole life of a broker process: blocks SIGINT and SIGTERM (call before any other thread
// exists), load(), start(), waits for a signal, requestStop() or `runForS` seconds (<= 0: forever),
// shutdown(). Prints progress to stderr; returns the process exit code (0 after a signal or the run
// time, 1 after a required module failed or a load/start error).
int runBrokerProcess(Config config, Broker::Options options, double runForS);

}  // namespace naokit
