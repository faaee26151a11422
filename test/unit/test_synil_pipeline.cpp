// synil_pipeline end to end with the tiny profile (test/data/tiny_pipeline.yaml: 12 demos,
// 2 seeds, 200 steps): every artefact exists, loads and has sane values; a rerun skips every
// stage; a changed `policy:` re-runs training and evaluation only.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "synil/core/synergy.h"
#include "synil/data/bag_io.h"
#include "synil/io/stats_io.h"
#include "synil/learning/policy.h"
#include "synil/learning/reward_model.h"
#include "test_util.h"

namespace synil {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kMethods{"synil", "synil_none", "synil_standardize", "iql_sparse",
                                        "bc"};
const std::vector<int> kSeeds{0, 1};
constexpr int kDemos = 12, kSteps = 200, kEvalEvery = 100, kEvalEpisodes = 3;

using synil_test::readAll;

std::vector<std::vector<std::string>> readCsv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream cells_in(line);
    for (std::string cell; std::getline(cells_in, cell, ',');) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

struct PipelineRun {
  int exitCode = -1;
  std::string out;
};

class PipelineTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<synil_test::TempDir>("synil_pipeline_test");
    root_ = dir_->path();
    profile_ = root_ + "/tiny.yaml";
    fs::copy_file(std::string(SYNIL_SOURCE_DIR) + "/test/data/tiny_pipeline.yaml", profile_);
    first_ = pipeline("");
  }
  static void TearDownTestSuite() { dir_.reset(); }

  static PipelineRun pipeline(const std::string& extra) {
    const std::string log = root_ + "/pipeline.log";
    const std::string command = std::string(SYNIL_PIPELINE_BIN) + " --profile " + profile_ +
                                " --results " + root_ + " --run-id run " + extra + " >" + log +
                                " 2>&1";
    const int status = std::system(command.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, readAll(log)};
  }
  static std::string run() { return root_ + "/run"; }
  static std::string policyPath(const std::string& m, int s) {
    return run() + "/policies/" + m + "_seed" + std::to_string(s) + ".pt";
  }

  static std::unique_ptr<synil_test::TempDir> dir_;
  static std::string root_, profile_;
  static PipelineRun first_;
};
std::unique_ptr<synil_test::TempDir> PipelineTest::dir_;
std::string PipelineTest::root_, PipelineTest::profile_;
PipelineRun PipelineTest::first_;

