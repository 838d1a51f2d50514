#include "naomo/kinematics/balance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace naomo {

Eigen::Vector2d zmpCartTable(const Eigen::Vector3d& c, const Eigen::Vector3d& a, double g) {
  if (!c.allFinite() || !a.allFinite() || !std::isfinite(g)) throw std::invalid_argument("ZMP: non-finite input");
  const double den = g + a.z();
  if (std::fabs(den) < 1e-9) throw std::invalid_argument("ZMP: vertical CoM acceleration cancels gravity");
  return c.head<2>() - c.z() / den * a.head<2>();
}

std::vector<Eigen::Vector2d> zmpFromComTrajectory(const std::vector<ComSample>& s, double g) {
  if (s.size() < 3) throw std::invalid_argument("ZMP: need at least 3 CoM samples, got " + std::to_string(s.size()));
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!std::isfinite(s[i].t) || !s[i].com.allFinite())
      throw std::invalid_argument("ZMP: sample " + std::to_string(i) + " is not finite");
    if (i > 0 && !(s[i].t > s[i - 1].t))
      throw std::invalid_argument("ZMP: sample " + std::to_string(i) + " is not later than the one before");
  }
  std::vector<Eigen::Vector3d> acc(s.size());
  for (std::size_t i = 1; i + 1 < s.size(); ++i) {
    const double h1 = s[i].t - s[i - 1].t, h2 = s[i + 1].t - s[i].t;
    acc[i] = 2.0 * ((s[i + 1].com - s[i].com) / h2 - (s[i].com - s[i - 1].com) / h1) / (h1 + h2);
  }
  acc.front() = acc[1];
  acc.back() = acc[s.size() - 2];
  std::vector<Eigen::Vector2d> out(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) out[i] = zmpCartTable(s[i].com, acc[i], g);
  return out;
}

std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (p.size() < 3) return p;
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2d> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

std::vector<Eigen::Vector2d> supportPolygon(const Kinematics& kin, const JointVector& q,
                                            const Eigen::Isometry3d& torsoToRobot, bool leftContact,
                                            bool rightContact) {
  const auto poses = kin.linkPoses(q);
  const auto& links = kin.model().links();
  std::vector<Eigen::Vector2d> pts;
  for (std::size_t i = 0; i < links.size(); ++i) {
    const std::string& n = links[i].name;
    const bool isFsr = n.find("Fsr") != std::string::npos && n.size() > 1;
    if (!isFsr) continue;
    if ((n[0] == 'L' && leftContact) || (n[0] == 'R' && rightContact))
      pts.push_back((torsoToRobot * poses[i].translation()).head<2>());
  }
  return convexHull(pts);
}

Stability checkStability(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p, double required) {
  Stability s;
  if (poly.size() < 3 || !p.allFinite()) {
    s.margin = -std::numeric_limits<double>::infinity();
    return s;
  }
  double m = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d a = poly[i], b = poly[(i + 1) % poly.size()];
    const Eigen::Vector2d e = b - a;
    const double signedDist = (e.x() * (p.y() - a.y()) - e.y() * (p.x() - a.x())) / e.norm();  // >0 left of edge
    m = std::min(m, signedDist);
  }
  s.margin = m;
  s.stable = m >= required;
  return s;
}

}  // namespace naomo
