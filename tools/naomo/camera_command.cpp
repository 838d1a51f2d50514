// naomo camera: the camera matrix (camera pose in the robot frame on the ground) from joint angles and
// IMU angles. Joints from --joints (26 values, Aldebaran's order) or from a row of a B-Human 2009
// joint_data_rad.csv (--csv FILE --row N, data rows counted from 0; their conventions converted).
//   naomo camera --csv ../shared/data/bhuman2009/csv/joint_data_rad.csv --row 0 --imu 0.038,-0.087
//                --camera Bottom --model V33 [--support left|right] [--torso imu|foot] [--json]
#include <fstream>
#include <sstream>

#include "cli.h"
#include "common.h"
#include "naomo/kinematics/bhuman2009.h"
#include "naomo/kinematics/camera_matrix.h"

namespace {

naomo::JointVector csvRow(const std::string& path, long row) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open '" + path + "'");
  std::string line;
  std::getline(in, line);
  if (line.rfind("timestamp_ms,headPan,headTilt", 0) != 0)
    throw std::runtime_error(path + ":1: not a B-Human 2009 joint_data_rad.csv header");
  for (long i = 0; std::getline(in, line); ++i) {
    if (i != row) continue;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::array<double, 22> b{};
    std::stringstream ss(line);
    std::string cell;
    std::getline(ss, cell, ',');  // timestamp
    for (std::size_t k = 0; k < 22; ++k) {
      if (!std::getline(ss, cell, ','))
        throw std::runtime_error(path + ":" + std::to_string(row + 2) + ": row has fewer than 23 columns");
      char* end = nullptr;
      b[k] = std::strtod(cell.c_str(), &end);
      if (cell.empty() || *end != '\0' || !std::isfinite(b[k]))
        throw std::runtime_error(path + ":" + std::to_string(row + 2) + ": column " +
                                 std::string(naomo::kBHuman2009JointNames[k]) + " is not a finite number");
    }
    return naomo::fromBHuman2009(b);
  }
  throw std::runtime_error(path + ": has no data row " + std::to_string(row));
}

int camera(int argc, char** argv) {
  return naomo_tool::guarded("camera", [&] {
    naomo_tool::Args a(argc, argv, {"json"});
    a.only({"model", "model-file", "model-dir", "joints", "csv", "row", "imu", "camera", "support", "torso", "json"});
    naomo::JointVector q{};
    if (a.has("csv")) {
      const auto r = naomo_tool::parseNumbers(a.get("row", "0"), "--row");
      if (r.size() != 1 || r[0] < 0 || r[0] != std::floor(r[0]))
        throw naomo_tool::UsageError("--row takes one index >= 0");
      q = csvRow(a.get("csv"), static_cast<long>(r[0]));
    } else if (a.has("joints")) {
      const auto v = naomo_tool::parseNumbers(a.get("joints"), "--joints");
      if (v.size() != naomo::kJointCount)
        throw naomo_tool::UsageError("--joints takes 26 angles in Aldebaran's order, got " + std::to_string(v.size()));
      for (std::size_t i = 0; i < v.size(); ++i) q[i] = static_cast<float>(v[i]);
    } else {
      throw naomo_tool::UsageError("give --joints or --csv with --row");
    }
    naomo::ImuAngles imu;
    if (a.has("imu")) {
      const auto v = naomo_tool::parseNumbers(a.get("imu"), "--imu");
      if (v.size() != 2) throw naomo_tool::UsageError("--imu takes angleX,angleY (rad)");
      imu = {v[0], v[1]};
    }
    const std::string cam = a.get("camera", "Bottom");
    if (cam != "Top" && cam != "Bottom") throw naomo_tool::UsageError("--camera is Top or Bottom, not '" + cam + "'");
    naomo::CameraMatrixOptions o;
    const std::string sup = a.get("support", "left");
    if (sup != "left" && sup != "right") throw naomo_tool::UsageError("--support is left or right");
    o.support = sup == "left" ? naomo::SupportFoot::Left : naomo::SupportFoot::Right;
    const std::string torso = a.get("torso", "imu");
    if (torso != "imu" && torso != "foot") throw naomo_tool::UsageError("--torso is imu or foot");
    o.torsoSource = torso == "imu" ? naomo::TorsoSource::Imu : naomo::TorsoSource::SupportFoot;
    const naomo::Kinematics kin = naomo_tool::loadKinematics(a, "V33");
    const Eigen::Isometry3d t = naomo::cameraToRobot(kin, q, imu, naomo::Calibration{},
                                                     cam == "Top" ? naomo::CameraId::Top : naomo::CameraId::Bottom, o);
    if (a.has("json")) {
      naomo_tool::printPoseJson(t);
      std::printf("\n");
    } else {
      std::printf("camera %s in the robot frame\n", cam.c_str());
      naomo_tool::printPoseText(t);
    }
    return 0;
  });
}
NAOKIT_COMMAND({"camera", "camera matrix in the robot frame from joint angles and IMU angles (--csv/--row or --joints)",
                camera});
}  // namespace
