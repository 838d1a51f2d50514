// Balance: ZMP from a CoM trajectory (cart-table model), the support polygon from the feet in contact,
// and a stability check. Ground-plane quantities are in the robot frame (x forward, y left, m).
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "naomo/kinematics/camera_matrix.h"

namespace naomo {

inline constexpr double kGravity = 9.80665;  // m/s^2

// Cart-table ZMP of one sample: p = c_xy - c_z / (g + c''_z) * c''_xy (c_z above the ground).
Eigen::Vector2d zmpCartTable(const Eigen::Vector3d& com, const Eigen::Vector3d& comAcceleration, double g = kGravity);

struct ComSample {
  double t = 0;  // s, strictly increasing
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
};
// ZMP at every sample; accelerations by second differences on the (possibly uneven) time grid, the
// end samples using their neighbour's. Throws std::invalid_argument for fewer than 3 samples,
// non-increasing times or non-finite values.
std::vector<Eigen::Vector2d> zmpFromComTrajectory(const std::vector<ComSample>& samples, double g = kGravity);

// Convex polygon (counter-clockwise) of the FSR points of the feet in contact, in the robot frame
// (torsoToRobot applied to the FSR frames of the model). Empty when no foot is in contact.
std::vector<Eigen::Vector2d> supportPolygon(const Kinematics& kin, const JointVector& q,
                                            const Eigen::Isometry3d& torsoToRobot, bool leftContact, bool rightContact);

std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> points);

struct Stability {
  bool stable = false;  // the point lies inside the polygon by at least the margin asked
  double margin = 0;    // signed distance to the nearest edge (m, positive inside)
};
Stability checkStability(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& point,
                         double requiredMargin = 0);

}  // namespace naomo
