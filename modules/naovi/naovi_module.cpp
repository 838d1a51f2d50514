// naovi_module: runs the low-level NaoVi on each new camera frame (event Camera/NewFrame) and publishes
// the results on the blackboard. Per frame of a configured camera C (Top, Bottom):
//   1. the camera model: intrinsics from the frame size (the B-Human 2009 CameraInfo for 640x240 frames
//      with pixel aspect 2, else the Nao V3 or V4 lens), the pose from, in this order of preference,
//      the recorded camera matrix `bhuman2009/CameraMatrix` (when replaying the B-Human 2009 log), the
//      kinematics of the joint sensors `Sensors/Joints` (+ torso angles from `Sensors/Imu`), or the fixed
//      pose of the parameters (what `naovi render` uses by default: 0.5 m high, pitch 0.25 rad);
//   2. detectFrame() (param.detect, default true): the detection pipeline, its Percepts published;
//   3. the low level: the horizon, the field boundary and the two-level scanline segmentation of the
//      pipeline's own stages (one segmentation per frame), or, with detection off (or failed), the
//      same stages here (CameraModel::horizon, findFieldBoundary with the LUT, ScanlineSegmenter);
//      the blobs of the runs (ScanlineBlobs, green skipped);
//   4. the keys NaoVi/C/Horizon, FieldBoundary, Runs, Blobs, Samples, FrameSequence, FrameTimestampMs,
//      Frames, Skipped, TimeUs, PoseSource, and Percepts, Ball, DetectUs, DetectError (docs/modules.md
//      lists them with their layout).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "frame_blob.h"
#include "module_util.h"
#include "naokit/memory/memory.h"
#include "naokit/module.h"
#include "naomo/kinematics/camera_matrix.h"
#include "naomo/model/robot_model.h"
#include "naovi/color/lut.h"
#include "naovi/detect/json.h"
#include "naovi/detect/pipeline.h"
#include "naovi/detect/robots.h"
#include "naovi/geometry/camera_model.h"
#include "naovi/scan/field_boundary.h"
#include "naovi/scan/scanlines.h"
#include "sensor_keys.h"

namespace {

using naokit::modules::FrameBlob;
namespace geo = naovi::geometry;
namespace scan = naovi::scan;

constexpr std::size_t kBoundaryFloats = 4 + 2 * scan::FieldBoundary::kMaxScanlines;

class NaoViModule : public naokit::Module {
 public:
  void configure() override {
    const auto& p = params();
    lutPath_ = naokit::modules::pathParam(p, "lut");
    if (lutPath_.empty()) throw naokit::ModuleError("module " + name() + ": parameter 'param.lut' is required");
    viewsPath_ = naokit::modules::pathParam(p, "robot_views");
    const std::string cams = p.getString("camera", "both");
    if (cams == "both") {
      cams_ = {naovi::CameraId::Top, naovi::CameraId::Bottom};
    } else {
      cams_ = {naokit::modules::parseCamera(cams, "module " + name() + ": param.camera")};
    }
    poseSource_ = p.getString("pose_source", "auto");
    if (poseSource_ != "auto" && poseSource_ != "matrix" && poseSource_ != "joints" && poseSource_ != "fixed")
      throw naokit::ModuleError("module " + name() +
                                ": param.pose_source must be auto, matrix, joints or fixed, got '" + poseSource_ + "'");
    lens_ = p.getString("lens", "auto");
    if (lens_ != "auto" && lens_ != "v3" && lens_ != "v4" && lens_ != "bhuman2009")
      throw naokit::ModuleError("module " + name() + ": param.lens must be auto, v3, v4 or bhuman2009, got '" + lens_ +
                                "'");
    fixedPos_ = {p.getDouble("camera_x", 0.0), 0.0, p.getDouble("camera_height", 0.5)};
    fixedYaw_ = p.getDouble("camera_yaw", 0.0);
    fixedPitch_ = p.getDouble("camera_pitch", 0.25);
    fixedRoll_ = p.getDouble("camera_roll", 0.0);
    urdfDir_ = naokit::modules::pathParam(p, "urdf_dir");
    nao_ = p.getString("nao", "V33");
    boundaryCfg_.scanlines = p.getInt("boundary_scanlines", 9);
    scanCfg_.lowerSpacing = p.getInt("lower_spacing", 4);
    scanCfg_.upperSpacing = p.getInt("upper_spacing", 16);
    scanCfg_.step = p.getInt("step", 1);
    detect_ = p.getBool("detect", true);
    try {
      scan::checkConfig(boundaryCfg_);
    } catch (const std::exception& e) {
      throw naokit::ModuleError("module " + name() + ": " + e.what());
    }
    for (auto c : cams_) {
      reads(naokit::modules::frameKey(c));
      for (const char* leaf :
           {"Horizon", "FieldBoundary", "Runs", "Blobs", "Samples", "FrameSequence", "FrameTimestampMs", "Frames",
            "Skipped", "TimeUs", "PoseSource", "Percepts", "Ball", "DetectUs", "DetectError"})
        writes(out(c, leaf));
    }
  }

