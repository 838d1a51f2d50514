// Helpers shared by the log tests: a temporary file name and a log with every kind of stream.
#pragma once

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "naokit/log/reader.h"
#include "naokit/log/writer.h"

namespace logtest {

inline std::string tempPath(const std::string& tag) {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir ? dir : "/tmp") + "/naokit-logtest-" + std::to_string(::getpid()) + "-" + tag + ".nklog";
}

inline std::vector<std::uint8_t> readAll(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

// Deterministic pseudo-random numbers (no std:: distributions: their output differs between libraries).
struct Lcg {
  std::uint32_t s;
  explicit Lcg(std::uint32_t seed) : s(seed) {}
  std::uint32_t next() { return s = s * 1664525u + 1013904223u; }
  float unit() { return static_cast<float>(next() >> 8) / 16777216.0f; }
};

inline naokit::log::JointSensorsRecord joints(std::uint32_t seed) {
  Lcg r(seed);
  naokit::log::JointSensorsRecord j;
  for (std::size_t i = 0; i < naokit::log::kLogJointCount; ++i) {
    j.position[i] = r.unit() * 4 - 2;
    j.stiffness[i] = r.unit();
    j.current[i] = r.unit() * 0.5f;
    j.temperature[i] = 30 + r.unit() * 40;
  }
  return j;
}

}  // namespace logtest
