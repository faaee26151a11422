// synil_validate: how well each label-free ranking of a dataset's episodes (synergy, SSRR reward,
// synil_doctor's score, one-line baselines) agrees with labels the user has (docs/validate.md).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>

#include "dataset_load_args.h"
#include "ranking_sources.h"
#include "synil/cli/command_line.h"
#include "synil/cli/run_tool.h"
#include "synil/core/atomic_file.h"
#include "synil/core/errors.h"
#include "synil/core/normalizer.h"
#include "synil/core/package_paths.h"
#include "synil/eval/doctor.h"
#include "synil/eval/doctor_input.h"
#include "synil/eval/validation_report.h"
#include "synil/io/json_io.h"
#include "synil/io/stats_io.h"
#include "synil/io/tuned_params.h"
#include "synil/learning/reward_model.h"

namespace {

const char* kUsage =
    R"(usage: synil_validate --input DATA [--labels labels.csv | --label-from KIND]
                      [--out-dir DIR] [--reward-model reward.pt]
                      [--horizon H] [--stride S] [--eta E | --params tuned.yaml]
                      [--stats-in stats.yaml] [--path-dims D1,D2,..]
                      [--resamples N] [--seed N] [--quiet]
                      [--peer-rankings LIST] [--rate HZ] [--sparc-dims LIST] [--peer-seed N]
                      [--peer-folds K] [--peer-bc-steps N]
                      [--ranking-file NAME=SCORES.csv]...
                      [--format auto|csv|bags|bag|robomimic|d4rl] [--obs-keys K1,K2,..]
                      [--filter-key KEY] [--topics topics.yaml]

Ranks the episodes by each label-free measure and says how well each ranking agrees with the
labels: Spearman (ties get average ranks) and Kendall tau-b, with percentile bootstrap
intervals, and whether each beats the duration baseline (and in what share of resamples).
Rankings, each with its direction: mean xi, mean ln zeta, mean ln sigma over the episode's
windows (higher = better); with --reward-model the SSRR reward's episode sum and per-step mean
(higher = better); synil_doctor's 0-100 score (higher = better); duration, path length, idle
share, mean squared jerk (lower = better). Where the dataset has per-step rewards, also the
window level: Pearson and Spearman of xi and of the SSRR reward, summed over each window,
against the true reward summed over it (as synil_reward_correlation).
For every ranking also, on the same bootstrap draws: the kept-label curve (the mean label of
the kept episodes as the worst-ranked are removed one at a time, with a bootstrap band) and its
area against the random curve (the mean over removal steps of curve - mean label); and,
controlling for length, the partial Spearman with the labels given duration (both rank-
residualised on duration's ranks) with its interval, the Spearman within duration terciles,
and "carries information beyond length" only when that interval lies above 0.

  --input PATH        any dataset synil reads (as synil_score)
  --labels FILE       CSV with header 'episode,label' or 'episode,label,group': one line per
                      episode (higher label = better). A group (e.g. the operator) makes the
                      bootstrap resample whole groups
  --label-from KIND   labels from the dataset: return (sum of rewards), max-reward,
                      final-reward, success, tier (worse < okay < better). Default: return if
                      every episode has rewards, else tier
  --out-dir DIR       DIR/validate.json (schema: docs/validate.md), DIR/validate.md,
                      DIR/intervals.png and DIR/kept_label_curves.png (scripts/plot_validate.py)
  --reward-model F    an SSRR reward model (synil_train_reward) trained on this kind of data
  --horizon H, --stride S, --eta E   window scoring (default 20, H, 0.05: the paper's)
  --params FILE       H, S and eta from synil_tune (which never sees labels)
  --stats-in FILE     normalise with saved statistics (default: this input's)
  --path-dims LIST    state columns for path length, idle share and jerk, by name (the
                      dataset's state names, e.g. agent_pos_0, or s_3) or index; default all
  --resamples N       bootstrap resamples (default 2000)
  --seed N            bootstrap seed (default 1); the same seed gives the same intervals
  --quiet             no table
  --peer-rankings LIST  also the peer scorers of docs/peer_scorers.md, computed only when named
                      (they train models: minutes each): mutual_information (DemInf),
                      sparc, compatibility, bc_loss, action_std (one BC ensemble for the
                      three); higher = better
  --rate HZ           sparc: the dataset's sampling rate (required for sparc)
  --sparc-dims LIST   sparc: state columns for the speed profile (default all)
  --peer-seed N       mutual_information, compatibility, bc_loss, action_std: their seed
                      (default 0)
  --peer-folds K      compatibility, bc_loss, action_std: folds over episodes (default 5)
  --peer-bc-steps N   compatibility, bc_loss, action_std: training steps of each fold's
                      ensemble (default 1000); both as synil_peer_scores --folds, --bc-steps
  --ranking-file NAME=SCORES.csv   also a ranking read from a file (header 'episode,score',
                      one line per episode, higher = better; e.g. synil_peer_scores' output);
                      repeatable
  -h, --help          this text

exit status: 0 ok, 2 bad input (e.g. a bad label line), 1 internal error
)";

}  // namespace

int main(int argc, char** argv) {
  return synil::runTool([&]() -> int {
    std::string input, labelsPath, labelKind, outDir, rewardPath, paramsPath, statsIn, dimsList;
    synil::DatasetLoadOptions load;
    synil::ValidationResult result;
    bool strideGiven = false, quiet = false;
    std::vector<std::string> peerNames;
    std::vector<std::pair<std::string, std::string>> rankingFiles;
    synil::PeerRankingOptions peer;
    synil::CommandLine args(argc, argv, kUsage, {"--quiet"});
    while (args.next()) {
      if (args.is("--input"))
        input = args.value();
      else if (args.is("--labels"))
        labelsPath = args.value();
      else if (args.is("--label-from"))
        labelKind = args.value();
      else if (args.is("--out-dir"))
        outDir = args.value();
      else if (args.is("--reward-model"))
        rewardPath = args.value();
      else if (args.is("--horizon"))
        result.synergy.horizon = args.integer(2);
      else if (args.is("--stride"))
        result.synergy.stride = args.integer(1), strideGiven = true;
      else if (args.is("--eta"))
        result.synergy.eta = args.number();
      else if (args.is("--params"))
        paramsPath = args.value();
      else if (args.is("--stats-in"))
        statsIn = args.value();
      else if (args.is("--path-dims"))
        dimsList = args.value();
      else if (args.is("--resamples"))
        result.bootstrap.resamples = args.integer(1);
      else if (args.is("--seed"))
        result.bootstrap.seed = args.unsignedInteger();
      else if (args.is("--quiet"))
        quiet = true;
      else if (args.is("--peer-rankings"))
        peerNames = synil::commaList(args.value());
      else if (args.is("--ranking-file"))
        rankingFiles.push_back(synil::parseRankingFileOption(args.value()));
      else if (synil::parsePeerRankingOption(args, peer))
        continue;
      else if (!synil::parseDatasetLoadOption(args, load))
        args.unknown();
    }
    synil::requireOption(input, "--input");
    if (!labelsPath.empty() && !labelKind.empty())
      throw synil::InputError("--labels and --label-from exclude each other");
    for (const std::string& name : peerNames)
      if (!synil::isPeerRanking(name))
        throw synil::InputError("--peer-rankings: '" + name +
                                "' is not a peer ranking (mutual_information, sparc, "
                                "compatibility, bc_loss, action_std)");
    if (std::find(peerNames.begin(), peerNames.end(), "sparc") != peerNames.end() &&
        !(peer.params.rateHz > 0.0))
      throw synil::InputError("--peer-rankings sparc needs --rate HZ (the dataset's rate)");

    synil::DoctorInput in = synil::loadDoctorInput(input, load);
    const synil::Dataset& data = in.data;
    if (data.episodes.size() < 3)
      throw synil::InputError(input + ": " + std::to_string(data.episodes.size()) +
                              " episodes; ranking agreement needs at least 3");
    result.paramsSource = "options";
    if (!paramsPath.empty()) {
      const synil::TunedParams tuned = synil::loadTunedParams(paramsPath);
      synil::checkTunedParamsMatch(tuned, data.stateDim, data.actionDim, paramsPath, input);
      result.synergy = tuned.synergy;
      result.paramsSource = paramsPath;
    } else if (!strideGiven) {
      result.synergy.stride = result.synergy.horizon;
    }
    const std::string problem = synil::synergyParamsProblem(result.synergy);
    if (!problem.empty()) throw synil::InputError(problem);

    if (labelsPath.empty() && labelKind.empty()) labelKind = synil::defaultLabelKind(data);
    if (labelsPath.empty() && labelKind.empty())
      throw synil::InputError(input +
                              ": the dataset carries no labels (rewards or tiers); give "
                              "--labels FILE.csv");
    result.labels = labelsPath.empty() ? synil::labelsFromDataset(data, labelKind, input)
                                       : synil::readLabelsCsv(labelsPath, data);

    const synil::NormalizationStats stats =
        statsIn.empty() ? synil::computeStats(data) : synil::loadStats(statsIn);
    result.statistics = statsIn.empty() ? "this input" : statsIn;
    result.input = input;
    for (const synil::Episode& e : data.episodes) result.episodes.push_back(e.name);

    synil::RankingParams rankingParams;
    rankingParams.synergy = result.synergy;
    if (!dimsList.empty()) rankingParams.pathDims = synil::parsePathDims(dimsList, data);
    std::fprintf(stderr, "scoring %zu episodes...\n", data.episodes.size());
    result.rankings = synil::episodeRankings(data, stats, rankingParams);

    std::vector<Eigen::VectorXd> predicted;
    if (!rewardPath.empty()) {
      predicted = synil::predictedRewards(rewardPath, data, input);
      for (synil::EpisodeRanking& r : synil::rewardRankings(predicted))
        result.rankings.push_back(std::move(r));
      result.rewardModel = rewardPath;
    }

    result.rankings.push_back(synil::doctorScoreRanking(in, statsIn.empty() ? nullptr : &stats,
                                                        statsIn, result.synergy, input));

    if (!peerNames.empty()) {
      std::fprintf(stderr, "peer rankings (%zu)...\n", peerNames.size());
      for (synil::EpisodeRanking& r : synil::namedPeerRankings(data, peerNames, peer, input))
        result.rankings.push_back(std::move(r));
    }
    for (const auto& [name, path] : rankingFiles)
      result.rankings.push_back(synil::rankingFromCsv(path, result.episodes, name));
    for (std::size_t i = 0; i < result.rankings.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (result.rankings[i].name == result.rankings[j].name)
          throw synil::InputError("ranking '" + result.rankings[i].name +
                                  "' given twice (--ranking-file NAME must be new)");

    std::fprintf(stderr, "bootstrap: %d resamples...\n", result.bootstrap.resamples);
    synil::computeAgreement(result);
    result.window = synil::windowAgreement(
        synil::windowSums(data, stats, result.synergy, predicted), !predicted.empty());

    if (!quiet) std::fputs(synil::validationTable(result).c_str(), stdout);
    if (!outDir.empty()) {
      std::filesystem::create_directories(outDir);
      const std::string jsonPath = outDir + "/validate.json";
      synil::writeJsonAtomically(jsonPath, synil::validationJson(result));
      const std::string command =
          "/usr/bin/python3 '" + synil::sharePath("scripts/plot_validate.py") + "' '" + jsonPath +
          "' '" + outDir + "/intervals.png' '" + outDir + "/kept_label_curves.png'";
      const bool plotted = std::system(command.c_str()) == 0;
      if (!plotted)
        std::fprintf(stderr, "warning: the plots were not drawn (%s failed)\n", command.c_str());
      synil::writeFileAtomically(outDir + "/validate.md", [&](std::ostream& out) {
        out << synil::validationMarkdown(result, plotted ? "intervals.png" : "",
                                         plotted ? "kept_label_curves.png" : "");
      });
      std::printf("wrote %s/validate.json, validate.md%s\n", outDir.c_str(),
                  plotted ? ", intervals.png, kept_label_curves.png" : "");
    }
    return synil::kExitOk;
  });
}
