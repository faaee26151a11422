// The square task's plan for the scripted operators (the person x device model is
// operator_model.h): reach above the nut's handle, descend, grasp, lift the nut clear of the peg,
// carry it over the peg while turning it square to the peg, lower it down the peg, release.
// Heights come from the scene (square_task.h), the aim from what the person sees (the
// observation); a nut that lands on the peg's top is lifted, re-aimed and lowered again.
#include <cmath>

#include "operator_model.h"
#include "synil/sim/square_task.h"

namespace synil {
namespace {

constexpr double kAboveHandle = 0.10;  // eef above the handle before descending
// Where along the handle the pads close (nut-local x): the pads are 0.04 m long, so at the
// handle's centre (0.054) they would land on the nut's wall (outer face at 0.04375); people
// grasp the handle's outer part, the pads' inner end a few mm clear of the wall.
constexpr double kGraspAlongHandle = 0.0675;
constexpr double kGraspAbove = 0.015;      // eef above the handle centre when closing
constexpr double kLowApproach = 0.06;      // "down first": slide across this far above the handle
constexpr double kMissHeight = 0.09;       // a misjudged grasp closes this far too high
constexpr double kDirectClearance = 0.02;  // nut bottom above the peg top, carried straight over
constexpr double kHighClearance = 0.08;    // "from above": carried high, then brought down
constexpr double kHoverClearance = 0.01;   // nut bottom above the peg top before lowering
constexpr double kSeatedDepth = 0.03;      // nut this far down the peg: it is on
constexpr int kMaxPlaceTries = 3;          // lowering attempts before letting go and regrasping

Vec3 nutPos(const Observation& o) {
  return Vec3(o[obs::kObjectPos], o[obs::kObjectPos + 1], o[obs::kObjectPos + 2]);
}
Quat nutQuat(const Observation& o) {
  return Quat(o[obs::kObjectQuat], o[obs::kObjectQuat + 1], o[obs::kObjectQuat + 2],
              o[obs::kObjectQuat + 3]);
}
Vec3 handlePos(const Observation& o) {
  return nutPos(o) + nutQuat(o) * Vec3(kGraspAlongHandle, 0.0, 0.0);
}
// Heading of the nut's local x axis (its handle) about world z.
double nutYaw(const Observation& o) {
  const Vec3 x = nutQuat(o) * Vec3::UnitX();
  return std::atan2(x.y(), x.x());
}
double wrapPi(double a) { return std::remainder(a, 2.0 * M_PI); }

}  // namespace

void ScriptedOperator::Impl::startSquareAttempt(const Observation& o, const Vec3& eef) {
  beginAttempt();
  place_tries = 0;
  const Vec3 aim = handlePos(o) + aim_offset;
  // The fingers close along the eef y axis, which is world y turned by `yaw`: across the handle
  // means yaw = nut yaw (mod pi). The usual wrist turn is the one within a quarter turn; the
  // other side is the same grasp with the wrist turned half a turn further, where it reaches.
  const double usual = std::remainder(nutYaw(o), M_PI);
  const double other = usual > 0 ? usual - M_PI : usual + M_PI;
  yaw = strategy.high_grasp && std::abs(other) < 2.4 ? other : usual;
  lying = false;
  approach(eef, aim, kAboveHandle, kLowApproach);
}

bool ScriptedOperator::Impl::squareObjectLost(const Observation& o, const Vec3& eef) const {
  return (stage == Stage::kCarry || stage == Stage::kPlace) && (handlePos(o) - eef).norm() > 0.04;
}

void ScriptedOperator::Impl::advanceSquareStage(const Observation& o, const Vec3& eef) {
  const Vec3 nut = nutPos(o), handle = handlePos(o);  // handle: the grasp point
  const double fingers = 0.5 * (o[obs::kFingers] + o[obs::kFingers + 1]);
  const bool holding = fingers > kNutHandleHalfWidth - 0.006 && (handle - eef).norm() < 0.03;
  const double clearance = strategy.high_carry ? kHighClearance : kDirectClearance;
  // eef height that puts the held nut's bottom `above` the peg top.
  const auto eefZFor = [&](double above) {
    return kPegHeight + above + kNutHalfThickness + (eef.z() - nut.z());
  };
  switch (stage) {
    case Stage::kStart:
      startAttempt(o, eef);
      break;
    case Stage::kReach: {
      stage = Stage::kDescend;
      const Vec3 aim = handle + aim_offset;  // re-aimed at where the handle is now
      const double z = handle.z() + kGraspAbove + (miss_this_attempt ? kMissHeight : 0.0);
      move(Vec3(aim.x(), aim.y(), z), true, true);
      break;
    }
    case Stage::kDescend:
    case Stage::kGrasp:
    case Stage::kLift: {
      if (advancePickStage(holding, eefZFor(clearance))) break;
      // Carry over the peg, turning the nut square to it on the way (the smaller turn).
      stage = Stage::kCarry;
      const double turn = -std::remainder(nutYaw(o), M_PI / 2);
      yaw = wrapPi(yaw + turn);
      const Vec3 r = Eigen::AngleAxisd(turn, Vec3::UnitZ()) * Vec3(nut - eef);
      const Vec3 goal(kPegX + p.aim_error * normal(rng) - r.x(),
                      kPegY + p.aim_error * normal(rng) - r.y(), ref.z());
      move(goal, true, false, p.curvature);
      break;
    }
    case Stage::kCarry: {
      // Over the peg: look, correct the nut's offset from the peg axis, come down to just above
      // the peg (from above: a descent first), then lower it down the peg.
      stage = Stage::kPlace;
      const Vec3 off(kPegX - nut.x(), kPegY - nut.y(), 0.0);
      const double hover = std::min(ref.z(), eefZFor(kHoverClearance));
      move(Vec3(ref.x() + off.x(), ref.y() + off.y(), hover), true, true);
      const double down = std::max(0.0, nut.z() - kNutHalfThickness - 0.002);
      move(Vec3(ref.x(), ref.y(), eef.z() - down), false, false);
      break;
    }
    case Stage::kPlace:
      if (nut.z() - kNutHalfThickness > kPegHeight - kSeatedDepth) {
        // Sitting on the peg's top edge: lift, re-aim, lower again; after a few tries regrasp.
        if (++place_tries > kMaxPlaceTries) {
          abortAttempt();
        } else {
          stage = Stage::kCarry;
          move(ref + Vec3(0, 0, 0.03), false, false);
        }
        break;
      }
      dwellThenRelease();
      break;
    default:
      advanceEndStage(o, eef);
      break;
  }
}

}  // namespace synil
