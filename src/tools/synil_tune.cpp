// synil_tune: chooses the synergy parameters (η, H, S) from the demonstrations alone
// (docs/tuning.md); --oracle also reports what a true per-step signal would have chosen.
//
// Exit codes: 0 ok; 2 bad input (the message names the file, field or episode); 1 internal error.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "dataset_load_args.h"
#include "synil/cli/command_line.h"
#include "synil/cli/run_tool.h"
#include "synil/core/atomic_file.h"
#include "synil/core/errors.h"
#include "synil/core/normalizer.h"
#include "synil/core/package_paths.h"
#include "synil/data/dataset_io.h"
#include "synil/eval/synergy_tuning.h"
#include "synil/io/stats_io.h"
#include "synil/io/tuned_params.h"
#include "synil/sim/arm_dataset.h"

namespace {

const char* kUsage =
    R"(usage: synil_tune --input DATA --out tuned.yaml [--csv criterion.csv]
                  [--horizons 10,20,50,100,200] [--etas 0,0.01,0.02,0.05,0.1,0.2,0.5,1]
                  [--degradations idle_bout,slow_segment,action_noise | all]
                  [--stride S] [--seed 0] [--stats-in stats.yaml] [--oracle [--model FILE.xml]]
                  [--format auto|csv|bags|bag|robomimic|d4rl|lerobot] [--obs-keys K1,..]
                  [--filter-key KEY] [--topics topics.yaml] [--quiet]

Chooses the synergy parameters eta, horizon H and stride S = H/2 from the states and actions
alone (no reward, success, tier or operator label is read): every demonstration gets degraded
copies (an inserted pause, a slowed stretch, noisy actions; deterministic per --seed), every candidate (eta, H) scores the demonstrations and the
copies, and the criterion is the fraction of (demonstration, copy) pairs in which the
demonstration's mean window score is the higher (a paired AUC; windows without movement count
as the candidate's lowest score). The best candidate goes to --out (read by synil_score
--params, the scoring node's ~params and the pipeline); every candidate's criterion to --csv
(plot: scripts/plot_tuning.py CSV PNG). docs/tuning.md explains the criterion.

  --input DATA        demonstrations, any format synil_score reads
  --out FILE.yaml     the chosen parameters and what they were chosen on
  --csv FILE.csv      every candidate (default: --out with .csv for .yaml)
  --horizons LIST     candidate window lengths H
  --stride S          one stride for every candidate (default: H/2 of each)
  --etas LIST         candidate weights of ln(mean_std)
  --degradations L    which degradations make the copies: a list of idle_bout, slow_segment,
                      action_noise, correction, shuffle, or all (default: the first three;
                      docs/tuning.md says why)
  --seed S            seed of the degradations (default 0)
  --stats-in FILE     normalise with saved statistics (default: from the input)
  --oracle            evaluation only: also correlate every candidate's window scores with
                      the true signal's change over the window (the dataset's per-step rewards
                      if every episode has them, else the arm task's dense progress replayed
                      from each episode's seed) and report the candidate it would choose, the
                      label-free choice and the paper's fixed H = 20, S = 20, eta = 0.05
  --model FILE.xml    the arm task's MuJoCo model for --oracle replays (default: the built-in
                      model of the data's task)
  --quiet             no per-candidate table
  -h, --help          this text

exit status: 0 ok, 2 bad input, 1 internal error
)";

struct Options {
  std::string input, out, csv, statsIn, model;
  synil::DatasetLoadOptions load;
  std::vector<int> horizons{10, 20, 50, 100, 200};
  std::vector<double> etas{0.0, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0};
  std::vector<synil::Degradation> kinds = synil::defaultTuningDegradations();
  uint64_t seed = 0;
  int stride = 0;  // 0: H/2
  bool oracle = false, quiet = false;
};

