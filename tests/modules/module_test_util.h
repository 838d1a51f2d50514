// Helpers shared by the module tests that run a broker: unique instance names, polling with a
// deadline, reading an int key that may not have been written yet, broker options without output.
#pragma once

#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <thread>

#include "naokit/broker/broker.h"
#include "naokit/memory/memory.h"

namespace modtest {

inline std::string uniq(const std::string& tag) {
  static int n = 0;
  return std::to_string(::getpid()) + "-" + tag + "-" + std::to_string(n++);
}

inline bool eventually(const std::function<bool()>& pred, double seconds = 30.0) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return pred();
}

// -1 while the key is missing or never written.
inline std::int32_t getInt(naokit::Memory& m, const std::string& key) {
  auto i = m.info(key);
  if (!i || i->sequence == 0) return -1;
  return m.getData(key).asInt();
}

// A broker that reports nothing and opens no control socket.
inline naokit::Broker::Options quietBroker() {
  naokit::Broker::Options o;
  o.report = [](const std::string&) {};
  o.controlSocket = false;
  return o;
}

}  // namespace modtest
