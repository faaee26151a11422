// Scripted operators: a stage machine (reach above can, descend, grasp, lift, carry, place,
// release, retreat) whose movements are minimum-jerk segments shaped by the operator's motor
// parameters. The action is feedback on a reference path: (p_ref(t+1) + tremor - p_eef) / 0.05.
#include "synil/demonstrator.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <deque>
#include <random>

namespace synil {
namespace {

using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;

constexpr double kDt = 1.0 / kControlHz;
constexpr double kAboveCan = 0.125;        // eef height above the can centre before descending
constexpr double kGraspOffset = 0.005;     // eef above the can centre when closing
constexpr double kCarryZ = 0.21;           // eef height while carrying (can clears the walls)
constexpr double kPlaceClearance = 0.008;  // can bottom above the table when releasing
constexpr double kRetreatUp = 0.08;
constexpr double kMissHeight = 0.09;  // a misjudged grasp closes this far too high
constexpr double kRotGain = 0.5;      // fraction of the orientation error corrected per step
constexpr int kMaxAttempts = 6;       // grasp attempts before the operator gives up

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
const char* kStageNames[] = {"start", "reach",   "descend", "grasp", "lift", "carry",
                             "place", "release", "retreat", "abort", "idle"};

// Portable draws (std:: distributions are implementation-defined).
double uniform01(std::mt19937& g) { return static_cast<double>(g()) / 4294967296.0; }
double uniform(std::mt19937& g, double lo, double hi) { return lo + (hi - lo) * uniform01(g); }
int uniformInt(std::mt19937& g, int lo, int hi) {
  return hi <= lo ? lo : lo + static_cast<int>(uniform01(g) * (hi - lo + 1));
}
double normal(std::mt19937& g) {  // Box-Muller
  const double u1 = 1.0 - uniform01(g), u2 = uniform01(g);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}
double minJerk(double t) { return t * t * t * (10.0 - 15.0 * t + 6.0 * t * t); }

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

}  // namespace

struct ScriptedOperator::Impl {
  OperatorParams p;
  std::mt19937 rng;
  Tremor tremor, rot_tremor;
  std::deque<Segment> queue;
  Stage stage = Stage::kStart;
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
  int steps(double dist) const {
    // Min-jerk peak speed is 1.875 × the mean speed.
    return std::max(3, static_cast<int>(std::ceil(1.875 * dist / (p.peak_speed * kDt))));
  }
  // Plans a movement from the current reference to `to` with the operator's motor style.
  // Transport moves (lateral) may overshoot and bow; vertical approach moves may stop short.
  void move(const Vec3& to, bool lateral, bool vertical_undershoot) {
    if (uniform01(rng) < p.hesitation_prob)
      pause(uniformInt(rng, p.hesitation_min, p.hesitation_max));
    Vec3 primary = to;
    const Vec3 d = to - ref;
    Vec3 dh(d.x(), d.y(), 0.0);
    if (lateral && p.overshoot > 0) primary += p.overshoot * uniform(rng, 0.5, 1.5) * dh;
    if (vertical_undershoot && p.overshoot > 0 && d.z() < 0) {
      primary.z() -= p.overshoot * uniform(rng, 0.5, 1.5) * 0.3 * d.z();  // stop short, above
    }
    Segment s;
    s.from = ref;
    s.delta = primary - ref;
    const double len = s.delta.norm();
    // Indirect path: bow sideways (horizontal perpendicular) or upward, random sign and size.
    Vec3 side = s.delta.cross(Vec3::UnitZ());
    if (side.norm() < 1e-6) side = Vec3::UnitX();
    side.normalize();
    if (uniform01(rng) < 0.3)
      side = Vec3::UnitZ();
    else if (uniform01(rng) < 0.5)
      side = -side;
    s.bow = lateral ? Vec3(side * (p.curvature * uniform(rng, 0.5, 1.5) * len)) : Vec3::Zero();
    const int pieces = len < 0.04 ? 1 : std::max(1, p.submovements);
    double u = 0.0;
    for (int i = 0; i < pieces; ++i) {
      const double nominal = static_cast<double>(i + 1) / pieces;
      const double jitter = i + 1 < pieces ? uniform(rng, -0.3, 0.3) / pieces : 0.0;
      Segment piece = s;
      piece.u0 = u;
      piece.u1 = nominal + jitter;
      const double plen = (s.at(piece.u1) - s.at(piece.u0)).norm() * (1.0 + 2.0 * p.curvature);
      piece.n = steps(plen);
      queue.push_back(piece);
      u = piece.u1;
      if (i + 1 < pieces) {
        ref = s.at(u);
        pause(uniformInt(rng, p.pause_min, p.pause_max));
      }
    }
    ref = primary;
    if ((primary - to).norm() > 1e-6) {  // corrective sub-movement onto the real target
      if (p.pause_max > 0) pause(uniformInt(rng, 1, std::max(1, p.pause_max / 2)));
      Segment c;
      c.from = primary;
      c.delta = to - primary;
      c.bow = Vec3::Zero();
      c.n = steps(c.delta.norm()) + 2;  // corrections are slower and more careful
      queue.push_back(c);
      ref = to;
    }
  }