  void init() override {
    try {
      lut_ = naovi::color::loadLut(lutPath_);
    } catch (const std::exception& e) {
      throw naokit::ModuleError("module " + name() + ": " + e.what());
    }
    bits_ = dynamic_cast<const naovi::color::BitLut*>(lut_.get());
    cube_ = dynamic_cast<const naovi::color::CubeLut*>(lut_.get());
    const int green = lut_->findClass("green");
    if (green == 0) throw naokit::ModuleError("module " + name() + ": LUT " + lutPath_ + " has no class 'green'");
    if (!viewsPath_.empty()) {
      try {
        views_ =
            std::make_shared<naovi::detect::RobotViewClassifier>(naovi::detect::RobotViewClassifier::load(viewsPath_));
      } catch (const std::exception& e) {
        throw naokit::ModuleError("module " + name() + ": param.robot_views: " + e.what());
      }
    }
    boundaryCfg_.greenClass = static_cast<scan::ClassIndex>(green);
    if (poseSource_ == "auto" || poseSource_ == "joints") {
      try {
        const auto v = naomo::versionFromName(nao_);
        if (!v) throw std::invalid_argument("param.nao: unknown Nao version '" + nao_ + "'");
        kin_ = std::make_unique<naomo::Kinematics>(naomo::RobotModel::load(*v, urdfDir_));
      } catch (const std::exception& e) {
        if (poseSource_ == "joints") throw naokit::ModuleError("module " + name() + ": " + e.what());
        std::fprintf(stderr, "%s: no kinematics (%s): the camera pose comes from a recorded matrix or param.camera_*\n",
                     name().c_str(), e.what());
      }
    }
    for (auto c : cams_) {
      PerCamera pc;
      pc.camera = c;
      pc.horizon = memory().floatVectorWriter(out(c, "Horizon"), 3, name());
      pc.boundary = memory().floatVectorWriter(out(c, "FieldBoundary"), kBoundaryFloats, name());
      pc.runs = memory().writer<std::int32_t>(out(c, "Runs"), name());
      pc.blobs = memory().writer<std::int32_t>(out(c, "Blobs"), name());
      pc.samples = memory().writer<std::int32_t>(out(c, "Samples"), name());
      pc.sequence = memory().writer<std::int32_t>(out(c, "FrameSequence"), name());
      pc.stampMs = memory().writer<float>(out(c, "FrameTimestampMs"), name());
      pc.framesOut = memory().writer<std::int32_t>(out(c, "Frames"), name());
      pc.skippedOut = memory().writer<std::int32_t>(out(c, "Skipped"), name());
      pc.timeUs = memory().writer<float>(out(c, "TimeUs"), name());
      pc.pose = memory().writer<std::string>(out(c, "PoseSource"), name());
      if (detect_) {
        memory().declareData(out(c, "Percepts"), naokit::ValueType::String, kPerceptsBytes, name());
        pc.percepts = memory().writer<std::string>(out(c, "Percepts"), name());
        pc.ball = memory().floatVectorWriter(out(c, "Ball"), 5, name());
        pc.detectUs = memory().writer<float>(out(c, "DetectUs"), name());
        memory().declareData(out(c, "DetectError"), naokit::ValueType::String, 1024, name());
        pc.detectError = memory().writer<std::string>(out(c, "DetectError"), name());
      }
      per_.push_back(std::move(pc));
    }
  }

  void cycle() override {
    for (auto& pc : per_) {
      if (!pc.reader && !resolve(pc)) continue;
      const std::uint64_t seq = pc.reader.sequence();
      if (seq == 0 || seq == pc.lastKeySeq) continue;
      pc.lastKeySeq = seq;
      naokit::HeldBinary held = pc.reader.hold();
      if (!held) continue;
      FrameBlob blob;
      std::string why;
      if (!naokit::modules::parseFrameBlob(held.data(), held.size(), blob, &why)) {
        if (!pc.warned) std::fprintf(stderr, "%s: %s: %s\n", name().c_str(), pc.reader.key().c_str(), why.c_str());
        pc.warned = true;
        continue;
      }
      process(pc, blob);
    }
  }

