// The can task: the arm (arm_task.h) moves a can from the start bin to the goal bin, a stand-in
// for Robomimic "Can" (config/mujoco/arm_can.xml).
#pragma once

#include <string>

#include "synil/sim/arm_task.h"

namespace synil {

// Stages of CanTask::denseProgress(), in task order.
enum class TaskStage { kReach = 0, kGrasp, kLift, kCarry, kPlace, kRelease, kSuccess };
constexpr int kNumStages = 6;  // stages before kSuccess

class CanTask : public ArmTask {
 public:
  explicit CanTask(const std::string& mjcf_path);
  const char* taskName() const override { return "can"; }

  // The can rests inside the goal bin's walls, near the table, slowly moving, not gripped.
  bool success() const override;
  // (stage + fraction) / kNumStages, where fraction is 1 - normalised distance to the current
  // stage's goal (reach: eef to pre-grasp point; grasp: finger closure on the can; lift: can
  // height to lift height; carry: can xy to goal-bin centre; place: can height to table;
  // release: finger opening).
  double denseProgress() const override;
  TaskStage stage() const;
  int stageIndex() const override { return static_cast<int>(stage()); }
  int numStages() const override { return kNumStages; }
  const char* stageName(int index) const override;
  bool canGripped() const { return objectGripped(); }  // both finger pads touch the can

 protected:
  std::array<double, 7> placeObject(std::mt19937& gen) const override;
};

}  // namespace synil
