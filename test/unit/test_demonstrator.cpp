// Scripted operators: config loading, episode records, success, and that skill tiers differ in
// measured motor behaviour (smoothness, length, failed grasps) in the intended order.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "synil/demonstrator.h"
#include "synil/errors.h"
#include "test_util.h"

namespace synil {
namespace {

const std::string kSrc = SYNIL_SOURCE_DIR;
const std::string kModel = kSrc + "/config/mujoco/arm_can.xml";
const std::string kOperators = kSrc + "/config/operators.yaml";
constexpr int kSeeds = 10;

struct TierStats {
  int attempts = 0, successes = 0, failed_grasps = 0;
  double jerk = 0, length = 0;  // means over successful episodes
};

// Runs every operator on seeds 0..kSeeds-1 once for the whole suite (≈ 60 episodes).
class Operators : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    params_ = new std::vector<OperatorParams>(loadOperatorParams(kOperators));
    episodes_ = new std::map<std::string, std::vector<EpisodeRecord>>();
    ArmTask task(kModel);
    for (const auto& name : operatorNames()) {
      ScriptedOperator op(findOperator(*params_, name));
      for (int s = 0; s < kSeeds; ++s)
        (*episodes_)[name].push_back(runEpisode(task, op, s, kHorizon));
    }
  }
  static void TearDownTestSuite() {
    delete params_;
    delete episodes_;
  }
  static TierStats tier(const std::string& prefix) {
    TierStats t;
    for (const auto& [name, eps] : *episodes_) {
      if (name.rfind(prefix, 0) != 0) continue;
      for (const auto& e : eps) {
        ++t.attempts;
        t.failed_grasps += e.failed_grasps;
        if (!e.success) continue;
        ++t.successes;
        t.jerk += meanSquaredJerk(e);
        t.length += e.length;
      }
    }
    t.jerk /= t.successes;
    t.length /= t.successes;
    return t;
  }
  static std::vector<OperatorParams>* params_;
  static std::map<std::string, std::vector<EpisodeRecord>>* episodes_;
};
std::vector<OperatorParams>* Operators::params_ = nullptr;
std::map<std::string, std::vector<EpisodeRecord>>* Operators::episodes_ = nullptr;

TEST_F(Operators, ConfigHasTheSixNamedOperatorsWithMatchingTiers) {
  ASSERT_EQ(params_->size(), 6u);
  for (const auto& name : operatorNames()) {
    const OperatorParams& p = findOperator(*params_, name);
    EXPECT_EQ(name.rfind(p.tier + "_operator_", 0), 0u) << name << " tier " << p.tier;
  }
  EXPECT_THROW(findOperator(*params_, "expert_operator_9"), InputError);
}

// Seeds 0, 1, 2: the better and okay operators must succeed on all three, the worse ones (which
// fail now and then by design: misses, slips, timeouts) on at least two.
TEST_F(Operators, EachOperatorSucceedsOnFixedSeeds) {
  for (const auto& name : operatorNames()) {
    int ok = 0;
    for (int s : {0, 1, 2}) ok += (*episodes_)[name][s].success;
    EXPECT_GE(ok, name.rfind("worse", 0) == 0 ? 2 : 3) << name;
  }
}

TEST_F(Operators, SuccessRatesPerTier) {
  EXPECT_GE(tier("better").successes, 19);  // of 20 attempts
  EXPECT_GE(tier("okay").successes, 17);
  EXPECT_GE(tier("worse").successes, 14);
}

TEST_F(Operators, TiersDifferInSmoothnessLengthAndGraspFailures) {
  const TierStats b = tier("better"), o = tier("okay"), w = tier("worse");
  EXPECT_LT(b.jerk, o.jerk);
  EXPECT_LT(o.jerk, w.jerk);
  EXPECT_LT(b.length, o.length);
  EXPECT_LT(o.length, w.length);
  EXPECT_EQ(b.failed_grasps, 0);
  EXPECT_GT(w.failed_grasps, o.failed_grasps);
  // Demo lengths in the intended range.
  EXPECT_GT(b.length, 60);
  EXPECT_LT(w.length, 450);
}

