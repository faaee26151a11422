// The scripted operator's person x device model (private to src/sim): minimum-jerk primary plus
// corrective submovements, idle bouts and dwells, tremor, and the input devices. The task plans
// (the stage targets) are demonstrator.cpp (can) and square_plan.cpp (square), on the steps they
// share (plan_steps.cpp).
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <deque>
#include <random>

#include "synil/core/portable_random.h"
#include "synil/sim/demonstrator.h"

namespace synil {
namespace operator_model {

using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;

constexpr double kDt = 1.0 / kControlHz;
constexpr double kRotGain = 0.5;     // fraction of the orientation error corrected per step
constexpr int kMaxAttempts = 6;      // grasp attempts before the operator gives up
constexpr double kRetreatUp = 0.08;  // eef rise after the release

enum class Stage {
  kStart,
  kReach,
  kDescend,
  kGrasp,
  kLift,
  kCarry,
  kPlace,
  kRelease,
  kRetreat,
  kAbort,
  kIdle
};
inline const char* const kStageNames[] = {"start", "reach",   "descend", "grasp", "lift", "carry",
                                          "place", "release", "retreat", "abort", "idle"};

using detail::normal;
using detail::uniform;
using detail::uniform01;
using detail::uniformInt;
inline double minJerk(double t) { return t * t * t * (10.0 - 15.0 * t + 6.0 * t * t); }

// Band-limited tremor: white noise through a 2nd-order resonator (AR(2)), scaled to unit std.
struct Tremor {
  double a1 = 0, a2 = 0, gain = 0;
  Eigen::Vector3d x1 = Vec3::Zero(), x2 = Vec3::Zero();
  void configure(double f_hz, double bw_hz) {
    const double r = std::exp(-M_PI * bw_hz * kDt);
    a1 = 2.0 * r * std::cos(2.0 * M_PI * f_hz * kDt);
    a2 = -r * r;
    const double var = (1.0 - a2) / ((1.0 + a2) * ((1.0 - a2) * (1.0 - a2) - a1 * a1));
    gain = 1.0 / std::sqrt(var);
    x1.setZero();
    x2.setZero();
  }
  Vec3 next(std::mt19937& g) {
    const Vec3 w(normal(g), normal(g), normal(g));
    const Vec3 x = a1 * x1 + a2 * x2 + w;
    x2 = x1;
    x1 = x;
    return gain * x;
  }
};

// A piece of a path p(u) = from + delta*u + bow*4u(1-u), covering u0..u1 with a min-jerk
// profile over n steps; a pause holds p(u0).
struct Segment {
  Vec3 from, delta, bow;
  double u0 = 0, u1 = 1;
  int n = 1, k = 0;
  Vec3 at(double u) const { return from + delta * u + bow * (4.0 * u * (1.0 - u)); }
};

}  // namespace operator_model

using namespace operator_model;  // NOLINT: private header of two sources

struct ScriptedOperator::Impl {
  OperatorParams p;
  std::mt19937 rng;
  Tremor tremor, rot_tremor;
  std::deque<Segment> queue;
  std::deque<Vec3> hand;  // recent hand targets: the pose device replays them latency_steps late
  Stage stage = Stage::kStart;
  OperatorStrategy strategy;
  Vec3 ref = Vec3::Zero();
  double yaw = 0.0;  // desired rotation of the down-pointing gripper about world z
  double grip = -1.0;
  Vec3 aim_offset = Vec3::Zero();  // this attempt's aiming error relative to the can
  int attempts = 0, failures = 0, deliberate_misses = 0;
  bool miss_this_attempt = false;
  bool lying = false;  // the can is on its side