  void startAttempt(const Observation& o, const Vec3& eef) {
    ++attempts;
    const Vec3 can(o[obs::kCanPos], o[obs::kCanPos + 1], o[obs::kCanPos + 2]);
    aim_offset = Vec3(p.aim_error * normal(rng), p.aim_error * normal(rng), 0.0);
    const Vec3 aim = can + aim_offset;
    miss_this_attempt =
        deliberate_misses < p.max_failed_grasps && uniform01(rng) < p.grasp_fail_prob;
    if (miss_this_attempt) ++deliberate_misses;
    // A tipped can is grasped across its axis: turn the fingers' closing direction (eef y)
    // perpendicular to the can's axis projected on the table.
    const Quat qc(o[obs::kCanQuat], o[obs::kCanQuat + 1], o[obs::kCanQuat + 2],
                  o[obs::kCanQuat + 3]);
    const Vec3 axis = qc * Vec3::UnitZ();
    lying = std::abs(axis.z()) < 0.7;
    if (lying) {
      yaw = std::atan2(axis.y(), axis.x());
      if (yaw > M_PI / 2) yaw -= M_PI;
      if (yaw < -M_PI / 2) yaw += M_PI;
    } else {
      yaw = 0.0;
    }
    ref = eef;
    stage = Stage::kReach;
    grip = -1.0;
    const double top = std::max(can.z() + kAboveCan, ref.z());
    move(Vec3(ref.x(), ref.y(), top), false, false);  // clear whatever is below first
    move(Vec3(aim.x(), aim.y(), top), true, false);
  }