Options parseOptions(int argc, char** argv) {
  Options o;
  synil::CommandLine args(argc, argv, kUsage, {"--oracle", "--quiet"});
  while (args.next()) {
    if (args.is("--input"))
      o.input = args.value();
    else if (args.is("--out"))
      o.out = args.value();
    else if (args.is("--csv"))
      o.csv = args.value();
    else if (args.is("--stats-in"))
      o.statsIn = args.value();
    else if (args.is("--model"))
      o.model = args.value();
    else if (args.is("--stride"))
      o.stride = args.integer(1);
    else if (args.is("--seed"))
      o.seed = args.unsignedInteger();
    else if (args.is("--oracle"))
      o.oracle = true;
    else if (args.is("--quiet"))
      o.quiet = true;
    else if (synil::parseDatasetLoadOption(args, o.load))
      continue;
    else if (args.is("--horizons")) {
      o.horizons.clear();
      for (const std::string& h : synil::commaList(args.value())) {
        char* end = nullptr;
        const long v = std::strtol(h.c_str(), &end, 10);
        if (end == h.c_str() || *end != '\0' || v < 2 || v > 1000000)
          throw synil::InputError("--horizons: '" + h + "' is not an integer >= 2");
        o.horizons.push_back(static_cast<int>(v));
      }
    } else if (args.is("--etas")) {
      o.etas.clear();
      for (const std::string& e : synil::commaList(args.value())) {
        char* end = nullptr;
        const double v = std::strtod(e.c_str(), &end);
        if (end == e.c_str() || *end != '\0' || !(v >= 0.0) || !std::isfinite(v))
          throw synil::InputError("--etas: '" + e + "' is not a finite number >= 0");
        o.etas.push_back(v);
      }
    } else if (args.is("--degradations")) {
      o.kinds = synil::allDegradations();
      if (args.value() != "all") {
        o.kinds.clear();
        for (const std::string& k : synil::commaList(args.value()))
          o.kinds.push_back(synil::parseDegradation(k));
      }
    } else
      args.unknown();
  }
  synil::requireOption(o.input, "--input");
  synil::requireOption(o.out, "--out");
  if (o.horizons.empty()) throw synil::InputError("--horizons: no horizon given");
  if (o.etas.empty()) throw synil::InputError("--etas: no eta given");
  if (o.kinds.empty()) throw synil::InputError("--degradations: none given");
  if (o.csv.empty()) {
    const size_t dot = o.out.rfind(".yaml");
    o.csv = (dot != std::string::npos && dot + 5 == o.out.size() ? o.out.substr(0, dot) : o.out) +
            ".csv";
  }
  return o;
}

std::string describe(const synil::SynergyParams& p) {
  char text[96];
  std::snprintf(text, sizeof text, "eta %g, H %d, S %d", p.eta, p.horizon, p.stride);
  return text;
}

synil::TrueSignal trueSignal(const Options& o, const synil::Dataset& data) {
  bool allRewards = true;
  for (const synil::Episode& e : data.episodes)
    allRewards = allRewards && e.rewards.size() == e.steps();
  if (allRewards) return synil::cumulativeRewardSignal(data);
  const std::string taskName =
      synil::taskOfDatasetTask(data.episodes.empty() ? "" : data.episodes.front().info.task);
  const auto taskPtr =
      synil::makeTask(taskName, o.model.empty() ? synil::defaultTaskModelPath(taskName) : o.model);
  synil::ArmTask& task = *taskPtr;
  synil::TrueSignal truth;
  truth.name = "arm task progress made in the window";
  for (const synil::Episode& e : data.episodes) {
    truth.afterStep.push_back(synil::replayDenseProgress(task, e));
    task.reset(e.info.seed);
    truth.before.push_back(task.denseProgress());
  }
  return truth;
}

void writeCsv(const Options& o, const std::vector<synil::CandidateCriterion>& criteria,
              const std::vector<synil::CandidateOracle>& oracle, size_t gridSize) {
  synil::writeFileAtomically(o.csv, [&](std::ostream& csv) {
    csv.precision(17);
    csv << "horizon,stride,eta,in_grid,pairs,auc";
    for (synil::Degradation k : o.kinds) csv << ",auc_" << synil::degradationName(k);
    csv << ",invalid_fraction";
    if (!oracle.empty()) csv << ",oracle_windows,oracle_spearman,oracle_pearson,tier_spearman";
    csv << "\n";
    for (size_t i = 0; i < criteria.size(); ++i) {
      const synil::CandidateCriterion& c = criteria[i];
      csv << c.params.horizon << "," << c.params.stride << "," << c.params.eta << ","
          << (i < gridSize ? 1 : 0) << "," << c.pairs << "," << c.auc;
      for (double a : c.aucByKind) csv << "," << a;
      csv << "," << c.invalidFraction;
      if (!oracle.empty())
        csv << "," << oracle[i].windows << "," << oracle[i].spearman << "," << oracle[i].pearson
            << "," << oracle[i].tierSpearman;
      csv << "\n";
    }
  });
}

