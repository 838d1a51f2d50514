// Helpers of the kinematics tests: the shipped models, random in-limit angles, data paths.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "naomo/kinematics/kinematics.h"

namespace naomo_test {

inline const std::vector<naomo::NaoVersion>& allVersions() {
  static const std::vector<naomo::NaoVersion> v = {naomo::NaoVersion::V32, naomo::NaoVersion::V33,
                                                   naomo::NaoVersion::V40, naomo::NaoVersion::V50,
                                                   naomo::NaoVersion::V60};
  return v;
}

inline const naomo::Kinematics& kinematics(naomo::NaoVersion v) {
  static std::vector<std::unique_ptr<naomo::Kinematics>> cache(5);
  auto& k = cache[static_cast<std::size_t>(v)];
  if (!k) k = std::make_unique<naomo::Kinematics>(naomo::RobotModel::load(v, NAOMO_MODEL_DIR));
  return *k;
}

inline std::string dataDir() {
  const char* e = std::getenv("NAOKIT_DATA_DIR");
  return e && *e ? e : NAOKIT_SOURCE_DIR "/../shared/data";
}

inline void randomAngles(const naomo::Kinematics& kin, naomo::Chain c, std::mt19937& rng, double* q) {
  for (std::size_t i = 0; i < naomo::chainDof(c); ++i) {
    std::uniform_real_distribution<double> d(kin.lower(c, i), kin.upper(c, i));
    q[i] = d(rng);
  }
}

// Fewer iterations under qemu (about 10x slower than native).
#if defined(__i386__)
inline constexpr int kScale = 10;
#else
inline constexpr int kScale = 1;
#endif

}  // namespace naomo_test
