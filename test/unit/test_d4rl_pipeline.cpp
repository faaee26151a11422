// synil_pipeline on a tiny D4RL profile (test/data/tiny_d4rl.yaml: half_cheetah, 2 ARS
// iterations, two small datasets, 2 seeds): every artefact exists; the correlation agrees with
// h5py + NumPy on the same files; every normalised score follows from its return and the run's
// reference returns; table.md carries the paper's numbers; a rerun skips every stage.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "synil/learning/policy.h"
#include "synil/learning/reward_model.h"
#include "test_util.h"

namespace synil {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kDatasets{"half_cheetah-medium-expert",
                                         "half_cheetah-medium-replay"};
const std::vector<std::string> kMethods{"synil", "bc", "iql_true"};
constexpr int kSeeds = 2, kHorizon = 50, kStride = 25, kSteps = 50;

nlohmann::json readJson(const std::string& path) {
  return nlohmann::json::parse(synil_test::readAll(path));
}

class D4rlPipelineTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<synil_test::TempDir>("synil_d4rl_pipeline_test");
    profile_ = dir_->path() + "/tiny_d4rl.yaml";
    fs::copy_file(std::string(SYNIL_SOURCE_DIR) + "/test/data/tiny_d4rl.yaml", profile_);
    first_ = pipeline();
  }
  static void TearDownTestSuite() { dir_.reset(); }

  static synil_test::RunResult pipeline() {
    return synil_test::runCapture(std::string(SYNIL_PIPELINE_BIN) + " --profile " + profile_ +
                                      " --results " + dir_->path() + " --run-id run",
                                  dir_->path());
  }
  static std::string run() { return dir_->path() + "/run"; }

  static std::unique_ptr<synil_test::TempDir> dir_;
  static std::string profile_;
  static synil_test::RunResult first_;
};
std::unique_ptr<synil_test::TempDir> D4rlPipelineTest::dir_;
std::string D4rlPipelineTest::profile_;
synil_test::RunResult D4rlPipelineTest::first_;

TEST_F(D4rlPipelineTest, RunsEveryStage) {
  ASSERT_EQ(first_.exitCode, 0) << first_.out << first_.err;
  EXPECT_NE(first_.out.find("0 failed or not run"), std::string::npos) << first_.out;
  for (const char* kind : {"random", "medium", "medium-replay", "expert", "medium-expert"})
    EXPECT_TRUE(
        fs::exists(run() + "/d4rl/half_cheetah/half_cheetah-" + std::string(kind) + ".hdf5"))
        << kind;
  EXPECT_TRUE(fs::exists(run() + "/report/correlation_scatter.png"));
  for (const std::string& d : kDatasets)
    EXPECT_TRUE(fs::exists(run() + "/report/" + d + "/scatter.png")) << d;
}

TEST_F(D4rlPipelineTest, CorrelationMatchesH5pyAndNumpy) {
  ASSERT_EQ(first_.exitCode, 0) << first_.out << first_.err;
  for (const std::string& d : kDatasets) {
    const std::string report = run() + "/report/" + d;
    const nlohmann::json ours = readJson(report + "/correlation.json");
    EXPECT_EQ(ours["horizon"].get<int>(), kHorizon);
    EXPECT_EQ(ours["stride"].get<int>(), kStride);
    const synil_test::RunResult check =
        synil_test::runCapture(std::string(SYNIL_PYTHON) + " " + SYNIL_SOURCE_DIR +
                                   "/test/scripts/check_d4rl_correlation.py " + run() +
                                   "/d4rl/half_cheetah/" + d + ".hdf5 " + report + "/windows.csv " +
                                   std::to_string(kHorizon) + " " + std::to_string(kStride),
                               dir_->path());
    ASSERT_EQ(check.exitCode, 0) << check.err;
    const nlohmann::json numpy = nlohmann::json::parse(check.out);
    EXPECT_GT(numpy["windows"].get<int>(), 10) << d;
    EXPECT_EQ(numpy["windows"], numpy["windows_expected"]) << d;
    EXPECT_EQ(ours["windows"], numpy["windows"]) << d;
    EXPECT_LT(numpy["max_true_sum_diff"].get<double>(), 1e-9) << d;
    ASSERT_TRUE(ours["pearson"].is_number()) << d;
    EXPECT_NEAR(ours["pearson"].get<double>(), numpy["pearson"].get<double>(), 1e-9) << d;
    EXPECT_NEAR(ours["spearman"].get<double>(), numpy["spearman"].get<double>(), 1e-9) << d;
    // The raw score beside the model, scored again in NumPy from the HDF5 file.
    EXPECT_LT(numpy["max_xi_diff"].get<double>(), 1e-9) << d;
    EXPECT_LT(numpy["max_ln_sigma_step_diff"].get<double>(), 1e-9) << d;
    ASSERT_TRUE(ours["raw_score"]["xi"]["pearson"].is_number()) << d;
    EXPECT_NEAR(ours["raw_score"]["xi"]["pearson"].get<double>(), numpy["xi_pearson"].get<double>(),
                1e-9)
        << d;
    // The model's own fit record travels with the correlation.
    EXPECT_GT(ours["fit"]["validation_windows"].get<long>(), 0) << d;
    EXPECT_TRUE(ours["fit"]["validation_r2"].is_number()) << d;
    EXPECT_EQ(ours["fit"]["test_windows"].get<long>(), 0)
        << d << ": the profiles have no test split";
    EXPECT_TRUE(ours["fit"]["test_r2"].is_null()) << d;
  }
}