int run(const Options& o) {
  const synil::Dataset data = synil::loadDataset(o.input, o.load);
  if (data.episodes.empty()) throw synil::InputError(o.input + ": no episode");
  for (const synil::Episode& e : data.episodes) {
    const synil::NonFiniteValue bad = synil::findNonFinite(e);
    if (bad.found)
      throw synil::InputError(o.input + ": episode '" + e.name + "': non-finite value at step " +
                              std::to_string(bad.step) + ", column " +
                              data.dimensionName(bad.dimension));
  }
  synil::NormalizationStats stats;
  if (!o.statsIn.empty()) {
    stats = synil::loadStats(o.statsIn);
    synil::checkStatsMatch(stats, data, o.statsIn, o.input);
  } else {
    stats = synil::computeStats(data);
  }

  std::vector<synil::SynergyParams> candidates = synil::candidateGrid(o.horizons, o.etas, o.stride);
  const size_t gridSize = candidates.size();
  const synil::SynergyParams paper{synil::kPaperHorizon, synil::kPaperHorizon, synil::kPaperEta};
  if (o.oracle) candidates.push_back(paper);  // the baseline row, never chosen

  const std::vector<synil::DegradedPair> pairs = synil::degradeDataset(data, o.kinds, o.seed);
  std::vector<synil::CandidateCriterion> criteria =
      synil::evaluateCriterion(data, stats, pairs, o.kinds, candidates);
  const size_t chosen = synil::bestCandidate(
      std::vector<synil::CandidateCriterion>(criteria.begin(), criteria.begin() + gridSize));

  std::vector<synil::CandidateOracle> oracle;
  std::string truthName;
  if (o.oracle) {
    const synil::TrueSignal truth = trueSignal(o, data);
    truthName = truth.name;
    oracle = synil::evaluateOracle(data, stats, truth, candidates);
  }
  writeCsv(o, criteria, oracle, gridSize);

  synil::TunedParams tuned;
  tuned.synergy = criteria[chosen].params;
  tuned.stateDim = data.stateDim;
  tuned.actionDim = data.actionDim;
  tuned.input = o.input;
  tuned.criterion = "paired_auc";
  tuned.criterionValue = criteria[chosen].auc;
  tuned.candidates = static_cast<long>(gridSize);
  tuned.episodes = static_cast<long>(data.episodes.size());
  tuned.seed = o.seed;
  for (synil::Degradation k : o.kinds) tuned.degradations.push_back(synil::degradationName(k));
  synil::saveTunedParams(o.out, tuned);

  if (!o.quiet) {
    std::printf("%6s %6s %8s %8s %8s %9s", "H", "S", "eta", "pairs", "auc", "invalid");
    if (o.oracle) std::printf(" %9s %9s", "spearman", "tier_rho");
    std::printf("\n");
    for (size_t i = 0; i < criteria.size(); ++i) {
      const synil::CandidateCriterion& c = criteria[i];
      std::printf("%6d %6d %8g %8ld %8.4f %9.4f", c.params.horizon, c.params.stride, c.params.eta,
                  c.pairs, c.auc, c.invalidFraction);
      if (o.oracle) std::printf(" %9.4f %9.4f", oracle[i].spearman, oracle[i].tierSpearman);
      std::printf("%s\n", i == chosen     ? "  <- chosen"
                          : i >= gridSize ? "  (paper, not a candidate)"
                                          : "");
    }
  }
  std::printf(
      "synil_tune: %zu episodes, %zu degraded copies, %zu candidates: chosen %s "
      "(criterion %.4f) -> %s; every candidate in %s\n",
      data.episodes.size(), pairs.size(), gridSize, describe(tuned.synergy).c_str(),
      tuned.criterionValue, o.out.c_str(), o.csv.c_str());
  if (o.oracle) {
    const size_t best = synil::oracleCandidate(
        std::vector<synil::CandidateOracle>(oracle.begin(), oracle.begin() + gridSize));
    const synil::CandidateOracle &mine = oracle[chosen], &top = oracle[best],
                                 &fixed = oracle.back();
    std::printf("\noracle: correlation of the window scores with the %s\n\n", truthName.c_str());
    std::printf("| choice | eta | H | S | Spearman | Pearson | tier Spearman | criterion |\n");
    std::printf("|---|---|---|---|---|---|---|---|\n");
    auto row = [&](const char* name, const synil::CandidateOracle& r, double auc) {
      std::printf("| %s | %g | %d | %d | %.3f | %.3f | %.3f | %.4f |\n", name, r.params.eta,
                  r.params.horizon, r.params.stride, r.spearman, r.pearson, r.tierSpearman, auc);
    };
    row("label-free (synil_tune)", mine, criteria[chosen].auc);
    row("oracle (true signal)", top, criteria[best].auc);
    row("paper fixed", fixed, criteria.back().auc);
    std::printf("\nlabel-free / oracle Spearman: %.1f %%\n", 100.0 * mine.spearman / top.spearman);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return synil::runTool([&]() -> int { return run(parseOptions(argc, argv)); });
}
