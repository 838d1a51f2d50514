// The B-Human 2009 log: our camera pose from their logged joint angles (interpolated in time to each
// image), their robot's dimensions and calibration, against the camera matrix B-Human logged for each
// of the 160 images. B-Human 2009 took the torso's orientation from the support leg (sole flat on the
// ground), so TorsoSource::SupportFoot is used; their joint conventions are converted by fromBHuman2009.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

#include "naomo/kinematics/bhuman2009.h"
#include "naomo/kinematics/camera_matrix.h"
#include "test_util.h"

using namespace naomo;

namespace {

std::vector<std::vector<double>> readCsv(const std::string& path, std::vector<std::string>* header) {
  std::ifstream in(path);
  if (!in) ADD_FAILURE() << "missing data file " << path << " (set NAOKIT_DATA_DIR to ../shared/data)";
  std::vector<std::vector<double>> rows;
  std::string line;
  if (!std::getline(in, line)) return rows;
  {
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) header->push_back(cell);
  }
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string cell;
    std::vector<double> r;
    while (std::getline(ss, cell, ',')) r.push_back(std::strtod(cell.c_str(), nullptr));  // text columns -> 0
    rows.push_back(r);
  }
  return rows;
}

// The numbers of a B-Human 2009 .cfg file in order (comments start with #).
std::vector<double> readCfgNumbers(const std::string& path) {
  std::ifstream in(path);
  if (!in) ADD_FAILURE() << "missing config file " << path;
  std::vector<double> v;
  std::string line;
  while (std::getline(in, line)) {
    line = line.substr(0, line.find('#'));
    std::stringstream ss(line);
    double x;
    while (ss >> x) v.push_back(x);
  }
  return v;
}

std::size_t column(const std::vector<std::string>& h, const std::string& n) {
  const auto it = std::find(h.begin(), h.end(), n);
  EXPECT_NE(it, h.end()) << "no column " << n;
  return static_cast<std::size_t>(it - h.begin());
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : (v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]));
}

struct Figures {
  std::vector<double> height, rotation, pitch, yaw, roll;
  std::size_t frames = 0;
};

