// synil_score: synergy scores (docs/method.md §2–4) of every window of a demonstration dataset.
//
// Exit codes: 0 ok; 2 bad input (the message names file, line/episode/step and column); 1 internal
// error. An episode with NaN/Inf is rejected and reported; the others are still scored and
// written, and the exit code is then 2.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "dataset_load_args.h"
#include "score_shards.h"
#include "synil/cli/command_line.h"
#include "synil/cli/run_tool.h"
#include "synil/core/batch_scoring.h"
#include "synil/core/errors.h"
#include "synil/core/normalizer.h"
#include "synil/core/synergy.h"
#include "synil/data/dataset_io.h"
#include "synil/io/csv_io.h"
#include "synil/io/stats_io.h"
#include "synil/io/tuned_params.h"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;

const char* kUsage =
    R"(usage: synil_score --input FILE.csv|DIR_OF_BAGS|FILE.bag|FILE.hdf5 --output scores.csv
                   [--horizon H] [--stride S] [--eta E | --params tuned.yaml]
                   [--stats-out stats.yaml | --stats-in stats.yaml]
                   [--format auto|csv|bags|bag|robomimic|d4rl|lerobot] [--obs-keys K1,K2,..]
                   [--filter-key KEY] [--topics topics.yaml] [--threads T] [--shard I/N]
       synil_score --merge PART.csv[,PART.csv..] --output scores.csv

