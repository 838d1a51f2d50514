// Shared helpers of the naomo subcommands: option parsing, model loading, number lists, output.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "naomo/kinematics/kinematics.h"
#include "naomo/model/robot_model.h"

namespace naomo_tool {

// Thrown for bad command lines; main prints "naomo CMD: message" and exits with 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// --key value options and bare --flags.
class Args {
 public:
  Args(int argc, char** argv, const std::vector<std::string>& flags) {
    for (int i = 1; i < argc; ++i) {
      std::string a = argv[i];
      if (a.rfind("--", 0) != 0) throw UsageError("unexpected argument '" + a + "'");
      a = a.substr(2);
      bool isFlag = false;
      for (const auto& f : flags) isFlag = isFlag || f == a;
      if (isFlag) {
        values_[a] = "1";
      } else {
        if (i + 1 >= argc) throw UsageError("option --" + a + " needs a value");
        values_[a] = argv[++i];
      }
    }
  }
  bool has(const std::string& k) const { return values_.count(k) != 0; }
  std::string get(const std::string& k, const std::string& def = "") const {
    auto it = values_.find(k);
    return it == values_.end() ? def : it->second;
  }
  std::string require(const std::string& k) const {
    if (!has(k)) throw UsageError("missing option --" + k);
    return get(k);
  }
  // Every option must be one of `known`.
  void only(const std::vector<std::string>& known) const {
    for (const auto& [k, v] : values_) {
      bool ok = false;
      for (const auto& n : known) ok = ok || n == k;
      if (!ok) throw UsageError("unknown option --" + k);
    }
  }

 private:
  std::map<std::string, std::string> values_;
};

inline std::vector<double> parseNumbers(const std::string& s, const std::string& what) {
  std::vector<double> out;
  std::size_t pos = 0;
  while (pos <= s.size()) {
    std::size_t comma = s.find(',', pos);
    if (comma == std::string::npos) comma = s.size();
    const std::string item = s.substr(pos, comma - pos);
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size())
      throw UsageError(what + ": '" + item + "' (item " + std::to_string(out.size() + 1) + ") is not a number");
    if (!std::isfinite(v))
      throw UsageError(what + ": item " + std::to_string(out.size() + 1) + " is not a finite number ('" + item + "')");
    out.push_back(v);
    pos = comma + 1;
  }
  return out;
}

inline std::string modelDir(const Args& a) {
  if (a.has("model-dir")) return a.get("model-dir");
  std::string d = naomo::RobotModel::modelDir();
  return d.empty() ? std::string(NAOMO_SOURCE_MODEL_DIR) : d;
}

// --model V40 (default) or --model-file path.urdf.
inline naomo::Kinematics loadKinematics(const Args& a, const char* defaultModel = "V40") {
  if (a.has("model-file")) return naomo::Kinematics(naomo::RobotModel::fromUrdfFile(a.get("model-file")));
  const std::string name = a.get("model", defaultModel);
  const auto v = naomo::versionFromName(name);
  if (!v) throw UsageError("unknown model '" + name + "' (known: V32, V33, V40, V50, V60)");
  return naomo::Kinematics(naomo::RobotModel::load(*v, modelDir(a)));
}

inline naomo::Chain parseChain(const std::string& s) {
  const auto c = naomo::chainFromName(s);
  if (!c) throw UsageError("unknown chain '" + s + "' (known: Head, LArm, RArm, LLeg, RLeg, CameraTop, CameraBottom)");
  return *c;
}

inline void printPoseJson(const Eigen::Isometry3d& t) {
  const Eigen::Vector3d p = t.translation();
  const Eigen::Matrix3d& r = t.linear();
  std::printf(
      "{\"position\": [%.12g, %.12g, %.12g], \"rotation\": [[%.12g, %.12g, %.12g], [%.12g, %.12g, %.12g], "
      "[%.12g, %.12g, %.12g]]}",
      p.x(), p.y(), p.z(), r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2));
}

inline void printPoseText(const Eigen::Isometry3d& t) {
  const Eigen::Vector3d p = t.translation();
  const Eigen::Matrix3d& r = t.linear();
  std::printf("position (m): %.6f %.6f %.6f\nrotation:\n", p.x(), p.y(), p.z());
  for (int i = 0; i < 3; ++i) std::printf("  %9.6f %9.6f %9.6f\n", r(i, 0), r(i, 1), r(i, 2));
}

// Runs a command body, turning exceptions into messages and exit codes.
template <class F>
int guarded(const char* cmd, F&& f) {
  try {
    return f();
  } catch (const UsageError& e) {
    std::fprintf(stderr, "naomo %s: %s\n", cmd, e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "naomo %s: %s\n", cmd, e.what());
    return 1;
  }
}

}  // namespace naomo_tool
