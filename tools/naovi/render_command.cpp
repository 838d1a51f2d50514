// naovi render: synthetic YUV422 frames of the 2009 SPL field with ground truth (docs/vision.md).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli.h"
#include "naomo/kinematics/camera_matrix.h"
#include "naomo/model/robot_model.h"
#include "naovi/render/renderer.h"

namespace {

using namespace naovi;

int usage(FILE* f) {
  std::fprintf(f,
               "usage: naovi render --out DIR [--count N] [--seed S]\n"
               "         [--camera v3|v4|bhuman2009] [--width W --height H]\n"
               "         [--camera-height M] [--camera-x M] [--pitch RAD] [--yaw RAD] [--roll RAD]\n"
               "         [--observer X,Y,HEADING] [--ball X,Y | --no-ball] [--robot X,Y,red|blue]...\n"
               "         [--noise SIGMA] [--blur PASSES] [--gain G] [--offset O] [--cast DU,DV]\n"
               "         [--field-cfg FIELD.CFG] [--blue-at-positive-x] [--no-goals]\n"
               "         [--head YAW,PITCH [--nao V32|V33|V40|V50|V60] [--urdf-dir DIR] [--bottom]]\n"
               "Writes DIR/frame_NNN.yuyv (raw YUYV), frame_NNN.png (preview), frame_NNN_classes.pgm (one byte a\n"
               "luma sample: 0 none, 1 green, 2 white, 3 orange, 4 yellow, 5 blue, 6 red, 7 robotblue),\n"
               "frame_NNN_classes.png and frame_NNN.json (truth). Units: metres and radians; the camera pose is\n"
               "camera-to-robot (position (camera-x, 0, camera-height), yaw, pitch down, roll); the observer and\n"
               "the ball are in the field frame (origin at the centre, x towards the yellow goal). With --count\n"
               "above 1, what is not given is drawn per frame from the seed: observer pose on the field, ball\n"
               "position, yaw in [-0.6, 0.6], pitch in [0.05, 0.45].\n"
               "--head takes the camera pose from NaoMo's kinematics instead (HeadYaw, HeadPitch in rad,\n"
               "every other joint 0: standing straight; --bottom for the lower camera; URDFs from --urdf-dir or\n"
               "$NAOMO_MODEL_DIR); it replaces --camera-height, --camera-x, --pitch, --yaw and --roll.\n"
               "Defaults: V3 camera, 320x240, 0.5 m high, pitch 0.25, observer (0, 0, 0), ball at (1, 0).\n");
  return f == stdout ? 0 : 2;
}

std::vector<double> numbers(const std::string& opt, const std::string& s, std::size_t n) {
  std::vector<double> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(x))
      throw std::invalid_argument(opt + ": '" + item + "' is not a number");
    v.push_back(x);
  }
  if (v.size() != n) throw std::invalid_argument(opt + ": expected " + std::to_string(n) + " comma-separated values");
  return v;
}
double number(const std::string& opt, const std::string& s) { return numbers(opt, s, 1)[0]; }