  void advanceStage(const Observation& o, const Vec3& eef) {
    const Vec3 can(o[obs::kCanPos], o[obs::kCanPos + 1], o[obs::kCanPos + 2]);
    const double fingers = 0.5 * (o[obs::kFingers] + o[obs::kFingers + 1]);
    const bool holding = fingers > kCanRadius - 0.008 && (can - eef).norm() < 0.04;
    switch (stage) {
      case Stage::kStart:
        startAttempt(o, eef);
        break;
      case Stage::kReach: {
        stage = Stage::kDescend;
        double z = can.z() + kGraspOffset + (miss_this_attempt ? kMissHeight : 0.0);
        if (lying) z = can.z() + 0.002;
        const Vec3 aim = can + aim_offset;  // re-aimed at where the can is now
        move(Vec3(aim.x(), aim.y(), z), false, true);
        break;
      }
      case Stage::kDescend:
        stage = Stage::kGrasp;
        grip = 1.0;
        pause(p.grip_close_steps);
        break;
      case Stage::kGrasp:
      case Stage::kLift:
        if (!holding) {  // closed on nothing, or the can slipped out: open and try again
          ++failures;
          stage = Stage::kAbort;
          grip = -1.0;
          pause(p.release_steps + 2);
        } else if (stage == Stage::kGrasp) {
          stage = Stage::kLift;
          move(Vec3(ref.x(), ref.y(), kCarryZ), false, false);
        } else {
          stage = Stage::kCarry;
          const Vec3 goal(kGoalBinX + p.aim_error * normal(rng),
                          kGoalBinY + p.aim_error * normal(rng), kCarryZ);
          move(goal, true, false);
        }
        break;
      case Stage::kCarry: {
        stage = Stage::kPlace;
        const double lower = can.z() - (kCanHalfHeight + kPlaceClearance);
        move(ref - Vec3(0, 0, std::max(0.0, lower)), false, true);
        break;
      }
      case Stage::kPlace:
        stage = Stage::kRelease;
        grip = -1.0;
        pause(p.release_steps);
        break;
      case Stage::kRelease:
        stage = Stage::kRetreat;
        move(ref + Vec3(0, 0, kRetreatUp), false, false);
        break;
      case Stage::kAbort:
        if (attempts < kMaxAttempts)
          startAttempt(o, eef);
        else
          stage = Stage::kIdle;
        break;
      case Stage::kRetreat:
      case Stage::kIdle:
        stage = Stage::kIdle;
        pause(1);
        break;
    }
  }
};

ScriptedOperator::ScriptedOperator(OperatorParams params) : impl_(std::make_unique<Impl>()) {
  impl_->p = std::move(params);
  reset(0);
}
ScriptedOperator::~ScriptedOperator() = default;
ScriptedOperator::ScriptedOperator(ScriptedOperator&&) noexcept = default;
ScriptedOperator& ScriptedOperator::operator=(ScriptedOperator&&) noexcept = default;

const OperatorParams& ScriptedOperator::params() const { return impl_->p; }
int ScriptedOperator::failedGrasps() const { return impl_->failures; }
std::string ScriptedOperator::stageName() const {
  return kStageNames[static_cast<int>(impl_->stage)];
}

void ScriptedOperator::reset(uint32_t episode_seed) {
  Impl& I = *impl_;
  std::seed_seq seq{episode_seed, I.p.seed_offset};  // seed_seq's algorithm is standardised
  I.rng.seed(seq);
  I.tremor.configure(I.p.tremor_freq_hz, I.p.tremor_bandwidth_hz);
  I.rot_tremor.configure(I.p.tremor_freq_hz * 0.8, I.p.tremor_bandwidth_hz);
  I.queue.clear();
  I.stage = Stage::kStart;
  I.grip = -1.0;
  I.yaw = 0.0;
  I.attempts = I.failures = I.deliberate_misses = 0;
  I.miss_this_attempt = I.lying = false;
}

Action ScriptedOperator::act(const Observation& o) {
  Impl& I = *impl_;
  const Vec3 eef(o[obs::kEefPos], o[obs::kEefPos + 1], o[obs::kEefPos + 2]);
  const Vec3 can(o[obs::kCanPos], o[obs::kCanPos + 1], o[obs::kCanPos + 2]);
  // Losing the can mid-transport sends the operator back to a new attempt.
  if ((I.stage == Stage::kCarry || I.stage == Stage::kPlace) && (can - eef).norm() > 0.06) {
    ++I.failures;
    I.queue.clear();
    I.ref = eef;
    I.stage = Stage::kAbort;
    I.grip = -1.0;
    I.pause(I.p.release_steps);
  }
  while (I.queue.empty()) I.advanceStage(o, eef);
  Segment& s = I.queue.front();
  ++s.k;
  const double u = s.u0 + (s.u1 - s.u0) * minJerk(static_cast<double>(s.k) / s.n);
  const Vec3 target = s.at(u);
  if (s.k >= s.n) I.queue.pop_front();

  Action a{};
  const Vec3 cmd = target + I.p.tremor_amplitude * I.tremor.next(I.rng);
  const Vec3 dp = (cmd - eef) / kPositionScale;
  // Orientation: hold the gripper pointing down at the desired yaw, plus rotational tremor.
  const Quat down(0.0, 0.0, 1.0, 0.0);
  const Quat want = Quat(Eigen::AngleAxisd(I.yaw, Vec3::UnitZ())) * down;
  const Quat cur(o[obs::kEefQuat], o[obs::kEefQuat + 1], o[obs::kEefQuat + 2],
                 o[obs::kEefQuat + 3]);
  Quat err = want * cur.conjugate();
  if (err.w() < 0) err.coeffs() *= -1.0;
  const Eigen::AngleAxisd aa(err);
  const Vec3 dr = (kRotGain * aa.angle() * aa.axis() + I.p.rot_tremor * I.rot_tremor.next(I.rng)) /
                  kRotationScale;
  for (int k = 0; k < 3; ++k) {
    a[k] = std::clamp(dp(k), -1.0, 1.0);
    a[3 + k] = std::clamp(dr(k), -1.0, 1.0);
  }
  a[6] = I.grip;
  return a;
}

EpisodeRecord runEpisode(ArmTask& task, ScriptedOperator& op, uint32_t seed, int max_steps) {
  EpisodeRecord rec;
  rec.operator_name = op.name();
  rec.tier = op.params().tier;
  rec.seed = seed;
  Observation o = task.reset(seed);
  op.reset(seed);
  for (int t = 0; t < max_steps && !rec.success; ++t) {
    const Action a = op.act(o);
    rec.observations.push_back(o);
    rec.actions.push_back(a);
    o = task.step(a);
    rec.dense_progress.push_back(task.denseProgress());
    rec.sparse_rewards.push_back(task.sparseReward());
    rec.success = task.success();
  }
  rec.final_observation = o;
  rec.length = static_cast<int>(rec.actions.size());
  rec.failed_grasps = op.failedGrasps();
  rec.sim_warnings = task.simulationWarnings();
  return rec;
}

namespace {
std::vector<Vec3> eefPath(const EpisodeRecord& e) {
  std::vector<Vec3> p;
  p.reserve(e.observations.size() + 1);
  for (const auto& o : e.observations) p.emplace_back(o[0], o[1], o[2]);
  const auto& f = e.final_observation;
  p.emplace_back(f[0], f[1], f[2]);
  return p;
}
}  // namespace

double meanSquaredJerk(const EpisodeRecord& e) {
  const auto p = eefPath(e);
  if (p.size() < 4) return 0.0;
  double sum = 0.0;
  for (size_t t = 3; t < p.size(); ++t) {
    const Vec3 j = (p[t] - 3.0 * p[t - 1] + 3.0 * p[t - 2] - p[t - 3]) / (kDt * kDt * kDt);
    sum += j.squaredNorm();
  }
  return sum / static_cast<double>(p.size() - 3);
}

double eefPathLength(const EpisodeRecord& e) {
  const auto p = eefPath(e);
  double len = 0.0;
  for (size_t t = 1; t < p.size(); ++t) len += (p[t] - p[t - 1]).norm();
  return len;
}

}  // namespace synil
