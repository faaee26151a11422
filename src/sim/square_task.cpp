// synil::SquareTask: the nut's placement in robosuite's region, robosuite's on-peg success and
// the dense progress over reach, grasp, lift, align and insert.
#include "synil/sim/square_task.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "synil/core/portable_random.h"

namespace synil {
namespace {

// robosuite NutAssembly.on_peg and _check_success.
constexpr double kOnPegHalf = 0.03;
constexpr double kOnPegMaxZ = 0.05;
const double kMinEefDistance = std::atanh(0.4) / 10.0;  // 1 - tanh(10 d) < 0.6
// Dense progress.
constexpr double kFitTolerance = kNutHoleHalfWidth - kPegHalfWidth;  // the hole's clearance
constexpr double kReachDistance = 0.35;      // home pose to the nut region, typical
constexpr double kTransportDistance = 0.35;  // nut region to the peg, typical
constexpr double kLiftClearance = 0.01;      // nut bottom this far above the peg top: lifted

using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;
using detail::uniform;

}  // namespace

SquareTask::SquareTask(const std::string& mjcf_path) : ArmTask(mjcf_path, "nut", "nut_joint") {
  reset(0);
}

std::array<double, 7> SquareTask::placeObject(std::mt19937& gen) const {
  const double x = uniform(gen, kNutRegionMinX, kNutRegionMaxX);
  const double y = uniform(gen, kNutRegionMinY, kNutRegionMaxY);
  const double yaw = uniform(gen, -M_PI, M_PI);
  return {x, y, kNutHalfThickness, std::cos(yaw / 2), 0, 0, std::sin(yaw / 2)};
}

std::array<double, 3> SquareTask::handlePos() const {
  const std::array<double, 4> q = objectQuat();
  const Vec3 h =
      Vec3(objectPos().data()) + Quat(q[0], q[1], q[2], q[3]) * Vec3(kNutHandleOffset, 0.0, 0.0);
  return {h(0), h(1), h(2)};
}

bool SquareTask::success() const {
  const Vec3 n(objectPos().data());
  return std::abs(n(0) - kPegX) < kOnPegHalf && std::abs(n(1) - kPegY) < kOnPegHalf &&
         n(2) < kOnPegMaxZ && (Vec3(eefPos().data()) - n).norm() > kMinEefDistance;
}

SquareStage SquareTask::stage() const {
  if (success()) return SquareStage::kSuccess;
  const Vec3 n(objectPos().data());
  const double off_axis = std::hypot(n(0) - kPegX, n(1) - kPegY);
  const double bottom = n(2) - kNutHalfThickness;
  if (off_axis < kFitTolerance && bottom < kPegHeight + kLiftClearance) return SquareStage::kInsert;
  if (objectGripped())
    return bottom < kPegHeight + kLiftClearance ? SquareStage::kLift : SquareStage::kAlign;
  const Vec3 rel = Vec3(handlePos().data()) - Vec3(eefPos().data());
  if (rel.head<2>().norm() < 0.02 && std::abs(rel(2)) < 0.03) return SquareStage::kGrasp;
  return SquareStage::kReach;
}

const char* SquareTask::stageName(int index) const {
  static const char* const kNames[kNumSquareStages + 1] = {"reach", "grasp",  "lift",
                                                           "align", "insert", "success"};
  return index >= 0 && index <= kNumSquareStages ? kNames[index] : "?";
}

double SquareTask::denseProgress() const {
  const SquareStage s = stage();
  if (s == SquareStage::kSuccess) return 1.0;
  const Vec3 n(objectPos().data());
  const double bottom = n(2) - kNutHalfThickness;
  const std::array<double, 2> f = fingerPositions();
  const double fingers = 0.5 * (f[0] + f[1]);
  double frac = 0.0;
  switch (s) {
    case SquareStage::kReach:
      frac = 1.0 - (Vec3(handlePos().data()) - Vec3(eefPos().data())).norm() / kReachDistance;
      break;
    case SquareStage::kGrasp:
      frac = (kFingerOpen - fingers) / (kFingerOpen - kNutHandleHalfWidth);
      break;
    case SquareStage::kLift:
      frac = bottom / (kPegHeight + kLiftClearance);
      break;
    case SquareStage::kAlign:
      frac = 1.0 - std::hypot(n(0) - kPegX, n(1) - kPegY) / kTransportDistance;
      break;
    case SquareStage::kInsert:
      frac = 1.0 - bottom / (kPegHeight + kLiftClearance);
      break;
    case SquareStage::kSuccess:
      break;
  }
  frac = std::clamp(frac, 0.0, 1.0);
  // Stay strictly below the next stage so the measure is monotone across the stage boundary.
  return (static_cast<int>(s) + 0.999 * frac) / (kNumSquareStages + 0.0);
}

}  // namespace synil
