// The D4RL plan from the shipped profiles: nine datasets x the three methods x the seeds, each
// stage reading what its dependency writes; the profile's d4rl: section is checked by name.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "pipeline_test_util.h"
#include "synil/core/errors.h"
#include "synil/pipeline/d4rl_plan.h"
#include "synil/pipeline/pipeline_profile.h"
#include "test_util.h"

namespace synil {
namespace {

const std::string kSrc = SYNIL_SOURCE_DIR;
namespace fs = std::filesystem;

using synil_test::has;
PipelineLayout layout() { return synil_test::planLayout(); }

TEST(D4rlPlan, QuickProfilePlansTheNineDatasetsOfThePaper) {
  const PipelineProfile p = loadPipelineProfile(kSrc + "/config/d4rl_quick.yaml");
  ASSERT_EQ(p.benchmark, Benchmark::kD4rl);
  EXPECT_EQ(p.d4rl.robots.size(), 3u);
  EXPECT_EQ(p.d4rl.datasets,
            (std::vector<std::string>{"medium", "medium-replay", "medium-expert"}));
  EXPECT_EQ(p.learning.synergy.horizon, 200);  // the paper's D4RL windows
  EXPECT_EQ(p.learning.synergy.stride, 100);
  EXPECT_EQ(p.learning.synergy.eta, 0.05);
  EXPECT_EQ(p.evalEpisodes, 10);
  EXPECT_EQ(p.seeds.size(), 3u);
  const auto tasks = planD4rlPipeline(p, layout());
  std::map<std::string, const PipelineTask*> byId;
  std::set<std::string> outputs;
  for (const PipelineTask& t : tasks) {
    EXPECT_TRUE(byId.emplace(t.id, &t).second) << "duplicate " << t.id;
    for (const std::string& o : t.outputs) EXPECT_TRUE(outputs.insert(o).second) << o;
  }
  // 3 robots + 9 datasets x (score, reward, correlation + 7 methods x 3 seeds x 2) + plot +
  // table; the 7: the paper's BC, SynIL, IQL-true, the offset ablation and three controls.
  ASSERT_EQ(d4rlMethods().size(), 7u);
  EXPECT_EQ(tasks.size(), 3u + 9u * (3u + 42u) + 2u);
  // The controls' rewards: the shuffled SSRR model (it waits for the model) and the constants.
  const std::string name = d4rlDatasetName("hopper", "medium-replay");
  for (const auto& [id, reward] :
       std::vector<std::pair<std::string, std::string>>{{"synil_shuffled", "shuffled:"},
                                                        {"iql_time", "constant:-1"},
                                                        {"iql_survival", "constant:1"},
                                                        {"synil_offset_none", "synergy:"}}) {
    const PipelineTask& t = *byId.at("train_" + id + "_" + name + "_seed0");
    const auto at = std::find(t.command.begin(), t.command.end(), "--reward");
    ASSERT_NE(at, t.command.end()) << id;
    EXPECT_EQ((at + 1)->rfind(reward, 0), 0u) << id << ": " << *(at + 1);
    const bool waits = std::find(t.deps.begin(), t.deps.end(), "reward_" + name) != t.deps.end();
    EXPECT_EQ(waits, reward.back() == ':') << id;
  }
  const PipelineTask& none = *byId.at("train_synil_offset_none_" + name + "_seed0");
  EXPECT_NE(std::find(none.command.begin(), none.command.end(), "--reward-offset"),
            none.command.end());
  int withPaper = 0;
  for (const std::string& robot : p.d4rl.robots)
    for (const std::string& kind : p.d4rl.datasets) {
      withPaper += d4rlPaperRow(robot, kind) != nullptr;
      const std::string name = d4rlDatasetName(robot, kind);
      const PipelineTask& train = *byId.at("train_synil_" + name + "_seed1");
      EXPECT_TRUE(has(train.command, "synergy:/run/rewards/" + name + ".pt")) << name;
      EXPECT_TRUE(has(train.command, "/run/d4rl/" + robot + "/" + name + ".hdf5")) << name;
      EXPECT_TRUE(has(train.deps, "reward_" + name));
      EXPECT_TRUE(has(byId.at("train_iql_true_" + name + "_seed0")->command, "dataset"));
      EXPECT_FALSE(has(byId.at("train_bc_" + name + "_seed0")->command, "--reward"));
      const PipelineTask& eval = *byId.at("eval_bc_" + name + "_seed2");
      EXPECT_TRUE(has(eval.command, robot)) << name;  // --task ROBOT
      EXPECT_TRUE(has(eval.command, "/run/d4rl/" + robot + "/reference_returns.json"));
      EXPECT_TRUE(has(eval.command, "10"));
    }
  EXPECT_EQ(withPaper, 9);  // every dataset has the paper's numbers beside it
  for (const PipelineTask& t : tasks)
    for (const std::string& dep : t.deps) EXPECT_TRUE(byId.count(dep)) << t.id << " -> " << dep;
}

// A dataset whose every episode is shorter than H (walker2d falling early) has no window: its
// reward stage says so, from the score stage's output, instead of failing the run.
TEST(D4rlPlan, ADatasetWithoutWindowsMakesTheRewardStageNotApplicable) {
  synil_test::TempDir dir;
  PipelineLayout l = layout();
  l.runDir = dir.path();
  const PipelineProfile p = loadPipelineProfile(kSrc + "/test/data/tiny_d4rl.yaml");
  const auto tasks = planD4rlPipeline(p, l);
  const auto reward = std::find_if(tasks.begin(), tasks.end(), [](const PipelineTask& t) {
    return t.id == "reward_half_cheetah-medium-expert";
  });
  ASSERT_NE(reward, tasks.end());
  ASSERT_TRUE(reward->notApplicable);
  const std::string scores = D4rlPaths(l).scores("half_cheetah-medium-expert");
  std::filesystem::create_directories(dir.path() + "/scores");
  const std::string header = "episode,window_start,valid,synergy_level,mean_std,score\n";
  synil_test::writeFile(scores, header);
  EXPECT_NE(reward->notApplicable().find("no episode is 50 steps long"), std::string::npos);
  synil_test::writeFile(scores, header + "episode_0,0,0,0,0,0\n");  // an invalid window only
  EXPECT_EQ(validScoredWindows(scores), 0);
  EXPECT_FALSE(reward->notApplicable().empty());
  synil_test::writeFile(scores, header + "episode_0,0,0,0,0,0\nepisode_0,25,1,0.9,0.5,-0.1\n");
  EXPECT_EQ(validScoredWindows(scores), 1);
  EXPECT_EQ(reward->notApplicable(), "");
  synil_test::writeFile(scores, "not,a,score,file\n");
  EXPECT_THROW(reward->notApplicable(), std::runtime_error);
  // The summaries run whatever is not applicable; nothing else is a summary.
  for (const PipelineTask& t : tasks)
    EXPECT_EQ(t.acceptsNotApplicableDeps,
              t.id == "table" || t.id == "plot_correlation" || t.id == "plot_curves")
        << t.id;
}

TEST(D4rlPlan, PaperProfileHasD4rlsSizesAndThePapersHyperparameters) {
  const PipelineProfile p = loadPipelineProfile(kSrc + "/config/d4rl_paper.yaml");
  ASSERT_EQ(p.benchmark, Benchmark::kD4rl);
  EXPECT_EQ(p.d4rl.transitions, 1000000);
  EXPECT_EQ(p.learning.policy.steps, 1000000);
  EXPECT_EQ(p.learning.reward.hidden, 512);
  // + plot_curves: the paper profile has learning curves (policy.eval_every 5000).
  EXPECT_EQ(planD4rlPipeline(p, layout()).size(), 3u + 9u * (3u + 42u) + 3u);
  EXPECT_EQ(p.learning.policy.rewardOffset, RewardOffset::kShiftNonNegative);
}

TEST(D4rlPlan, BadSectionsAreNamed) {
  synil_test::TempDir dir;
  const std::string base = synil_test::readAll(kSrc + "/test/data/tiny_d4rl.yaml");
  auto errorOf = [&](const std::string& from, const std::string& to) {
    const std::string path = dir.path() + "/p.yaml";
    std::string text = base;
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    synil_test::writeFile(path, text);
    return synil_test::inputErrorOf([&] { loadPipelineProfile(path); });
  };
  EXPECT_NE(errorOf("robots: [half_cheetah]", "robots: [ant]").find("'d4rl.robots' holds 'ant'"),
            std::string::npos);
  EXPECT_NE(errorOf("datasets: [medium-expert, medium-replay]", "datasets: [medium, medium]")
                .find("lists 'medium' twice"),
            std::string::npos);
  EXPECT_NE(errorOf("ars_iterations: {half_cheetah: 2}", "ars_iterations: {hopper: 2}")
                .find("no entry for robot 'half_cheetah'"),
            std::string::npos);
  EXPECT_NE(errorOf("transitions: 2000", "transitions: 0").find("'d4rl.transitions' must be >= 1"),
            std::string::npos);
  EXPECT_NE(errorOf("benchmark: d4rl", "benchmark: atari").find("'pipeline.benchmark'"),
            std::string::npos);
  EXPECT_NE(errorOf("jobs: 2", "jobs: 2\n  methods: [iql_sparse]").find("not a method id"),
            std::string::npos);
  // synergy: auto needs the arm task's oracle: named, not silently ignored.
  const std::string path = dir.path() + "/auto.yaml";
  std::string text = base;
  text.replace(text.find("horizon: 50\n  stride: 25"), 24, "horizon: auto");
  synil_test::writeFile(path, text);
  EXPECT_NE(synil_test::inputErrorOf([&] {
              planD4rlPipeline(loadPipelineProfile(path), layout());
            }).find("synergy: auto is not supported on D4RL"),
            std::string::npos);
}

TEST(D4rlPlan, SacQuickProfileRebuildsFromBundlesAndNamesAMissingOne) {
  synil_test::TempDir dir;
  std::string text = synil_test::readAll(kSrc + "/config/d4rl_sac_quick.yaml");
  const std::string from = "bundle_dir: data/d4rl_sac";
  ASSERT_NE(text.find(from), std::string::npos);
  const PipelineProfile shipped = loadPipelineProfile(kSrc + "/config/d4rl_sac_quick.yaml");
  EXPECT_EQ(shipped.d4rl.behaviour, "sac_bundle");
  EXPECT_TRUE(shipped.d4rl.arsIterations.empty());
  // The same profile with its bundles in a fresh directory: none there yet, then all three.
  text.replace(text.find(from), from.size(), "bundle_dir: " + dir.path() + "/bundles");
  const std::string path = dir.path() + "/p.yaml";
  synil_test::writeFile(path, text);
  const PipelineProfile p = loadPipelineProfile(path);
  const std::string missing = synil_test::inputErrorOf([&] { planD4rlPipeline(p, layout()); });
  EXPECT_NE(missing.find("no SAC bundle for half_cheetah at " + dir.path() +
                         "/bundles/half_cheetah/bundle.json"),
            std::string::npos)
      << missing;
  for (const std::string& robot : p.d4rl.robots) {
    fs::create_directories(dir.path() + "/bundles/" + robot);
    synil_test::writeFile(dir.path() + "/bundles/" + robot + "/bundle.json", "{}");
  }
  const auto tasks = planD4rlPipeline(p, layout());
  EXPECT_EQ(tasks.size(), 3u + 9u * (3u + 2u * 3u * d4rlMethods().size()) + 2u);
  for (const PipelineTask& t : tasks) {
    if (t.id.rfind("d4rl_", 0) != 0) continue;
    EXPECT_TRUE(has(t.command, "--from-bundle")) << t.id;
    EXPECT_FALSE(has(t.command, "--iterations")) << t.id;
  }
  std::string bad = text;
  bad.replace(bad.find("behaviour: sac_bundle"), 21, "behaviour: ppo");
  synil_test::writeFile(path, bad);
  EXPECT_NE(synil_test::inputErrorOf([&] {
              loadPipelineProfile(path);
            }).find("'d4rl.behaviour' is 'ppo', not ars or sac_bundle"),
            std::string::npos);
}

TEST(D4rlPlan, DatasetsCanBeSelectedOneAtATimeAndAnUnknownOneIsNamed) {
  PipelineProfile p = loadPipelineProfile(kSrc + "/config/d4rl_quick_100k.yaml");
  ASSERT_EQ(p.d4rl.datasets, (std::vector<std::string>{"medium-replay", "medium-expert"}));
  const size_t rows = p.methods.size() * p.seeds.size() * 2u;  // train + eval per seed
  const size_t both = planD4rlPipeline(p, layout()).size();
  // hopper's ARS + two datasets + the two plots (correlation, curves) + table
  EXPECT_EQ(both, 1u + 2u * (3u + rows) + 3u);
  selectD4rlDatasets(p, {"medium-expert"}, "--datasets");
  EXPECT_EQ(p.d4rl.datasets, std::vector<std::string>{"medium-expert"});
  const auto tasks = planD4rlPipeline(p, layout());
  EXPECT_EQ(tasks.size(), 1u + 1u * (3u + rows) + 3u);
  for (const PipelineTask& t : tasks)
    EXPECT_EQ(t.id.find("medium-replay"), std::string::npos) << t.id;
  // Both, given in another order, keep the profile's order.
  PipelineProfile q = loadPipelineProfile(kSrc + "/config/d4rl_quick_100k.yaml");
  selectD4rlDatasets(q, {"medium-expert", "medium-replay"}, "--datasets");
  EXPECT_EQ(q.d4rl.datasets, (std::vector<std::string>{"medium-replay", "medium-expert"}));
  const std::string unknown =
      synil_test::inputErrorOf([&] { selectD4rlDatasets(q, {"expert"}, "--datasets"); });
  EXPECT_NE(unknown.find("--datasets: 'expert' is not among"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("(medium-replay, medium-expert)"), std::string::npos) << unknown;
  PipelineProfile arm = loadPipelineProfile(kSrc + "/config/quick.yaml");
  EXPECT_NE(synil_test::inputErrorOf([&] {
              selectD4rlDatasets(arm, {"medium"}, "--datasets");
            }).find("is not a D4RL profile"),
            std::string::npos);
}

// policy.eval_every > 0 on a D4RL profile: every training run writes a learning curve on its own
// robot, normalised by the run's reference returns, and plot_curves waits for all of them.
TEST(D4rlPlan, LearningCurvesOnTheRobotWhenEvalEveryIsSet) {
  const PipelineProfile p = loadPipelineProfile(kSrc + "/config/d4rl_quick_100k.yaml");
  ASSERT_EQ(p.learning.policy.evalEvery, 10000);
  const auto tasks = planD4rlPipeline(p, layout());
  const D4rlPaths paths(layout());
  std::vector<std::string> trainIds;
  const PipelineTask* plot = nullptr;
  for (const PipelineTask& t : tasks) {
    if (t.id == "plot_curves") plot = &t;
    if (t.id.rfind("train_", 0) != 0) continue;
    trainIds.push_back(t.id);
    const auto at = std::find(t.command.begin(), t.command.end(), "--curve");
    ASSERT_NE(at, t.command.end()) << t.id;
    EXPECT_TRUE(has(t.outputs, *(at + 1))) << t.id;
    EXPECT_NE((at + 1)->find("/curves/hopper-medium"), std::string::npos) << *(at + 1);
    const auto task = std::find(t.command.begin(), t.command.end(), "--task");
    ASSERT_NE(task, t.command.end()) << t.id;
    EXPECT_EQ(*(task + 1), "hopper");
    const auto ref = std::find(t.command.begin(), t.command.end(), "--reference");
    ASSERT_NE(ref, t.command.end()) << t.id;
    EXPECT_EQ(*(ref + 1), paths.reference("hopper"));
    EXPECT_TRUE(has(t.command, "--curve-episodes")) << t.id;
  }
  ASSERT_NE(plot, nullptr);
  EXPECT_EQ(plot->deps, trainIds);
  EXPECT_TRUE(plot->acceptsNotApplicableDeps);
  // The 5 000-step profile has none.
  for (const PipelineTask& t :
       planD4rlPipeline(loadPipelineProfile(kSrc + "/config/d4rl_quick.yaml"), layout())) {
    EXPECT_NE(t.id, "plot_curves");
    EXPECT_FALSE(has(t.command, "--curve")) << t.id;
  }
}

}  // namespace
}  // namespace synil
