// naomo dh [--model V40] [--chain LLeg] [--markdown]: the modified D-H tables derived from the model.
#include <cmath>

#include "cli.h"
#include "common.h"

namespace {
void printIso(const char* label, const Eigen::Isometry3d& t, bool md) {
  const Eigen::Vector3d p = t.translation() * 1000.0;
  const Eigen::Vector3d e = t.linear().eulerAngles(2, 1, 0);  // yaw, pitch, roll
  std::printf(md ? "%s: translation (%.2f, %.2f, %.2f) mm, rotZ %.2f deg rotY %.2f deg rotX %.2f deg  \n"
                 : "  %s: translation (%.2f, %.2f, %.2f) mm, rotZ %.2f rotY %.2f rotX %.2f deg\n",
              label, p.x(), p.y(), p.z(), e[0] * 180 / M_PI, e[1] * 180 / M_PI, e[2] * 180 / M_PI);
}

int dh(int argc, char** argv) {
  return naomo_tool::guarded("dh", [&] {
    naomo_tool::Args a(argc, argv, {"markdown"});
    a.only({"model", "model-file", "model-dir", "chain", "markdown"});
    const naomo::Kinematics kin = naomo_tool::loadKinematics(a);
    const bool md = a.has("markdown");
    for (naomo::Chain c : naomo::kAllChains) {
      if (a.has("chain") && c != naomo_tool::parseChain(a.get("chain"))) continue;
      const naomo::DhChain& d = kin.dh(c);
      std::printf(md ? "\n**%s** (%s)\n\n" : "%s (%s)\n", naomo::toString(c), kin.model().source().c_str());
      printIso("base", d.base, md);
      std::printf(
          md ? "\n| joint | alpha (deg) | a (mm) | theta (deg) | d (mm) | limits (deg) |\n|---|---|---|---|---|---|\n"
             : "  %-15s %10s %9s %10s %9s   limits (deg)\n",
          "joint", "alpha deg", "a mm", "theta deg", "d mm");
      for (std::size_t i = 0; i < d.rows.size(); ++i) {
        const naomo::DhRow& r = d.rows[i];
        std::printf(md ? "| %s | %.2f | %.2f | %.2f | %.2f | %.2f .. %.2f |\n"
                       : "  %-15s %10.2f %9.2f %10.2f %9.2f   %.2f .. %.2f\n",
                    r.joint.c_str(), r.alpha * 180 / M_PI, r.a * 1000, r.theta * 180 / M_PI, r.d * 1000,
                    d.lower[i] * 180 / M_PI, d.upper[i] * 180 / M_PI);
      }
      if (md) std::printf("\n");
      printIso("end", d.end, md);
    }
    return 0;
  });
}
NAOKIT_COMMAND({"dh", "print the D-H tables derived from a model (--model, --chain, --markdown)", dh});
}  // namespace
