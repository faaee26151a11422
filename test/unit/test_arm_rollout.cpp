// Arm-task evaluation: where rollouts stop (the furthest task stage, synil_evaluate's table) for a
// policy whose action is known, and the stage names both arm tasks report.
#include <gtest/gtest.h>

#include <numeric>
#include <string>

#include "policy_fixtures.h"
#include "synil/eval/policy_rollout.h"
#include "synil/sim/can_task.h"
#include "synil/sim/square_task.h"

namespace synil {
namespace {

const std::string kMujocoDir = std::string(SYNIL_SOURCE_DIR) + "/config/mujoco/";

TEST(ArmRollout, AStillArmNeverLeavesTheReachStage) {
  CanTask task(kMujocoDir + "arm_can.xml");
  Policy still = constantPolicy(kObservationDim, std::vector<float>(kActionDim, 0.0f));
  const EvaluationGroup g = evaluatePolicy(task, still, 0, 3, 30);
  ASSERT_EQ(g.furthestStageCounts.size(), static_cast<size_t>(task.numStages() + 1));
  EXPECT_EQ(g.furthestStageCounts[0], 3);
  EXPECT_EQ(std::accumulate(g.furthestStageCounts.begin(), g.furthestStageCounts.end(), 0), 3);
  EXPECT_EQ(g.successRate, 0.0);
  for (const RolloutResult& r : g.rollouts) {
    EXPECT_EQ(r.furthestStage, 0);
    EXPECT_EQ(r.length, 30);
  }
}

// The arm moving straight down from home (action z = tanh(-0.5) ~ -0.46, ~2 cm per step) reaches
// the table beside the can, never the can itself: still reach, whatever the seed.
TEST(ArmRollout, MovingAwayFromTheCanStaysInReachAndCountsEveryRollout) {
  CanTask task(kMujocoDir + "arm_can.xml");
  std::vector<float> down(kActionDim, 0.0f);
  down[2] = -0.5f;
  Policy policy = constantPolicy(kObservationDim, down);
  const EvaluationGroup g = evaluatePolicy(task, policy, 1, 4, 40);
  EXPECT_EQ(std::accumulate(g.furthestStageCounts.begin(), g.furthestStageCounts.end(), 0), 4);
  EXPECT_EQ(g.furthestStageCounts.back(), 0);  // the last entry counts successes
  EXPECT_EQ(g.furthestStageCounts[0], 4);
}

TEST(ArmRollout, StageNamesEndInSuccess) {
  CanTask can(kMujocoDir + "arm_can.xml");
  SquareTask square(kMujocoDir + "arm_square.xml");
  EXPECT_STREQ(can.stageName(0), "reach");
  EXPECT_STREQ(can.stageName(static_cast<int>(TaskStage::kRelease)), "release");
  EXPECT_STREQ(can.stageName(can.numStages()), "success");
  EXPECT_STREQ(square.stageName(static_cast<int>(SquareStage::kInsert)), "insert");
  EXPECT_STREQ(square.stageName(square.numStages()), "success");
  EXPECT_STREQ(can.stageName(-1), "?");
  EXPECT_STREQ(square.stageName(square.numStages() + 1), "?");
}

}  // namespace
}  // namespace synil
