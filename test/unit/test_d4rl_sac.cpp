// SAC behaviour data (d4rl_sac.h, synil_make_d4rl --behaviour sac) on a tiny budget: the five
// datasets are written and read back, medium-replay is the replay buffer's prefix up to the
// medium snapshot and replays from its seeds, the recorded actions are sampled (not the mean),
// the metadata names the behaviour, and a run extended on the same directory resumes from its
// checkpoint and gives what one uninterrupted run gives.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <string>

#include "synil/d4rl/d4rl_sac.h"
#include "synil/io/hdf5_io.h"
#include "test_util.h"

namespace synil {
namespace {

using synil_test::freshTempDir;
using synil_test::runCapture;
using synil_test::RunResult;

constexpr long kRandomSteps = 200;

std::string makeCommand(const std::string& out, long envSteps) {
  return std::string(SYNIL_MAKE_D4RL_BIN) + " --robot hopper --behaviour sac --out-dir " + out +
         " --env-steps " + std::to_string(envSteps) + " --random-steps " +
         std::to_string(kRandomSteps) +
         " --eval-every-steps 200 --checkpoint-every 100 --eval-episodes 1 --transitions 300";
}

SacReplay replayOf(const std::string& checkpoint, long envSteps) {
  SacConfig config = defaultSacConfig(0, envSteps);
  config.randomSteps = kRandomSteps;
  SacLearner learner(11, 3, config);
  learner.loadCheckpoint(checkpoint);
  return learner.replay();
}

TEST(SynilMakeD4rlSac, TinyRunWritesTheDatasetsFromTheReplayAndSampledActions) {
  const std::string dir = freshTempDir("synil_make_d4rl_sac");
  const RunResult r = runCapture(makeCommand(dir + "/out", 400) + " --quiet", dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  for (const char* kind : {"random", "medium", "expert", "medium-expert"}) {
    const Dataset d = readD4rlHdf5(dir + "/out/hopper-" + kind + ".hdf5");
    EXPECT_EQ(d.stateDim, 11) << kind;
    EXPECT_EQ(d.totalSteps(), std::string(kind) == "medium-expert" ? 600 : 300) << kind;
  }
  const YAML::Node ref = YAML::LoadFile(dir + "/out/reference_returns.json");
  EXPECT_EQ(ref["behaviour"].as<std::string>(), "sac");
  EXPECT_EQ(ref["sac"]["env_steps"].as<long>(), 400);
  EXPECT_EQ(ref["sac"]["actions"].as<std::string>(), "sampled");
  EXPECT_EQ(ref["training_env_steps"].as<long>(), 400);
  const long mediumSteps = ref["medium_snapshot"]["env_steps"].as<long>();
  EXPECT_TRUE(mediumSteps == 200 || mediumSteps == 400) << mediumSteps;

  // medium-replay: the buffer's first mediumSteps transitions, in order, cut into its episodes.
  const Dataset replayData = readD4rlHdf5(dir + "/out/hopper-medium-replay.hdf5");
  ASSERT_EQ(replayData.totalSteps(), mediumSteps);
  const SacReplay replay = replayOf(dir + "/out/sac_checkpoint.pt", 400);
  ASSERT_EQ(replay.size(), 400);
  long row = 0;
  LocomotionTask task(LocomotionRobot::kHopper);
  for (const Episode& e : replayData.episodes) {
    std::vector<double> obs = task.reset(kSacTrainingSeedBase + replay.episode[row]);
    for (long t = 0; t < e.steps(); ++t, ++row) {
      ASSERT_EQ(e.states.row(t), replay.states.row(row)) << e.name << " t " << t;
      ASSERT_EQ(e.actions.row(t), replay.actions.row(row)) << e.name << " t " << t;
      for (size_t k = 0; k < obs.size(); ++k) ASSERT_EQ(obs[k], e.states(t, k)) << e.name;
      const Eigen::RowVectorXd a = e.actions.row(t);
      obs = task.step(std::vector<double>(a.data(), a.data() + a.size())).observation;
    }
  }
  EXPECT_EQ(row, mediumSteps);

  // The expert's actions are draws from its tanh-Gaussian, not its mean action.
  const long expertSteps = ref["expert_snapshot"]["env_steps"].as<long>();
  char name[64];
  std::snprintf(name, sizeof name, "/out/policies/sac_%09ld.json", expertSteps);
  const SacSnapshot expert = loadSacSnapshot(dir + name, "hopper");
  const Dataset expertData = readD4rlHdf5(dir + "/out/hopper-expert.hdf5");
  const Episode& e = expertData.episodes.front();
  int differ = 0;
  for (long t = 0; t < e.steps(); ++t) {
    const Eigen::VectorXd mean = expert.policy.mean(e.states.row(t).transpose());
    if ((mean - e.actions.row(t).transpose()).norm() > 1e-6) ++differ;
  }
  EXPECT_EQ(differ, e.steps());
}

TEST(SynilMakeD4rlSac, AnExtendedRunResumesAndEqualsOneUninterruptedRun) {
  const std::string dir = freshTempDir("synil_make_d4rl_sac");
  ASSERT_EQ(runCapture(makeCommand(dir + "/a", 200) + " --quiet", dir).exitCode, 0);
  const RunResult resumed = runCapture(makeCommand(dir + "/a", 400), dir);
  ASSERT_EQ(resumed.exitCode, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("resumed from"), std::string::npos) << resumed.err;
  EXPECT_NE(resumed.err.find("at env step 200 of 400"), std::string::npos) << resumed.err;
  ASSERT_EQ(runCapture(makeCommand(dir + "/b", 400) + " --quiet", dir).exitCode, 0);
  const SacReplay a = replayOf(dir + "/a/sac_checkpoint.pt", 400),
                  b = replayOf(dir + "/b/sac_checkpoint.pt", 400);
  EXPECT_EQ(a.actions, b.actions);
  const Dataset ea = readD4rlHdf5(dir + "/a/hopper-expert.hdf5"),
                eb = readD4rlHdf5(dir + "/b/hopper-expert.hdf5");
  ASSERT_EQ(ea.episodes.size(), eb.episodes.size());
  for (size_t i = 0; i < ea.episodes.size(); ++i)
    EXPECT_EQ(ea.episodes[i].actions, eb.episodes[i].actions) << i;
  const RunResult bad = runCapture(
      std::string(SYNIL_MAKE_D4RL_BIN) + " --robot hopper --behaviour ppo --out-dir " + dir + "/x",
      dir);
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_NE(bad.err.find("--behaviour"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace synil