  void pause(int n) {
    if (n <= 0) return;
    Segment s;
    s.from = ref;
    s.delta = s.bow = Vec3::Zero();
    s.u0 = s.u1 = 0.0;
    s.n = n;
    queue.push_back(s);
  }
  int steps(double dist, double speed) const {
    // Min-jerk peak speed is 1.875 × the mean speed.
    return std::max(3, static_cast<int>(std::ceil(1.875 * dist / (speed * kDt))));
  }
  // One minimum-jerk submovement from ref to `to` (with an optional sideways bow).
  void submove(const Vec3& to, double speed, double bow_fraction) {
    Segment s;
    s.from = ref;
    s.delta = to - ref;
    const double len = s.delta.norm();
    Vec3 side = s.delta.cross(Vec3::UnitZ());
    if (side.norm() < 1e-6) side = Vec3::UnitX();
    side.normalize();
    if (uniform01(rng) < 0.5) side = -side;
    s.bow = side * (bow_fraction * uniform(rng, 0.5, 1.5) * len);
    s.n = steps(len * (1.0 + 2.0 * bow_fraction), speed);
    queue.push_back(s);
    ref = to;
    // Move-and-wait: with a laggy device the person waits for the arm to catch up.
    pause(p.latency_steps);
  }
  // A movement to `to`: an idle bout now and then, a primary submovement whose endpoint error
  // grows with its mean speed, then corrections (each after a reaction pause) until the error is
  // within the person's tolerance; the last allowed correction lands exactly. `precise` moves
  // (approach, transport) get the error and corrections; others (lift, retreat) go straight.
  // `from_above` keeps the error of a descent above the target (people stop short, not into
  // the can).
  void move(const Vec3& to, bool precise, bool from_above, double bow_fraction = 0.0) {
    if (uniform01(rng) < p.idle_prob) pause(uniformInt(rng, p.idle_min, p.idle_max));
    double speed = p.peak_speed;
    if (!precise) {
      submove(to, speed, bow_fraction);
      return;
    }
    for (int k = 0; k <= p.max_corrections; ++k) {
      const double dist = (to - ref).norm();
      if (k > 0 && dist <= p.correction_tolerance) break;
      const double mean_speed = dist / (steps(dist, speed) * kDt);
      const double sd = p.endpoint_sd_per_speed * mean_speed;
      Vec3 err(sd * normal(rng), sd * normal(rng), sd * normal(rng));
      if (from_above) err.z() = std::abs(err.z());
      if (k == p.max_corrections) err.setZero();
      if (k > 0) pause(uniformInt(rng, p.reaction_min, p.reaction_max));
      submove(to + err, speed, k == 0 ? bow_fraction : 0.0);
      speed = p.peak_speed * p.correction_speed;
    }
  }

  // The task plan: the stage targets of the task the person demonstrates (can: this file's
  // namesake demonstrator.cpp; square: square_plan.cpp).
  bool square = false;
  void startAttempt(const Observation& o, const Vec3& eef) {
    square ? startSquareAttempt(o, eef) : startCanAttempt(o, eef);
  }
  void advanceStage(const Observation& o, const Vec3& eef) {
    square ? advanceSquareStage(o, eef) : advanceCanStage(o, eef);
  }
  // The object is lost mid-transport: back to a new attempt.
  bool objectLost(const Observation& o, const Vec3& eef) const {
    return square ? squareObjectLost(o, eef) : canObjectLost(o, eef);
  }
  void startCanAttempt(const Observation& o, const Vec3& eef);
  void advanceCanStage(const Observation& o, const Vec3& eef);
  bool canObjectLost(const Observation& o, const Vec3& eef) const;
  void startSquareAttempt(const Observation& o, const Vec3& eef);
  void advanceSquareStage(const Observation& o, const Vec3& eef);
  bool squareObjectLost(const Observation& o, const Vec3& eef) const;
  int place_tries = 0;  // square: lowering attempts onto the peg in this attempt

  // Steps both plans share (plan_steps.cpp): pick up an object, lower it, let go.
  void beginAttempt();  // a new attempt's aiming error and whether it is a deliberate miss
  void approach(const Vec3& eef, const Vec3& aim, double above, double low);
  bool advancePickStage(bool holding, double liftZ);
  void abortAttempt();
  void dwellThenRelease();
  bool advanceEndStage(const Observation& o, const Vec3& eef);

  bool grip_pending = false, release_pending = false;

  // The device between the person's hand target and the action stream.
  Action device(const Vec3& target, const Vec3& rot_cmd, const Vec3& eef) {
    Action a{};
    Vec3 dp = (target - eef) / kPositionScale;
    Vec3 dr = rot_cmd / kRotationScale;
    if (p.device == "spacemouse") {
      // Rate control: the puck's deflection is the velocity; small deflections read zero.
      for (int k = 0; k < 3; ++k) {
        if (std::abs(dp(k)) < p.deadband) dp(k) = 0.0;
        if (std::abs(dr(k)) < p.rot_deadband) dr(k) = 0.0;
      }
    } else if (p.device == "keyboard") {
      // One key at a time, fixed-size impulse; rotation keys only for large orientation errors.
      int axis = 0;
      dp.cwiseAbs().maxCoeff(&axis);
      const double v = dp(axis);
      dp.setZero();
      if (std::abs(v) >= 0.5 * p.keyboard_step)
        dp(axis) = v > 0 ? p.keyboard_step : -p.keyboard_step;
      int raxis = 0;
      dr.cwiseAbs().maxCoeff(&raxis);
      const double r = dr(raxis);
      dr.setZero();
      if (dp.isZero() && std::abs(r) >= 0.5 * p.keyboard_step)
        dr(raxis) = r > 0 ? p.keyboard_step : -p.keyboard_step;
    }
    for (int k = 0; k < 3; ++k) {
      a[k] = std::clamp(dp(k), -1.0, 1.0);
      a[3 + k] = std::clamp(dr(k), -1.0, 1.0);
    }
    return a;
  }
};

}  // namespace synil