TEST_F(D4rlPipelineTest, PoliciesAndScoresFollowTheirInputs) {
  ASSERT_EQ(first_.exitCode, 0) << first_.out << first_.err;
  const nlohmann::json ref = readJson(run() + "/d4rl/half_cheetah/reference_returns.json");
  const double random = ref["random_return"].get<double>(),
               expert = ref["expert_return"].get<double>();
  ASSERT_GT(expert, random);
  for (const std::string& d : kDatasets) {
    const RewardModel reward = RewardModel::load(run() + "/rewards/" + d + ".pt");
    EXPECT_EQ(reward.info().synergy.horizon, kHorizon);
    for (const std::string& m : kMethods)
      for (int s = 0; s < kSeeds; ++s) {
        const std::string id = m + "_seed" + std::to_string(s);
        const Policy policy = Policy::load(run() + "/policies/" + d + "/" + id + ".pt");
        EXPECT_EQ(policy.info().algo, m == "bc" ? "bc" : "iql") << id;
        EXPECT_EQ(policy.info().stepsTrained, kSteps) << id;
        EXPECT_EQ(policy.stateDim(), 17);
        // The normalised score is D4RL's formula on the return and this run's references.
        const nlohmann::json e = readJson(run() + "/eval/" + d + "/" + id + ".json");
        const double r = e["return_mean"].get<double>();
        EXPECT_NEAR(e["normalized_mean"].get<double>(), 100.0 * (r - random) / (expert - random),
                    1e-6)
            << id;
        // Its learning curve on the robot: a point every eval_every steps, the same formula.
        const auto rows = synil_test::readCsv(run() + "/curves/" + d + "/" + id + ".csv");
        ASSERT_EQ(rows.size(), 2u) << id;
        for (size_t k = 0; k < rows.size(); ++k) {
          EXPECT_EQ(std::stol(rows[k].at("step")), 25 * static_cast<long>(k + 1)) << id;
          EXPECT_EQ(rows[k].at("episodes"), "1");
          const double ret = std::stod(rows[k].at("mean_return"));
          EXPECT_NEAR(std::stod(rows[k].at("normalized_score")),
                      100.0 * (ret - random) / (expert - random), 1e-6)
              << id;
          EXPECT_EQ(std::stod(rows[k].at("mean_length")), 1000.0);  // half_cheetah never falls
        }
      }
  }
}

TEST_F(D4rlPipelineTest, TableHasEveryCellAndThePapersNumbers) {
  ASSERT_EQ(first_.exitCode, 0) << first_.out << first_.err;
  const std::string table = synil_test::readAll(run() + "/table.md");
  EXPECT_NE(table.find("| half_cheetah-medium-expert |"), std::string::npos) << table;
  EXPECT_NE(table.find("0.9959 (halfcheetah-medium-expert-v2)"), std::string::npos) << table;
  EXPECT_NE(table.find("90.9 ± 1.3"), std::string::npos) << table;  // the paper's SynIL cell
  EXPECT_NE(table.find("0.8039 (halfcheetah-medium-replay-v2)"), std::string::npos) << table;
  // The raw score's columns and the fit beside the SSRR reward's.
  EXPECT_NE(table.find("| ξ | ln ζ | ln σ̄ | ln σ̄ per step | SSRR fit R² (test) |"),
            std::string::npos)
      << table;
  // This profile has no test split: the fit cells say theirs is the validation score.
  EXPECT_NE(table.find(" (val.) |"), std::string::npos) << table;
  // The controls say what they share with SynIL.
  EXPECT_NE(table.find("- SynIL, shuffled reward: shares SynIL's reward model"), std::string::npos)
      << table;
  EXPECT_NE(table.find("- IQL, r = -1 (time penalty): shares SynIL's IQL settings"),
            std::string::npos)
      << table;
}

TEST_F(D4rlPipelineTest, RerunSkipsEveryStage) {
  ASSERT_EQ(first_.exitCode, 0) << first_.out << first_.err;
  const synil_test::RunResult again = pipeline();
  ASSERT_EQ(again.exitCode, 0) << again.out << again.err;
  // 1 make + 2 datasets x (score, reward, correlation, 7 methods x 2 seeds x train + eval) +
  // the two plots + table; the table is an in-process step and always runs.
  EXPECT_NE(again.out.find("1 ran, 65 skipped, 0 failed"), std::string::npos) << again.out;
  EXPECT_TRUE(fs::exists(run() + "/learning_curves.png"));
}

}  // namespace
}  // namespace synil
