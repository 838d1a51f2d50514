// Helpers for the blackboard tests: unique instance names (the pid and a counter, so that parallel
// ctest runs never collide) and small segments.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <memory>
#include <string>

#include "naokit/memory/memory.h"

namespace naokit::test {

inline std::string uniqueInstance(const char* what) {
  static std::atomic<int> n{0};
  return std::string("test-") + what + "-" + std::to_string(getpid()) + "-" + std::to_string(n++);
}

inline Memory::Options smallOptions(const std::string& instance, std::size_t capacity = 4u << 20,
                                    std::size_t maxKeys = 256) {
  Memory::Options o;
  o.instance = instance;
  o.capacityBytes = capacity;
  o.maxKeys = maxKeys;
  return o;
}

inline std::unique_ptr<Memory> makeMemory(const char* what, std::size_t capacity = 4u << 20,
                                          std::size_t maxKeys = 256) {
  return Memory::create(smallOptions(uniqueInstance(what), capacity, maxKeys));
}

// Runs f and returns the message of the exception of type E it throws ("" and a test failure if none).
template <class E, class F>
std::string messageOf(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  ADD_FAILURE() << "no exception thrown";
  return "";
}

}  // namespace naokit::test