Scores every window of H consecutive (state, action) steps of each episode by its motor
synergy (docs/method.md §4): xi = ln(zeta) + eta * ln(mean_std).

  --input PATH         a CSV with header 'episode,s_0..s_{k-1},a_0..a_{m-1}' (one row per
                       step, an episode's rows contiguous and in time order), a directory of
                       synil bags, a bag with state/action topics, a robomimic/D4RL HDF5, or
                       a LeRobot dataset directory (meta/info.json; docs/lerobot.md)
  --format F           force the input format (default: by content)
  --obs-keys K1,K2     robomimic: the obs/<key> datasets that form the state, in order;
                       lerobot: the state features (default observation.state)
  --filter-key KEY     robomimic: only the demos listed in mask/KEY
  --topics FILE        bag with real-robot topics: the pairing config (config/topics.yaml)
  --output FILE.csv    'episode,window_start,valid,synergy_level,mean_std,score'; the run's
                       parameters and statistics go to FILE.csv.meta.yaml beside it
  --horizon H          window length in steps (default 20, the paper's Robomimic value)
  --stride S           steps between window starts (default: H)
  --eta E              weight of ln(mean_std) (default 0.05)
  --params FILE        H, S and eta from a synil_tune output (instead of --horizon, --stride
                       and --eta; the data must have the dimensions it was tuned on)
  --stats-out FILE     save the normalisation statistics computed from this input
  --stats-in FILE      normalise with saved statistics instead (live and later data must be
                       normalised like the training data)
  --threads T          scoring threads (default: one per core); the scores do not depend on it
  --shard I/N          score only slice I (0 <= I < N) of the episodes sorted by name; the
                       statistics still come from the whole input. Writes a partial output
                       (and OUTPUT.shard.yaml) for --merge
  --merge P1,P2,..     join the partial outputs of shards 0..N-1 (repeatable) into --output:
                       the same bytes as the unsharded run
  --quiet              no per-episode table
  -h, --help           this text

Per-transition rewards of a reward model: synil_reward_annotate.

exit status: 0 ok, 2 bad input, 1 internal error
)";

struct Options {
  std::string input, output, statsOut, statsIn, paramsFile;
  synil::DatasetLoadOptions load;
  synil::SynergyParams params;
  bool strideGiven = false;
  bool synergyGiven = false;  // any of --horizon, --stride, --eta
  bool quiet = false;
  int threads = 0;
  synil::ShardSpec shard;
  std::vector<std::string> merge;
};

Options parseOptions(int argc, char** argv) {
  Options o;
  synil::CommandLine args(argc, argv, kUsage, {"--quiet"});
  while (args.next()) {
    if (args.is("--quiet"))
      o.quiet = true;
    else if (args.is("--input"))
      o.input = args.value();
    else if (args.is("--output"))
      o.output = args.value();
    else if (args.is("--stats-out"))
      o.statsOut = args.value();
    else if (args.is("--stats-in"))
      o.statsIn = args.value();
    else if (args.is("--reward-model"))  // moved, so that synil_score links no LibTorch
      throw synil::InputError(
          "--reward-model moved to its own tool: synil_reward_annotate --input " +
          (o.input.empty() ? std::string("DATA") : o.input) + " --reward-model " + args.value() +
          " --output REWARDS.csv");
    else if (synil::parseDatasetLoadOption(args, o.load))
      continue;
    else if (args.is("--params"))
      o.paramsFile = args.value();
    else if (args.is("--threads"))
      o.threads = args.integer(1);
    else if (args.is("--shard"))
      o.shard = synil::parseShardSpec(args.value());
    else if (args.is("--merge")) {
      for (const std::string& part : synil::commaList(args.value())) o.merge.push_back(part);
    } else if (args.is("--horizon")) {
      o.params.horizon = args.integer(std::numeric_limits<int>::min());
      o.synergyGiven = true;
    } else if (args.is("--stride")) {
      o.params.stride = args.integer(std::numeric_limits<int>::min());
      o.strideGiven = o.synergyGiven = true;
    } else if (args.is("--eta")) {
      o.synergyGiven = true;
      o.params.eta = args.number();
    } else
      args.unknown();
  }
  if (!o.merge.empty()) {
    synil::requireOption(o.output, "--output");
    if (!o.input.empty() || o.shard.sharded())
      throw synil::InputError("--merge excludes --input and --shard");
    return o;
  }
  synil::requireOption(o.input, "--input");
  synil::requireOption(o.output, "--output");
  if (!o.statsIn.empty() && !o.statsOut.empty())
    throw synil::InputError("--stats-in and --stats-out exclude each other");
  if (!o.paramsFile.empty()) {
    if (o.synergyGiven)
      throw synil::InputError("--params excludes --horizon, --stride and --eta (" + o.paramsFile +
                              " sets them)");
    o.params = synil::loadTunedParams(o.paramsFile).synergy;
  } else if (!o.strideGiven) {
    o.params.stride = o.params.horizon;
  }
  if (const std::string problem = synil::synergyParamsProblem(o.params); !problem.empty())
    throw synil::InputError("--" + problem);
  return o;
}

struct EpisodeSummary {
  std::string name;
  long steps = 0;
  long windows = 0;
  long invalid = 0;
  double mean = 0.0, min = 0.0, max = 0.0;
};

EpisodeSummary summarize(const std::string& name, long steps,
                         const std::vector<synil::WindowScore>& windows) {
  EpisodeSummary s{name,
                   steps,
                   static_cast<long>(windows.size()),
                   0,
                   0.0,
                   std::numeric_limits<double>::infinity(),
                   -std::numeric_limits<double>::infinity()};
  long valid = 0;
  for (const synil::WindowScore& w : windows) {
    if (!w.valid) {
      ++s.invalid;
      continue;
    }
    ++valid;
    s.mean += w.score;
    s.min = std::min(s.min, w.score);
    s.max = std::max(s.max, w.score);
  }
  if (valid > 0) s.mean /= valid;
  return s;
}

void printTable(const Options& o, const synil::Dataset& data,
                const synil::NormalizationStats& stats, const std::vector<EpisodeSummary>& rows) {
  std::printf("synil_score: %s: %zu episodes, %ld steps, state dim %d, action dim %d (N = %d)\n",
              o.input.c_str(), data.episodes.size(), data.totalSteps(), data.stateDim,
              data.actionDim, data.dims());
  std::printf("horizon %d, stride %d, eta %g, statistics %s\n", o.params.horizon, o.params.stride,
              o.params.eta, o.statsIn.empty() ? "from this input" : o.statsIn.c_str());
  std::string constant;
  for (int d : stats.constantDimensions)
    constant += (constant.empty() ? "" : ", ") + stats.names[d];
  std::printf("constant dimensions (centred, not scaled): %s\n\n",
              constant.empty() ? "none" : constant.c_str());
  std::printf("%-20s %8s %8s %8s %12s %12s %12s\n", "episode", "steps", "windows", "invalid",
              "mean_score", "min_score", "max_score");
  for (const EpisodeSummary& r : rows) {
    if (r.windows - r.invalid > 0)
      std::printf("%-20s %8ld %8ld %8ld %12.6f %12.6f %12.6f\n", r.name.c_str(), r.steps, r.windows,
                  r.invalid, r.mean, r.min, r.max);
    else
      std::printf("%-20s %8ld %8ld %8ld %12s %12s %12s\n", r.name.c_str(), r.steps, r.windows,
                  r.invalid, "-", "-", "-");
  }
}

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

int run(const Options& o) {
  const auto readStart = Clock::now();
  synil::Dataset data = synil::loadDataset(o.input, o.load);
  const double readSeconds = secondsSince(readStart);
  if (!o.paramsFile.empty())
    synil::checkTunedParamsMatch(synil::loadTunedParams(o.paramsFile), data.stateDim,
                                 data.actionDim, o.paramsFile, o.input);

  // docs/method.md §4: an episode with NaN/Inf is rejected by name; the rest of the run goes on.
  std::vector<std::string> rejected;
  synil::Dataset accepted = data;
  accepted.episodes.clear();
  for (synil::Episode& e : data.episodes) {
    const synil::NonFiniteValue bad = synil::findNonFinite(e);
    if (bad.found) {
      rejected.push_back(o.input + ":" + std::to_string(e.firstLine + bad.step) + ": episode '" +
                         e.name + "' rejected: " + std::to_string(bad.value) + " at step " +
                         std::to_string(bad.step) + ", column " +
                         data.dimensionName(bad.dimension));
    } else {
      accepted.episodes.push_back(std::move(e));
    }
  }
  for (const std::string& r : rejected) std::fprintf(stderr, "error: %s\n", r.c_str());
  if (accepted.episodes.empty()) throw synil::InputError(o.input + ": no episode left to score");

  synil::NormalizationStats stats;
  if (!o.statsIn.empty()) {
    stats = synil::loadStats(o.statsIn);
    synil::checkStatsMatch(stats, accepted, o.statsIn, o.input);
  } else {
    stats = synil::computeStats(accepted);
  }

  std::vector<std::string> names;
  for (const synil::Episode& e : accepted.episodes) names.push_back(e.name);
  const std::vector<size_t> slice = synil::shardEpisodeIndices(names, o.shard);

  const auto scoreStart = Clock::now();
  synil::BatchSynergyScorer scorer(accepted.dims(), o.params.horizon, o.params.eta, o.threads);
  std::vector<synil::RowMatrix> normalized;
  for (size_t i : slice) {
    normalized.push_back(synil::stateActionRows(accepted.episodes[i]));
    stats.normalizeRows(normalized.back());
  }
  std::vector<std::vector<synil::WindowScore>> windows =
      synil::scoreEpisodesWindows(scorer, normalized, o.params.stride);
  const double scoreSeconds = secondsSince(scoreStart);
  std::vector<synil::EpisodeWindowScores> scores;
  std::vector<EpisodeSummary> rows;
  std::vector<std::string> tooShort;
  for (size_t k = 0; k < slice.size(); ++k) {
    const synil::Episode& e = accepted.episodes[slice[k]];
    scores.push_back({e.name, std::move(windows[k])});
    rows.push_back(summarize(e.name, e.steps(), scores.back().windows));
    if (e.steps() < o.params.horizon)
      tooShort.push_back("'" + e.name + "' (" + std::to_string(e.steps()) + " steps)");
  }

  synil::writeWindowScoresCsv(o.output, scores);
  if (o.shard.sharded()) synil::saveShardInfo(o.output, o.shard, names);
  synil::ScoreMetadata meta{o.input, o.params, stats, static_cast<long>(accepted.episodes.size()),
                            static_cast<long>(rejected.size())};
  synil::saveScoreMetadata(o.output + ".meta.yaml", meta);
  if (!o.statsOut.empty()) synil::saveStats(o.statsOut, stats);

  if (!o.quiet) printTable(o, accepted, stats, rows);
  long windowCount = 0, invalid = 0;
  for (const EpisodeSummary& r : rows) windowCount += r.windows, invalid += r.invalid;
  std::printf("\n%ld windows (%ld invalid: no movement) written to %s\n", windowCount, invalid,
              o.output.c_str());
  if (o.shard.sharded())
    std::printf("shard %d of %d: %zu of %zu episodes (merge with --merge)\n", o.shard.index,
                o.shard.count, slice.size(), names.size());
  std::printf("time: reading %.3f s, scoring %.3f s (%d threads%s)\n", readSeconds, scoreSeconds,
              scorer.threads(), scorer.simd() ? ", SIMD lanes" : "");
  if (!tooShort.empty()) {
    std::string list;
    for (const std::string& s : tooShort) list += (list.empty() ? "" : ", ") + s;
    std::printf("episodes shorter than the horizon %d (no window): %s\n", o.params.horizon,
                list.c_str());
  }
  if (!rejected.empty()) {
    std::fprintf(stderr, "error: %zu episode(s) rejected for non-finite values (listed above)\n",
                 rejected.size());
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  return synil::runTool([&]() -> int {
    const Options o = parseOptions(argc, argv);
    if (!o.merge.empty()) {
      synil::mergeShards(o.merge, o.output);
      std::printf("%zu shards merged into %s\n", o.merge.size(), o.output.c_str());
      return kExitOk;
    }
    return run(o);
  });
}
