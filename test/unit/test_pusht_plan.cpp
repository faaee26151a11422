// The pusht plan from the shipped profile (config/pusht.yaml): its data stage, the four rows x
// three seeds with their rewards and the Push-T evaluation, each stage reading what its
// dependency writes, and which profile sections each stage's key follows.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "pipeline_test_util.h"
#include "synil/core/errors.h"
#include "synil/pipeline/pipeline_profile.h"
#include "synil/pipeline/pusht_plan.h"
#include "test_util.h"

namespace synil {
namespace {

const std::string kSrc = SYNIL_SOURCE_DIR;
using synil_test::has;

std::map<std::string, PipelineTask> byId(const std::vector<PipelineTask>& tasks) {
  std::map<std::string, PipelineTask> out;
  for (const PipelineTask& t : tasks) EXPECT_TRUE(out.emplace(t.id, t).second) << t.id;
  return out;
}

std::string after(const std::vector<std::string>& command, const std::string& flag) {
  const auto at = std::find(command.begin(), command.end(), flag);
  return at == command.end() || at + 1 == command.end() ? "" : *(at + 1);
}

TEST(PushTPlan, TheProfileFixesItsSettings) {
  const PipelineProfile p = loadPipelineProfile(kSrc + "/config/pusht.yaml");
  EXPECT_EQ(p.benchmark, Benchmark::kPushT);
  EXPECT_EQ(p.learning.synergy.horizon, 20);
  EXPECT_EQ(p.learning.synergy.stride, 20);
  EXPECT_EQ(p.learning.synergy.eta, 0.05);
  EXPECT_EQ(p.learning.policy.steps, 4000);
  EXPECT_EQ(p.learning.policy.inputNormalization, InputNormalization::kStandardize);
  EXPECT_EQ(p.seeds, (std::vector<uint64_t>{0, 1, 2}));
  EXPECT_EQ(p.evalEpisodes, 50);
  EXPECT_EQ(p.jobs, 1);
}

TEST(PushTPlan, FourRowsTimesThreeSeedsEachReadingWhatItsDependencyWrites) {
  const PipelineProfile p = loadPipelineProfile(kSrc + "/config/pusht.yaml");
  const std::vector<PipelineTask> tasks = planPushTPipeline(p, synil_test::planLayout());
  // pusht_data, score, reward, 4 rows x 3 seeds x (train, eval), table.
  ASSERT_EQ(pushTMethods().size(), 4u);
  EXPECT_EQ(tasks.size(), 3u + 4u * 3u * 2u + 1u);
  const auto ids = byId(tasks);
  std::set<std::string> outputs;
  for (const PipelineTask& t : tasks) {
    for (const std::string& o : t.outputs) EXPECT_TRUE(outputs.insert(o).second) << o;
    for (const std::string& dep : t.deps) EXPECT_TRUE(ids.count(dep)) << t.id << " -> " << dep;
  }
  const PipelineTask& data = ids.at("pusht_data");
  EXPECT_TRUE(has(data.command, kSrc + "/" + kPushTHumanDemos));
  EXPECT_EQ(after(data.command, "--goal"), "356,356,0.7853981633974483");
  EXPECT_TRUE(has(data.command, "--unit-actions"));
  EXPECT_TRUE(has(data.command, "--successor-rewards"));
  EXPECT_EQ(after(data.command, "--output"), "/run/pusht/pusht-demos.hdf5");
  EXPECT_EQ(after(ids.at("score").command, "--input"), "/run/pusht/pusht-demos.hdf5");
  EXPECT_TRUE(has(ids.at("reward").deps, "score"));

  const std::map<std::string, std::string> rewards{{"synil", "synergy:/run/reward.pt"},
                                                   {"iql_true", "dataset"},
                                                   {"iql_sparse", "sparse"},
                                                   {"bc", ""}};
  std::set<std::string> trainKeys;
  for (const auto& [method, reward] : rewards)
    for (int seed = 0; seed < 3; ++seed) {
      const std::string s = std::to_string(seed);
      const PipelineTask& train = ids.at("train_" + method + "_seed" + s);
      EXPECT_EQ(after(train.command, "--reward"), reward) << method;
      EXPECT_EQ(after(train.command, "--task"), "pusht");
      EXPECT_EQ(after(train.command, "--seed"), s);
      EXPECT_EQ(after(train.command, "--input"), "/run/pusht/pusht-demos.hdf5");
      EXPECT_EQ(after(train.command, "--curve"), "/run/curves/" + method + "_seed" + s + ".csv");
      EXPECT_EQ(has(train.deps, "reward"), method == "synil") << method;
      EXPECT_TRUE(has(train.deps, "pusht_data"));
      EXPECT_TRUE(trainKeys.insert(train.keyText).second) << train.id << ": key not its own";
      const PipelineTask& eval = ids.at("eval_" + method + "_seed" + s);
      EXPECT_EQ(after(eval.command, "--task"), "pusht");
      EXPECT_EQ(after(eval.command, "--episodes"), "50");
      EXPECT_EQ(after(eval.command, "--seeds"), "0");  // every seed meets the same 50 resets
      EXPECT_EQ(after(eval.command, "--policy"), train.outputs.front());
      EXPECT_EQ(eval.deps, std::vector<std::string>{train.id});
      EXPECT_TRUE(has(ids.at("table").deps, eval.id));
      EXPECT_TRUE(has(ids.at("table").deps, train.id));
    }
  EXPECT_TRUE(has(ids.at("table").command, kSrc + "/scripts/pusht_table.py"));
}

TEST(PushTPlan, AStageKeyFollowsTheSectionsItReads) {
  PipelineProfile p = loadPipelineProfile(kSrc + "/config/pusht.yaml");
  const auto before = byId(planPushTPipeline(p, synil_test::planLayout()));
  p.policyText += "changed";
  const auto policy = byId(planPushTPipeline(p, synil_test::planLayout()));
  EXPECT_EQ(policy.at("score").keyText, before.at("score").keyText);
  EXPECT_EQ(policy.at("reward").keyText, before.at("reward").keyText);
  EXPECT_NE(policy.at("train_bc_seed0").keyText, before.at("train_bc_seed0").keyText);
  p.rewardText += "changed";
  const auto reward = byId(planPushTPipeline(p, synil_test::planLayout()));
  EXPECT_EQ(reward.at("score").keyText, before.at("score").keyText);
  EXPECT_NE(reward.at("reward").keyText, policy.at("reward").keyText);
  EXPECT_EQ(reward.at("pusht_data").keyText, before.at("pusht_data").keyText);
}

TEST(PushTPlan, MethodsAreCheckedAgainstItsOwnRows) {
  synil_test::TempDir dir;
  std::ifstream in(kSrc + "/config/pusht.yaml");
  std::ostringstream text;
  text << in.rdbuf();
  const std::string base = text.str();
  const std::string path = dir.path() + "/p.yaml";
  synil_test::writeFile(path, base + "  methods: [bc, synil]\n");
  const PipelineProfile p = loadPipelineProfile(path);
  const auto tasks = planPushTPipeline(p, synil_test::planLayout());
  EXPECT_EQ(tasks.size(), 3u + 2u * 3u * 2u + 1u);
  synil_test::writeFile(path, base + "  methods: [bc, synil_shuffled]\n");
  try {
    loadPipelineProfile(path);
    FAIL() << "an arm row accepted in the pusht profile";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("synil_shuffled"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("iql_true"), std::string::npos) << e.what();
  }
  EXPECT_THROW(checkPushTMethods({"bc", "bc"}, "x"), InputError);
  EXPECT_THROW(
      planPushTPipeline(loadPipelineProfile(kSrc + "/config/quick.yaml"), synil_test::planLayout()),
      InputError);
}

// config/pusht_curation.yaml: its BC row plus 6 rankings x 2 fractions of curated BC, each
// trained on the kept copy synil_curate writes (mask/curated), the oracle's kept set chosen on
// the label dataset (the environment's goal), gaps to BC and to duration per fraction.
TEST(PushTPlan, CurationRowsTrainOnTheKeptCopyAndTheOracleReadsTheLabelData) {
  const PipelineProfile p = loadPipelineProfile(kSrc + "/config/pusht_curation.yaml");
  EXPECT_EQ(p.methods, std::vector<std::string>{"bc"});
  EXPECT_EQ(p.learning.policy.steps, 4000);  // BC's budget, as config/pusht.yaml
  const std::vector<PipelineTask> tasks = planPushTPipeline(p, synil_test::planLayout());
  // pusht_data, pusht_label_data, score, reward, 12 curate, 13 rows x 3 seeds x (train, eval),
  // validate, 2 gap tables, table.
  EXPECT_EQ(tasks.size(), 4u + 12u + 13u * 3u * 2u + 1u + 2u + 1u);
  const auto ids = byId(tasks);
  for (const PipelineTask& t : tasks)
    for (const std::string& dep : t.deps) EXPECT_TRUE(ids.count(dep)) << t.id << " -> " << dep;
  const PipelineTask& label = ids.at("pusht_label_data");
  EXPECT_EQ(after(label.command, "--goal"), "");  // synil_pusht_reward's default: PushTEnv's
  EXPECT_TRUE(has(label.command, "--unit-actions"));
  const std::string labelData = after(label.command, "--output");
  EXPECT_NE(labelData, "/run/pusht/pusht-demos.hdf5");

  const PipelineTask& oracle = ids.at("curate_bc_kept33_oracle_max-reward");
  EXPECT_EQ(after(oracle.command, "--input"), labelData);
  EXPECT_EQ(after(oracle.command, "--ranking"), "label:max-reward");
  EXPECT_TRUE(has(oracle.deps, "pusht_label_data"));
  const PipelineTask& byXi = ids.at("curate_bc_kept67_mean_xi");
  EXPECT_EQ(after(byXi.command, "--input"), "/run/pusht/pusht-demos.hdf5");
  EXPECT_EQ(after(byXi.command, "--keep-fraction"), "0.66700000000000004");
  for (const std::string row : {"bc_kept33_mean_xi", "bc_kept67_oracle_max-reward"}) {
    const PipelineTask& curate = ids.at("curate_" + row);
    const PipelineTask& train = ids.at("train_" + row + "_seed1");
    EXPECT_EQ(after(train.command, "--input"), after(curate.command, "--output")) << row;
    EXPECT_EQ(after(train.command, "--filter-key"), "curated") << row;
    EXPECT_EQ(after(train.command, "--algo"), "bc");
    EXPECT_EQ(after(train.command, "--stats-in"), "/run/stats.yaml");  // the full data's
    EXPECT_TRUE(has(train.deps, curate.id)) << row;
  }
  EXPECT_EQ(after(ids.at("train_bc_seed0").command, "--filter-key"), "");
  const PipelineTask& validate = ids.at("validate_curation");
  EXPECT_EQ(after(validate.command, "--input"), labelData);
  EXPECT_EQ(after(validate.command, "--label-from"), "max-reward");
  const PipelineTask& gaps = ids.at("gaps_kept33");
  EXPECT_EQ(after(gaps.command, "--against"), "bc,bc_kept33_duration");
  EXPECT_NE(after(gaps.command, "--methods").find("bc_kept33_random2"), std::string::npos);
  EXPECT_TRUE(has(gaps.deps, "eval_bc_seed2"));
  EXPECT_TRUE(has(ids.at("table").deps, "gaps_kept67"));
  EXPECT_TRUE(has(ids.at("table").deps, "validate_curation"));
  // Without pipeline.curation there is no label dataset (config/pusht.yaml's plan is unchanged).
  const auto plain = byId(planPushTPipeline(loadPipelineProfile(kSrc + "/config/pusht.yaml"),
                                            synil_test::planLayout()));
  EXPECT_EQ(plain.count("pusht_label_data"), 0u);
}

}  // namespace
}  // namespace synil
