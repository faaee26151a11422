// Scripted operators: the can task's plan, a stage machine (reach above can, descend, grasp,
// lift, carry, place, release, retreat), on the person x device model of operator_model.h, whose
// movements are minimum-jerk primary plus corrective submovements
// (optimised-submovement model), with idle bouts, verification dwells and a per-demo strategy.
// The person's hand target goes through a device model (pose following with latency, rate
// control with a deadband, or keyboard impulses) that turns it into the action.
#include "synil/sim/demonstrator.h"

#include <stdexcept>

#include "operator_model.h"

namespace synil {
namespace {

constexpr double kAboveCan = 0.125;        // eef height above the can centre before descending
constexpr double kGraspOffset = 0.005;     // eef above the can centre when closing
constexpr double kCarryZ = 0.21;           // eef height while carrying (can clears the walls)
constexpr double kPlaceClearance = 0.008;  // can bottom above the table when releasing
constexpr double kMissHeight = 0.09;       // a misjudged grasp closes this far too high
constexpr double kHighGraspOffset = 0.03;  // "high" grasp strategy: upper half of the can body
constexpr double kHighCarryZ = 0.27;       // "high" carry strategy
constexpr double kLowApproach = 0.10;      // "down first": slide across this far above the can
constexpr double kPlaceSideOffset = 0.03;  // near / far drop spot in the goal bin (x)

}  // namespace

void ScriptedOperator::Impl::startCanAttempt(const Observation& o, const Vec3& eef) {
  beginAttempt();
  const Vec3 can(o[obs::kCanPos], o[obs::kCanPos + 1], o[obs::kCanPos + 2]);
  const Vec3 aim = can + aim_offset;
  // A tipped can is grasped across its axis: turn the fingers' closing direction (eef y)
  // perpendicular to the can's axis projected on the table.
  const Quat qc(o[obs::kCanQuat], o[obs::kCanQuat + 1], o[obs::kCanQuat + 2], o[obs::kCanQuat + 3]);
  const Vec3 axis = qc * Vec3::UnitZ();
  lying = std::abs(axis.z()) < 0.7;
  if (lying) {
    yaw = std::atan2(axis.y(), axis.x());
    if (yaw > M_PI / 2) yaw -= M_PI;
    if (yaw < -M_PI / 2) yaw += M_PI;
  } else {
    yaw = 0.0;
  }
  // Down first: to just above the bin's walls, then across to the can.
  approach(eef, aim, kAboveCan, kLowApproach);
}

void ScriptedOperator::Impl::advanceCanStage(const Observation& o, const Vec3& eef) {
  const Vec3 can(o[obs::kCanPos], o[obs::kCanPos + 1], o[obs::kCanPos + 2]);
  const double fingers = 0.5 * (o[obs::kFingers] + o[obs::kFingers + 1]);
  const bool holding = fingers > kCanRadius - 0.008 && (can - eef).norm() < 0.04;
  const double carry_z = strategy.high_carry ? kHighCarryZ : kCarryZ;
  switch (stage) {
    case Stage::kStart:
      startAttempt(o, eef);
      break;
    case Stage::kReach: {
      stage = Stage::kDescend;
      double z = can.z() + (strategy.high_grasp ? kHighGraspOffset : kGraspOffset) +
                 (miss_this_attempt ? kMissHeight : 0.0);
      if (lying) z = can.z() + 0.002;
      const Vec3 aim = can + aim_offset;  // re-aimed at where the can is now
      move(Vec3(aim.x(), aim.y(), z), true, true);
      break;
    }
    case Stage::kDescend:
    case Stage::kGrasp:
    case Stage::kLift: {
      if (advancePickStage(holding, carry_z)) break;
      stage = Stage::kCarry;
      const double dx = strategy.place_side * kPlaceSideOffset;
      const Vec3 goal(kGoalBinX + dx + p.aim_error * normal(rng),
                      kGoalBinY + p.aim_error * normal(rng), carry_z);
      move(goal, true, false, p.curvature);
      break;
    }
    case Stage::kCarry: {
      stage = Stage::kPlace;
      const double lower = can.z() - (kCanHalfHeight + kPlaceClearance);
      move(ref - Vec3(0, 0, std::max(0.0, lower)), true, true);
      break;
    }
    case Stage::kPlace:
      dwellThenRelease();
      break;
    default:
      advanceEndStage(o, eef);
      break;
  }
}

bool ScriptedOperator::Impl::canObjectLost(const Observation& o, const Vec3& eef) const {
  const Vec3 can(o[obs::kCanPos], o[obs::kCanPos + 1], o[obs::kCanPos + 2]);
  return (stage == Stage::kCarry || stage == Stage::kPlace) && (can - eef).norm() > 0.06;
}

ScriptedOperator::ScriptedOperator(OperatorParams params, const std::string& task)
    : impl_(std::make_unique<Impl>()) {
  if (task != "can" && task != "square")
    throw std::invalid_argument("scripted operator: unknown task '" + task + "'");
  impl_->p = std::move(params);
  impl_->square = task == "square";
  reset(0);
}
ScriptedOperator::~ScriptedOperator() = default;
ScriptedOperator::ScriptedOperator(ScriptedOperator&&) noexcept = default;
ScriptedOperator& ScriptedOperator::operator=(ScriptedOperator&&) noexcept = default;

const OperatorParams& ScriptedOperator::params() const { return impl_->p; }
int ScriptedOperator::failedGrasps() const { return impl_->failures; }
const OperatorStrategy& ScriptedOperator::strategy() const { return impl_->strategy; }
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
  I.hand.clear();
  I.stage = Stage::kStart;
  I.grip = -1.0;
  I.yaw = 0.0;
  I.attempts = I.failures = I.deliberate_misses = I.place_tries = 0;
  I.miss_this_attempt = I.lying = I.grip_pending = I.release_pending = false;
  // This demonstration's strategy, from the person's preferences.
  OperatorStrategy& s = I.strategy;
  s.down_first = uniform01(I.rng) < I.p.p_down_first;
  s.high_grasp = uniform01(I.rng) < I.p.p_high_grasp;
  s.high_carry = uniform01(I.rng) < I.p.p_high_carry;
  s.place_side = uniform01(I.rng) < I.p.p_offset_place ? (uniform01(I.rng) < 0.5 ? -1 : 1) : 0;
  s.regrasp = uniform01(I.rng) < I.p.regrasp_prob;
}

