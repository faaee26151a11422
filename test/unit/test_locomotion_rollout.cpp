// Locomotion evaluation: a policy whose mean action is a known constant earns the same return as
// that constant action stepped directly; D4RL's normalised score on hand values.
#include <gtest/gtest.h>

#include <cmath>

#include <yaml-cpp/yaml.h>

#include "policy_fixtures.h"
#include "synil/core/errors.h"
#include "synil/eval/locomotion_rollout.h"
#include "synil/eval/policy_rollout.h"
#include "test_util.h"

namespace synil {
namespace {

TEST(LocomotionRollout, ReturnOfAConstantPolicyMatchesDirectStepping) {
  const std::string path = std::string(SYNIL_SOURCE_DIR) + "/config/mujoco/hopper.xml";
  LocomotionTask task(LocomotionRobot::kHopper, path), direct(LocomotionRobot::kHopper, path);
  Policy policy = constantPolicy(11, {0.5f, -0.25f, 0.1f});
  const LocomotionEvaluationGroup g = evaluatePolicy(task, policy, 2, 3);
  ASSERT_EQ(g.rollouts.size(), 3u);
  double mean = 0.0;
  for (int k = 0; k < 3; ++k) {
    const uint32_t seed = evaluationTaskSeed(2, k);
    EXPECT_EQ(g.rollouts[k].taskSeed, seed);
    direct.reset(seed);
    // tanh of the float biases, as the actor computes them (float32 network).
    const std::vector<double> a = {std::tanh(0.5f), std::tanh(-0.25f), std::tanh(0.1f)};
    double ret = 0.0;
    int length = 0;
    for (;;) {
      const LocomotionStep s = direct.step(a);
      ret += s.reward;
      ++length;
      if (s.terminal || s.timeout) break;
    }
    EXPECT_NEAR(g.rollouts[k].totalReward, ret, 1e-6 * std::max(1.0, std::abs(ret)));
    EXPECT_EQ(g.rollouts[k].length, length);
    mean += ret / 3;
  }
  EXPECT_NEAR(g.meanReturn, mean, 1e-6 * std::max(1.0, std::abs(mean)));

  Policy wrong = constantPolicy(17, {0, 0, 0, 0, 0, 0});
  EXPECT_THROW(rolloutPolicy(task, wrong, 0), InputError);
}

TEST(LocomotionRollout, NormalizedScore) {
  EXPECT_DOUBLE_EQ(normalizedScore(-20.0, -20.0, 3180.0), 0.0);
  EXPECT_DOUBLE_EQ(normalizedScore(3180.0, -20.0, 3180.0), 100.0);
  EXPECT_DOUBLE_EQ(normalizedScore(1580.0, -20.0, 3180.0), 50.0);
  EXPECT_THROW(normalizedScore(1.0, 5.0, 5.0), InputError);
  EXPECT_THROW(normalizedScore(1.0, NAN, 5.0), InputError);
}

TEST(LocomotionRollout, ReferenceReturnsAreReadAndCheckedByName) {
  synil_test::TempDir dir;
  const std::string path = dir.file("reference_returns.json");
  synil_test::writeFile(path,
                        R"({"robot": "hopper", "random_return": -20, "expert_return": 3180})");
  const ReferenceReturns r = readReferenceReturns(path, LocomotionRobot::kHopper);
  EXPECT_DOUBLE_EQ(r.randomReturn, -20.0);
  EXPECT_DOUBLE_EQ(r.expertReturn, 3180.0);
  EXPECT_DOUBLE_EQ(r.normalized(1580.0), 50.0);
  auto errorOf = [&](const std::string& text, LocomotionRobot robot) {
    synil_test::writeFile(path, text);
    return synil_test::inputErrorOf([&] { readReferenceReturns(path, robot); });
  };
  const std::string good = R"({"robot": "hopper", "random_return": -20, "expert_return": 3180})";
  EXPECT_NE(errorOf(good, LocomotionRobot::kWalker2d).find("of robot 'hopper', not 'walker2d'"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({"robot": "hopper", "random_return": 5, "expert_return": 5})",
                    LocomotionRobot::kHopper)
                .find(path + ": reference returns: need finite random < expert"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({"robot": "hopper", "random_return": 5})", LocomotionRobot::kHopper)
                .find("missing field 'expert_return'"),
            std::string::npos);
  EXPECT_NE(errorOf("not json", LocomotionRobot::kHopper).find(path + ": not JSON"),
            std::string::npos);
  EXPECT_NE(synil_test::inputErrorOf([&] {
              readReferenceReturns(dir.file("none.json"), LocomotionRobot::kHopper);
            }).find("cannot open the reference returns"),
            std::string::npos);
}

TEST(LocomotionRollout, SynilEvaluateTaskReportsReturnAndNormalisedScore) {
  const std::string dir = synil_test::freshTempDir("synil_eval_loco");
  Policy policy = constantPolicy(17, {0.3f, -0.2f, 0.1f, 0.0f, 0.2f, -0.1f});
  policy.save(dir + "/policy.pt");
  synil_test::writeFile(dir + "/ref.json",
                        R"({"robot": "walker2d", "random_return": -5.0, "expert_return": 995.0})");
  const synil_test::RunResult r = synil_test::runCapture(
      std::string(SYNIL_EVALUATE_BIN) + " --policy " + dir + "/policy.pt --task walker2d" +
          " --reference " + dir + "/ref.json --episodes 1 --seeds 0,1 --json " + dir + "/e.json",
      dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const YAML::Node j = YAML::LoadFile(dir + "/e.json");
  const std::string path = std::string(SYNIL_SOURCE_DIR) + "/config/mujoco/walker2d.xml";
  LocomotionTask task(LocomotionRobot::kWalker2d, path);
  for (int g = 0; g < 2; ++g) {
    const double want = evaluatePolicy(task, policy, g, 1).meanReturn;
    EXPECT_NEAR(j["seeds"][g]["return"].as<double>(), want, 1e-9);
    EXPECT_NEAR(j["seeds"][g]["normalized"].as<double>(), (want + 5.0) / 10.0, 1e-9);
  }
  const synil_test::RunResult wrong =
      synil_test::runCapture(std::string(SYNIL_EVALUATE_BIN) + " --policy " + dir +
                                 "/policy.pt --task hopper" + " --reference " + dir + "/ref.json",
                             dir);
  EXPECT_EQ(wrong.exitCode, 2);
  EXPECT_NE(wrong.err.find("not 'hopper'"), std::string::npos) << wrong.err;
}

}  // namespace
}  // namespace synil