 private:
  struct PerCamera {
    naovi::CameraId camera = naovi::CameraId::Top;
    naokit::BinaryReader reader;
    std::uint64_t lastKeySeq = 0, lastFrameSeq = 0, nFrames = 0, nSkipped = 0;
    bool haveFrame = false, warned = false;
    int segW = 0, segH = 0;
    std::unique_ptr<scan::ScanlineSegmenter> seg;  // only when the pipeline is off or failed
    scan::FieldBoundary fb;
    scan::ScanlineBlobs blobsOf;
    naokit::FloatVectorWriter horizon, boundary;
    naokit::Writer<std::int32_t> runs, blobs, samples, sequence, framesOut, skippedOut;
    naokit::Writer<float> stampMs, timeUs;
    naokit::Writer<std::string> pose;
    std::string lastPose;
    // The detection pipeline (param.detect): its own instance per camera and frame size.
    std::unique_ptr<naovi::detect::Pipeline> pipeline;
    naokit::Writer<std::string> percepts, detectError;
    naokit::FloatVectorWriter ball;
    naokit::Writer<float> detectUs;
    bool detectFailed = false;
    int pipeW = 0, pipeH = 0;
    std::string json;
  };

  std::string out(naovi::CameraId c, const char* leaf) const {
    return std::string("NaoVi/") + naokit::modules::cameraName(c) + "/" + leaf;
  }

  bool resolve(PerCamera& pc) {
    const std::string key = naokit::modules::frameKey(pc.camera);
    if (!memory().info(key)) return false;
    pc.reader = memory().binaryReader(key);
    return true;
  }

  // Optional inputs, resolved once they appear.
  template <class R>
  bool lazyVector(R& r, const char* key) {
    if (r) return true;
    auto i = memory().info(key);
    if (!i || i->type != naokit::ValueType::FloatVector) return false;
    r = memory().floatVectorReader(key);
    return true;
  }

  geo::Intrinsics intrinsics(const naovi::ImageView& img) const {
    const bool bh = lens_ == "bhuman2009" || (lens_ == "auto" && img.width == 640 && img.height == 240 &&
                                              std::fabs(img.pixelAspect - 2.0f) < 1e-3f);
    if (bh) return geo::Intrinsics::bhuman2009();
    if (lens_ == "v4") return geo::Intrinsics::naoV4(img.width, img.height);
    return geo::Intrinsics::naoV3(img.width, img.height);
  }

  // The camera pose for this frame and where it came from.
  Eigen::Isometry3d pose(naovi::CameraId cam, std::string& source) {
    if (poseSource_ == "auto" || poseSource_ == "matrix") {
      auto i = memory().info("bhuman2009/CameraMatrix");
      if (i && i->sequence > 0 && i->type == naokit::ValueType::FloatVector) {
        const naokit::Value v = memory().getData("bhuman2009/CameraMatrix");
        const auto& f = v.asFloatVector();
        if (f.size() == 13 && f[12] != 0.0f) {
          Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
          for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) T.linear()(r, c) = f[static_cast<std::size_t>(3 * r + c)];
          T.translation() = Eigen::Vector3d(f[9], f[10], f[11]);
          source = "matrix";
          return T;
        }
      }
      if (poseSource_ == "matrix") throw std::runtime_error("no valid bhuman2009/CameraMatrix on the blackboard");
    }
    if ((poseSource_ == "auto" || poseSource_ == "joints") && kin_ && lazyVector(joints_, "Sensors/Joints")) {
      joints_.read(jointBuf_);
      if (joints_.sequence() > 0 && jointBuf_.size() >= naomo::kJointCount) {
        naomo::JointVector q{};
        for (std::size_t j = 0; j < naomo::kJointCount; ++j) q[j] = jointBuf_[j];
        naomo::ImuAngles imu;
        if (lazyVector(imu_, "Sensors/Imu") && imu_.sequence() > 0) {
          imu_.read(imuBuf_);
          if (imuBuf_.size() >= 8 && std::isfinite(imuBuf_[6]) && std::isfinite(imuBuf_[7])) {
            imu.roll = imuBuf_[6];
            imu.pitch = imuBuf_[7];
          }
        }
        source = "joints";
        return naomo::cameraToRobot(*kin_, q, imu, calib_, static_cast<naomo::CameraId>(cam));
      }
    }
    if (poseSource_ == "joints") throw std::runtime_error("no Sensors/Joints on the blackboard");
    source = "fixed";
    return geo::cameraPose(fixedPos_, fixedYaw_, fixedPitch_, fixedRoll_);
  }