TEST_F(PipelineTest, EveryArtefactExistsLoadsAndIsSane) {
  ASSERT_EQ(first_.exitCode, 0) << first_.out;
  EXPECT_NE(first_.out.find("0 failed or not run"), std::string::npos) << first_.out;
  EXPECT_NE(first_.out.find("ETA"), std::string::npos);  // progress with an estimate

  // The demonstrations: 6 operators x 2, tiers from the metadata.
  const Dataset demos = readSynilBagDirectory(run() + "/demos");
  ASSERT_EQ(static_cast<int>(demos.episodes.size()), kDemos);
  std::map<std::string, int> tiers;
  for (const Episode& e : demos.episodes) ++tiers[e.info.tier];
  EXPECT_EQ(tiers["better"], 4);
  EXPECT_EQ(tiers["okay"], 4);
  EXPECT_EQ(tiers["worse"], 4);

  // As many scored windows as the episodes' lengths imply (H 20, stride 20).
  long windows = 0;
  for (const Episode& e : demos.episodes) windows += windowStarts(e.steps(), 20, 20).size();
  const auto scores = readCsv(run() + "/scores.csv");
  EXPECT_EQ(static_cast<long>(scores.size()) - 1, windows);
  const auto report = readCsv(run() + "/report/windows.csv");
  long shortWindows = 0;
  for (size_t i = 1; i < report.size(); ++i) shortWindows += report[i][3] == "20";
  EXPECT_EQ(shortWindows, windows);

  // Artefacts carry matching statistics and dims.
  const NormalizationStats stats = loadStats(run() + "/stats.yaml");
  const RewardModel reward = RewardModel::load(run() + "/reward.pt");
  EXPECT_EQ(reward.stateDim(), demos.stateDim);
  EXPECT_EQ(reward.actionDim(), demos.actionDim);
  ASSERT_EQ(reward.stats().mean.size(), stats.mean.size());
  EXPECT_LT((reward.stats().mean - stats.mean).cwiseAbs().maxCoeff(), 1e-12);
  for (const std::string& m : kMethods)
    for (int s : kSeeds) {
      Policy policy = Policy::load(policyPath(m, s));
      EXPECT_EQ(policy.info().algo, m == "bc" ? "bc" : "iql") << m;
      EXPECT_EQ(policy.info().stepsTrained, kSteps) << m;
      EXPECT_EQ(policy.info().seed, static_cast<uint64_t>(s));
      EXPECT_EQ(policy.stateDim(), demos.stateDim);
      EXPECT_LT((policy.stats().mean - stats.mean).cwiseAbs().maxCoeff(), 1e-12);

      const auto curve = readCsv(run() + "/curves/" + m + "_seed" + std::to_string(s) + ".csv");
      ASSERT_EQ(curve.size(), 1u + kSteps / kEvalEvery) << m;
      ASSERT_EQ(curve[0].size(), 12u);
      EXPECT_EQ(curve[0][8], "weight_ess");
      EXPECT_EQ(curve[0].back(), "eval_seconds");
      for (size_t i = 1; i < curve.size(); ++i) {
        EXPECT_EQ(std::stol(curve[i][0]), static_cast<long>(i) * kEvalEvery);
        const double success = std::stod(curve[i][1]);
        EXPECT_TRUE(success >= 0.0 && success <= 1.0) << success;
        if (m != "bc") {
          const double ess = std::stod(curve[i][8]);
          EXPECT_TRUE(ess > 0.0 && ess <= 1.0 + 1e-12) << m << " ESS " << ess;
        }
      }
      if (m != "bc") {
        // The final diagnostics ride in the policy file; the weights file holds the batch.
        ASSERT_TRUE(policy.info().hasDiagnostics) << m;
        EXPECT_GT(policy.info().diagnostics.effectiveSampleSize, 0.0);
        const auto weights =
            readCsv(run() + "/curves/" + m + "_seed" + std::to_string(s) + "_weights.csv");
        EXPECT_EQ(static_cast<long>(weights.size()) - 1, policy.info().diagnostics.count) << m;
        const char* expected = m == "synil_none"          ? "none"
                               : m == "synil_standardize" ? "standardize"
                                                          : "return_range";
        EXPECT_STREQ(rewardNormalizationName(policy.info().rewardScaling.method), expected) << m;
      }
      const std::string json =
          readAll(run() + "/eval/" + m + "_seed" + std::to_string(s) + ".json");
      std::smatch match;
      ASSERT_TRUE(std::regex_search(json, match, std::regex("\"success_mean\": ([0-9.e-]+)")));
      const double success = std::stod(match[1]);
      EXPECT_TRUE(success >= 0.0 && success <= 1.0) << json;
      EXPECT_NE(json.find("\"episodes\": " + std::to_string(kEvalEpisodes)), std::string::npos);
    }

  // Finite correlations in the report, and the table holds every method with mean ± std.
  const std::string correlation = readAll(run() + "/report/correlation.md");
  const std::regex row("\\| (20|200)-step \\| [0-9]+ \\| (-?[0-9.]+|nan) \\| (-?[0-9.]+|nan) \\|");
  int rows = 0;
  for (std::sregex_iterator it(correlation.begin(), correlation.end(), row), end; it != end;
       ++it, ++rows) {
    EXPECT_TRUE(std::isfinite(std::stod((*it)[2]))) << it->str();
    EXPECT_TRUE(std::isfinite(std::stod((*it)[3]))) << it->str();
  }
  EXPECT_EQ(rows, 2) << correlation;
  // The raw score beside the SSRR reward, and the reward model's fit record.
  for (const char* line : {"| SSRR window sum | ", "| xi (the raw score, no model) | ",
                           "| ln sigma (per step, the paper's literal reading) | ",
                           "SSRR fit of the window sums to xi", "| train | ", "| validation | "})
    EXPECT_NE(correlation.find(line), std::string::npos) << line << "\n" << correlation;
  const std::string table = readAll(run() + "/table.md");
  for (const char* label :
       {"| SynIL (IQL + SSRR reward) | ", "| IQL (sparse reward) | ", "| BC | ",
        "| SynIL, reward normalisation none | ", "| SynIL, reward normalisation standardize | ",
        "| ESS / n |", "| SynIL, reward offset shift_nonnegative | ",
        "| SynIL, shuffled reward (null control) | ", "| IQL, time penalty only (r = -1) | ",
        "| IQL, survival only (r = +1) | "})
    EXPECT_NE(table.find(label), std::string::npos) << label << "\n" << table;
  // Each control says what it shares with its treatment; the ± says its ddof.
  EXPECT_NE(table.find("**Controls** (each differs from SynIL in one thing):\n\n- SynIL, "
                       "shuffled reward (null control): shares SynIL's reward model"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("- IQL, survival only (r = +1): shares SynIL's IQL settings"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("mean ± population std (ddof 0) over seeds"), std::string::npos) << table;
  EXPECT_NE(table.find("94.0 ± 3.3"), std::string::npos);   // the paper's column
  EXPECT_NE(table.find("| 20-step |"), std::string::npos);  // the correlation table inside

  // The controls: their reward sources and the offset as recorded in the policy files.
  EXPECT_NE(Policy::load(policyPath("synil_shuffled", 1)).info().rewardSource.find("(seed 1)"),
            std::string::npos);
  EXPECT_EQ(Policy::load(policyPath("iql_time", 0)).info().rewardSource, "constant:-1");
  EXPECT_EQ(Policy::load(policyPath("synil_shift", 0)).info().rewardScaling.offsetMode,
            RewardOffset::kShiftNonNegative);
  EXPECT_EQ(Policy::load(policyPath("synil", 0)).info().rewardScaling.offsetMode,
            RewardOffset::kNone);

  // BC on one tier trained on that tier's episodes only; the demos' statistics are reported.
  EXPECT_NE(Policy::load(policyPath("bc_better", 0)).info().trainedOn.find("(tiers better)"),
            std::string::npos);
  EXPECT_NE(table.find("| BC, worse operators only | "), std::string::npos) << table;
  const auto motion = readCsv(run() + "/report/dataset/dataset_stats.csv");
  EXPECT_EQ(static_cast<int>(motion.size()), 1 + kDemos);
  EXPECT_NE(readAll(run() + "/report/dataset/dataset_stats.md").find("| worse / better duration |"),
            std::string::npos);

  // The plots are PNG files.
  for (const char* png :
       {"/learning_curves.png", "/report/reward_scatter.png", "/report/tier_scores.png",
        "/weight_distributions.png", "/report/dataset/dataset_stats.png"}) {
    const std::string bytes = readAll(run() + png);
    ASSERT_GT(bytes.size(), 8u) << png;
    EXPECT_EQ(bytes.substr(1, 3), "PNG") << png;
  }
}

TEST_F(PipelineTest, RerunSkipsEveryStageAndAChangedPolicyConfigRerunsTraining) {
  ASSERT_EQ(first_.exitCode, 0) << first_.out;
  const auto policyTime = fs::last_write_time(policyPath("bc", 0));
  const auto rewardTime = fs::last_write_time(run() + "/reward.pt");

  const PipelineRun again = pipeline("");
  ASSERT_EQ(again.exitCode, 0) << again.out;
  // collect, score, reward, 11 rows x 2 seeds x (train, eval), report, dataset stats and the
  // plots, and the table (in-process, always runs).
  EXPECT_NE(again.out.find("1 ran, 53 skipped, 0 failed"), std::string::npos) << again.out;
  for (const char* stage : {"collect", "score", "reward", "train_bc_seed0", "eval_synil_seed1",
                            "report", "plot_curves"})
    EXPECT_NE(again.out.find(std::string("skipped ") + stage + " "), std::string::npos) << stage;
  EXPECT_EQ(fs::last_write_time(policyPath("bc", 0)), policyTime);

  // More policy steps: the data and reward stages stay, training and what follows re-run.
  std::string text = readAll(profile_);
  const size_t at = text.find("steps: 200");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 10, "steps: 300");
  std::ofstream(profile_) << text;
  const PipelineRun changed = pipeline("");
  ASSERT_EQ(changed.exitCode, 0) << changed.out;
  for (const char* stage : {"collect", "score", "reward", "report", "plot_report"})
    EXPECT_NE(changed.out.find(std::string("skipped ") + stage + " "), std::string::npos) << stage;
  for (const char* stage :
       {"train_synil_seed0", "train_bc_seed1", "eval_iql_sparse_seed0", "plot_curves", "table"})
    EXPECT_NE(changed.out.find(std::string("done    ") + stage + " "), std::string::npos)
        << stage << "\n"
        << changed.out;
  EXPECT_EQ(fs::last_write_time(run() + "/reward.pt"), rewardTime);
  EXPECT_EQ(Policy::load(policyPath("bc", 0)).info().stepsTrained, 300);
  EXPECT_EQ(readCsv(run() + "/curves/bc_seed0.csv").size(), 4u);  // header + 100, 200, 300
}

TEST_F(PipelineTest, BadProfileAndOptionsAreNamed) {
  const std::string bad = root_ + "/no_pipeline.yaml";
  std::string text = readAll(profile_);
  std::ofstream(bad) << text.substr(0, text.find("pipeline:"));
  const std::string log = root_ + "/bad.log";
  int status = std::system((std::string(SYNIL_PIPELINE_BIN) + " --profile " + bad + " --results " +
                            root_ + " > " + log + " 2>&1")
                               .c_str());
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_NE(readAll(log).find(bad + ": missing section 'pipeline:'"), std::string::npos)
      << readAll(log);
  status = std::system((std::string(SYNIL_PIPELINE_BIN) + " --jobs 0 > " + log + " 2>&1").c_str());
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_NE(readAll(log).find("--jobs"), std::string::npos);
  status = std::system(
      (std::string(SYNIL_PIPELINE_BIN) + " --profile nonsense > " + log + " 2>&1").c_str());
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_NE(readAll(log).find("'nonsense'"), std::string::npos);
}

}  // namespace
}  // namespace synil
