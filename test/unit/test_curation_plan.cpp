// The curation rows of the arm plan (pipeline.curation): config/quick_curation.yaml plans every
// stage of config/quick.yaml unchanged (so a quick run's stages are reused), and adds per ranking
// and fraction a curate stage and a BC row that trains on its kept bags, the kept-tier curve
// (synil_validate) and per fraction the gap table against BC and duration-curation. The profile
// key's errors name the field.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "../../src/pipeline/curation_stages.h"
#include "pipeline_test_util.h"
#include "synil/core/errors.h"
#include "synil/eval/bc_ensemble_scores.h"
#include "synil/pipeline/d4rl_plan.h"
#include "synil/pipeline/pipeline_plan.h"
#include "synil/pipeline/pipeline_profile.h"
#include "synil/pipeline/pusht_plan.h"
#include "test_util.h"

namespace synil {
namespace {

const std::string kSrc = SYNIL_SOURCE_DIR;
using synil_test::has;

std::map<std::string, PipelineTask> byId(const std::vector<PipelineTask>& tasks) {
  std::map<std::string, PipelineTask> out;
  for (const PipelineTask& t : tasks) out[t.id] = t;
  return out;
}

// The word after `flag` in an argv ("" if absent).
std::string after(const std::vector<std::string>& argv, const std::string& flag) {
  const auto it = std::find(argv.begin(), argv.end(), flag);
  return it == argv.end() || it + 1 == argv.end() ? "" : *(it + 1);
}

TEST(CurationPlan, QuickCurationKeepsEveryQuickStage) {
  const PipelineProfile quick = loadPipelineProfile(kSrc + "/config/quick.yaml");
  const PipelineProfile curation = loadPipelineProfile(kSrc + "/config/quick_curation.yaml");
  EXPECT_TRUE(quick.curation.rankings.empty());  // off by default
  const auto quickTasks = planPipeline(quick, synil_test::planLayout());
  const auto curationTasks = byId(planPipeline(curation, synil_test::planLayout()));
  for (const PipelineTask& t : quickTasks) {
    ASSERT_TRUE(curationTasks.count(t.id)) << t.id;
    const PipelineTask& c = curationTasks.at(t.id);
    EXPECT_EQ(c.command, t.command) << t.id;
    EXPECT_EQ(c.keyText, t.keyText) << t.id;
    // Only the summaries also wait for the curation rows.
    if (t.id != "plot_curves" && t.id != "table") {
      EXPECT_EQ(c.deps, t.deps) << t.id;
    }
  }
  // 2 fractions x 8 rankings rows, each with a curate stage and 3 seeds of train + eval; the
  // curve and 2 gap tables.
  EXPECT_EQ(curationTasks.size(), quickTasks.size() + 16 * (1 + 3 * 2) + 1 + 2);
}

TEST(CurationPlan, RowsTrainBcOnTheirCuratedBags) {
  const PipelineProfile profile = loadPipelineProfile(kSrc + "/config/quick_curation.yaml");
  const auto rows = curationMethods(profile.curation);
  ASSERT_EQ(rows.size(), 16u);
  EXPECT_EQ(rows.front().id, "bc_kept33_mean_xi");  // fractions outer, in the profile's order
  EXPECT_EQ(rows.front().label, "BC, kept 1/3 by mean ξ");
  EXPECT_EQ(rows[4].id, "bc_kept33_random0");
  EXPECT_EQ(rows[7].id, "bc_kept33_oracle_tier");
  EXPECT_EQ(rows[8].id, "bc_kept67_mean_xi");
  EXPECT_EQ(rows[11].label, "BC, kept 2/3 by duration (shorter first)");
  const auto tasks = byId(planPipeline(profile, synil_test::planLayout()));
  const PipelineTask& bc = tasks.at("train_bc_seed1");
  for (const PlanMethod& row : rows) {
    const PipelineTask& curate = tasks.at("curate_" + row.id);
    EXPECT_EQ(after(curate.command, "--input"), "/run/demos");
    EXPECT_EQ(after(curate.command, "--ranking"), row.curateRanking);
    EXPECT_DOUBLE_EQ(std::stod(after(curate.command, "--keep-fraction")), row.keepFraction);
    EXPECT_EQ(after(curate.command, "--output"), "/run/curated/" + row.id);
    EXPECT_EQ(after(curate.command, "--stats-in"), "/run/stats.yaml");
    EXPECT_TRUE(has(curate.deps, "collect") && has(curate.deps, "score")) << row.id;
    const bool ssrr = row.curateRanking == "ssrr_reward_sum";
    EXPECT_EQ(has(curate.deps, "reward"), ssrr) << row.id;
    EXPECT_EQ(after(curate.command, "--reward-model"), ssrr ? "/run/reward.pt" : "") << row.id;

    const PipelineTask& train = tasks.at("train_" + row.id + "_seed1");
    EXPECT_EQ(after(train.command, "--input"), "/run/curated/" + row.id);
    EXPECT_EQ(after(train.command, "--algo"), "bc");
    EXPECT_TRUE(has(train.deps, "curate_" + row.id)) << row.id;
    EXPECT_FALSE(has(train.deps, "collect")) << row.id;
    // BC's budget, seed, statistics and config; only the input and the key's curation differ.
    for (const char* flag : {"--seed", "--stats-in", "--config", "--curve-episodes"})
      EXPECT_EQ(after(train.command, flag), after(bc.command, flag)) << row.id << " " << flag;
    EXPECT_EQ(train.keyText.substr(0, train.keyText.find("\ncode")),
              bc.keyText.substr(0, bc.keyText.find("\ncode")) + " curated " + row.curateRanking +
                  " " + after(curate.command, "--keep-fraction"))
        << row.id;
    EXPECT_EQ(tasks.at("eval_" + row.id + "_seed1").deps,
              std::vector<std::string>{"train_" + row.id + "_seed1"});
  }
}

TEST(CurationPlan, CurveAndGapStages) {
  const PipelineProfile profile = loadPipelineProfile(kSrc + "/config/quick_curation.yaml");
  const auto tasks = byId(planPipeline(profile, synil_test::planLayout()));
  const PipelineTask& validate = tasks.at("validate_curation");
  EXPECT_EQ(after(validate.command, "--label-from"), "tier");
  EXPECT_EQ(after(validate.command, "--reward-model"), "/run/reward.pt");
  EXPECT_TRUE(has(validate.deps, "reward"));

  const PipelineTask& gaps = tasks.at("gaps_kept33");
  EXPECT_EQ(after(gaps.command, "--against"), "bc,bc_kept33_duration");
  EXPECT_EQ(after(gaps.command, "--out"), "/run/curation/gaps_kept33.md");
  const std::string methods = after(gaps.command, "--methods");
  EXPECT_NE(methods.find("bc_kept33_oracle_tier"), std::string::npos);
  EXPECT_EQ(methods.find("bc_kept67"), std::string::npos);
  // It waits for the evaluations of BC and of the 1/3 rows, not of the 2/3 ones (a run may
  // finish one fraction first).
  EXPECT_EQ(gaps.deps.size(), 3u * 9);
  EXPECT_TRUE(has(gaps.deps, "eval_bc_seed2"));
  EXPECT_TRUE(has(gaps.deps, "eval_bc_kept33_random2_seed0"));
  for (const std::string& d : gaps.deps) EXPECT_EQ(d.find("kept67"), std::string::npos) << d;
  const PipelineTask& table = tasks.at("table");
  for (const char* d :
       {"validate_curation", "gaps_kept33", "gaps_kept67", "eval_bc_kept67_oracle_tier_seed2"})
    EXPECT_TRUE(has(table.deps, d)) << d;
}

TEST(CurationPlan, MethodsSelectTheFixedRowsOnly) {
  PipelineProfile profile = loadPipelineProfile(kSrc + "/config/quick_curation.yaml");
  profile.methods = {"bc"};
  const auto rows = selectedMethods(profile);
  ASSERT_EQ(rows.size(), 17u);
  EXPECT_EQ(rows.front().id, "bc");
  EXPECT_TRUE(rows.back().curated());
}

TEST(CurationPlan, NoAdvantageWeightPlotWithoutAnIqlRow) {
  PipelineProfile profile = loadPipelineProfile(kSrc + "/config/quick_curation.yaml");
  const auto all = byId(planPipeline(profile, synil_test::planLayout()));
  ASSERT_TRUE(all.count("plot_weights"));
  EXPECT_TRUE(has(all.at("table").deps, "plot_weights"));
  profile.methods = {"bc"};  // --methods bc: BC and the curation rows, no IQL row
  const auto bcOnly = byId(planPipeline(profile, synil_test::planLayout()));
  EXPECT_FALSE(bcOnly.count("plot_weights"));
  EXPECT_FALSE(has(bcOnly.at("table").deps, "plot_weights"));
  EXPECT_TRUE(has(bcOnly.at("table").deps, "plot_curves"));
  profile.methods = {"bc", "iql_sparse"};
  EXPECT_TRUE(byId(planPipeline(profile, synil_test::planLayout())).count("plot_weights"));
}

// config/d4rl_sac_quick_curation.yaml: d4rl_sac_quick's BC row on medium-replay and
// medium-expert, unchanged, and per dataset the curation rows on a kept D4RL file.
TEST(CurationPlan, D4rlRowsTrainBcOnTheirKeptFile) {
  const PipelineProfile sac = loadPipelineProfile(kSrc + "/config/d4rl_sac_quick.yaml");
  const PipelineProfile profile =
      loadPipelineProfile(kSrc + "/config/d4rl_sac_quick_curation.yaml");
  const auto plain = byId(planD4rlPipeline(sac, synil_test::planLayout()));
  const auto tasks = byId(planD4rlPipeline(profile, synil_test::planLayout()));
  const auto rows = d4rlCurationMethods(profile);
  ASSERT_EQ(rows.size(), 16u);
  EXPECT_EQ(rows[7].id, "bc_kept33_oracle_return");
  EXPECT_EQ(rows[7].label, "BC, kept 1/3 by episode return (oracle)");
  // Per robot its data stage; per dataset score, reward, correlation, 16 curate stages, the
  // curve, and 17 rows x 3 seeds of train + eval; the plot, 2 gap tables and the table.
  EXPECT_EQ(tasks.size(), 3u + 6u * (3u + 16u + 1u + 17u * 3u * 2u) + 1u + 2u + 1u);
  const std::vector<std::string> names{"half_cheetah-medium-replay", "hopper-medium-expert",
                                       "walker2d-medium-replay"};
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    const std::string robot = name.substr(0, name.find('-'));
    const std::string dataset = "/run/d4rl/" + robot + "/" + name + ".hdf5";
    // The BC row is d4rl_sac_quick's, stage for stage: the same budget, seeds and evaluation.
    for (const std::string& id : {"train_bc_" + name + "_seed2", "eval_bc_" + name + "_seed2"}) {
      ASSERT_TRUE(plain.count(id) && tasks.count(id)) << id;
      EXPECT_EQ(tasks.at(id).command, plain.at(id).command) << id;
      EXPECT_EQ(tasks.at(id).keyText, plain.at(id).keyText) << id;
    }
    const PipelineTask& bc = tasks.at("train_bc_" + name + "_seed2");
    const PipelineTask& bcEval = tasks.at("eval_bc_" + name + "_seed2");
    for (const PlanMethod& row : rows) {
      const std::string kept = "/run/curated/" + name + "/" + row.id + ".hdf5";
      const PipelineTask& curate = tasks.at("curate_" + row.id + "_" + name);
      EXPECT_EQ(after(curate.command, "--input"), dataset);
      EXPECT_EQ(after(curate.command, "--ranking"), row.curateRanking);
      EXPECT_EQ(after(curate.command, "--output"), kept);
      EXPECT_EQ(after(curate.command, "--list"), "/run/curated/" + name + "/" + row.id + ".csv");
      EXPECT_EQ(after(curate.command, "--stats-in"), "/run/stats/" + name + ".yaml");
      EXPECT_EQ(after(curate.command, "--horizon"), "200");
      EXPECT_TRUE(has(curate.deps, "d4rl_" + robot) && has(curate.deps, "score_" + name));
      const bool ssrr = row.curateRanking == "ssrr_reward_sum";
      EXPECT_EQ(has(curate.deps, "reward_" + name), ssrr) << row.id;
      EXPECT_EQ(after(curate.command, "--reward-model"), ssrr ? "/run/rewards/" + name + ".pt" : "")
          << row.id;

      const PipelineTask& train = tasks.at("train_" + row.id + "_" + name + "_seed2");
      EXPECT_EQ(after(train.command, "--input"), kept) << row.id;
      EXPECT_TRUE(has(train.deps, curate.id)) << row.id;
      // BC's command but the input and the policy file; its key but the curation.
      std::vector<std::string> expected = bc.command;
      std::replace(expected.begin(), expected.end(), dataset, kept);
      std::replace(expected.begin(), expected.end(), "/run/policies/" + name + "/bc_seed2.pt",
                   "/run/policies/" + name + "/" + row.id + "_seed2.pt");
      EXPECT_EQ(train.command, expected) << row.id;
      EXPECT_EQ(train.keyText.substr(0, train.keyText.find("\ncode")),
                bc.keyText.substr(0, bc.keyText.find("\ncode")) + " curated " + row.curateRanking +
                    " " + after(curate.command, "--keep-fraction"))
          << row.id;
      // Evaluated as BC is: the same robot, starts and episodes.
      const PipelineTask& evaluate = tasks.at("eval_" + row.id + "_" + name + "_seed2");
      for (const char* flag : {"--task", "--reference", "--episodes", "--seeds"})
        EXPECT_EQ(after(evaluate.command, flag), after(bcEval.command, flag)) << flag;
    }
    const PipelineTask& validate = tasks.at("validate_curation_" + name);
    EXPECT_EQ(after(validate.command, "--label-from"), "return");
    EXPECT_EQ(after(validate.command, "--input"), dataset);
    EXPECT_EQ(after(validate.command, "--out-dir"), "/run/curation/" + name);
    EXPECT_TRUE(has(validate.deps, "reward_" + name));
    EXPECT_TRUE(has(tasks.at("table").deps, validate.id));
  }
  // One gap table per fraction over the six datasets: one Holm family each.
  const PipelineTask& gaps = tasks.at("gaps_kept67");
  EXPECT_EQ(after(gaps.command, "--against"), "bc,bc_kept67_duration");
  EXPECT_EQ(after(gaps.command, "--out"), "/run/curation/gaps_kept67.md");
  EXPECT_EQ(gaps.deps.size(), 6u * 9u * 3u);
  EXPECT_TRUE(has(gaps.deps, "eval_bc_hopper-medium-replay_seed0"));
  EXPECT_TRUE(has(gaps.deps, "eval_bc_kept67_random2_walker2d-medium-expert_seed1"));
  for (const std::string& d : gaps.deps) EXPECT_EQ(d.find("kept33"), std::string::npos) << d;
  EXPECT_TRUE(has(tasks.at("table").deps, "gaps_kept33"));
  EXPECT_FALSE(tasks.count("plot_weights"));
}

TEST(CurationPlan, ProfileErrorsNameTheField) {
  const synil_test::TempDir dir("curation_profile");
  const std::string base = synil_test::readAll(kSrc + "/config/quick.yaml");
  auto error = [&](const std::string& curation) {
    const std::string path = dir.file("p.yaml");
    synil_test::writeFile(path, base + "  curation: " + curation + "\n");
    try {
      loadPipelineProfile(path);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  auto contains = [](const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
  };
  EXPECT_TRUE(contains(error("{fractions: [1.0], rankings: [duration]}"),
                       "'pipeline.curation.fractions' holds '1.0'"));
  EXPECT_TRUE(contains(error("{fractions: [0.5, 0.501], rankings: [duration]}"), "same percent"));
  EXPECT_TRUE(contains(error("{fractions: [0.5], rankings: [mean_chi]}"),
                       "'pipeline.curation.rankings' holds 'mean_chi'"));
  // A file: ranking's file is read from the profile's directory, and must be there.
  EXPECT_TRUE(contains(
      error("{fractions: [0.5], rankings: [\"file:x.csv\"]}"),
      "'pipeline.curation.rankings' holds 'file:x.csv': no scores file " + dir.file("x.csv")));
  EXPECT_TRUE(contains(error("{fractions: [0.5], rankings: [duration, duration]}"), "twice"));
  EXPECT_TRUE(
      contains(error("{fractions: [0.5], rankings: [duration], keep: 3}"), "unknown key 'keep'"));
  EXPECT_TRUE(contains(error("{fractions: [0.5], rankings: [compatibility], peer_folds: 1}"),
                       "'pipeline.curation.peer_folds' must be in [2, "));
  EXPECT_TRUE(contains(error("{fractions: [0.5], rankings: [compatibility], peer_seed: -1}"),
                       "'pipeline.curation.peer_seed' must be in [0, "));
  EXPECT_TRUE(contains(error("{fractions: [0.5], rankings: [bc_loss], peer_bc_steps: x}"),
                       "'pipeline.curation.peer_bc_steps' is not an integer"));
  EXPECT_TRUE(contains(error("{fractions: [0.5]}"), "'pipeline.curation.rankings' must be"));
  EXPECT_TRUE(contains(error("[0.5]"), "must be a map"));
  EXPECT_EQ(error("{fractions: [0.5], rankings: [\"label:tier\", \"random:4\"]}"), "(no error)");
  // Every peer: sparc with the data's rate, the ones that train a model with a scoring stage.
  EXPECT_EQ(error("{fractions: [0.5], rankings: [sparc, duration_longer_first]}"), "(no error)");
  EXPECT_EQ(error("{fractions: [0.5], rankings: [mutual_information, compatibility, bc_loss, "
                  "action_std], peer_seed: 3, peer_folds: 2, peer_bc_steps: 10}"),
            "(no error)");
  // Two files of one name in two directories would be one row id twice.
  synil_test::writeFile(dir.file("s.csv"), "episode,score\n");
  std::filesystem::create_directories(dir.file("more"));
  synil_test::writeFile(dir.file("more/s.csv"), "episode,score\n");
  EXPECT_TRUE(contains(error("{fractions: [0.5], rankings: [\"file:s.csv\", \"file:more/s.csv\"]}"),
                       "which name the same row (file_s)"));
}

// A sparc row's curate stage passes the benchmark's own sampling rate (hand values: the arm's
// 20 Hz action rate; a locomotion robot's MuJoCo timestep x frame_skip, Gym's hopper and
// walker2d 0.002 s x 4, half_cheetah 0.01 s x 5; Push-T's 10 Hz control rate) and keys on it;
// no other ranking's stage gets --rate, so their commands and keys are as before.
TEST(CurationPlan, SparcStagesPassTheDatasetsOwnRate) {
  auto check = [](const std::vector<PipelineTask>& tasks, const std::string& dataset, double hz) {
    SCOPED_TRACE(dataset);
    const std::string suffix = dataset.empty() ? "" : "_" + dataset;
    const auto byTask = byId(tasks);
    const PipelineTask& sparc = byTask.at("curate_bc_kept50_sparc" + suffix);
    EXPECT_EQ(after(sparc.command, "--ranking"), "sparc");
    ASSERT_NE(after(sparc.command, "--rate"), "");
    EXPECT_NEAR(std::stod(after(sparc.command, "--rate")), hz, 1e-9 * hz);
    EXPECT_NE(sparc.keyText.find(" rate " + after(sparc.command, "--rate")), std::string::npos);
    const PipelineTask& duration = byTask.at("curate_bc_kept50_duration" + suffix);
    EXPECT_EQ(after(duration.command, "--rate"), "");
    EXPECT_EQ(duration.keyText.find(" rate "), std::string::npos);
    EXPECT_TRUE(byTask.count("train_bc_kept50_sparc" + suffix + "_seed0"));
  };
  const std::vector<std::string> rankings{"sparc", "duration"};
  for (const char* task : {"can", "square"}) {
    PipelineProfile p = loadPipelineProfile(kSrc + "/config/quick.yaml");
    p.task = task;
    p.curation.fractions = {0.5};
    p.curation.rankings = rankings;
    check(planPipeline(p, synil_test::planLayout()), "", 20.0);
  }
  PipelineProfile d4rl = loadPipelineProfile(kSrc + "/config/d4rl_sac_quick_curation.yaml");
  d4rl.curation.fractions = {0.5};
  d4rl.curation.rankings = rankings;
  const auto d4rlTasks = planD4rlPipeline(d4rl, synil_test::planLayout());
  for (const char* kind : {"medium-replay", "medium-expert"}) {
    check(d4rlTasks, std::string("hopper-") + kind, 1.0 / (0.002 * 4));
    check(d4rlTasks, std::string("walker2d-") + kind, 1.0 / (0.002 * 4));
    check(d4rlTasks, std::string("half_cheetah-") + kind, 1.0 / (0.01 * 5));
  }
  PipelineProfile pusht = loadPipelineProfile(kSrc + "/config/pusht_curation.yaml");
  pusht.curation.fractions = {0.5};
  pusht.curation.rankings = rankings;
  check(planPushTPipeline(pusht, synil_test::planLayout()), "", 10.0);
}

// config/d4rl_sac_quick_curation_length_peer.yaml differs from d4rl_sac_quick_curation.yaml in
// its rankings only: the stages both plan (data, BC-all, the duration and oracle rows) are the
// same commands with the same keys, so its BC-all must reproduce the committed rows' BC-all.
TEST(CurationPlan, LengthPeerProfileChangesOnlyTheRankings) {
  const auto base =
      byId(planD4rlPipeline(loadPipelineProfile(kSrc + "/config/d4rl_sac_quick_curation.yaml"),
                            synil_test::planLayout()));
  const PipelineProfile profile =
      loadPipelineProfile(kSrc + "/config/d4rl_sac_quick_curation_length_peer.yaml");
  EXPECT_EQ(profile.curation.rankings, (std::vector<std::string>{"duration_longer_first", "sparc",
                                                                 "duration", "label:return"}));
  const auto tasks = byId(planD4rlPipeline(profile, synil_test::planLayout()));
  long shared = 0;
  for (const auto& [id, task] : tasks) {
    if (!base.count(id) || id == "table" || id.rfind("gaps_", 0) == 0) continue;
    ++shared;
    EXPECT_EQ(task.command, base.at(id).command) << id;
    EXPECT_EQ(task.keyText, base.at(id).keyText) << id;
  }
  EXPECT_TRUE(tasks.count("train_bc_hopper-medium-replay_seed2"));
  EXPECT_TRUE(tasks.count("train_bc_kept33_sparc_walker2d-medium-replay_seed0"));
  // Per dataset: score, reward, correlation, validate, BC x 3 seeds x 2, and 2 fractions x 2
  // rankings x (curate + 3 x 2); per robot its data stage; the correlation plot.
  EXPECT_EQ(shared, 6 * (4 + 6 + 2 * 2 * 7) + 3 + 1);
}

// The peers that train a model: per dataset one synil_peer_scores stage for DemInf's mutual
// information and one for the BC ensemble (all three of its scores, whichever the profile names),
// seeded with pipeline.curation.peer_seed; each such row's curate stage ranks by that stage's
// CSV and waits for it. The other rows' stages are as without them.
TEST(CurationPlan, TrainedPeersGetOneScoringStagePerDatasetAndGroup) {
  const std::vector<std::string> rankings{"mutual_information", "compatibility", "action_std",
                                          "duration"};
  auto check = [&](const std::vector<PipelineTask>& plain, const std::vector<PipelineTask>& tasks,
                   const std::string& dataset, const std::string& input) {
    SCOPED_TRACE(dataset);
    const std::string suffix = dataset.empty() ? "" : "_" + dataset;
    const std::string dir = "/run/curated/peer_scores/" + (dataset.empty() ? "" : dataset + "/");
    std::vector<PipelineTask> scoring;
    for (const PipelineTask& t : tasks)
      if (!t.command.empty() && t.command.front() == "/bin/synil_peer_scores" &&
          after(t.command, "--input") == input)
        scoring.push_back(t);
    ASSERT_EQ(scoring.size(), 2u);
    const auto byTask = byId(tasks);
    const PipelineTask& mi = byTask.at("peer_scores_mutual_information" + suffix);
    EXPECT_EQ(after(mi.command, "--scorer"), "mutual_information");
    EXPECT_EQ(after(mi.command, "--seed"), "7");
    EXPECT_EQ(after(mi.command, "--output"), dir + "mutual_information.csv");
    EXPECT_EQ(mi.outputs, std::vector<std::string>{dir + "mutual_information.csv"});
    EXPECT_EQ(after(mi.command, "--folds"), "");
    const PipelineTask& ensemble = byTask.at("peer_scores_bc_ensemble" + suffix);
    EXPECT_EQ(after(ensemble.command, "--scorer"), "compatibility,bc_loss,action_std");
    EXPECT_EQ(after(ensemble.command, "--seed"), "7");
    EXPECT_EQ(after(ensemble.command, "--output"), dir + "{scorer}.csv");
    // synil_peer_scores' own defaults when the profile leaves them out.
    const BcEnsembleScoreParams defaults;
    EXPECT_EQ(after(ensemble.command, "--folds"), std::to_string(defaults.folds));
    EXPECT_EQ(after(ensemble.command, "--bc-steps"), std::to_string(defaults.ensemble.steps));
    EXPECT_EQ(ensemble.outputs.size(), 3u);
    for (const PipelineTask* t : {&mi, &ensemble}) {
      EXPECT_NE(t->keyText.find(" seed 7"), std::string::npos) << t->keyText;
      EXPECT_EQ(t->deps.size(), 1u);
    }
    const auto plainTasks = byId(plain);
    for (const std::string percent : {"33", "67"}) {
      for (const auto& [ranking, stage] :
           std::vector<std::pair<std::string, std::string>>{{"mutual_information", mi.id},
                                                            {"compatibility", ensemble.id},
                                                            {"action_std", ensemble.id}}) {
        const PipelineTask& curate = byTask.at("curate_bc_kept" + percent + "_" + ranking + suffix);
        EXPECT_EQ(after(curate.command, "--ranking"), "file:" + dir + ranking + ".csv");
        EXPECT_TRUE(has(curate.deps, stage)) << curate.id;
        EXPECT_FALSE(has(curate.deps, stage == mi.id ? ensemble.id : mi.id)) << curate.id;
        EXPECT_TRUE(
            has(byTask.at("train_bc_kept" + percent + "_" + ranking + suffix + "_seed0").deps,
                curate.id));
      }
      // duration's curate stage: as in the plan without the peers.
      const std::string id = "curate_bc_kept" + percent + "_duration" + suffix;
      EXPECT_EQ(byTask.at(id).command, plainTasks.at(id).command);
      EXPECT_EQ(byTask.at(id).keyText, plainTasks.at(id).keyText);
      EXPECT_EQ(byTask.at(id).deps, plainTasks.at(id).deps);
    }
  };
  auto withPeers = [&](PipelineProfile p) {
    p.curation.fractions = {0.333, 0.667};
    p.curation.rankings = rankings;
    p.curation.peerSeed = 7;
    return p;
  };
  auto withoutPeers = [&](PipelineProfile p) {
    p.curation.fractions = {0.333, 0.667};
    p.curation.rankings = {"duration"};
    return p;
  };
  const PipelineProfile arm = loadPipelineProfile(kSrc + "/config/quick.yaml");
  const auto armTasks = planPipeline(withPeers(arm), synil_test::planLayout());
  check(planPipeline(withoutPeers(arm), synil_test::planLayout()), armTasks, "", "/run/demos");

  const PipelineProfile d4rl = loadPipelineProfile(kSrc + "/config/d4rl_sac_quick_curation.yaml");
  const auto d4rlTasks = planD4rlPipeline(withPeers(d4rl), synil_test::planLayout());
  const auto d4rlPlain = planD4rlPipeline(withoutPeers(d4rl), synil_test::planLayout());
  long scoring = 0;
  for (const PipelineTask& t : d4rlTasks)
    scoring += !t.command.empty() && t.command.front() == "/bin/synil_peer_scores";
  EXPECT_EQ(scoring, 2 * 6);  // two groups on each of the six datasets
  for (const char* robot : {"hopper", "half_cheetah", "walker2d"})
    for (const char* kind : {"medium-replay", "medium-expert"}) {
      const std::string name = std::string(robot) + "-" + kind;
      check(d4rlPlain, d4rlTasks, name, "/run/d4rl/" + std::string(robot) + "/" + name + ".hdf5");
    }

  const PipelineProfile pusht = loadPipelineProfile(kSrc + "/config/pusht_curation.yaml");
  const auto pushtTasks = planPushTPipeline(withPeers(pusht), synil_test::planLayout());
  const auto pushtPlain = planPushTPipeline(withoutPeers(pusht), synil_test::planLayout());
  const std::string pushtInput = after(byId(pushtPlain).at("score").command, "--input");
  check(pushtPlain, pushtTasks, "", pushtInput);

  // The seed and the ensemble's settings are in the scoring stages' keys.
  PipelineProfile other = withPeers(arm);
  other.curation.peerSeed = 8;
  other.curation.peerFolds = 3;
  const auto otherTasks = byId(planPipeline(other, synil_test::planLayout()));
  const auto armById = byId(armTasks);
  for (const char* id : {"peer_scores_mutual_information", "peer_scores_bc_ensemble"})
    EXPECT_NE(otherTasks.at(id).keyText, armById.at(id).keyText) << id;
  EXPECT_EQ(after(otherTasks.at("peer_scores_bc_ensemble").command, "--folds"), "3");
}

// A file: ranking reads a relative path from the profile's directory; its curate stage keys on
// the file's bytes (an edit re-runs the row; the same bytes elsewhere do not), and a file gone
// when the plan is made is an InputError naming it.
TEST(CurationPlan, FileRankingKeysOnTheFilesBytes) {
  const synil_test::TempDir dir("curation_file_ranking");
  std::filesystem::create_directories(dir.file("profiles/scores"));
  const std::string profilePath = dir.file("profiles/p.yaml");
  synil_test::writeFile(profilePath, synil_test::readAll(kSrc + "/config/quick.yaml") +
                                         "  curation: {fractions: [0.5], rankings: "
                                         "[\"file:scores/my_scores.csv\", duration]}\n");
  const std::string scores = dir.file("profiles/scores/my_scores.csv");
  synil_test::writeFile(scores, "episode,score\na,1\nb,2\n");
  const PipelineProfile profile = loadPipelineProfile(profilePath);
  const std::string id = "curate_bc_kept50_file_my_scores";
  auto plan = [&](const PipelineProfile& p) {
    return byId(planPipeline(p, synil_test::planLayout()));
  };
  const auto first = plan(profile);
  ASSERT_TRUE(first.count(id));
  EXPECT_EQ(after(first.at(id).command, "--ranking"), "file:" + scores);
  EXPECT_TRUE(first.count("train_bc_kept50_file_my_scores_seed0"));
  EXPECT_EQ(curationMethods(profile.curation).front().label,
            "BC, kept 1/2 by scores of my_scores.csv");

  synil_test::writeFile(scores, "episode,score\na,2\nb,1\n");  // the same size, other bytes
  const auto edited = plan(profile);
  EXPECT_NE(edited.at(id).keyText, first.at(id).keyText);
  EXPECT_EQ(edited.at("curate_bc_kept50_duration").keyText,
            first.at("curate_bc_kept50_duration").keyText);
  // The same bytes under another directory: the same key (the path is not what is keyed).
  std::filesystem::copy(dir.file("profiles"), dir.file("moved"),
                        std::filesystem::copy_options::recursive);
  const auto moved = plan(loadPipelineProfile(dir.file("moved/p.yaml")));
  EXPECT_EQ(after(moved.at(id).command, "--ranking"),
            "file:" + dir.file("moved/scores/my_scores.csv"));
  EXPECT_EQ(moved.at(id).keyText, edited.at(id).keyText);

  std::filesystem::remove(scores);
  try {
    plan(profile);
    ADD_FAILURE() << "no error for a missing scores file";
  } catch (const InputError& e) {
    const std::string text = e.what();
    EXPECT_NE(text.find(id), std::string::npos) << text;
    EXPECT_NE(text.find(scores), std::string::npos) << text;
  }
  try {
    loadPipelineProfile(profilePath);
    ADD_FAILURE() << "no error for a missing scores file";
  } catch (const InputError& e) {
    const std::string text = e.what();
    EXPECT_NE(text.find("'pipeline.curation.rankings' holds 'file:scores/my_scores.csv': no "
                        "scores file " +
                        scores),
              std::string::npos)
        << text;
  }
}

TEST(CurationPlan, RowLabelsSayWhatTheRankingIs) {
  EXPECT_EQ(curationRankingLabel("duration"), "duration (shorter first)");
  EXPECT_EQ(curationRankingLabel("duration_longer_first"), "duration (longer first)");
  EXPECT_EQ(curationRankingLabel("sparc"), "SPARC (smoothness)");
  EXPECT_EQ(curationRankingLabel("mutual_information"), "DemInf mutual information");
  EXPECT_EQ(curationRankingLabel("compatibility"), "compatibility (BC ensemble)");
  EXPECT_EQ(curationRankingLabel("file:a/b/my.csv"), "scores of my.csv");
  EXPECT_EQ(curationRankingId("file:a/b/my-scores.csv"), "file_myscores");
  EXPECT_EQ(curationRankingId("mutual_information"), "mutual_information");
  CurationProfile c;
  c.fractions = {0.333};
  c.rankings = {"duration_longer_first", "sparc"};
  const std::vector<PlanMethod> rows = curationMethods(c);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].id, "bc_kept33_duration_longer_first");
  EXPECT_EQ(rows[0].label, "BC, kept 1/3 by duration (longer first)");
  EXPECT_EQ(rows[1].id, "bc_kept33_sparc");
  EXPECT_EQ(rows[1].label, "BC, kept 1/3 by SPARC (smoothness)");
}

}  // namespace
}  // namespace synil
