// naomo com [--model V40] [--joints 26 values in Aldebaran's order] [--json]: whole-robot centre of mass
// in the torso frame.
#include "cli.h"
#include "common.h"

namespace {
int com(int argc, char** argv) {
  return naomo_tool::guarded("com", [&] {
    naomo_tool::Args a(argc, argv, {"json"});
    a.only({"model", "model-file", "model-dir", "joints", "json"});
    naomo::JointVector q{};
    if (a.has("joints")) {
      const auto v = naomo_tool::parseNumbers(a.get("joints"), "--joints");
      if (v.size() != naomo::kJointCount)
        throw naomo_tool::UsageError("--joints takes 26 angles in Aldebaran's order, got " + std::to_string(v.size()));
      for (std::size_t i = 0; i < v.size(); ++i) q[i] = static_cast<float>(v[i]);
    }
    const naomo::Kinematics kin = naomo_tool::loadKinematics(a);
    const Eigen::Vector3d c = kin.com(q);
    if (a.has("json"))
      std::printf("{\"com\": [%.9g, %.9g, %.9g], \"mass\": %.9g}\n", c.x(), c.y(), c.z(), kin.totalMass());
    else
      std::printf("centre of mass (torso frame, m): %.6f %.6f %.6f\nmass: %.5f kg\n", c.x(), c.y(), c.z(),
                  kin.totalMass());
    return 0;
  });
}
NAOKIT_COMMAND({"com", "whole-robot centre of mass in the torso frame (--joints, --model)", com});
}  // namespace
