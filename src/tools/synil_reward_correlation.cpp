// synil_reward_correlation: how well an SSRR reward model tracks a dataset's own per-step
// rewards (the paper's D4RL correlation table and scatter figure): both summed over every window
// of the model's horizon H (stride S), then Pearson and Spearman over the windows. Evaluation
// only: the dataset's rewards never train the reward model.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "dataset_load_args.h"
#include "synil/cli/command_line.h"
#include "synil/cli/run_tool.h"
#include "synil/core/correlation.h"
#include "synil/core/dataset.h"
#include "synil/core/errors.h"
#include "synil/core/synergy.h"
#include "synil/core/version.h"
#include "synil/data/dataset_io.h"
#include "synil/eval/episode_rankings.h"
#include "synil/io/json_io.h"
#include "synil/learning/reward_model.h"

namespace {

const char* kUsage =
    R"(usage: synil_reward_correlation --input DATA --reward-model reward.pt --out-dir DIR
                                [--horizon H --stride S] [--format auto|csv|bags|bag|robomimic|d4rl|lerobot]
                                [--obs-keys K1,K2,..] [--filter-key KEY] [--topics topics.yaml]

Sums the reward model's per-step reward and the dataset's own per-step reward (a D4RL file's
'rewards') over every window of H steps (stride S; default the model's own H and S, the paper's
200 and 100 on D4RL) and reports their Pearson and Spearman correlation over all windows.
Beside the model, the raw synergy score of each window (normalised with the model's statistics,
the model's eta) and its parts are correlated with the true reward too: xi, ln zeta, ln sigma
(per variable, the default reading) and ln sigma per step (the paper's literal reading), and xi
with the per-step sigma: the upper bound of what the regression can keep.
Writes DIR/windows.csv (episode, window_start, predicted_sum, true_sum, xi, ln_zeta, ln_mean_std,
ln_mean_std_per_step, xi_per_step; empty for an invalid window) and DIR/correlation.json
(windows, pearson, spearman, raw_score.<part>.{pearson,spearman}, ssrr_vs_xi, the model's fit
record, horizon, stride, input, reward model, synil version); DIR is created if missing. An
episode shorter than H has no window.

exit status: 0 ok, 2 bad input (e.g. a dataset without per-step rewards), 1 internal error
)";

}  // namespace

int main(int argc, char** argv) {
  return synil::runTool([&]() -> int {
    std::string input, rewardPath, outDir;
    int horizon = 0, stride = 0;
    synil::DatasetLoadOptions load;
    synil::CommandLine args(argc, argv, kUsage);
    while (args.next()) {
      if (args.is("--input"))
        input = args.value();
      else if (args.is("--reward-model"))
        rewardPath = args.value();
      else if (args.is("--out-dir"))
        outDir = args.value();
      else if (args.is("--horizon"))
        horizon = args.integer(2);
      else if (args.is("--stride"))
        stride = args.integer(1);
      else if (!synil::parseDatasetLoadOption(args, load))
        args.unknown();
    }
    synil::requireOption(input, "--input");
    synil::requireOption(rewardPath, "--reward-model");
    synil::requireOption(outDir, "--out-dir");
    if ((horizon > 0) != (stride > 0))
      throw synil::InputError("--horizon and --stride go together (or neither: the model's)");

    const synil::Dataset data = synil::loadDataset(input, load);
    const synil::RewardModel reward = synil::RewardModel::load(rewardPath);
    reward.checkCompatible(data, input);
    if (horizon == 0) {
      horizon = reward.info().synergy.horizon;
      stride = reward.info().synergy.stride;
    }
    // The raw score's parts per window: what synergy itself says, with no model in between.
    enum Part { kXi, kLnZeta, kLnMeanStd, kLnMeanStdPerStep, kXiPerStep, kParts };
    const char* partNames[kParts] = {"xi", "ln_zeta", "ln_mean_std", "ln_mean_std_per_step",
                                     "xi_per_step"};
    std::vector<Eigen::VectorXd> perStep;
    for (const synil::Episode& e : data.episodes) {
      if (e.rewards.size() != e.steps())
        throw synil::InputError(input + ": episode '" + e.name + "' has " +
                                std::to_string(e.rewards.size()) + " per-step rewards for " +
                                std::to_string(e.steps()) +
                                " steps (the true reward this tool compares with; D4RL files "
                                "carry it in 'rewards')");
      perStep.push_back(reward.predictEpisode(e));
    }
    synil::SynergyParams windows = reward.info().synergy;
    windows.horizon = horizon;
    windows.stride = stride;
    const synil::WindowSums sums = synil::windowSums(data, reward.stats(), windows, perStep);
    const std::vector<double>& predicted = sums.predicted;
    const std::vector<double>& truth = sums.truth;
    std::vector<double> parts[kParts];
    std::filesystem::create_directories(outDir);
    const std::string csvPath = outDir + "/windows.csv";
    std::ofstream csv(csvPath);
    if (!csv) throw std::runtime_error(csvPath + ": cannot write");
    csv.precision(17);
    csv << "episode,window_start,predicted_sum,true_sum";
    for (const char* name : partNames) csv << ',' << name;
    csv << '\n';
    for (std::size_t w = 0; w < truth.size(); ++w) {
      const synil::WindowScoreParts& p = sums.parts[w];
      const double values[kParts] = {p.xi, p.lnZeta, p.lnMeanStd, p.lnMeanStdPerStep, p.xiPerStep};
      csv << data.episodes[sums.episode[w]].name << ',' << sums.start[w] << ',' << predicted[w]
          << ',' << truth[w];
      for (int k = 0; k < kParts; ++k) {
        parts[k].push_back(values[k]);
        csv << ',';
        if (std::isfinite(values[k])) csv << values[k];  // an invalid window: empty
      }
      csv << '\n';
    }
    csv.close();
    if (predicted.empty())
      throw synil::InputError(input + ": no episode has " + std::to_string(horizon) +
                              " steps, so there is no window to correlate");
    const double r = synil::pearson(predicted, truth), rho = synil::spearman(predicted, truth);
    // NaN (a side without variance) is written as null.
    const auto number = [](double v) {
      return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
    };
    nlohmann::json out;
    out["input"] = input;
    out["reward_model"] = rewardPath;
    out["horizon"] = horizon;
    out["stride"] = stride;
    out["windows"] = predicted.size();
    out["pearson"] = number(r);
    out["spearman"] = number(rho);
    size_t valid = 0;
    for (int k = 0; k < kParts; ++k) {
      size_t pairs = 0;
      out["raw_score"][partNames[k]] = {
          {"pearson", number(synil::pearsonFinite(parts[k], truth, &pairs))},
          {"spearman", number(synil::spearmanFinite(parts[k], truth))}};
      if (k == kXi) valid = pairs;
    }
    out["valid_windows"] = valid;
    // How well the model reproduces xi on these windows, and its own record of the fit.
    out["ssrr_vs_xi"] = {{"pearson", number(synil::pearsonFinite(predicted, parts[kXi]))}};
    const synil::SsrrFit& fit = reward.info().fit;
    // test_r2: null when the test split has fewer than kMinTestWindows windows.
    out["fit"] = {{"test_r2", number(synil::reportedTestR2(fit))},
                  {"test_pearson", number(fit.test.pearson)},
                  {"test_windows", fit.test.windows},
                  {"validation_r2", number(fit.validation.r2)},
                  {"validation_pearson", number(fit.validation.pearson)},
                  {"validation_windows", fit.validation.windows},
                  {"train_r2", number(fit.train.r2)},
                  {"epochs_run", fit.epochsRun},
                  {"steps", fit.steps},
                  {"stop", fit.stop}};
    out["synil_version"] = synil::kSynilVersion;
    synil::writeJsonAtomically(outDir + "/correlation.json", out);
    std::printf("%s: %zu windows of %d steps (stride %d): Pearson %.4f, Spearman %.4f\n",
                input.c_str(), predicted.size(), horizon, stride, r, rho);
    std::printf(
        "the raw score vs the true reward (%zu valid windows): xi %.4f, ln zeta %.4f, "
        "ln sigma %.4f, ln sigma per step %.4f (Pearson); fit R2 %.4f test (%ld windows), "
        "%.4f validation\n",
        valid, synil::pearsonFinite(parts[kXi], truth), synil::pearsonFinite(parts[kLnZeta], truth),
        synil::pearsonFinite(parts[kLnMeanStd], truth),
        synil::pearsonFinite(parts[kLnMeanStdPerStep], truth), synil::reportedTestR2(fit),
        fit.test.windows, fit.validation.r2);
    return synil::kExitOk;
  });
}