int run(int argc, char** argv) {
  try {
    std::string out, cameraKind = "v3", fieldCfg;
    int count = 1, width = 0, height = 0, blur = 0;
    std::uint32_t seed = 1;
    double camH = 0.5, camX = 0.05, roll = 0, noise = 0, gain = 1, offset = 0, du = 0, dv = 0;
    std::optional<double> pitch, yaw;
    std::optional<Eigen::Vector3d> observer;
    std::optional<Eigen::Vector2d> ball;
    bool noBall = false, bluePositive = false, noGoals = false, bottom = false;
    std::optional<Eigen::Vector2d> head;
    std::string nao = "V33", urdfDir;
    std::vector<render::RobotSpec> robots;
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--help" || a == "-h") return usage(stdout);
      if (a == "--no-ball") {
        noBall = true;
        continue;
      }
      if (a == "--blue-at-positive-x") {
        bluePositive = true;
        continue;
      }
      if (a == "--no-goals") {
        noGoals = true;
        continue;
      }
      if (a == "--bottom") {
        bottom = true;
        continue;
      }
      if (i + 1 >= argc) throw std::invalid_argument("unknown option or missing value '" + a + "'");
      const std::string v = argv[++i];
      if (a == "--out")
        out = v;
      else if (a == "--count")
        count = static_cast<int>(number(a, v));
      else if (a == "--seed")
        seed = static_cast<std::uint32_t>(number(a, v));
      else if (a == "--camera")
        cameraKind = v;
      else if (a == "--width")
        width = static_cast<int>(number(a, v));
      else if (a == "--height")
        height = static_cast<int>(number(a, v));
      else if (a == "--camera-height")
        camH = number(a, v);
      else if (a == "--camera-x")
        camX = number(a, v);
      else if (a == "--pitch")
        pitch = number(a, v);
      else if (a == "--yaw")
        yaw = number(a, v);
      else if (a == "--roll")
        roll = number(a, v);
      else if (a == "--observer") {
        const auto n = numbers(a, v, 3);
        observer = Eigen::Vector3d(n[0], n[1], n[2]);
      } else if (a == "--ball") {
        const auto n = numbers(a, v, 2);
        ball = Eigen::Vector2d(n[0], n[1]);
      } else if (a == "--robot") {
        const auto c = v.rfind(',');
        if (c == std::string::npos) throw std::invalid_argument("--robot: expected X,Y,red|blue");
        const std::string team = v.substr(c + 1);
        if (team != "red" && team != "blue") throw std::invalid_argument("--robot: team must be red or blue");
        const auto n = numbers(a, v.substr(0, c), 2);
        robots.push_back({Eigen::Vector2d(n[0], n[1]), team == "red" ? render::Red : render::RobotBlue});
      } else if (a == "--noise")
        noise = number(a, v);
      else if (a == "--blur")
        blur = static_cast<int>(number(a, v));
      else if (a == "--gain")
        gain = number(a, v);
      else if (a == "--offset")
        offset = number(a, v);
      else if (a == "--cast") {
        const auto n = numbers(a, v, 2);
        du = n[0];
        dv = n[1];
      } else if (a == "--head") {
        const auto n = numbers(a, v, 2);
        head = Eigen::Vector2d(n[0], n[1]);
      } else if (a == "--nao")
        nao = v;
      else if (a == "--urdf-dir")
        urdfDir = v;
      else if (a == "--field-cfg")
        fieldCfg = v;
      else
        throw std::invalid_argument("unknown option '" + a + "'");
    }
    if (out.empty()) return usage(stderr);
    if (count < 1 || count > 100000) throw std::invalid_argument("--count must be in [1, 100000]");
    if (noise < 0 || blur < 0 || blur > 20) throw std::invalid_argument("--noise must be >= 0, --blur in [0, 20]");

    geometry::Intrinsics k;
    if (cameraKind == "v3")
      k = geometry::Intrinsics::naoV3(width ? width : 320, height ? height : 240);
    else if (cameraKind == "v4")
      k = geometry::Intrinsics::naoV4(width ? width : 320, height ? height : 240);
    else if (cameraKind == "bhuman2009") {
      k = geometry::Intrinsics::bhuman2009();
      if (width || height) k = k.scaled((width ? width : 640) / 640.0, (height ? height : 240) / 240.0);
    } else
      throw std::invalid_argument("--camera: unknown camera '" + cameraKind + "' (v3, v4, bhuman2009)");
    if (k.width % 2 || k.width < 2 || k.height < 1)
      throw std::invalid_argument("image size " + std::to_string(k.width) + "x" + std::to_string(k.height) +
                                  ": width must be even and positive");

    render::Scene base;
    if (!fieldCfg.empty()) base.field = render::FieldDims::fromBHumanConfig(fieldCfg);
    base.robots = robots;
    base.yellowAtPositiveX = !bluePositive;
    base.showGoals = !noGoals;
    base.hasBall = !noBall;
    base.lighting = {gain, offset, du, dv};
    base.effects.noiseSigma = noise;
    base.effects.blurPasses = blur;

    // The joint-angle path: NaoMo's camera matrix for a straight standing robot with the given head.
    std::optional<Eigen::Isometry3d> kinematicPose;
    if (head) {
      const auto version = naomo::versionFromName(nao);
      if (!version) throw std::invalid_argument("--nao: unknown version '" + nao + "'");
      const naomo::Kinematics kin(naomo::RobotModel::load(*version, urdfDir));
      naomo::JointVector q{};
      q[static_cast<std::size_t>(naomo::Joint::HeadYaw)] = static_cast<float>(head->x());
      q[static_cast<std::size_t>(naomo::Joint::HeadPitch)] = static_cast<float>(head->y());
      kinematicPose = naomo::cameraToRobot(kin, q, naomo::ImuAngles{}, naomo::Calibration{},
                                           bottom ? naomo::CameraId::Bottom : naomo::CameraId::Top);
    }

    std::filesystem::create_directories(out);
    std::mt19937 rng(seed);
    auto uni = [&](double lo, double hi) { return lo + (hi - lo) * (rng() / 4294967296.0); };
    const auto& f = base.field;
    for (int n = 0; n < count; ++n) {
      render::Scene s = base;
      s.effects.seed = seed + static_cast<std::uint32_t>(n);
      const bool vary = count > 1;
      s.observer = observer ? *observer
                   : vary   ? Eigen::Vector3d(uni(-f.halfLength, f.halfLength), uni(-f.halfWidth, f.halfWidth),
                                              uni(-3.14159, 3.14159))
                            : Eigen::Vector3d(0, 0, 0);
      s.ball = ball   ? *ball
               : vary ? Eigen::Vector2d(uni(-f.halfLength, f.halfLength), uni(-f.halfWidth, f.halfWidth))
                      : Eigen::Vector2d(1.0, 0.0);
      const double y = yaw ? *yaw : vary ? uni(-0.6, 0.6) : 0.0;
      const double p = pitch ? *pitch : vary ? uni(0.05, 0.45) : 0.25;
      const geometry::CameraModel cam(
          k, kinematicPose ? *kinematicPose : geometry::cameraPose(Eigen::Vector3d(camX, 0, camH), y, p, roll));
      Image img;
      render::Truth truth;
      render::renderScene(s, cam, img, truth);
      char stem[32];
      std::snprintf(stem, sizeof stem, "frame_%03d", n);
      const std::string dir = out + "/", name = stem;
      const int repeat = k.fx / k.fy > 1.5 ? 2 : 1;  // tall pixels shown at their real shape
      render::writeRaw(dir + name + ".yuyv", img.view());
      render::writePng(dir + name + ".png", img.view(), repeat);
      render::writePgm(dir + name + "_classes.pgm", truth.classes.data(), truth.width, truth.height);
      render::writeClassPng(dir + name + "_classes.png", truth.classes.data(), truth.width, truth.height, repeat);
      std::ofstream js(dir + name + ".json");
      js << render::truthToJson(truth, s, cam, name + ".yuyv", name + "_classes.pgm");
      if (!js) throw std::runtime_error(dir + name + ".json: write failed");
    }
    std::printf("wrote %d frame(s) of %dx%d to %s\n", count, k.width, k.height, out.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "naovi render: %s\n", e.what());
    return 2;
  }
}

}  // namespace

NAOKIT_COMMAND({"render", "render synthetic frames of the 2009 field with ground truth", run});