// interpolate: linear in time between the neighbouring joint samples; otherwise the latest sample at or
// before the image. bhumanTorso: B-Human 2009's own torso convention (bhuman2009CameraToRobot); otherwise
// naokit's TorsoSource::SupportFoot with the support foot from the foot sensors.
Figures compare(bool interpolate, bool validOnly, bool bhumanTorso = false) {
  const std::string dir = naomo_test::dataDir() + "/bhuman2009";
  std::vector<std::string> jh, ih, sh;
  const auto joints = readCsv(dir + "/csv/joint_data_rad.csv", &jh);
  const auto images = readCsv(dir + "/csv/images_cameramatrix.csv", &ih);
  const auto sensors = readCsv(dir + "/csv/sensor_data.csv", &sh);
  Figures f;
  if (joints.empty() || images.size() != 160 || sensors.size() != joints.size()) {
    ADD_FAILURE() << "unexpected B-Human 2009 csv contents in " << dir;
    return f;
  }
  // B-Human's robot: robotDimensions.cfg (mm) and cameraCalibration.cfg (rad).
  const auto dim = readCfgNumbers(dir + "/config/Robots/Nao/robotDimensions.cfg");
  const auto cal = readCfgNumbers(dir + "/config/Robots/Nao/cameraCalibration.cfg");
  EXPECT_GE(dim.size(), 8u);
  EXPECT_EQ(cal.size(), 4u);
  RobotModel m = RobotModel::load(NaoVersion::V33, NAOMO_MODEL_DIR);
  auto tr = [](double x, double y, double z) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.translation() = Eigen::Vector3d(x, y, z) / 1000.0;
    return t;
  };
  const double hipZ = 85.0;  // their zLegJoint1ToHeadPan (211.5) = HipOffsetZ + NeckOffsetZ
  m.setJointOrigin("HeadYaw", tr(0, 0, dim[4] - hipZ));
  m.setJointOrigin("LHipYawPitch", tr(0, dim[0] / 2, -hipZ));
  m.setJointOrigin("RHipYawPitch", tr(0, -dim[0] / 2, -hipZ));
  for (const char* s : {"L", "R"}) {
    m.setJointOrigin(std::string(s) + "KneePitch", tr(0, 0, -dim[1]));
    m.setJointOrigin(std::string(s) + "AnklePitch", tr(0, 0, -dim[2]));
    m.setJointOrigin(std::string(s) + "Sole_fixedjoint", tr(0, 0, -dim[3]));
  }
  Eigen::Isometry3d cam = tr(dim[5], 0, dim[6]);
  cam.linear() = Eigen::AngleAxisd(dim[7], Eigen::Vector3d::UnitY()).toRotationMatrix();
  m.setJointOrigin("CameraBottom_fixedjoint", cam);
  const Kinematics kin(std::move(m));
  Calibration calib;
  calib.camera[static_cast<std::size_t>(CameraId::Bottom)].pitch = cal[0];  // cameraTiltCorrection
  calib.camera[static_cast<std::size_t>(CameraId::Bottom)].roll = cal[1];
  calib.bodyPitch = cal[2];
  calib.bodyRoll = cal[3];

  const std::size_t it = column(ih, "timestamp_ms"), iv = column(ih, "cm_isValid"), itz = column(ih, "cm_tz_mm");
  const std::size_t ir00 = column(ih, "cm_r00");
  const std::size_t sfsr = column(sh, "fsrLFL");
  for (const auto& img : images) {
    if (validOnly && img[iv] == 0) continue;
    const double t = img[it];
    std::size_t k = 0;
    while (k + 1 < joints.size() && joints[k + 1][0] <= t) ++k;
    std::array<double, 22> b{};
    double w = 0;
    if (interpolate && k + 1 < joints.size() && joints[k][0] <= t)
      w = (t - joints[k][0]) / (joints[k + 1][0] - joints[k][0]);
    for (std::size_t j = 0; j < 22; ++j) {
      const double a0 = joints[k][j + 1];
      const double a1 = k + 1 < joints.size() ? joints[k + 1][j + 1] : a0;
      b[j] = a0 + w * (a1 - a0);
    }
    const JointVector q = fromBHuman2009(b);
    FootPressure fp;
    for (int j = 0; j < 4; ++j) {
      fp.left[static_cast<std::size_t>(j)] = sensors[k][sfsr + static_cast<std::size_t>(j)];
      fp.right[static_cast<std::size_t>(j)] = sensors[k][sfsr + 4 + static_cast<std::size_t>(j)];
    }
    CameraMatrixOptions o;
    o.torsoSource = TorsoSource::SupportFoot;
    o.support = supportFootFromFsr(fp);
    const Eigen::Isometry3d ours = bhumanTorso ? bhuman2009CameraToRobot(kin, q, calib, CameraId::Bottom)
                                               : cameraToRobot(kin, q, ImuAngles{}, calib, CameraId::Bottom, o);
    Eigen::Matrix3d theirs;
    for (int c = 0; c < 3; ++c) {
      for (int r = 0; r < 3; ++r) theirs(r, c) = img[ir00 + static_cast<std::size_t>(3 * c + r)];  // column-major
    }
    f.height.push_back(std::fabs(ours.translation().z() * 1000.0 - img[itz]));
    f.rotation.push_back(Eigen::AngleAxisd(ours.linear().transpose() * theirs).angle() * 180 / M_PI);
    auto pitch = [](const Eigen::Matrix3d& r) { return std::atan2(-r(2, 0), std::hypot(r(0, 0), r(1, 0))); };
    f.pitch.push_back(std::fabs(pitch(ours.linear()) - pitch(theirs)) * 180 / M_PI);
    auto yaw = [](const Eigen::Matrix3d& r) { return std::atan2(r(1, 0), r(0, 0)); };
    auto roll = [](const Eigen::Matrix3d& r) { return std::atan2(r(2, 1), r(2, 2)); };
    f.yaw.push_back(std::fabs(yaw(ours.linear()) - yaw(theirs)) * 180 / M_PI);
    f.roll.push_back(std::fabs(roll(ours.linear()) - roll(theirs)) * 180 / M_PI);
    ++f.frames;
  }
  return f;
}