TEST_F(Operators, EpisodeRecordIsConsistent) {
  ArmTask task(kModel);
  for (const auto& [name, eps] : *episodes_) {
    for (const auto& e : eps) {
      ASSERT_EQ(e.observations.size(), static_cast<size_t>(e.length)) << name;
      ASSERT_EQ(e.actions.size(), e.observations.size());
      ASSERT_EQ(e.dense_progress.size(), e.observations.size());
      ASSERT_EQ(e.sparse_rewards.size(), e.observations.size());
      EXPECT_EQ(e.sim_warnings, 0) << name << " seed " << e.seed;
      double reward_sum = 0;
      for (double r : e.sparse_rewards) reward_sum += r;
      for (const auto& a : e.actions) {
        for (double v : a) ASSERT_TRUE(v >= -1.0 && v <= 1.0) << name;
      }
      if (e.success) {
        EXPECT_EQ(reward_sum, 1.0) << name << " seed " << e.seed;
        EXPECT_EQ(e.sparse_rewards.back(), 1.0);
        EXPECT_EQ(e.dense_progress.back(), 1.0);
        EXPECT_LE(e.length, kHorizon);
      } else {
        EXPECT_EQ(reward_sum, 0.0);
        EXPECT_EQ(e.length, kHorizon);
      }
    }
  }
  // observations[0] is the reset observation of that seed.
  const auto& e = (*episodes_)["okay_operator_1"][3];
  const Observation reset = task.reset(e.seed);
  for (int i = 0; i < kObservationDim; ++i) EXPECT_EQ(e.observations[0][i], reset[i]);
}

TEST_F(Operators, DenseProgressRisesThroughTheStagesForASmoothOperator) {
  const auto& e = (*episodes_)["better_operator_1"][0];
  ASSERT_TRUE(e.success);
  double lowest_after = 1.0;  // monotone up to small dips (the eef rises before grasping)
  int big_drops = 0;
  for (size_t t = 1; t < e.dense_progress.size(); ++t) {
    if (e.dense_progress[t] < e.dense_progress[t - 1] - 0.02) ++big_drops;
  }
  for (size_t t = e.dense_progress.size() / 2; t < e.dense_progress.size(); ++t) {
    lowest_after = std::min(lowest_after, e.dense_progress[t]);
  }
  EXPECT_EQ(big_drops, 0);
  EXPECT_GT(lowest_after, e.dense_progress[e.dense_progress.size() / 4]);
}

TEST_F(Operators, OperatorsAreDeterministicAndDistinct) {
  ArmTask task(kModel);
  ScriptedOperator worse(findOperator(*params_, "worse_operator_1"));
  const EpisodeRecord again = runEpisode(task, worse, 4, kHorizon);
  const EpisodeRecord& first = (*episodes_)["worse_operator_1"][4];
  ASSERT_EQ(again.length, first.length);
  for (int t = 0; t < again.length; ++t) {
    for (int i = 0; i < kActionDim; ++i) ASSERT_EQ(again.actions[t][i], first.actions[t][i]);
  }
  // Same seed, other operator of the same tier: different motion.
  EXPECT_NE((*episodes_)["worse_operator_2"][4].actions[5],
            (*episodes_)["worse_operator_1"][4].actions[5]);
}

TEST(OperatorConfig, MissingFileAndBadFieldAreReported) {
  try {
    loadOperatorParams("/nonexistent/operators.yaml");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/operators.yaml"), std::string::npos);
  }
  const synil_test::TempDir dir("synil_operators");
  const std::string path = dir.file("bad_operators.yaml");
  {
    std::ifstream in(kOperators);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto at = text.find("peak_speed: 0.45");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 16, "peak_speed: -3.0");
    std::ofstream(path) << text;
  }
  try {
    loadOperatorParams(path);
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("peak_speed"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("better_operator_1"), std::string::npos) << e.what();
  }
}

TEST(MotionMetrics, JerkAndPathLengthOfKnownPaths) {
  EpisodeRecord e;
  const double dt = 1.0 / kControlHz;
  for (int t = 0; t < 10; ++t) {
    Observation o{};
    o[0] = 0.01 * t;  // constant velocity: zero jerk
    e.observations.push_back(o);
  }
  e.final_observation = Observation{};
  e.final_observation[0] = 0.1;
  EXPECT_NEAR(meanSquaredJerk(e), 0.0, 1e-6);
  EXPECT_NEAR(eefPathLength(e), 0.1, 1e-12);
  e.observations[5][0] += 0.001;  // one bump: third differences 1, -3, 3, -1 (× 1 mm / dt³)
  const double unit = 0.001 / (dt * dt * dt);
  EXPECT_NEAR(meanSquaredJerk(e), unit * unit * 20.0 / 8.0, 1e-6 * unit * unit);
}

}  // namespace
}  // namespace synil
