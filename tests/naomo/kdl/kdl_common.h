#pragma once

#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "naomo/model/robot_model.h"

namespace naomo_kdl {

inline std::string dataDir() {
  const char* e = std::getenv("NAOKIT_DATA_DIR");
  return e && *e ? e : NAOKIT_SOURCE_DIR "/../shared/data";
}

// The ros-naoqi URDFs and the naokit model of the same version.
inline const std::vector<std::pair<std::string, naomo::NaoVersion>>& urdfs() {
  static const std::vector<std::pair<std::string, naomo::NaoVersion>> v = {
      {"naoV32_generated_urdf", naomo::NaoVersion::V32},
      {"naoV33_generated_urdf", naomo::NaoVersion::V33},
      {"naoV40_generated_urdf", naomo::NaoVersion::V40},
      {"naoV50_generated_urdf", naomo::NaoVersion::V50}};
  return v;
}

inline std::string urdfPath(const std::string& folder) {
  return dataDir() + "/robot/ros-naoqi_nao_robot/" + folder + "/nao.urdf";
}

}  // namespace naomo_kdl
