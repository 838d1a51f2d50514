// Broker-internal access to a Module's private state.
#pragma once

#include "naokit/module.h"

namespace naokit::detail {

struct ModuleAccess {
  static void setup(Module& m, const std::string& name, const std::string& thread, const Parameters& p,
                    Broker* broker) {
    m.name_ = name;
    m.thread_ = thread;
    m.params_ = p;
    m.broker_ = broker;
    for (auto& b : m.methods_) b->info.module = name;  // methods bound in the constructor
  }
  static void setMemory(Module& m, Memory* mem) { m.memory_ = mem; }
  static const MethodFn* find(const Module& m, const std::string& method, const MethodInfo** info) {
    for (const auto& b : m.methods_)
      if (b->info.name == method) {
        *info = &b->info;
        return &b->fn;
      }
    return nullptr;
  }
};

}  // namespace naokit::detail
