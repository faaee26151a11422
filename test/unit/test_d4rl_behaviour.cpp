// D4RL behaviour data: the learner's rollouts are recorded exactly (replayable from their seeds),
// collected datasets have the asked size, policies round-trip with their metadata, snapshot
// choice follows D4RL's "medium ≈ 1/3 expert", and the files round-trip through the reader,
// h5py and synil_convert.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "synil/d4rl/d4rl_behaviour.h"
#include "synil/io/hdf5_io.h"
#include "test_util.h"

namespace synil {
namespace {

using synil_test::freshTempDir;
using synil_test::inputErrorOf;
using synil_test::runCapture;
using synil_test::RunResult;
using synil_test::writeFile;

std::string modelPath(LocomotionRobot robot) {
  return std::string(SYNIL_SOURCE_DIR) + "/" + locomotionSpec(robot).mjcf_file;
}

// Re-simulates an episode from its seed and actions; its states and rewards must come back.
void expectReplayable(LocomotionTask& task, const Episode& e) {
  std::vector<double> obs = task.reset(e.info.seed);
  for (long t = 0; t < e.steps(); ++t) {
    for (size_t k = 0; k < obs.size(); ++k)
      ASSERT_EQ(obs[k], e.states(t, k)) << e.name << " t " << t;
    const Eigen::RowVectorXd a = e.actions.row(t);
    const LocomotionStep s = task.step(std::vector<double>(a.data(), a.data() + a.size()));
    ASSERT_EQ(s.reward, e.rewards(t)) << e.name << " t " << t;
    obs = s.observation;
    if (t + 1 == e.steps()) {
      EXPECT_EQ(s.terminal, e.info.success) << e.name;
    }
  }
  for (size_t k = 0; k < obs.size(); ++k) EXPECT_EQ(obs[k], e.finalState(k));
}

TEST(D4rlBehaviour, LearnerRolloutsAreRecordedExactly) {
  LocomotionTask task(LocomotionRobot::kHopper, modelPath(LocomotionRobot::kHopper));
  LocomotionTask check(LocomotionRobot::kHopper, modelPath(LocomotionRobot::kHopper));
  RecordedRollouts replay;
  int iteration = 0;
  const ArsEnvironment env = locomotionEnvironment(task, &replay, &iteration);
  ArsConfig config = defaultArsConfig(LocomotionRobot::kHopper, 3);
  config.directions = 2;
  config.top_directions = 1;
  config.max_episode_steps = 60;  // cut some rollouts short: they must be recorded too
  Ars ars(11, 3, config);
  for (iteration = 0; iteration < 3; ++iteration) ars.iterate(env);
  EXPECT_EQ(replay.data.episodes.size(), 3u * 2 * 2);
  EXPECT_EQ(replay.data.totalSteps(), ars.envSteps());
  ASSERT_EQ(replay.iteration.size(), replay.data.episodes.size());
  EXPECT_EQ(replay.iteration.front(), 0);
  EXPECT_EQ(replay.iteration.back(), 2);
  for (const Episode& e : replay.data.episodes) expectReplayable(check, e);
}

TEST(D4rlBehaviour, CollectedDatasetHasTheBudgetAndReplays) {
  LocomotionTask task(LocomotionRobot::kWalker2d, modelPath(LocomotionRobot::kWalker2d));
  const Dataset d = collectLocomotionDataset(task, uniformRandomPolicy(6, 1), 1234, 50);
  EXPECT_EQ(d.totalSteps(), 1234);
  ASSERT_GT(d.episodes.size(), 2u);              // random walkers fall within ~ a hundred steps
  EXPECT_FALSE(d.episodes.back().info.success);  // cut at the budget, not fallen
  EXPECT_TRUE(d.episodes.front().info.success);
  for (const Episode& e : d.episodes) expectReplayable(task, e);
}

// Hand-worked: 10 episodes of 100 steps, target 300 -> every ceil(1000 / 300) = 4th episode,
// i.e. episodes 0, 4, 8 (300 steps), in their order.
TEST(D4rlBehaviour, ThinningKeepsEveryKthEpisode) {
  Dataset data;
  data.stateDim = 1;
  data.actionDim = 1;
  for (int i = 0; i < 10; ++i) {
    Episode e;
    e.name = "e" + std::to_string(i);
    e.states = RowMatrix::Constant(100, 1, i);
    e.actions = RowMatrix::Zero(100, 1);
    data.episodes.push_back(e);
  }
  const Dataset thin = thinEpisodes(data, 300);
  ASSERT_EQ(thin.episodes.size(), 3u);
  EXPECT_EQ(thin.episodes[0].name, "e0");
  EXPECT_EQ(thin.episodes[1].name, "e4");
  EXPECT_EQ(thin.episodes[2].name, "e8");
  EXPECT_EQ(thin.totalSteps(), 300);
  EXPECT_EQ(thinEpisodes(data, 1000).episodes.size(), 10u);  // within the target: unchanged
  EXPECT_EQ(thinEpisodes(data, 0).episodes.size(), 10u);     // 0: no thinning
  EXPECT_EQ(thinEpisodes(data, 999).episodes.size(), 5u);    // every 2nd
}

TEST(D4rlBehaviour, SnapshotChoiceAndPolicyFile) {
  std::vector<LinearPolicySnapshot> s(5);
  const double returns[5] = {10, 300, 900, 3000, 2500};
  for (int i = 0; i < 5; ++i) s[i].eval_return = returns[i];
  EXPECT_EQ(expertSnapshotIndex(s), 3);
  EXPECT_EQ(mediumSnapshotIndex(s, 3), 2);  // 900 is nearest to 3000 / 3
  s[2].eval_return = 1200;                  // 200 from the target 1000, 300 is 700 from it
  EXPECT_EQ(mediumSnapshotIndex(s, 3), 2);
  s[2].eval_return = 1800;  // 800 from the target, 300 is 700 from it
  EXPECT_EQ(mediumSnapshotIndex(s, 3), 1);

  const std::string dir = freshTempDir("synil_d4rl");
  LinearPolicySnapshot p;
  p.robot = "hopper";
  p.iteration = 40;
  p.env_steps = 123456;
  p.eval_return = 1234.5;
  p.ars = defaultArsConfig(LocomotionRobot::kHopper, 9);
  p.policy.weights = Eigen::MatrixXd::Random(3, 11);
  p.policy.mean = Eigen::VectorXd::Random(11);
  p.policy.scale = Eigen::VectorXd::Random(11).cwiseAbs();
  saveLinearPolicy(dir + "/p.json", p);
  const LinearPolicySnapshot q = loadLinearPolicy(dir + "/p.json", "hopper");
  EXPECT_EQ(q.policy.weights, p.policy.weights);  // JSON keeps doubles exactly
  EXPECT_EQ(q.policy.mean, p.policy.mean);
  EXPECT_EQ(q.policy.scale, p.policy.scale);
  EXPECT_EQ(q.env_steps, 123456);
  EXPECT_EQ(q.ars.directions, 8);
  EXPECT_EQ(q.ars.seed, 9u);
  EXPECT_NE(inputErrorOf([&] {
              loadLinearPolicy(dir + "/p.json", "walker2d");
            }).find("a policy for robot 'hopper', not 'walker2d'"),
            std::string::npos);
  writeFile(dir + "/bad.json", R"({"format": "synil_linear_policy", "robot": "hopper"})");
  EXPECT_NE(inputErrorOf([&] { loadLinearPolicy(dir + "/bad.json"); }).find("iteration"),
            std::string::npos);
}

TEST(D4rlBehaviour, FilesRoundTripThroughReaderH5pyAndSynilConvert) {
  const std::string dir = freshTempDir("synil_d4rl");
  LocomotionTask task(LocomotionRobot::kHopper, modelPath(LocomotionRobot::kHopper));
  const Dataset d = collectLocomotionDataset(task, uniformRandomPolicy(3, 2), 500, 7);
  writeD4rlHdf5(dir + "/hopper-random.hdf5", d);

  const Dataset back = readD4rlHdf5(dir + "/hopper-random.hdf5");
  ASSERT_EQ(back.episodes.size(), d.episodes.size());
  for (size_t i = 0; i < d.episodes.size(); ++i) {
    EXPECT_TRUE((back.episodes[i].states.array() == d.episodes[i].states.array()).all());
    EXPECT_TRUE((back.episodes[i].actions.array() == d.episodes[i].actions.array()).all());
    EXPECT_TRUE((back.episodes[i].rewards.array() == d.episodes[i].rewards.array()).all());
    EXPECT_EQ(back.episodes[i].info.success, d.episodes[i].info.success);
  }

  const RunResult py =
      runCapture(std::string(SYNIL_PYTHON) + " " + SYNIL_SOURCE_DIR +
                     "/test/scripts/check_d4rl_h5py.py " + dir + "/hopper-random.hdf5",
                 dir);
  ASSERT_EQ(py.exitCode, 0) << py.err;
  const YAML::Node j = YAML::Load(py.out);  // JSON is YAML
  EXPECT_EQ(j["shapes"]["observations"][0].as<long>(), 500);
  EXPECT_EQ(j["shapes"]["observations"][1].as<int>(), 11);
  EXPECT_EQ(j["shapes"]["actions"][1].as<int>(), 3);
  EXPECT_EQ(j["shapes"]["rewards"].size(), 1u);
  EXPECT_EQ(j["dtypes"]["observations"].as<std::string>(), "float64");
  EXPECT_TRUE(j["chained"].as<bool>());
  ASSERT_EQ(j["episodes"].size(), d.episodes.size());
  for (size_t i = 0; i < d.episodes.size(); ++i) {
    EXPECT_EQ(j["episodes"][i]["steps"].as<long>(), d.episodes[i].steps());
    EXPECT_NEAR(j["episodes"][i]["return"].as<double>(), d.episodes[i].rewards.sum(), 1e-9);
    EXPECT_EQ(j["episodes"][i]["terminal"].as<bool>(), d.episodes[i].info.success);
  }

  const RunResult conv =
      runCapture(std::string(SYNIL_CONVERT_BIN) + " --input " + dir +
                     "/hopper-random.hdf5 --output " + dir + "/copy.hdf5 --to d4rl",
                 dir);
  ASSERT_EQ(conv.exitCode, 0) << conv.err;
  const Dataset copy = readD4rlHdf5(dir + "/copy.hdf5");
  ASSERT_EQ(copy.episodes.size(), d.episodes.size());
  for (size_t i = 0; i < d.episodes.size(); ++i) {
    EXPECT_TRUE((copy.episodes[i].states.array() == d.episodes[i].states.array()).all());
    EXPECT_TRUE((copy.episodes[i].rewards.array() == d.episodes[i].rewards.array()).all());
  }
}

TEST(SynilMakeD4rl, TinyRunWritesTheFiveDatasetsAndReferenceReturns) {
  const std::string dir = freshTempDir("synil_make_d4rl");
  const RunResult r =
      runCapture(std::string(SYNIL_MAKE_D4RL_BIN) + " --robot walker2d --out-dir " + dir +
                     "/out --iterations 2 --eval-every 1 --eval-episodes 1"
                     " --transitions 300 --quiet",
                 dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  for (const char* kind : {"random", "medium", "expert", "medium-replay", "medium-expert"}) {
    const Dataset d = readD4rlHdf5(dir + "/out/walker2d-" + kind + ".hdf5");
    EXPECT_EQ(d.stateDim, 17) << kind;
    EXPECT_EQ(d.actionDim, 6) << kind;
    const std::string k = kind;
    if (k == "medium-expert") {
      EXPECT_EQ(d.totalSteps(), 600);
    } else if (k != "medium-replay") {
      EXPECT_EQ(d.totalSteps(), 300) << kind;
    }
  }
  const YAML::Node ref = YAML::LoadFile(dir + "/out/reference_returns.json");
  EXPECT_EQ(ref["robot"].as<std::string>(), "walker2d");
  EXPECT_TRUE(std::isfinite(ref["random_return"].as<double>()));
  EXPECT_TRUE(std::isfinite(ref["expert_return"].as<double>()));
  EXPECT_DOUBLE_EQ(ref["d4rl_published"]["expert_return"].as<double>(), 4592.3);
  EXPECT_NEAR(ref["d4rl_published"]["our_expert_fraction"].as<double>(),
              ref["expert_return"].as<double>() / 4592.3, 1e-12);
  const LinearPolicySnapshot p =
      loadLinearPolicy(dir + "/out/policies/iter_00002.json", "walker2d");
  EXPECT_EQ(p.iteration, 2);
  EXPECT_EQ(p.ars.directions, 40);

  const RunResult bad =
      runCapture(std::string(SYNIL_MAKE_D4RL_BIN) + " --robot ant --out-dir " + dir + "/x", dir);
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_NE(bad.err.find("unknown locomotion robot 'ant'"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace synil
