// The square task: the arm (arm_task.h) picks a square nut by its handle and fits it over a
// square peg, a stand-in for Robomimic "Square" (robosuite NutAssemblySquare,
// config/mujoco/arm_square.xml). The physical sizes are robosuite's.
#pragma once

#include <string>

#include "synil/sim/arm_task.h"

namespace synil {

// Scene geometry shared with config/mujoco/arm_square.xml (keep in sync). robosuite's layout is
// turned by 90 degrees about z so that it fits this arm's reach: robosuite's nut region
// (NutAssembly placement sampler: x in [-0.115, -0.11], y in [0.11, 0.225] about the table
// centre, any yaw) and peg1 (0.23, 0.1) become the region and the peg below.
constexpr double kPegX = 0.45, kPegY = 0.17;
constexpr double kPegHalfWidth = 0.016;  // robosuite peg1: box half-size 0.016 m
constexpr double kPegHeight = 0.13;      // peg1 top above robosuite's table top
constexpr double kNutRegionMinX = 0.325, kNutRegionMaxX = 0.44;
constexpr double kNutRegionMinY = -0.175, kNutRegionMaxY = -0.17;
// robosuite square-nut.xml: walls 0.021 m thick around a hole of half-width 0.03325 - 0.0105,
// a handle box centred 0.054 m out along the nut's local x, 0.0318 m wide, all 0.02 m thick.
constexpr double kNutHalfThickness = 0.01;
constexpr double kNutOuterHalfWidth = 0.04375;  // the walls' outer faces (arm_square.xml)
constexpr double kNutHoleHalfWidth = 0.02275;
constexpr double kNutHandleOffset = 0.054;
constexpr double kNutHandleHalfWidth = 0.015875;

// Stages of SquareTask::denseProgress(), in task order.
enum class SquareStage { kReach = 0, kGrasp, kLift, kAlign, kInsert, kSuccess };
constexpr int kNumSquareStages = 5;  // stages before kSuccess

class SquareTask : public ArmTask {
 public:
  explicit SquareTask(const std::string& mjcf_path);
  const char* taskName() const override { return "square"; }

  // robosuite's on_peg test: the nut centre within 0.03 m of the peg axis in x and y and below
  // 0.05 m above the table (it sits down the peg: a nut beside the peg is at least 0.06 m
  // off its axis), and the eef away from the nut centre (robosuite: 1 - tanh(10 d) < 0.6).
  bool success() const override;
  // (stage + fraction) / kNumSquareStages; fraction per stage: reach: eef to the handle; grasp:
  // finger closure on the handle; lift: nut bottom to the peg top; align: nut centre xy to the
  // peg axis; insert: nut height down the peg.
  double denseProgress() const override;
  SquareStage stage() const;
  int stageIndex() const override { return static_cast<int>(stage()); }
  int numStages() const override { return kNumSquareStages; }
  const char* stageName(int index) const override;
  // World position of the handle's centre (where the operators grasp).
  std::array<double, 3> handlePos() const;

 protected:
  std::array<double, 7> placeObject(std::mt19937& gen) const override;
};

}  // namespace synil
