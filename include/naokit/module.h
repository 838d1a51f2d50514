// The module API: what a team writes to run code inside the broker (NAOqi's ALModule in spirit, in
// plain C++). A module has a name (from the configuration), parameters, declared blackboard reads and
// writes (the broker orders the modules of one thread from them), bound methods that other modules and
// tools call by name, a lifecycle (configure, init, start, cycle, stop, exit) and optional pre/post
// hooks on the motion cycle. A module library exports one `extern "C"` entry point, see the end of
// this file and docs/modules.md.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "naokit/value.h"

namespace naokit {

class Memory;
class Broker;
class Proxy;

// Bumped whenever Module, ModuleDescriptor or anything a module library compiles in changes layout.
// The broker refuses a library whose descriptor carries another version.
constexpr std::uint32_t kModuleAbiVersion = 2;  // 2: inline blackboard handles (memory/detail/seqlock.h)

// A bad parameter or declaration: names the module and the parameter (and the config file and line).
class ModuleError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ParamInfo {
  std::string name;
  ValueType type = ValueType::None;  // None: any type is accepted
  std::string description;
};

struct MethodInfo {
  std::string module;
  std::string name;
  std::string description;
  std::vector<ParamInfo> params;
  ValueType returnType = ValueType::None;
  std::string returnDescription;
  // "name(a: int, b: float) -> int" and the descriptions, for `naokit call MODULE METHOD --help`.
  std::string signature() const;
  std::string help() const;
};

using MethodFn = std::function<Value(const Value::List& args)>;

// Returned by Module::bindMethod: describes the parameters and the result, NAOqi's addParam/setReturn.
class MethodBuilder {
 public:
  explicit MethodBuilder(MethodInfo* info) : info_(info) {}
  MethodBuilder& param(const std::string& name, ValueType type, const std::string& description);
  MethodBuilder& returns(ValueType type, const std::string& description);

 private:
  MethodInfo* info_;
};

// A module's parameters, as written in its configuration section (`param.NAME = VALUE`). Getters
// convert and throw ModuleError naming module, parameter, file and line for a malformed value;
// the ones without a default throw for a missing parameter.
class Parameters {
 public:
  struct Entry {
    std::string value;
    std::string file;
    int line = 0;
  };
  Parameters() = default;
  explicit Parameters(std::string module) : module_(std::move(module)) {}

  void set(const std::string& name, Entry e) { map_[name] = std::move(e); }
  bool has(const std::string& name) const { return map_.count(name) != 0; }
  std::vector<std::string> names() const;
  const Entry* entry(const std::string& name) const;

  std::string getString(const std::string& name) const;
  std::string getString(const std::string& name, const std::string& def) const;
  int getInt(const std::string& name) const;
  int getInt(const std::string& name, int def) const;
  double getDouble(const std::string& name) const;
  double getDouble(const std::string& name, double def) const;
  bool getBool(const std::string& name) const;
  bool getBool(const std::string& name, bool def) const;

 private:
  const Entry& need(const std::string& name) const;
  std::string where(const Entry& e) const;
  std::string module_;
  std::map<std::string, Entry> map_;
};

namespace detail {
struct ModuleAccess;
}

class Module {
 public:
  Module();
  virtual ~Module();
  Module(const Module&) = delete;
  Module& operator=(const Module&) = delete;

  // The instance name from the configuration (`[module NAME]`).
  const std::string& name() const { return name_; }
  // The thread that runs this module's cycle, hooks, method calls and event callbacks.
  const std::string& threadName() const { return thread_; }

  // Lifecycle, called by the broker. configure(): read parameters, declare reads/writes/dependencies,
  // bind methods (no blackboard access yet). init(): acquire resources and blackboard handles, in
  // dependency order, on the broker's main thread. start(): just before the threads run. cycle():
  // once per period (periodic thread) or once per triggering event (event thread), on the module's
  // thread. stop() then exit(): in reverse dependency order after the threads stopped.
  // An exception from any of these is reported with the module's name and message.
  virtual void configure() {}
  virtual void init() {}
  virtual void start() {}
  virtual void cycle() {}
  virtual void stop() {}
  virtual void exit() {}
  // DCM-style hooks, called on the motion thread only: every atPreProcess of the thread's modules
  // (in order), then every cycle, then every atPostProcess.
  virtual void atPreProcess() {}
  virtual void atPostProcess() {}

  const std::vector<std::string>& readKeys() const { return reads_; }
  const std::vector<std::string>& writeKeys() const { return writes_; }
  const std::vector<std::string>& dependencies() const { return deps_; }
  std::vector<MethodInfo> methods() const;

 protected:
  // Declarations (in configure()). The broker orders the modules of one thread so that the writer of
  // a key runs before its readers, refuses cycles and two writers of one key.
  void reads(const std::string& key);
  void writes(const std::string& key);
  // A module this one calls methods of: initialised before, stopped after this one.
  void dependsOn(const std::string& module);
  // Binds a method callable by name (Broker::call, Proxy, `naokit call`). It runs on this module's
  // thread (never concurrently with cycle()), so it needs no locking of the module's own state.
  MethodBuilder bindMethod(const std::string& name, const std::string& description, MethodFn fn);

  const Parameters& params() const { return params_; }
  Memory& memory() const;
  Broker& broker() const;
  Proxy proxy(const std::string& module) const;

 private:
  friend struct detail::ModuleAccess;
  struct Bound {
    MethodInfo info;
    MethodFn fn;
  };
  std::string name_, thread_;
  Parameters params_;
  Memory* memory_ = nullptr;
  Broker* broker_ = nullptr;
  std::vector<std::string> reads_, writes_, deps_;
  std::vector<std::unique_ptr<Bound>> methods_;
};

// What a module library's entry point returns. Field order and sizes are part of the ABI.
struct ModuleDescriptor {
  std::uint32_t abiVersion;      // kModuleAbiVersion of the headers the library was built with
  std::uint32_t descriptorSize;  // sizeof(ModuleDescriptor) there
  const char* typeName;          // e.g. "HelloModule", for messages
  Module* (*create)();
  void (*destroy)(Module*);
};

// The one registration call: `return naokit::describeModule<HelloModule>("HelloModule");`
template <class M>
const ModuleDescriptor* describeModule(const char* typeName) {
  static const ModuleDescriptor d{kModuleAbiVersion, static_cast<std::uint32_t>(sizeof(ModuleDescriptor)), typeName,
                                  []() -> Module* { return new M(); }, [](Module* m) { delete m; }};
  return &d;
}

}  // namespace naokit

// The entry point every module library exports:
//   extern "C" NAOKIT_MODULE_EXPORT const naokit::ModuleDescriptor* naokit_module_entry() { ... }
#define NAOKIT_MODULE_ENTRY_SYMBOL "naokit_module_entry"
#define NAOKIT_MODULE_EXPORT __attribute__((visibility("default")))
extern "C" {
typedef const naokit::ModuleDescriptor* (*naokit_module_entry_fn)();
}
