// synil::CanTask: the can's placement in the start bin, success in the goal bin and the dense
// progress over the six stages of the can task.
#include "synil/sim/can_task.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "synil/core/portable_random.h"

namespace synil {
namespace {

constexpr double kSpawnHalf = 0.05;  // can spawn: bin centre ± this in x and y
// Task thresholds (success and dense progress).
constexpr double kGoalMargin = 0.01;  // can centre at least this far inside the walls
constexpr double kRestMaxZ = kCanHalfHeight + 0.02;
constexpr double kRestMaxSpeed = 0.05, kRestMaxAngSpeed = 0.5;
constexpr double kLiftHeight = 0.08;   // can raised this much counts as lifted
constexpr double kCarryHeight = 0.12;  // typical carry height above rest, for place progress
constexpr double kBinDistance = 0.40;  // start-to-goal bin centre distance

using Vec3 = Eigen::Vector3d;
using detail::uniform;  // portable: the same scene from a seed on every platform

}  // namespace

CanTask::CanTask(const std::string& mjcf_path) : ArmTask(mjcf_path, "can", "can_joint") {
  reset(0);
}

std::array<double, 7> CanTask::placeObject(std::mt19937& gen) const {
  const double x = kStartBinX + uniform(gen, -kSpawnHalf, kSpawnHalf);
  const double y = kStartBinY + uniform(gen, -kSpawnHalf, kSpawnHalf);
  const double yaw = uniform(gen, -M_PI, M_PI);
  return {x, y, kCanHalfHeight, std::cos(yaw / 2), 0, 0, std::sin(yaw / 2)};
}

bool CanTask::success() const {
  const std::array<double, 3> c = objectPos();
  const std::array<double, 6> v = objectVel();
  const double inner = kBinInnerHalf - kGoalMargin;
  return std::abs(c[0] - kGoalBinX) < inner && std::abs(c[1] - kGoalBinY) < inner &&
         c[2] < kRestMaxZ && Vec3(v[0], v[1], v[2]).norm() < kRestMaxSpeed &&
         Vec3(v[3], v[4], v[5]).norm() < kRestMaxAngSpeed && !canGripped();
}

TaskStage CanTask::stage() const {
  if (success()) return TaskStage::kSuccess;
  const Vec3 c(objectPos().data());
  const Vec3 rel = c - Vec3(eefPos().data());
  const double inner = kBinInnerHalf - kGoalMargin;
  const bool over_goal = std::abs(c(0) - kGoalBinX) < inner && std::abs(c(1) - kGoalBinY) < inner;
  const double h = c(2) - kCanHalfHeight;
  if (canGripped()) {
    if (over_goal) return TaskStage::kPlace;
    return h < kLiftHeight ? TaskStage::kLift : TaskStage::kCarry;
  }
  if (over_goal && h < 0.03) return TaskStage::kRelease;
  if (rel.head<2>().norm() < 0.02 && std::abs(rel(2)) < 0.03) return TaskStage::kGrasp;
  return TaskStage::kReach;
}

const char* CanTask::stageName(int index) const {
  static const char* const kNames[kNumStages + 1] = {"reach", "grasp",   "lift",   "carry",
                                                     "place", "release", "success"};
  return index >= 0 && index <= kNumStages ? kNames[index] : "?";
}

double CanTask::denseProgress() const {
  const TaskStage s = stage();
  if (s == TaskStage::kSuccess) return 1.0;
  const Vec3 c(objectPos().data());
  const double h = std::max(0.0, c(2) - kCanHalfHeight);
  const std::array<double, 2> f = fingerPositions();
  const double fingers = 0.5 * (f[0] + f[1]);
  const double stroke = kFingerOpen - kCanRadius;
  double frac = 0.0;
  switch (s) {
    case TaskStage::kReach:
      frac = 1.0 - (c - Vec3(eefPos().data())).norm() / kBinDistance;
      break;
    case TaskStage::kGrasp:
      frac = (kFingerOpen - fingers) / stroke;
      break;
    case TaskStage::kLift:
      frac = h / kLiftHeight;
      break;
    case TaskStage::kCarry: {
      const double dx = std::max(0.0, std::abs(c(0) - kGoalBinX) - kBinInnerHalf);
      const double dy = std::max(0.0, std::abs(c(1) - kGoalBinY) - kBinInnerHalf);
      frac = 1.0 - std::hypot(dx, dy) / (kBinDistance - 2 * kBinInnerHalf);
      break;
    }
    case TaskStage::kPlace:
      frac = 1.0 - h / kCarryHeight;
      break;
    case TaskStage::kRelease:
      frac = (fingers - kCanRadius) / stroke;
      break;
    case TaskStage::kSuccess:
      break;
  }
  frac = std::clamp(frac, 0.0, 1.0);
  // Stay strictly below the next stage so the measure is monotone across the stage boundary.
  return (static_cast<int>(s) + 0.999 * frac) / (kNumStages + 0.0);
}

}  // namespace synil