  void process(PerCamera& pc, const FrameBlob& blob) {
    const auto t0 = std::chrono::steady_clock::now();
    const naovi::ImageView& img = blob.image;
    // (t0: the low level's time when it runs here.)
    if (pc.haveFrame && blob.sequence > pc.lastFrameSeq + 1) pc.nSkipped += blob.sequence - pc.lastFrameSeq - 1;
    pc.haveFrame = true;
    pc.lastFrameSeq = blob.sequence;
    std::string source;
    const geo::CameraModel camera(intrinsics(img), pose(pc.camera, source));
    // With detection on, the pipeline's own horizon, boundary and scanline stages are the low level
    // published here (the frame is segmented once); with detection off or failed, the same stages
    // run here on the module's own segmenter.
    const bool viaPipeline = detect_ && detectFrame(pc, img, camera, blob.sequence);
    geo::Horizon h;
    const scan::FieldBoundary* fbp;
    const scan::ScanlineSegmenter* segp;
    double us;
    if (viaPipeline) {
      const auto t1 = std::chrono::steady_clock::now();
      const naovi::detect::Pipeline& pl = *pc.pipeline;
      h = pl.horizon();
      fbp = &pl.boundary();
      segp = &pl.segmenter();
      pc.blobsOf.form(*segp, boundaryCfg_.greenClass);
      const auto& last = pl.times().last_ns;
      us = 1e-3 * static_cast<double>(last[static_cast<int>(naovi::detect::Stage::Horizon)] +
                                      last[static_cast<int>(naovi::detect::Stage::Boundary)] +
                                      last[static_cast<int>(naovi::detect::Stage::Scanlines)]) +
           std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t1).count();
    } else {
      if (!pc.seg || pc.segW != img.width || pc.segH != img.height) {
        pc.seg = std::make_unique<scan::ScanlineSegmenter>(img.width, img.height, scanCfg_);
        pc.segW = img.width;
        pc.segH = img.height;
      }
      h = camera.horizon();
      if (bits_) {
        const auto cls = scan::lutClassifier(*bits_);
        pc.fb = scan::findFieldBoundary(img, camera, cls, boundaryCfg_);
        pc.seg->segment(img, pc.fb, cls);
      } else {
        const auto cls = scan::lutClassifier(*cube_);
        pc.fb = scan::findFieldBoundary(img, camera, cls, boundaryCfg_);
        pc.seg->segment(img, pc.fb, cls);
      }
      pc.blobsOf.form(*pc.seg, boundaryCfg_.greenClass);
      fbp = &pc.fb;
      segp = pc.seg.get();
      us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    }
    const scan::FieldBoundary& fb = *fbp;

