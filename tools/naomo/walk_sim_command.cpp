// naomo walk-sim --backend mujoco|kinematic --scenario straight|turn|diagonal|arc|start-stop|push|getup|kick
//   [--distance M] [--speed V] [--turn-rate W] [--radius R] [--cycles N] [--push-force N]
//   [--cycle-ms 20] [--model V40] [--mjcf FILE] [--plot FILE.png] [--json] [--trace]
// (--torque-scale K: the servos' torque limits times K, for sensitivity studies only.)
// (--peak-budget S: each motor's thermal budget at its peak torque, s; 0 = rated torque only.)
// (getup, MuJoCo: --start-yaw/--start-roll/--start-pitch RAD turn both lying start poses.)
// (--trace: every state change of the controller on stderr.) Exit code 3 when the robot fell.
// Runs NaoMo's MotionController (the walk, the automaton, the safety layer) against a simulated robot
// through the JointBackend interface, exactly as on the robot, and measures what happened. With MuJoCo
// the figures are ground truth from the physics (distance, heading, falls, the cart-table ZMP of the
// simulated centre of mass against the feet actually on the ground); with the kinematic simulation
// (no physics) they come from the walk's own odometry and plan. See docs/simulation.md.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "cli.h"
#include "common.h"
#include "naomo/dcm/kinematic_sim.h"
#include "naomo/kinematics/balance.h"
#include "naomo/motion/motion_controller.h"
#ifdef NAOMO_HAVE_MUJOCO
#include "naomo/sim/mujoco_backend.h"
#include "naomo/sim/walk_plot.h"
#endif

namespace {

using naomo::motion::MotionController;
using naomo::motion::MotionState;

constexpr double kPi = 3.14159265358979323846;

std::string jsonEscape(const std::string& in) {
  std::string out;
  for (char c : in) {
    if (c == '"' || c == '\\')
      out += '\\', out += c;
    else if (static_cast<unsigned char>(c) < 0x20)
      out += ' ';
    else
      out += c;
  }
  return out;
}

double wrap(double a) {
  while (a > kPi) a -= 2 * kPi;
  while (a < -kPi) a += 2 * kPi;
  return a;
}

// How far q lies outside the model's limits (HeadPitch against HeadYaw included), rad.
double limitViolation(const naomo::Kinematics& kin, const naomo::JointVector& q) {
  double worst = 0;
  for (std::size_t i = 0; i < naomo::kJointCount; ++i) {
    const auto& j = kin.model().joint(naomo::kJointNames[i]);
    double lo = j.lower, hi = j.upper;
    if (static_cast<naomo::Joint>(i) == naomo::Joint::HeadPitch) {
      const auto r = naomo::headPitchLimits(q[naomo::index(naomo::Joint::HeadYaw)]);
      lo = std::max(lo, r.first), hi = std::min(hi, r.second);
    }
    const double v = q[i];
    if (!std::isfinite(v)) return std::numeric_limits<double>::infinity();
    worst = std::max({worst, lo - v, v - hi});
  }
  return worst;
}

struct Result {
  bool fell = false, completed = false;
  double distance = 0, time = 0, speed = 0, turnRate = 0, heading = 0, lateral = 0;
  double steadySpeed = 0, steadyTurn = 0;
  std::uint64_t zmpCycles = 0, zmpInside = 0;
  double plannedRatio = -1;
  double maxViolation = 0;
  double minZmpMargin = std::numeric_limits<double>::infinity();
  int startStopDone = 0;
  std::string note;
  double fallTime = -1;
  // getup
  bool frontOk = false, backOk = false;
  double frontTime = -1, backTime = -1;
  // kick: measured ZMP in the Kick state (all, and with one foot only on the ground), the ball
  std::uint64_t kickZmpCycles = 0, kickZmpInside = 0, kickSingleCycles = 0, kickSingleInside = 0;
  double kickMinMargin = std::numeric_limits<double>::infinity();
  double kickTime = -1, ballSpeed = 0, ballDistance = 0, ballDirection = 0;
  bool kickDone = false, hasBall = false;
};

class Runner {
 public:
  Runner(const naomo::Kinematics& kin, naomo::dcm::JointBackend& backend, int cycleMs, bool physics)
      : kin_(kin), backend_(backend), physics_(physics), cycleMs_(cycleMs) {
    restartController();
  }
  // A fresh controller (as when the robot is switched on where it lies).
  void restartController() {
    naomo::motion::MotionConfig cfg;
    cfg.cycleMs = cycleMs_;
    mc_ = std::make_unique<MotionController>(kin_, cfg);
    lastState_ = MotionState::Init;
    lastEvent_.clear();
  }
  MotionController& mc() { return *mc_; }
  double dt() const { return mc_->dt(); }
  double t() const { return static_cast<double>(cycles_) * dt(); }
#ifdef NAOMO_HAVE_MUJOCO
  void setSim(naomo::sim::MuJoCoBackend* s) { sim_ = s; }
#endif

