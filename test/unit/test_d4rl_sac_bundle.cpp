// The SAC snapshot bundle (d4rl_sac_bundle.h, synil_make_d4rl --export-bundle / --from-bundle)
// on a tiny budget: a SAC run's bundle rebuilds all five datasets equal to the run's own, value
// for value (states, actions, rewards, final states, terminals, log densities), and two rebuilds
// are identical; a missing bundle, another robot or a damaged binary file is a named error.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "synil/core/errors.h"
#include "synil/d4rl/d4rl_sac_bundle.h"
#include "synil/io/hdf5_io.h"
#include "test_util.h"

namespace synil {
namespace {

using synil_test::freshTempDir;
using synil_test::runCapture;
using synil_test::RunResult;

const std::string kTool = SYNIL_MAKE_D4RL_BIN;
const char* const kKinds[] = {"random", "medium", "expert", "medium-expert", "medium-replay"};

void expectSameDatasets(const std::string& a, const std::string& b) {
  for (const char* kind : kKinds) {
    const Dataset x = readD4rlHdf5(a + "/hopper-" + kind + ".hdf5");
    const Dataset y = readD4rlHdf5(b + "/hopper-" + kind + ".hdf5");
    ASSERT_EQ(x.episodes.size(), y.episodes.size()) << kind;
    ASSERT_GT(x.totalSteps(), 0) << kind;
    for (size_t i = 0; i < x.episodes.size(); ++i) {
      const Episode &e = x.episodes[i], &f = y.episodes[i];
      EXPECT_EQ(e.states, f.states) << kind << " " << i;
      EXPECT_EQ(e.actions, f.actions) << kind << " " << i;
      EXPECT_EQ(e.rewards, f.rewards) << kind << " " << i;
      EXPECT_EQ(e.finalState, f.finalState) << kind << " " << i;
      EXPECT_EQ(e.info.success, f.info.success) << kind << " " << i;
      EXPECT_EQ(e.actionLogProbs, f.actionLogProbs) << kind << " " << i;
    }
  }
}

TEST(SacBundle, RebuildsTheRunsDatasetsExactlyAndTwiceTheSame) {
  const std::string dir = freshTempDir("synil_sac_bundle");
  const RunResult run = runCapture(
      kTool + " --robot hopper --behaviour sac --out-dir " + dir +
          "/run --env-steps 400 --random-steps 200 --eval-every-steps 200 --checkpoint-every 400"
          " --eval-episodes 1 --transitions 300 --replay-transitions 150 --seed 3 --quiet",
      dir);
  ASSERT_EQ(run.exitCode, 0) << run.err;
  const RunResult exported = runCapture(
      kTool + " --robot hopper --out-dir " + dir + "/run --export-bundle " + dir + "/bundle", dir);
  ASSERT_EQ(exported.exitCode, 0) << exported.err;
  const SacBundle bundle = readSacBundle(dir + "/bundle", "hopper");
  EXPECT_EQ(bundle.seed, 3u);
  EXPECT_EQ(bundle.transitions, 300);
  EXPECT_EQ(bundle.replayActions.rows(), bundle.replayLogProbs.size());
  EXPECT_FALSE(std::filesystem::exists(dir + "/bundle/sac_checkpoint.pt"));
  for (const char* out : {"/r1", "/r2"}) {
    const RunResult r = runCapture(kTool + " --robot hopper --out-dir " + dir + out +
                                       " --from-bundle " + dir + "/bundle --quiet",
                                   dir);
    ASSERT_EQ(r.exitCode, 0) << r.err;
  }
  expectSameDatasets(dir + "/run", dir + "/r1");
  expectSameDatasets(dir + "/r1", dir + "/r2");

  // A rebuilt dataset's reference returns name the bundle and keep the run's choices.
  std::ifstream refFile(dir + "/r1/reference_returns.json");
  const nlohmann::json ref = nlohmann::json::parse(refFile);
  EXPECT_EQ(ref["behaviour"], "sac");
  EXPECT_EQ(ref["rebuilt_from_bundle"]["version"], kSacBundleVersion);
  EXPECT_EQ(ref["medium_snapshot"]["env_steps"], bundle.meta["medium_snapshot"]["env_steps"]);

  // Errors: no bundle, another robot, a truncated action file.
  const RunResult missing = runCapture(
      kTool + " --robot hopper --out-dir " + dir + "/x --from-bundle " + dir + "/nothing", dir);
  EXPECT_EQ(missing.exitCode, 2);
  EXPECT_NE(missing.err.find("nothing/bundle.json"), std::string::npos) << missing.err;
  const RunResult robot = runCapture(
      kTool + " --robot walker2d --out-dir " + dir + "/x --from-bundle " + dir + "/bundle", dir);
  EXPECT_EQ(robot.exitCode, 2);
  EXPECT_NE(robot.err.find("robot"), std::string::npos) << robot.err;
  std::filesystem::resize_file(dir + "/bundle/replay_actions.f64", 16);
  try {
    readSacBundle(dir + "/bundle");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("replay_actions.f64: 16 bytes"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace synil
