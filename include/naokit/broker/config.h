// The broker's configuration file: an INI-like text format (documented in docs/modules.md) naming
// the threads, the module libraries to load, each module's thread, parameters and whether it is
// required. Parsed here by a small parser (robot side: no YAML library).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "naokit/module.h"

namespace naokit {

// "FILE:LINE: message", naming the key or section where one is involved.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ThreadConfig {
  std::string name;
  int periodUs = 0;       // > 0: periodic thread; 0: event-driven thread
  std::string event;      // event-driven: the blackboard event that triggers one cycle (may be empty)
  bool realtime = false;  // SCHED_FIFO when permitted (else a warning); off by default
  int priority = 10;      // SCHED_FIFO priority 1..99 when realtime
  int stallLimitMs = 0;   // watchdog: a task running longer raises Broker/Watchdog/Stall; 0: default
  std::string file;
  int line = 0;
};

struct ModuleConfig {
  std::string name;
  std::string library;  // a path (relative to the config file's folder) or a bare name searched on the module path
  std::string thread = "main";
  bool required = true;
  Parameters params;
  std::string file;
  int line = 0;
};

struct Config {
  std::string file;                     // where it was read from ("" for text)
  std::string instance = "default";     // blackboard and control-socket name
  std::vector<std::string> modulePath;  // folders searched for bare library names
  std::string motionThread = "motion";  // the thread whose deadlines the watchdog guards
  int motionMissLimit = 3;              // more consecutive misses than this: event + safe pose
  bool controlSocket = true;            // serve `naokit call` on a Unix socket
  double callTimeoutS = 5.0;            // synchronous calls across threads give up after this
  std::vector<ThreadConfig> threads;    // always contains "motion" (20 ms) and "main" (event-driven)
  std::vector<ModuleConfig> modules;    // in file order

  const ThreadConfig* thread(const std::string& name) const;
};

// `fileName` is used in messages and to resolve relative library paths.
Config parseConfig(const std::string& text, const std::string& fileName);
Config loadConfig(const std::string& path);

}  // namespace naokit