Action ScriptedOperator::act(const Observation& o) {
  Impl& I = *impl_;
  const Vec3 eef(o[obs::kEefPos], o[obs::kEefPos + 1], o[obs::kEefPos + 2]);
  // Losing the object mid-transport sends the operator back to a new attempt.
  if (I.objectLost(o, eef)) {
    ++I.failures;
    I.queue.clear();
    I.ref = eef;
    I.stage = Stage::kAbort;
    I.grip = -1.0;
    I.release_pending = false;
    I.pause(I.p.release_steps);
  }
  while (I.queue.empty()) I.advanceStage(o, eef);
  Segment& s = I.queue.front();
  ++s.k;
  const double u = s.u0 + (s.u1 - s.u0) * minJerk(static_cast<double>(s.k) / s.n);
  const Vec3 hand = s.at(u) + I.p.tremor_amplitude * I.tremor.next(I.rng);
  if (s.k >= s.n) I.queue.pop_front();
  // Pose following with latency: the arm is sent where the hand was latency_steps ago.
  I.hand.push_back(hand);
  while (static_cast<int>(I.hand.size()) > I.p.latency_steps + 1) I.hand.pop_front();
  const Vec3 cmd = I.p.device == "pose" ? I.hand.front() : hand;

  // Orientation: hold the gripper pointing down at the desired yaw, plus rotational tremor.
  const Quat down(0.0, 0.0, 1.0, 0.0);
  const Quat want = Quat(Eigen::AngleAxisd(I.yaw, Vec3::UnitZ())) * down;
  const Quat cur(o[obs::kEefQuat], o[obs::kEefQuat + 1], o[obs::kEefQuat + 2],
                 o[obs::kEefQuat + 3]);
  Quat err = want * cur.conjugate();
  if (err.w() < 0) err.coeffs() *= -1.0;
  const Eigen::AngleAxisd aa(err);
  const Vec3 rot = kRotGain * aa.angle() * aa.axis() + I.p.rot_tremor * I.rot_tremor.next(I.rng);
  Action a = I.device(cmd, rot, eef);
  a[6] = I.grip;
  return a;
}

EpisodeRecord runEpisode(ArmTask& task, ScriptedOperator& op, uint32_t seed, int max_steps) {
  EpisodeRecord rec;
  rec.operator_name = op.name();
  rec.tier = op.params().tier;
  rec.seed = seed;
  rec.task = datasetTaskName(task.taskName());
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
