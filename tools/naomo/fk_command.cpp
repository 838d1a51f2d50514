// naomo fk --model V40 --chain LLeg --joints q1,...,q6 [--json]: forward kinematics of one chain in the
// torso frame (metres). Joints in Aldebaran's order; the end points are those of naomo::chainEndLink().
#include "cli.h"
#include "common.h"

namespace {
int fk(int argc, char** argv) {
  return naomo_tool::guarded("fk", [&] {
    naomo_tool::Args a(argc, argv, {"json"});
    a.only({"model", "model-file", "model-dir", "chain", "joints", "json"});
    const naomo::Chain c = naomo_tool::parseChain(a.require("chain"));
    const std::vector<double> q = naomo_tool::parseNumbers(a.require("joints"), "--joints");
    if (q.size() != naomo::chainDof(c))
      throw naomo_tool::UsageError(std::string("chain ") + naomo::toString(c) + " takes " +
                                   std::to_string(naomo::chainDof(c)) + " joint angles, got " +
                                   std::to_string(q.size()));
    const naomo::Kinematics kin = naomo_tool::loadKinematics(a);
    const Eigen::Isometry3d t = kin.fk(c, q);
    if (!kin.withinLimits(c, q.data()))
      std::fprintf(stderr, "naomo fk: warning: some angles are outside the joint limits (FK computed as given)\n");
    if (a.has("json")) {
      naomo_tool::printPoseJson(t);
      std::printf("\n");
    } else {
      naomo_tool::printPoseText(t);
    }
    return 0;
  });
}
NAOKIT_COMMAND({"fk", "forward kinematics of a chain in the torso frame (--chain, --joints, --model, --json)", fk});
}  // namespace
