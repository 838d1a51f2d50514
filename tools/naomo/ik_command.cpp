// naomo ik --chain LLeg --position x,y,z [--rpy roll,pitch,yaw] [--model V40] [--json]: inverse
// kinematics of one chain (legs analytic with their own HipYawPitch; arms position only by damped least
// squares; Head/cameras: look-at of the given point). Rotation = RotZ(yaw) RotY(pitch) RotX(roll).
#include "cli.h"
#include "common.h"
#include "naomo/kinematics/ik.h"

namespace {
int ik(int argc, char** argv) {
  return naomo_tool::guarded("ik", [&] {
    naomo_tool::Args a(argc, argv, {"json"});
    a.only({"model", "model-file", "model-dir", "chain", "position", "rpy", "json"});
    const naomo::Chain c = naomo_tool::parseChain(a.require("chain"));
    const auto p = naomo_tool::parseNumbers(a.require("position"), "--position");
    if (p.size() != 3) throw naomo_tool::UsageError("--position takes x,y,z (m)");
    std::vector<double> rpy = {0, 0, 0};
    if (a.has("rpy")) rpy = naomo_tool::parseNumbers(a.get("rpy"), "--rpy");
    if (rpy.size() != 3) throw naomo_tool::UsageError("--rpy takes roll,pitch,yaw (rad)");
    const naomo::Kinematics kin = naomo_tool::loadKinematics(a);
    Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
    target.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
    target.linear() =
        (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    naomo::IkResult r;
    if (c == naomo::Chain::LLeg || c == naomo::Chain::RLeg) {
      r = naomo::solveLeg(kin, c == naomo::Chain::LLeg ? naomo::LegSide::Left : naomo::LegSide::Right, target);
    } else if (c == naomo::Chain::LArm || c == naomo::Chain::RArm) {
      r = naomo::solveArm(kin, c, target.translation());
    } else {
      const naomo::Chain cam = c == naomo::Chain::Head ? naomo::Chain::CameraTop : c;
      const naomo::LookAtResult l = naomo::lookAt(kin, cam, target.translation());
      r.q = {l.yaw, l.pitch, 0, 0, 0, 0};
      r.reachable = l.reachable;
      r.achieved = kin.fkUnchecked(cam, r.q.data());
      r.rotationError = l.angleError;
      r.note = l.reachable ? "" : "the camera cannot look at that point within the head's limits";
    }
    const std::size_t n = naomo::chainDof(c);
    if (a.has("json")) {
      std::printf("{\"joints\": [");
      for (std::size_t i = 0; i < n; ++i) std::printf("%s%.12g", i ? ", " : "", r.q[i]);
      std::printf("], \"reachable\": %s, \"position_error\": %.6g, \"rotation_error\": %.6g, \"achieved\": ",
                  r.reachable ? "true" : "false", r.positionError, r.rotationError);
      naomo_tool::printPoseJson(r.achieved);
      std::printf("}\n");
    } else {
      for (std::size_t i = 0; i < n; ++i)
        std::printf("%-15s %10.6f rad\n", std::string(naomo::name(naomo::chainJoints(c)[i])).c_str(), r.q[i]);
      std::printf("reachable: %s%s%s\nposition error %.3g m, rotation error %.3g rad\n", r.reachable ? "yes" : "no",
                  r.note.empty() ? "" : " - ", r.note.c_str(), r.positionError, r.rotationError);
    }
    return r.reachable ? 0 : 3;
  });
}
NAOKIT_COMMAND({"ik",
                "inverse kinematics of a chain (--chain, --position, --rpy, --model, --json); exit 3 when unreachable",
                ik});
}  // namespace