void report(const char* what, const Figures& f) {
  std::printf(
      "B-Human 2009, %s: %zu frames; camera height error median %.2f mm, max %.2f mm; rotation error median "
      "%.3f deg, max %.3f deg; pitch error median %.3f deg, max %.3f deg; yaw median %.3f deg; roll median %.3f deg\n",
      what, f.frames, median(f.height), *std::max_element(f.height.begin(), f.height.end()), median(f.rotation),
      *std::max_element(f.rotation.begin(), f.rotation.end()), median(f.pitch),
      *std::max_element(f.pitch.begin(), f.pitch.end()), median(f.yaw), median(f.roll));
}

}  // namespace

TEST(BHuman2009, CameraMatrixOnValidFrames) {
  const Figures f = compare(true, true);
  ASSERT_EQ(f.frames, 138u);
  report("valid frames, joints interpolated", f);
  EXPECT_LT(median(f.height), 10.0);
  // The camera's pitch (what ground projection depends on most) meets the 1.5 deg aim; the full
  // rotation does not yet (median about 2.4 deg: about 1.2 deg of yaw and 1.4 deg of roll remain,
  // see docs/kinematics.md). This bound guards against regressions, it is not the aim.
  EXPECT_LT(median(f.pitch), 1.5);
  EXPECT_LT(median(f.rotation), 3.0);
}

TEST(BHuman2009, CameraMatrixWithTheirTorsoConvention) {
  // Their torso orientation (mean of both legs, carpet factor, rotation vector without yaw; see
  // bhuman2009.h) instead of the support sole flat on the ground. Medians improve, the maximum grows
  // (frames with one foot in the air, where their filter's lag and our steady state differ): see
  // docs/kinematics.md. Same bounds as above (the aim for the height, the regression guards).
  const Figures f = compare(true, true, true);
  ASSERT_EQ(f.frames, 138u);
  report("valid frames, joints interpolated, B-Human 2009 torso convention", f);
  EXPECT_LT(median(f.height), 10.0);
  EXPECT_LT(median(f.pitch), 1.5);
  EXPECT_LT(median(f.rotation), 3.0);
  const Figures all = compare(true, false, true);
  report("all 160 frames, joints interpolated, B-Human 2009 torso convention", all);
  EXPECT_LT(median(all.height), 20.0);
}

TEST(BHuman2009, BadInput) {
  const Kinematics kin(RobotModel::load(NaoVersion::V33, NAOMO_MODEL_DIR));
  JointVector q{};
  q[index(Joint::LKneePitch)] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(bhuman2009CameraToRobot(kin, q, Calibration{}, CameraId::Bottom), std::invalid_argument);
  Calibration c;
  c.bodyRoll = std::numeric_limits<double>::infinity();
  EXPECT_THROW(bhuman2009TorsoToRobot(kin, JointVector{}, c), std::invalid_argument);
}

TEST(BHuman2009, ReportAllFramesAndNearestSample) {
  const Figures all = compare(true, false);
  ASSERT_EQ(all.frames, 160u);
  report("all 160 frames, joints interpolated", all);
  const Figures latest = compare(false, true);
  report("valid frames, latest joint sample", latest);
  // Loose sanity bounds on everything (the invalid frames were taken while B-Human distrusted the pose).
  EXPECT_LT(median(all.height), 20.0);
  EXPECT_LT(median(latest.height), 20.0);
}
