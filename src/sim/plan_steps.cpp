// The plan steps the can and the square task share: how a person starts an attempt, approaches
// the grasp point, verifies before closing and before opening, gives up an attempt, and ends.
// The task plans (demonstrator.cpp, square_plan.cpp) choose the targets.
#include "operator_model.h"

namespace synil {

void ScriptedOperator::Impl::beginAttempt() {
  ++attempts;
  aim_offset = Vec3(p.aim_error * normal(rng), p.aim_error * normal(rng), 0.0);
  miss_this_attempt = strategy.regrasp && deliberate_misses < p.max_regrasps;
  if (miss_this_attempt) ++deliberate_misses;
}

// From `eef` to `above` over the aim point: up first, so as to clear whatever is below, then
// across; or, with the "down first" strategy on the first attempt, down to `low` over the aim
// point's height first, then across at that height.
void ScriptedOperator::Impl::approach(const Vec3& eef, const Vec3& aim, double above, double low) {
  ref = eef;
  stage = Stage::kReach;
  grip = -1.0;
  const double top = std::max(aim.z() + above, ref.z());
  if (strategy.down_first && attempts == 1) {
    move(Vec3(ref.x(), ref.y(), std::min(ref.z(), aim.z() + low)), false, false);
    move(Vec3(aim.x(), aim.y(), ref.z()), true, false, p.curvature);
  } else {
    move(Vec3(ref.x(), ref.y(), top), false, false);
    move(Vec3(aim.x(), aim.y(), top), true, false, p.curvature);
  }
}

// The descend, grasp and lift stages: over the grasp point a verification dwell, then the
// fingers close, then the lift straight up to `liftZ`; holding nothing after closing (closed on
// nothing, or the object slipped out) opens the fingers and gives the attempt up. False once the
// object is lifted: the task's carry comes next.
bool ScriptedOperator::Impl::advancePickStage(bool holding, double liftZ) {
  if (stage == Stage::kDescend) {
    stage = Stage::kGrasp;
    pause(uniformInt(rng, p.dwell_min, p.dwell_max));  // verification before closing
    grip_pending = true;
    return true;
  }
  if (grip_pending) {
    grip_pending = false;
    grip = 1.0;
    pause(p.grip_close_steps);
    return true;
  }
  if (!holding) {
    abortAttempt();
    return true;
  }
  if (stage == Stage::kGrasp) {
    stage = Stage::kLift;
    move(Vec3(ref.x(), ref.y(), liftZ), false, false);
    return true;
  }
  return false;
}

void ScriptedOperator::Impl::abortAttempt() {
  ++failures;
  stage = Stage::kAbort;
  grip = -1.0;
  pause(p.release_steps + 2);
}

// In the place stage: a verification dwell first, then the fingers open.
void ScriptedOperator::Impl::dwellThenRelease() {
  if (!release_pending) {
    release_pending = true;
    pause(uniformInt(rng, p.dwell_min, p.dwell_max));  // verification before opening
    return;
  }
  release_pending = false;
  stage = Stage::kRelease;
  grip = -1.0;
  pause(p.release_steps);
}

// The stages after a release or an abort; false when `stage` is none of them.
bool ScriptedOperator::Impl::advanceEndStage(const Observation& o, const Vec3& eef) {
  switch (stage) {
    case Stage::kRelease:
      stage = Stage::kRetreat;
      move(ref + Vec3(0, 0, kRetreatUp), false, false);
      return true;
    case Stage::kAbort:
      if (attempts < kMaxAttempts)
        startAttempt(o, eef);
      else
        stage = Stage::kIdle;
      return true;
    case Stage::kRetreat:
    case Stage::kIdle:
      stage = Stage::kIdle;
      pause(1);
      return true;
    default:
      return false;
  }
}

}  // namespace synil
