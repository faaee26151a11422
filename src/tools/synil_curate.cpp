// synil_curate: rank a dataset's episodes by a named ranking, keep the top fraction or drop the
// bottom k, and write the kept set in the input's own form (docs/curation.md).
#include <cstdio>
#include <filesystem>
#include <set>

#include "dataset_load_args.h"
#include "ranking_sources.h"
#include "synil/cli/command_line.h"
#include "synil/cli/run_tool.h"
#include "synil/core/atomic_file.h"
#include "synil/core/errors.h"
#include "synil/core/normalizer.h"
#include "synil/data/lerobot_delete_command.h"
#include "synil/data/lerobot_io.h"
#include "synil/eval/curation.h"
#include "synil/eval/doctor_input.h"
#include "synil/eval/episode_labels.h"
#include "synil/io/hdf5_curation.h"
#include "synil/io/hdf5_io.h"
#include "synil/io/stats_io.h"
#include "synil/io/tuned_params.h"

namespace {

const char* kUsage =
    R"(usage: synil_curate --input DATA --ranking NAME (--keep-fraction F | --drop K)
                    [--output PATH] [--list FILE.csv] [--mask-name NAME] [--in-place]
                    [--reward-model reward.pt] [--horizon H] [--stride S]
                    [--eta E | --params tuned.yaml] [--stats-in stats.yaml]
                    [--path-dims D1,D2,..] [--rate HZ] [--sparc-dims LIST] [--peer-seed N]
                    [--peer-folds K] [--peer-bc-steps N]
                    [--repo-id ID] [--format auto|csv|bags|bag|robomimic|d4rl|lerobot]
                    [--obs-keys K1,K2,..] [--filter-key KEY] [--topics topics.yaml]

Ranks the episodes by a label-free ranking (or your own scores), keeps the best ones and writes
them in the input's own form (docs/curation.md), with a list of every episode.

