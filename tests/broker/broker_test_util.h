// Helpers of the broker tests: unique instance names, configs around the test module, polling.
#pragma once

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "naokit/broker/broker.h"

namespace brokertest {

inline std::string uniqueInstance(const std::string& tag) {
  static std::atomic<int> n{0};
  return "bt-" + std::to_string(::getpid()) + "-" + tag + "-" + std::to_string(n++);
}

inline std::string tempFile(const std::string& tag) {
  std::string p = "/tmp/naokit-broker-test-" + std::to_string(::getpid()) + "-" + tag + ".log";
  std::remove(p.c_str());
  return p;
}

inline std::vector<std::string> readLines(const std::string& path) {
  std::ifstream f(path);
  std::vector<std::string> out;
  std::string l;
  while (std::getline(f, l)) out.push_back(l);
  return out;
}

// Polls `pred` every 5 ms for up to `seconds` (generous: CI machines are noisy and qemu is slow).
inline bool eventually(const std::function<bool()>& pred, double seconds = 10.0) {
  auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return pred();
}

inline naokit::Config config(const std::string& body, const std::string& instance) {
  std::string text = "[broker]\ninstance = " + instance + "\ncontrol_socket = false\n" + body;
  return naokit::parseConfig(text, "test.conf");
}

// A [module NAME] section loading the test module, with extra lines; keys other than thread,
// optional and required are the test module's parameters (prefixed with "param." here).
inline std::string module(const std::string& name, const std::string& lines) {
  std::string out = "[module " + name + "]\nlibrary = " BROKER_TEST_MODULE "\n";
  std::stringstream ss(lines);
  std::string l;
  while (std::getline(ss, l)) {
    if (l.empty()) continue;
    std::string key = l.substr(0, l.find(' '));
    bool own = key == "thread" || key == "optional" || key == "required" || key.rfind("param.", 0) == 0;
    out += (own ? "" : "param.") + l + "\n";
  }
  return out;
}

inline naokit::Broker::Options quiet(std::vector<std::string>* sink = nullptr) {
  naokit::Broker::Options o;
  o.report = [sink](const std::string& s) {
    (void)sink;
    (void)s;
  };
  o.statsPeriodS = 0.2;
  return o;
}

inline bool anyContains(const std::vector<std::string>& v, const std::string& a, const std::string& b = "") {
  for (const auto& s : v)
    if (s.find(a) != std::string::npos && s.find(b) != std::string::npos) return true;
  return false;
}

}  // namespace brokertest