    const float hz[3] = {static_cast<float>(h.kase), static_cast<float>(h.line.vLeft),
                         static_cast<float>(h.line.vRight)};
    pc.horizon.write(hz, 3, img.timestamp_us);
    float b[kBoundaryFloats];
    b[0] = static_cast<float>(fb.status);
    b[1] = static_cast<float>(fb.found);
    b[2] = static_cast<float>(fb.ransac.vLeft);
    b[3] = static_cast<float>(fb.ransac.vRight);
    for (int i = 0; i < scan::FieldBoundary::kMaxScanlines; ++i) {
      const bool used = i < fb.scanlines;
      b[4 + 2 * i] = used ? static_cast<float>(fb.u[static_cast<std::size_t>(i)]) : -1.0f;
      b[5 + 2 * i] = used ? static_cast<float>(fb.v[static_cast<std::size_t>(i)]) : -1.0f;
    }
    pc.boundary.write(b, kBoundaryFloats, img.timestamp_us);
    const std::int64_t t = img.timestamp_us;
    pc.runs.write(segp->runCount(), t);
    pc.blobs.write(pc.blobsOf.blobCount(), t);
    pc.samples.write(static_cast<std::int32_t>(segp->samples()), t);
    pc.stampMs.write(static_cast<float>(static_cast<double>(t) * 1e-3), t);
    pc.timeUs.write(static_cast<float>(us), t);
    if (source != pc.lastPose) pc.pose.write(pc.lastPose = source, t);
    pc.skippedOut.write(static_cast<std::int32_t>(pc.nSkipped), t);
    ++pc.nFrames;
    // Written last: a reader that sees FrameSequence/Frames change sees this frame's results.
    pc.sequence.write(static_cast<std::int32_t>(blob.sequence), t);
    pc.framesOut.write(static_cast<std::int32_t>(pc.nFrames), t);
  }

  // ===== DETECTION PIPELINE HOOK =====
  // The detection pipeline (include/naovi/detect/pipeline.h: blobs, ball, goals, lines, robots, visual
  // sonar) on this frame, its Percepts published as NaoVi/C/Percepts (JSON, the line format of
  // `naovi detect --json`) and NaoVi/C/Ball (found, u, v, radius, confidence), its time as DetectUs.
  // Its horizon, boundary and scanline stages are also the low level that process() publishes (one
  // segmentation per frame). An exception from the pipeline is published once in NaoVi/C/DetectError
  // and detection stays off for that camera; the low level goes on, computed by process() itself.
  // Returns true when the pipeline ran on this frame.
  bool detectFrame(PerCamera& pc, const naovi::ImageView& img, const geo::CameraModel& camera, std::uint64_t seq) {
    if (pc.detectFailed) return false;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      if (!pc.pipeline || pc.pipeW != img.width || pc.pipeH != img.height) {
        naovi::detect::PipelineConfig cfg;
        cfg.scan = scanCfg_;
        cfg.boundary = boundaryCfg_;
        cfg.robotViews = views_;
        pc.pipeline = std::make_unique<naovi::detect::Pipeline>(img.width, img.height, *lut_, cfg);
        pc.pipeW = img.width;
        pc.pipeH = img.height;
      }
      const naovi::detect::Percepts& p = pc.pipeline->process(img, &camera);
      naovi::detect::JsonFrame jf;
      jf.index = static_cast<std::int64_t>(seq);
      jf.width = img.width;
      jf.height = img.height;
      pc.json = naovi::detect::perceptsToJson(p, jf);
      if (pc.json.size() > kPerceptsBytes) pc.json = "{\"error\": \"percepts longer than the key's capacity\"}";
      pc.percepts.write(pc.json, img.timestamp_us);
      const float ball[5] = {p.ball ? 1.0f : 0.0f, p.ball ? static_cast<float>(p.ball->u) : 0.0f,
                             p.ball ? static_cast<float>(p.ball->v) : 0.0f,
                             p.ball ? static_cast<float>(p.ball->radius) : 0.0f,
                             p.ball ? static_cast<float>(p.ball->confidence) : 0.0f};
      pc.ball.write(ball, 5, img.timestamp_us);
    } catch (const std::exception& e) {
      pc.detectFailed = true;
      std::string msg = std::string("detection pipeline: ") + e.what();
      if (msg.size() > 1000) msg.resize(1000);
      pc.detectError.write(msg);
      std::fprintf(stderr, "%s: %s (detection off for this camera)\n", name().c_str(), msg.c_str());
    }
    pc.detectUs.write(
        static_cast<float>(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count()),
        img.timestamp_us);
    return !pc.detectFailed;
  }

  static constexpr std::size_t kPerceptsBytes = 16384;
  bool detect_ = true;
  std::string lutPath_, viewsPath_, poseSource_, lens_, urdfDir_, nao_;
  std::shared_ptr<const naovi::detect::RobotViewClassifier> views_;  // param.robot_views; null: views unknown
  std::vector<naovi::CameraId> cams_;
  Eigen::Vector3d fixedPos_{0, 0, 0.5};
  double fixedYaw_ = 0, fixedPitch_ = 0.25, fixedRoll_ = 0;
  scan::FieldBoundaryConfig boundaryCfg_;
  scan::ScanlineConfig scanCfg_;
  std::unique_ptr<naovi::color::Classifier> lut_;
  const naovi::color::BitLut* bits_ = nullptr;
  const naovi::color::CubeLut* cube_ = nullptr;
  std::unique_ptr<naomo::Kinematics> kin_;
  naomo::Calibration calib_;
  naokit::FloatVectorReader joints_, imu_;
  std::vector<float> jointBuf_, imuBuf_;
  std::vector<PerCamera> per_;
};

}  // namespace

extern "C" NAOKIT_MODULE_EXPORT const naokit::ModuleDescriptor* naokit_module_entry() {
  return naokit::describeModule<NaoViModule>("NaoViModule");
}