  --input PATH        any dataset synil reads (as synil_score)
  --ranking NAME      mean_xi, mean_ln_zeta, mean_ln_sigma (higher = better), duration,
                      path_length, idle_share, mean_squared_jerk (lower = better),
                      doctor_score, ssrr_reward_sum, ssrr_reward_mean (with --reward-model;
                      higher = better) as synil_validate computes them;
                      duration_longer_first (the steps, longer = better: for data whose
                      short episodes are the failed ones; synil_curate only); the peer
                      scorers mutual_information, sparc (with --rate), compatibility,
                      bc_loss, action_std (docs/peer_scorers.md; they train models:
                      minutes); random:SEED (uniform values, std::mt19937 seeded with SEED);
                      file:SCORES.csv (header 'episode,score', one line per episode, higher
                      = better); label:KIND, the dataset's own label as synil_validate
                      --label-from reads it (return, max-reward, final-reward, success,
                      tier): the oracle a label-free ranking is compared with
  --keep-fraction F   keep round-half-up(F n) of the n episodes (at least 1), F in (0, 1]
  --drop K            drop the K worst-ranked (0 <= K < n)
  Ties keep dataset order (the earlier episode ranks better); unscored episodes (no valid
  window) rank last.
  --output PATH       bags (a directory or one bag): a new directory with the kept bags copied
                      byte for byte. robomimic: a copy of the file with the filter key
                      mask/NAME listing the kept demos (the input is not touched). D4RL: a new
                      file with only the kept episodes' rows. LeRobot: a new dataset in the
                      input's version with only the kept episodes, re-indexed as LeRobot's
                      delete_episodes does (docs/lerobot.md). Must not exist yet (a bags
                      directory may exist empty). Left out: only the list is written
  --in-place          robomimic only: add mask/NAME to the input file itself instead of a copy
  --mask-name NAME    robomimic filter key (default curated); an existing key is an error
  --list FILE.csv     every episode: episode,value,rank,status (kept|dropped). Default:
                      OUTPUT/curation.csv for bags, OUTPUT.curation.csv for a file or a
                      LeRobot copy, and with --in-place INPUT.NAME.curation.csv
  LeRobot input: also LIST's name with .lerobot.sh for .csv, the dropped episode_index values
  and LeRobot's own lerobot-edit-dataset delete_episodes command (printed too)
  --repo-id ID        the LeRobot dataset's Hugging Face repo id in that command (default
                      local/<directory name>; the copy's is ID_curated)
  --reward-model F    the SSRR reward model for ssrr_reward_sum / ssrr_reward_mean
  --horizon H, --stride S, --eta E   window scoring (default 20, H, 0.05: the paper's)
  --params FILE       H, S and eta from synil_tune
  --stats-in FILE     normalise with saved statistics (default: this input's)
  --path-dims LIST    state columns for path_length, idle_share and jerk (default all)
  --rate HZ           sparc: the dataset's sampling rate (required for sparc)
  --sparc-dims LIST   sparc: state columns for the speed profile (default all)
  --peer-seed N       mutual_information, compatibility, bc_loss, action_std: their seed
                      (default 0)
  --peer-folds K      compatibility, bc_loss, action_std: folds over episodes (default 5)
  --peer-bc-steps N   compatibility, bc_loss, action_std: training steps of each fold's
                      ensemble (default 1000); both as synil_peer_scores --folds, --bc-steps
  -h, --help          this text

Train on the kept set: synil_train_policy --input OUTPUT (bags, D4RL) or --input OUTPUT
--filter-key NAME (robomimic), as docs/curation.md shows.

exit status: 0 ok, 2 bad input (an unknown ranking, a fraction outside (0, 1], K >= n, a
scores file that misses episodes, an unreadable input), 1 internal error
)";

enum class Form { kBags, kRobomimic, kD4rl, kLerobot, kListOnly };

Form formOf(const std::string& input, const synil::DatasetLoadOptions& load,
            const synil::DoctorInput& in) {
  if (!in.evidence.empty() && in.evidence.front().synilBag) return Form::kBags;
  synil::DatasetFormat format = load.format;
  if (format == synil::DatasetFormat::kLerobot ||
      (format == synil::DatasetFormat::kAuto && synil::isLerobotDataset(input)))
    return Form::kLerobot;
  if (format == synil::DatasetFormat::kAuto && !std::filesystem::is_directory(input)) {
    const synil::Hdf5Layout layout = synil::detectHdf5Layout(input);
    if (layout == synil::Hdf5Layout::kRobomimic) format = synil::DatasetFormat::kRobomimicHdf5;
    if (layout == synil::Hdf5Layout::kD4rl) format = synil::DatasetFormat::kD4rlHdf5;
  }
  if (format == synil::DatasetFormat::kRobomimicHdf5) return Form::kRobomimic;
  if (format == synil::DatasetFormat::kD4rlHdf5) return Form::kD4rl;
  return Form::kListOnly;
}

void copyKeptBags(const synil::DoctorInput& in, const std::vector<int>& kept,
                  const std::string& output) {
  namespace fs = std::filesystem;
  if (fs::exists(output) && !(fs::is_directory(output) && fs::is_empty(output)))
    throw synil::InputError(output + ": exists and is not an empty directory; choose a new one");
  fs::create_directories(output);
  std::set<std::string> names;
  for (int i : kept) {
    const fs::path source = in.evidence[i].source;
    if (!names.insert(source.filename().string()).second)
      throw synil::InputError(source.string() + ": a second bag named " +
                              source.filename().string());
    fs::copy_file(source, fs::path(output) / source.filename());
  }
}

void writeRobomimicCopy(const std::string& input, const std::string& output,
                        const std::string& mask, const std::vector<std::string>& demos) {
  namespace fs = std::filesystem;
  const std::string partial = output + ".partial";
  fs::copy_file(input, partial, fs::copy_options::overwrite_existing);
  try {
    synil::addRobomimicFilterKey(partial, mask, demos);
  } catch (...) {
    fs::remove(partial);
    throw;
  }
  fs::rename(partial, output);
}

}  // namespace

int main(int argc, char** argv) {
  return synil::runTool([&]() -> int {
    std::string input, rankingText, output, listPath, maskName = "curated", rewardPath;
    std::string paramsPath, statsIn, dimsList, repoId;
    bool inPlace = false, strideGiven = false;
    synil::CurationRule rule;
    synil::SynergyParams synergy;
    synil::DatasetLoadOptions load;
    synil::PeerRankingOptions peer;
    synil::CommandLine args(argc, argv, kUsage, {"--in-place"});
    while (args.next()) {
      if (args.is("--input"))
        input = args.value();
      else if (args.is("--ranking"))
        rankingText = args.value();
      else if (args.is("--keep-fraction"))
        rule.byFraction = true, rule.keepFraction = args.number();
      else if (args.is("--drop"))
        rule.byDrop = true, rule.drop = args.integer(0);
      else if (args.is("--output"))
        output = args.value();
      else if (args.is("--list"))
        listPath = args.value();
      else if (args.is("--mask-name"))
        maskName = args.value();
      else if (args.is("--in-place"))
        inPlace = true;
      else if (args.is("--reward-model"))
        rewardPath = args.value();
      else if (args.is("--horizon"))
        synergy.horizon = args.integer(2);
      else if (args.is("--stride"))
        synergy.stride = args.integer(1), strideGiven = true;
      else if (args.is("--eta"))
        synergy.eta = args.number();
      else if (args.is("--params"))
        paramsPath = args.value();
      else if (args.is("--stats-in"))
        statsIn = args.value();
      else if (args.is("--path-dims"))
        dimsList = args.value();
      else if (args.is("--repo-id"))
        repoId = args.value();
      else if (synil::parsePeerRankingOption(args, peer))
        continue;
      else if (!synil::parseDatasetLoadOption(args, load))
        args.unknown();
    }
    synil::requireOption(input, "--input");
    synil::requireOption(rankingText, "--ranking");
    // Every check that needs no data comes before the (slow) load.
    const synil::RankingSpec spec = synil::parseRankingSpec(rankingText);
    synil::keptCount(rule, 1L << 40);  // neither / both given, a fraction outside (0, 1]
    if (spec.name == "sparc" && !(peer.params.rateHz > 0.0))
      throw synil::InputError("--ranking sparc needs --rate HZ (the dataset's rate)");
    if (spec.kind == synil::RankingSpec::kReward && rewardPath.empty())
      throw synil::InputError("--ranking " + rankingText + " needs --reward-model reward.pt");
    if (maskName.empty() || maskName.find('/') != std::string::npos)
      throw synil::InputError("--mask-name: '" + maskName + "' is not a plain key name");
    if (output.empty() && listPath.empty() && !inPlace)
      throw synil::InputError(
          "give --output PATH (the kept set) or --list FILE.csv (only the list)");
    if (inPlace && !output.empty())
      throw synil::InputError("--in-place writes into --input; leave out --output");
    if (!output.empty() && std::filesystem::exists(output) &&
        !std::filesystem::is_directory(output))
      throw synil::InputError(output +
                              ": exists; synil_curate never overwrites (choose a new "
                              "--output)");

    synil::DoctorInput in = synil::loadDoctorInput(input, load);
    if (!in.unreadable.empty()) {
      std::string what;
      for (const synil::UnreadableSource& u : in.unreadable)
        what += "\n  " + u.path + ": " + u.reason;
      throw synil::InputError(
          input + ": " + std::to_string(in.unreadable.size()) +
          " source(s) cannot be read, and curation ranks every episode:" + what);
    }
    const synil::Dataset& data = in.data;
    if (data.episodes.empty()) throw synil::InputError(input + ": no episodes");
    std::vector<std::string> names;
    for (const synil::Episode& e : data.episodes) names.push_back(e.name);
    const long n = static_cast<long>(names.size());
    synil::keptCount(rule, n);  // --drop K >= n

    if (!paramsPath.empty()) {
      const synil::TunedParams tuned = synil::loadTunedParams(paramsPath);
      synil::checkTunedParamsMatch(tuned, data.stateDim, data.actionDim, paramsPath, input);
      synergy = tuned.synergy;
    } else if (!strideGiven) {
      synergy.stride = synergy.horizon;
    }
    const std::string problem = synil::synergyParamsProblem(synergy);
    if (!problem.empty()) throw synil::InputError(problem);
    const synil::NormalizationStats stats =
        statsIn.empty() ? synil::computeStats(data) : synil::loadStats(statsIn);

    synil::EpisodeRanking ranking;
    switch (spec.kind) {
      case synil::RankingSpec::kEpisode: {
        synil::RankingParams params;
        params.synergy = synergy;
        if (!dimsList.empty()) params.pathDims = synil::parsePathDims(dimsList, data);
        for (synil::EpisodeRanking& r : synil::episodeRankings(data, stats, params))
          if (r.name == spec.name) ranking = std::move(r);
        break;
      }
      case synil::RankingSpec::kDurationLongerFirst:
        ranking = synil::durationLongerFirstRanking(data);
        break;
      case synil::RankingSpec::kDoctor:
        ranking = synil::doctorScoreRanking(in, statsIn.empty() ? nullptr : &stats, statsIn,
                                            synergy, input);
        break;
      case synil::RankingSpec::kReward:
        for (synil::EpisodeRanking& r :
             synil::rewardRankings(synil::predictedRewards(rewardPath, data, input)))
          if (r.name == spec.name) ranking = std::move(r);
        break;
      case synil::RankingSpec::kRandom:
        ranking = synil::randomRanking(names.size(), spec.seed, spec.name);
        break;
      case synil::RankingSpec::kFile:
        ranking = synil::rankingFromCsv(spec.path, names, spec.name);
        break;
      case synil::RankingSpec::kLabel:
        ranking = {spec.name, true, synil::labelsFromDataset(data, spec.labelKind, input).values};
        break;
      case synil::RankingSpec::kPeer:
        ranking = synil::namedPeerRankings(data, {spec.name}, peer, input).front();
        break;
    }
    const synil::EpisodeSelection selection = synil::selectEpisodes(ranking, names, rule);
    const std::vector<int> kept = selection.keptIndices();

    const Form form = formOf(input, load, in);
    if (inPlace && form != Form::kRobomimic)
      throw synil::InputError("--in-place applies to robomimic files only (a filter key)");
    std::string written;
    if (form != Form::kBags && !output.empty() && std::filesystem::exists(output))
      throw synil::InputError(output +
                              ": exists; synil_curate never overwrites (choose a new "
                              "--output)");
    // A LeRobot user acts by episode_index (the episode's name here), not by synil's row.
    const std::vector<long> lerobotIndices =
        form == Form::kLerobot ? synil::lerobotEpisodeIndices(names, input) : std::vector<long>{};
    if (!output.empty() || inPlace) {
      switch (form) {
        case Form::kBags:
          copyKeptBags(in, kept, output);
          if (listPath.empty()) listPath = output + "/curation.csv";
          break;
        case Form::kRobomimic: {
          const std::vector<std::string> demos = synil::robomimicDemoNames(input, load.filterKey);
          if (static_cast<long>(demos.size()) != n)
            throw synil::InputError(input + ": " + std::to_string(demos.size()) +
                                    " demos listed but " + std::to_string(n) + " loaded");
          std::vector<std::string> keptDemos;
          for (int i : kept) keptDemos.push_back(demos[i]);
          if (inPlace) {
            synil::addRobomimicFilterKey(input, maskName, keptDemos);
            if (listPath.empty()) listPath = input + "." + maskName + ".curation.csv";
            output = input;
          } else {
            writeRobomimicCopy(input, output, maskName, keptDemos);
            if (listPath.empty()) listPath = output + ".curation.csv";
          }
          written = " (filter key mask/" + maskName + ")";
          break;
        }
        case Form::kD4rl: {
          std::vector<synil::RowSpan> spans;
          std::vector<long> first(n, 0);
          for (long i = 1; i < n; ++i) first[i] = first[i - 1] + data.episodes[i - 1].steps();
          for (int i : kept) spans.push_back({first[i], data.episodes[i].steps()});
          synil::writeD4rlRows(input, output, spans);
          if (listPath.empty()) listPath = output + ".curation.csv";
          break;
        }
        case Form::kLerobot: {
          std::vector<long> keptIndices;
          for (int i : kept) keptIndices.push_back(lerobotIndices[i]);
          synil::writeLerobotSubset(input, output, keptIndices);
          if (listPath.empty()) listPath = output + ".curation.csv";
          break;
        }
        case Form::kListOnly:
          throw synil::InputError(
              input +
              ": synil_curate writes synil bags, robomimic, D4RL and LeRobot in their "
              "own form; for this input give --list FILE.csv only");
      }
    }
    synil::writeFileAtomically(listPath,
                               [&](std::ostream& out) { out << synil::selectionCsv(selection); });
    std::printf("kept %ld of %ld episodes by %s (%s)\n", selection.kept, n,
                selection.ranking.c_str(), selection.direction.c_str());
    if (!output.empty()) std::printf("wrote %s%s\n", output.c_str(), written.c_str());
    std::printf("list: %s\n", listPath.c_str());
    if (form == Form::kLerobot) {
      const synil::LerobotDeletion deletion =
          synil::lerobotDeletion(input, lerobotIndices, kept, {repoId, "", "", output});
      const std::string commandPath =
          std::filesystem::path(listPath).replace_extension(".lerobot.sh").string();
      synil::writeFileAtomically(commandPath, [&](std::ostream& out) { out << deletion.script; });
      std::printf("LeRobot command: %s\n%s", commandPath.c_str(), deletion.script.c_str());
    }
    return synil::kExitOk;
  });
}
