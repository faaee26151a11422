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

void ScriptedOperator::Impl::dwellBeforeGrasp() {
  stage = Stage::kGrasp;
  pause(uniformInt(rng, p.dwell_min, p.dwell_max));  // verification before closing
  grip_pending = true;
}

// In the grasp and lift stages: closes a pending grip, or, when nothing is held (closed on
// nothing, or the object slipped out), opens and gives up the attempt. True when it did either.
bool ScriptedOperator::Impl::closeGripOrAbort(bool holding) {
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