  // One motion cycle; records the metrics. Returns false when the backend failed.
  bool cycle(bool walking) {
    const auto st = backend_.cycle(frame_, 100);
    if (st != naomo::dcm::CycleStatus::Ok) {
      error_ = std::string("backend: ") + naomo::dcm::toString(st) + ": " + backend_.lastError();
      return false;
    }
    mc_->cycle(frame_, backend_);
    ++cycles_;
    if (trace_ && (mc_->state() != lastState_ || mc_->status().lastEvent != lastEvent_)) {
      lastState_ = mc_->state();
      lastEvent_ = mc_->status().lastEvent;
      std::fprintf(stderr, "t=%7.2f s  state %-8s  roll %+.2f pitch %+.2f  fsr %.2f kg  %s\n", t(),
                   naomo::motion::toString(lastState_), frame_.angles[0], frame_.angles[1], fsrTotal(),
                   lastEvent_.c_str());
    }
#ifdef NAOMO_HAVE_MUJOCO
    if (trace_ && sim_ && cycles_ % 10 == 0) {
      const auto tr = sim_->truth();
      int worst = 0;
      float err = 0;
      for (std::size_t i = 0; i < naomo::kJointCount; ++i) {
        const float e = std::fabs(mc_->lastCommand()[i] - frame_.position[i]);
        if (e > err) err = e, worst = static_cast<int>(i);
      }
      std::fprintf(stderr, "  t=%6.2f roll %+.2f pitch %+.2f com z %.3f  worst tracking %s %.2f rad  floor: %s\n", t(),
                   tr.roll, tr.pitch, tr.com.z(),
                   std::string(naomo::kJointNames[static_cast<std::size_t>(worst)]).c_str(), err,
                   sim_->floorContacts().c_str());
    }
#endif
    // Excesses below 1e-6 rad are the float rounding of the limits themselves (float JointVector
    // against the model's double limits), not commands outside them.
    const double v = limitViolation(kin_, mc_->lastCommand());
    if (v > 1e-6) res.maxViolation = std::max(res.maxViolation, v);
    const auto& ms = mc_->status();
    if (walking && ms.state == MotionState::Walk) {
      ++plannedCycles_;
      plannedInside_ += ms.zmpInside ? 1 : 0;
    }
#ifdef NAOMO_HAVE_MUJOCO
    if (sim_) {
      const auto tr = sim_->truth();
      if (sim_->maxCommandLimitViolation() > 1e-6)
        res.maxViolation = std::max(res.maxViolation, sim_->maxCommandLimitViolation());
      history_.push_back(tr);
      if (history_.size() > 5) history_.erase(history_.begin());
      if (history_.size() == 5) {
        // Cart-table ZMP of the simulated CoM two cycles ago (accelerations over +-2 cycles).
        const auto& a = history_[0];
        const auto& b = history_[2];
        const auto& c = history_[4];
        const double h = 2 * dt();
        const Eigen::Vector3d acc = (c.com - 2 * b.com + a.com) / (h * h);
        const Eigen::Vector2d zmp = naomo::zmpCartTable(b.com, acc);
        std::vector<Eigen::Vector2d> pts;
        for (int k = 0; k < 4; ++k) {
          if (b.leftFootContact) pts.push_back(b.soleCorners[static_cast<std::size_t>(k)]);
          if (b.rightFootContact) pts.push_back(b.soleCorners[static_cast<std::size_t>(4 + k)]);
        }
        const auto poly = naomo::convexHull(pts);
        if (ms.state == MotionState::Kick && poly.size() >= 3) {
          const auto stab = naomo::checkStability(poly, zmp);
          ++res.kickZmpCycles;
          res.kickZmpInside += stab.stable ? 1 : 0;
          res.kickMinMargin = std::min(res.kickMinMargin, stab.margin);
          if (b.leftFootContact != b.rightFootContact) {
            ++res.kickSingleCycles;
            res.kickSingleInside += stab.stable ? 1 : 0;
          }
        }
        if (walking && ms.state == MotionState::Walk && poly.size() >= 3) {
          const auto stab = naomo::checkStability(poly, zmp);
          ++res.zmpCycles;
          res.zmpInside += stab.stable ? 1 : 0;
          res.minZmpMargin = std::min(res.minZmpMargin, stab.margin);
        }
        if (plot_) plotSamples_.push_back({b.time_s, b.com.head<2>(), zmp, poly});
      }
      const bool down = std::fabs(tr.roll) > 0.8 || std::fabs(tr.pitch) > 0.8 || tr.otherContact;
      if (down && watchFalls_ && !res.fell) {
        res.fell = true;
        res.fallTime = tr.time_s;
      }
    }
#endif
    if (!physics_ && watchFalls_ && (ms.state == MotionState::Falling || ms.state == MotionState::Lying) && !res.fell) {
      res.fell = true;
      res.fallTime = t();
    }
    return true;
  }

  // Where the robot is: ground truth with physics, the walk's odometry otherwise.
  void pose(double& x, double& y, double& theta) const {
#ifdef NAOMO_HAVE_MUJOCO
    if (sim_) {
      const auto tr = sim_->truth();
      x = tr.com.x(), y = tr.com.y(), theta = tr.yaw;
      return;
    }
#endif
    const auto& o = mc_->status().odometry;
    x = o.x, y = o.y, theta = o.theta;
  }

  double plannedRatio() const {
    return plannedCycles_ ? static_cast<double>(plannedInside_) / static_cast<double>(plannedCycles_) : -1;
  }
  const std::string& error() const { return error_; }
  const naomo::dcm::SensorFrame& frame() const { return frame_; }
  void enablePlot() { plot_ = true; }
  void enableTrace() { trace_ = true; }
  float fsrTotal() const {
    float f = 0;
    for (float v : frame_.fsr) f += v;
    return f;
  }
  void watchFalls(bool on) { watchFalls_ = on; }
#ifdef NAOMO_HAVE_MUJOCO
  const std::vector<naomo::sim::WalkPlotSample>& plotSamples() const { return plotSamples_; }
#endif
  Result res;

 private:
  const naomo::Kinematics& kin_;
  naomo::dcm::JointBackend& backend_;
  bool physics_;
  int cycleMs_;
  std::unique_ptr<MotionController> mc_;
  naomo::dcm::SensorFrame frame_;
  std::uint64_t cycles_ = 0, plannedCycles_ = 0, plannedInside_ = 0;
  std::string error_;
  bool plot_ = false, watchFalls_ = true, trace_ = false;
  MotionState lastState_ = MotionState::Init;
  std::string lastEvent_;
#ifdef NAOMO_HAVE_MUJOCO
  naomo::sim::MuJoCoBackend* sim_ = nullptr;
  std::vector<naomo::sim::SimTruth> history_;
  std::vector<naomo::sim::WalkPlotSample> plotSamples_;
#endif
};

struct Scenario {
  std::string name;
  double vx = 0, vy = 0, omega = 0;
  double distance = 0;  // m along the path (0: run for `duration`)
  double duration = 0;  // s of walking
  int cycles = 0;       // start-stop
  double pushForce = 0;
};

// Waits (at most maxS) until the controller stands; returns false on failure.
bool settleStanding(Runner& r, double maxS, bool walking) {
  const double end = r.t() + maxS;
  while (r.t() < end) {
    if (!r.cycle(walking)) return false;
    if (r.mc().state() == MotionState::Stand && r.mc().walk().standing()) return true;
    if (r.res.fell) return true;
  }
  return true;
}

int walkSim(int argc, char** argv) {
  return naomo_tool::guarded("walk-sim", [&] {
    naomo_tool::Args a(argc, argv, {"json", "trace"});
    a.only({"backend",  "scenario",     "distance",    "speed",     "turn-rate",  "radius",     "cycles", "push-force",
            "cycle-ms", "model",        "model-file",  "model-dir", "mjcf",       "plot",       "json",   "max-time",
            "trace",    "torque-scale", "peak-budget", "start-yaw", "start-roll", "start-pitch"});
    const std::string backendName = a.get("backend", "mujoco");
    const std::string scenario = a.require("scenario");
    auto num = [&](const char* k, double def) {
      if (!a.has(k)) return def;
      const auto v = naomo_tool::parseNumbers(a.get(k), std::string("--") + k);
      if (v.size() != 1) throw naomo_tool::UsageError(std::string("--") + k + " takes one number");
      return v[0];
    };
    const int cycleMs = static_cast<int>(num("cycle-ms", 20));
    if (cycleMs != 10 && cycleMs != 12 && cycleMs != 20)
      throw naomo_tool::UsageError("--cycle-ms must be 10, 12 or 20");
    const naomo::Kinematics kin = naomo_tool::loadKinematics(a);

    Scenario sc;
    sc.name = scenario;
    const double speed = num("speed", scenario == "diagonal" ? 0.1 : 0.15);
    if (!(speed > 0)) throw naomo_tool::UsageError("--speed must be positive");
    if (scenario == "straight") {
      sc.vx = speed, sc.distance = num("distance", 3.0);
    } else if (scenario == "turn") {
      sc.omega = num("turn-rate", 0.5), sc.duration = num("max-time", 2 * kPi / std::max(0.1, std::fabs(sc.omega)));
    } else if (scenario == "diagonal") {
      sc.vx = speed * std::sqrt(0.5), sc.vy = speed * std::sqrt(0.5), sc.distance = num("distance", 1.0);
    } else if (scenario == "arc") {
      const double radius = num("radius", 1.0);
      sc.vx = speed, sc.omega = speed / radius, sc.distance = num("distance", 2.0);
    } else if (scenario == "start-stop") {
      sc.vx = speed, sc.cycles = static_cast<int>(num("cycles", 20)), sc.duration = 2.0;
    } else if (scenario == "push") {
      sc.vx = speed, sc.duration = 6.0, sc.pushForce = num("push-force", 10.0);
    } else if (scenario != "getup" && scenario != "kick") {
      throw naomo_tool::UsageError("unknown scenario '" + scenario +
                                   "' (known: straight, turn, diagonal, arc, start-stop, push, getup, kick)");
    }

    std::unique_ptr<naomo::dcm::JointBackend> backend;
#ifdef NAOMO_HAVE_MUJOCO
    naomo::sim::MuJoCoBackend* sim = nullptr;
#endif
    naomo::motion::WalkEngine probe(kin, naomo::motion::WalkParameters{}, cycleMs * 1e-3);
    const naomo::JointVector stand = probe.standPose();
    if (backendName == "mujoco") {
#ifdef NAOMO_HAVE_MUJOCO
      naomo::sim::MuJoCoOptions o;
      const std::string model = a.get("model", "V40");
      // The kick runs in the scene with the ball in front of the right foot.
      o.modelFile = a.has("mjcf")
                        ? a.get("mjcf")
                        : naomo_tool::modelDir(a) + "/mjcf/nao" + model + (scenario == "kick" ? "_ball" : "") + ".xml";
      o.period_us = cycleMs * 1000;
      o.torqueScale = num("torque-scale", 1.0);
      o.peakBudget_s = num("peak-budget", o.peakBudget_s);
      auto s = std::make_unique<naomo::sim::MuJoCoBackend>(o);
      sim = s.get();
      if (scenario == "getup")
        s->reset(naomo::sim::StartPose::LyingFront, naomo::sim::MuJoCoBackend::lyingPose(), 0.1f, num("start-yaw", 0.0),
                 num("start-roll", 0.0), num("start-pitch", 0.0));
      else
        s->reset(naomo::sim::StartPose::Standing, stand, 1.0f);
      backend = std::move(s);
#else
      throw naomo_tool::UsageError("this build has no MuJoCo backend (host builds with libmujoco-dev only)");
#endif
    } else if (backendName == "kinematic") {
      naomo::dcm::KinematicSimOptions o;
      o.period_us = cycleMs * 1000;
      o.initialPosition = stand;
      o.initialStiffness = 1.0f;
      o.massKg = static_cast<float>(kin.totalMass());
      backend = std::make_unique<naomo::dcm::KinematicSim>(o);
    } else {
      throw naomo_tool::UsageError("unknown backend '" + backendName + "' (known: mujoco, kinematic)");
    }
    const bool physics = backendName == "mujoco";
    Runner r(kin, *backend, cycleMs, physics);
#ifdef NAOMO_HAVE_MUJOCO
    r.setSim(sim);
#endif
    const bool plot = a.has("plot");
    if (plot) r.enablePlot();
    if (a.has("trace")) r.enableTrace();
    Result& res = r.res;
    auto fail = [&]() -> int {
      std::fprintf(stderr, "naomo walk-sim: %s\n", r.error().c_str());
      return 1;
    };

    if (scenario == "getup") {
      // Lying on the front, then on the back: the controller must notice and stand up by itself.
      r.watchFalls(false);
      for (int side = 0; side < 2; ++side) {
        auto* ks = dynamic_cast<naomo::dcm::KinematicSim*>(backend.get());
#ifdef NAOMO_HAVE_MUJOCO
        if (side == 1 && sim)
          sim->reset(naomo::sim::StartPose::LyingBack, naomo::sim::MuJoCoBackend::lyingPose(), 0.1f,
                     num("start-yaw", 0.0), num("start-roll", 0.0), num("start-pitch", 0.0));
#endif
        if (side == 1) r.restartController();
        if (ks) ks->setTorsoAngles(0.0f, side == 0 ? 1.5f : -1.5f);
        const double t0 = r.t();
        bool sawStandUp = false, ok = false;
        double upright = 0;
        while (r.t() - t0 < 20.0) {
          if (!r.cycle(false)) return fail();
          const auto st = r.mc().state();
          sawStandUp = sawStandUp || st == MotionState::StandUp;
          if (ks && sawStandUp && st != MotionState::StandUp) ks->setTorsoAngles(0, 0);
          bool up = st == MotionState::Stand && sawStandUp;
#ifdef NAOMO_HAVE_MUJOCO
          if (sim) {
            const auto tr = sim->truth();
            up = up && std::fabs(tr.roll) < 0.3 && std::fabs(tr.pitch) < 0.3 && tr.leftFootContact &&
                 tr.rightFootContact && !tr.otherContact;
          }
#endif
          upright = up ? upright + r.dt() : 0;
          if (upright >= 1.0) {
            ok = true;
            break;
          }
        }
        (side == 0 ? res.frontOk : res.backOk) = ok;
        (side == 0 ? res.frontTime : res.backTime) = ok ? r.t() - t0 - 1.0 : -1;
        if (ks) {
          // A new lying phase for the kinematic simulation: relax, then lie on the back.
          r.mc().relax();
          for (int k = 0; k < 10; ++k)
            if (!r.cycle(false)) return fail();
        }
      }
      res.completed = res.frontOk && res.backOk;
      if (!physics) res.note = "kinematic backend: lying faked through the IMU angles; proves the automaton only";
      res.fell = !res.completed;
    } else if (scenario == "kick") {
      // Stand, kick forward with the right foot, stand again; the ball (MuJoCo) lies in front of it.
      if (!settleStanding(r, 4.0, false)) return fail();
      Eigen::Vector3d ball0(0, 0, 0);
#ifdef NAOMO_HAVE_MUJOCO
      if (sim) {
        const auto tr = sim->truth();
        res.hasBall = tr.hasBall;
        ball0 = tr.ballPos;
      }
#endif
      const auto rep = r.mc().kick(naomo::motion::KickFoot::Right);
      if (!rep.accepted) res.note = rep.message;
      const double t0 = r.t();
      bool sawKick = false;
      while (!res.fell && r.t() - t0 < 8.0) {
        if (!r.cycle(false)) return fail();
        const auto st = r.mc().state();
        if (st == MotionState::Kick) sawKick = true;
#ifdef NAOMO_HAVE_MUJOCO
        if (sim && res.hasBall) res.ballSpeed = std::max(res.ballSpeed, sim->truth().ballVel.head<2>().norm());
#endif
        if (sawKick && st == MotionState::Stand) {
          res.kickDone = true;
          res.kickTime = r.t() - t0;
          break;
        }
      }
      // Stand for 2 s more (no fall), while the ball rolls.
      const double t1 = r.t();
      while (!res.fell && r.t() - t1 < 2.0) {
        if (!r.cycle(false)) return fail();
#ifdef NAOMO_HAVE_MUJOCO
        if (sim && res.hasBall) res.ballSpeed = std::max(res.ballSpeed, sim->truth().ballVel.head<2>().norm());
#endif
      }
#ifdef NAOMO_HAVE_MUJOCO
      if (sim && res.hasBall) {
        const Eigen::Vector3d d = sim->truth().ballPos - ball0;
        res.ballDistance = d.head<2>().norm();
        res.ballDirection = std::atan2(d.y(), d.x());
      }
#endif
      res.time = r.t() - t0;
      res.completed = res.kickDone && !res.fell;
      if (!physics) res.note = "kinematic backend: no ball, no physics";
    } else {
      // Stand first (the controller's Init), then walk.
      if (!settleStanding(r, 4.0, false)) return fail();
      double x0, y0, th0;
      r.pose(x0, y0, th0);
      const double maxT = sc.distance > 0 ? sc.distance / std::hypot(sc.vx, sc.vy) * 2.5 + 10 : sc.duration;
      // Distance: the CoM's path sampled every 0.6 s (two steps, so the sideways sway of each step does
      // not count), plus the last piece; for straight and diagonal walks the displacement.
      const bool along = sc.omega == 0 && sc.cycles == 0;
      double yaw = 0, prevTh = th0, path = 0, px = x0, py = y0, sampleT = 0;
      double walkTime = 0;
      auto distance = [&](double x, double y) {
        return along ? std::hypot(x - x0, y - y0) : path + std::hypot(x - px, y - py);
      };
      double travelled = 0;
      // Steady state: from kSteadyAfter of walking to the stop request (no acceleration phase).
      constexpr double kSteadyAfter = 1.5;
      double steadyT = -1, steadyYaw = 0, steadyDist = 0;
      auto track = [&]() {
        double x, y, th;
        r.pose(x, y, th);
        yaw += wrap(th - prevTh);
        prevTh = th;
        travelled = distance(x, y);
        if (r.t() - sampleT >= 0.6) {
          path += std::hypot(x - px, y - py);
          px = x, py = y, sampleT = r.t();
        }
      };
      if (sc.cycles > 0) {
        for (int c = 0; c < sc.cycles && !res.fell; ++c) {
          r.mc().setWalkVelocity(sc.vx, sc.vy, sc.omega);
          const double t1 = r.t();
          while (r.t() - t1 < sc.duration && !res.fell) {
            if (!r.cycle(true)) return fail();
            track();
            walkTime += r.dt();
          }
          r.mc().setWalkVelocity(0, 0, 0);
          const double t2 = r.t();
          while (!res.fell && r.t() - t2 < 6.0) {
            if (!r.cycle(true)) return fail();
            track();
            if (r.mc().state() == MotionState::Stand && r.mc().walk().standing() && r.t() - t2 > 0.5) break;
          }
          if (!res.fell && r.mc().walk().standing()) ++res.startStopDone;
        }
        res.completed = res.startStopDone == sc.cycles;
      } else {
        const auto rep = r.mc().setWalkVelocity(sc.vx, sc.vy, sc.omega);
        if (rep.clamped) res.note = rep.message;
        if (!physics && sc.pushForce > 0) res.note += "kinematic backend: no push (no physics)";
        bool pushed = false;
        while (!res.fell && walkTime < maxT) {
          if (!r.cycle(true)) return fail();
          walkTime += r.dt();
          track();
          if (steadyT < 0 && walkTime >= kSteadyAfter) steadyT = walkTime, steadyYaw = yaw, steadyDist = travelled;
#ifdef NAOMO_HAVE_MUJOCO
          if (sim && sc.pushForce > 0 && !pushed && walkTime >= 3.0) {
            sim->push(Eigen::Vector3d(0, sc.pushForce, 0), 0.1);  // sideways, 0.1 s
            pushed = true;
          }
#endif
          if (sc.distance > 0 && travelled >= sc.distance) break;
        }
        (void)pushed;
        if (steadyT >= 0 && walkTime > steadyT + 0.5) {
          res.steadySpeed = (travelled - steadyDist) / (walkTime - steadyT);
          res.steadyTurn = (yaw - steadyYaw) / (walkTime - steadyT);
        }
        res.completed = !res.fell && (sc.distance > 0 ? travelled >= sc.distance : walkTime >= sc.duration - 1e-9);
        r.mc().setWalkVelocity(0, 0, 0);
        settleStanding(r, 5.0, true);
        track();
      }
      double x1, y1, th1;
      r.pose(x1, y1, th1);
      res.distance = travelled;
      res.time = walkTime;
      res.speed = walkTime > 0 ? travelled / walkTime : 0;
      res.heading = yaw;
      res.turnRate = walkTime > 0 ? yaw / walkTime : 0;
      // Sideways drift relative to the start heading.
      res.lateral = -(x1 - x0) * std::sin(th0) + (y1 - y0) * std::cos(th0);
    }
    res.plannedRatio = r.plannedRatio();

#ifdef NAOMO_HAVE_MUJOCO
    if (plot) {
      if (!sim) throw naomo_tool::UsageError("--plot needs --backend mujoco");
      naomo::sim::writeWalkPlot(a.get("plot"), r.plotSamples(),
                                "naomo walk-sim " + scenario + " (" + backendName + ")");
    }
#else
    if (plot) throw naomo_tool::UsageError("--plot needs the MuJoCo build");
#endif
    const double ratio =
        physics ? (res.zmpCycles ? static_cast<double>(res.zmpInside) / res.zmpCycles : -1) : res.plannedRatio;
    const auto& ms = r.mc().status();
    if (a.has("json")) {
      std::printf(
          "{\"backend\": \"%s\", \"scenario\": \"%s\", \"fell\": %s, \"completed\": %s, \"distance_m\": %.4f, "
          "\"time_s\": %.3f, \"speed_mps\": %.4f, \"turn_rate_rps\": %.4f, \"steady_speed_mps\": %.4f, "
          "\"steady_turn_rate_rps\": %.4f, \"heading_change_rad\": %.4f, "
          "\"lateral_drift_m\": %.4f, \"zmp_inside_ratio\": %.4f, \"zmp_cycles\": %llu, \"min_zmp_margin_m\": %.4f, "
          "\"planned_zmp_inside_ratio\": %.4f, \"max_joint_limit_violation_rad\": %.6g, "
          "\"commanded\": {\"vx\": %.3f, \"vy\": %.3f, \"omega\": %.3f}, \"start_stop_cycles\": %d, "
          "\"fall_time_s\": %.2f, \"getup_front_ok\": %s, \"getup_back_ok\": %s, \"getup_front_s\": %.2f, "
          "\"getup_back_s\": %.2f, \"kick_done\": %s, \"kick_time_s\": %.2f, \"kick_zmp_inside_ratio\": %.4f, "
          "\"kick_single_support_cycles\": %llu, \"kick_single_support_zmp_inside_ratio\": %.4f, "
          "\"kick_min_zmp_margin_m\": %.4f, \"ball\": %s, \"ball_max_speed_mps\": %.3f, \"ball_distance_m\": %.3f, "
          "\"ball_direction_rad\": %.3f, \"controller_falls\": %llu, \"final_state\": \"%s\", \"note\": \"%s\"}\n",
          backendName.c_str(), scenario.c_str(), res.fell ? "true" : "false", res.completed ? "true" : "false",
          res.distance, res.time, res.speed, res.turnRate, res.steadySpeed, res.steadyTurn, res.heading, res.lateral,
          ratio, static_cast<unsigned long long>(res.zmpCycles),
          std::isfinite(res.minZmpMargin) ? res.minZmpMargin : 0.0, res.plannedRatio, res.maxViolation, sc.vx, sc.vy,
          sc.omega, res.startStopDone, res.fallTime, res.frontOk ? "true" : "false", res.backOk ? "true" : "false",
          res.frontTime, res.backTime, res.kickDone ? "true" : "false", res.kickTime,
          res.kickZmpCycles ? static_cast<double>(res.kickZmpInside) / res.kickZmpCycles : -1.0,
          static_cast<unsigned long long>(res.kickSingleCycles),
          res.kickSingleCycles ? static_cast<double>(res.kickSingleInside) / res.kickSingleCycles : -1.0,
          std::isfinite(res.kickMinMargin) ? res.kickMinMargin : 0.0, res.hasBall ? "true" : "false", res.ballSpeed,
          res.ballDistance, res.ballDirection, static_cast<unsigned long long>(ms.falls),
          naomo::motion::toString(ms.state), jsonEscape(res.note).c_str());
    } else {
      std::printf("%s on %s: %s, %s\n", scenario.c_str(), backend->describe().c_str(),
                  res.fell ? "FELL" : "did not fall", res.completed ? "completed" : "NOT completed");
      std::printf("distance %.3f m in %.2f s (%.3f m/s), turned %.3f rad (%.3f rad/s), drift %.3f m\n", res.distance,
                  res.time, res.speed, res.heading, res.turnRate, res.lateral);
      std::printf("ZMP inside %.2f %% of %llu walking cycles (planned: %.2f %%), max joint limit violation %.3g rad\n",
                  100 * ratio, static_cast<unsigned long long>(res.zmpCycles), 100 * res.plannedRatio,
                  res.maxViolation);
      if (scenario == "getup")
        std::printf("stand-up front: %s (%.2f s), back: %s (%.2f s)\n", res.frontOk ? "ok" : "FAILED", res.frontTime,
                    res.backOk ? "ok" : "FAILED", res.backTime);
      if (sc.cycles) std::printf("start-stop cycles: %d of %d\n", res.startStopDone, sc.cycles);
      if (scenario == "kick")
        std::printf("kick: %s in %.2f s, measured ZMP inside %.1f %% of %llu one-foot cycles; ball %.3f m/s, %.3f m\n",
                    res.kickDone ? "done" : "NOT done", res.kickTime,
                    res.kickSingleCycles ? 100.0 * res.kickSingleInside / res.kickSingleCycles : -1.0,
                    static_cast<unsigned long long>(res.kickSingleCycles), res.ballSpeed, res.ballDistance);
    }
    return res.fell ? 3 : 0;
  });
}
NAOKIT_COMMAND({"walk-sim",
                "walk, getup and kick scenarios on a simulated robot (--backend mujoco|kinematic --scenario ...)",
                walkSim});

}  // namespace
