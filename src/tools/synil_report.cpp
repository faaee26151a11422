// synil_report: how well the SSRR reward tracks the ground truth on the built-in arm task, and the
// synergy score per operator tier (evaluation only: tiers and progress never train anything).
// Ground truth is the task's dense progress, recomputed by replaying each episode from its seed.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>

#include "synil/cli/command_line.h"
#include "synil/cli/run_tool.h"
#include "synil/core/correlation.h"
#include "synil/core/errors.h"
#include "synil/core/package_paths.h"
#include "synil/core/synergy.h"
#include "synil/data/dataset_io.h"
#include "synil/eval/dataset_stats.h"
#include "synil/learning/reward_model.h"
#include "synil/sim/arm_dataset.h"

namespace {

const char* kUsage = R"(usage: synil_report --input DATA --reward-model reward.pt --out-dir DIR
                    [--long-window 200] [--model FILE.xml]

For every window of the reward model's horizon H (stride S) and of --long-window steps (stride
half of it), sums the predicted per-step reward and the true dense progress reward (replayed
from each episode's seed), and reports their Pearson and Spearman correlation; the same for the
progress made within the window (dense progress at its end minus at its start); per episode,
the correlation of the episode-summed reward with time to success and with idle fraction; and
the mean synergy score per tier. Writes DIR/windows.csv, DIR/episodes.csv and
DIR/correlation.md (DIR is created if missing).
)";

struct WindowRow {
  std::string episode, tier;
  long start = 0;
  int length = 0;
  double predicted = 0.0, truth = 0.0, score = std::nan("");
  bool synergyPass = false;       // a window of the model's H and S (not the long windows)
  synil::WindowScoreParts parts;  // of those only
  double progressMade = 0.0;  // dense progress after the window's last step minus before its first
};

struct EpisodeRow {
  std::string episode, tier;
  double predicted = 0.0;   // episode-summed predicted reward
  long stepsToSuccess = 0;  // the episode's length when it succeeded, else -1
  double idleFraction = 0.0;
};

std::string correlationLine(const char* what, const std::vector<double>& x,
                            const std::vector<double>& y) {
  char line[256];
  std::snprintf(line, sizeof line, "| %s | %zu | %.3f | %.3f |\n", what, x.size(),
                synil::pearson(x, y), synil::spearman(x, y));
  return line;
}

}  // namespace

int main(int argc, char** argv) {
  return synil::runTool([&]() -> int {
    std::string input, rewardPath, outDir;
    std::string model;
    int longWindow = 200;
    synil::CommandLine args(argc, argv, kUsage);
    while (args.next()) {
      if (args.is("--input"))
        input = args.value();
      else if (args.is("--reward-model"))
        rewardPath = args.value();
      else if (args.is("--out-dir"))
        outDir = args.value();
      else if (args.is("--long-window"))
        longWindow = args.integer(2);
      else if (args.is("--model"))
        model = args.value();
      else
        args.unknown();
    }
    if (input.empty() || rewardPath.empty() || outDir.empty())
      throw synil::InputError("--input, --reward-model and --out-dir are required (see --help)");
    if (longWindow < 2) throw synil::InputError("--long-window must be >= 2");
    const synil::Dataset data = synil::loadDataset(input);
    const synil::RewardModel reward = synil::RewardModel::load(rewardPath);
    reward.checkCompatible(data, input);
    const synil::SynergyParams params = reward.info().synergy;
    const std::string taskName =
        synil::taskOfDatasetTask(data.episodes.empty() ? "" : data.episodes.front().info.task);
    const auto taskPtr =
        synil::makeTask(taskName, model.empty() ? synil::defaultTaskModelPath(taskName) : model);
    synil::ArmTask& task = *taskPtr;
    synil::SynergyScorer scorer(data.dims(), params.horizon, params.eta);

    std::vector<WindowRow> rows;
    std::vector<EpisodeRow> episodeRows;
    std::map<std::string, std::vector<double>> tierScores;
    for (const synil::Episode& e : data.episodes) {
      const Eigen::VectorXd truth = synil::replayDenseProgress(task, e);
      const Eigen::VectorXd predicted = reward.predictEpisode(e);
      const double initial = [&] {
        task.reset(e.info.seed);
        return task.denseProgress();
      }();
      episodeRows.push_back({e.name, e.info.tier, predicted.sum(), e.info.success ? e.steps() : -1,
                             synil::episodeMotionStats(e, synil::kControlHz).idleFraction});
      synil::RowMatrix normalized = synil::stateActionRows(e);
      reward.stats().normalizeRows(normalized);
      for (int pass = 0; pass < 2; ++pass) {
        const int h = pass == 0 ? params.horizon : longWindow;
        const int s = pass == 0 ? params.stride : std::max(1, longWindow / 2);
        for (long start : synil::windowStarts(e.steps(), h, s)) {
          WindowRow r;
          r.episode = e.name;
          r.tier = e.info.tier;
          r.start = start;
          r.length = h;
          r.predicted = predicted.segment(start, h).sum();
          r.truth = truth.segment(start, h).sum();
          r.progressMade = truth[start + h - 1] - (start > 0 ? truth[start - 1] : initial);
          if (pass == 0) {
            r.synergyPass = true;
            r.parts = synil::scoreParts(scorer, normalized.middleRows(start, h));
            if (r.parts.valid) {
              r.score = r.parts.xi;
              tierScores[e.info.tier.empty() ? "unknown" : e.info.tier].push_back(r.score);
            }
          }
          rows.push_back(r);
        }
      }
    }
    std::filesystem::create_directories(outDir);
    std::ofstream csv(outDir + "/windows.csv");
    if (!csv)
      throw std::runtime_error(outDir + "/windows.csv: cannot write (does the directory exist?)");
    csv.precision(17);
    csv << "episode,tier,window_start,length,predicted_sum,true_sum,synergy_score,"
           "progress_made\n";
    for (const WindowRow& r : rows)
      csv << r.episode << "," << r.tier << "," << r.start << "," << r.length << "," << r.predicted
          << "," << r.truth << "," << (std::isnan(r.score) ? "" : std::to_string(r.score)) << ","
          << r.progressMade << "\n";
    std::ofstream episodesCsv(outDir + "/episodes.csv");
    episodesCsv.precision(17);
    episodesCsv << "episode,tier,predicted_sum,steps_to_success,idle_fraction\n";
    for (const EpisodeRow& r : episodeRows)
      episodesCsv << r.episode << "," << r.tier << "," << r.predicted << "," << r.stepsToSuccess
                  << "," << r.idleFraction << "\n";

    std::ostringstream md;
    md << "| windows | count | Pearson | Spearman |\n|---|---|---|---|\n";
    for (int h : {params.horizon, longWindow}) {
      std::vector<double> p, t;
      for (const WindowRow& r : rows)
        if (r.length == h) p.push_back(r.predicted), t.push_back(r.truth);
      char line[128];
      std::snprintf(line, sizeof(line), "| %d-step | %zu | %.3f | %.3f |\n", h, p.size(),
                    synil::pearson(p, t), synil::spearman(p, t));
      md << line;
      if (h == longWindow && h == params.horizon) break;
    }
    // Progress made within the window: the per-window counterpart of the paper's true
    // cumulative reward (the task's return over the window), where the summed progress level
    // above mostly measures where in the task the window lies.
    md << "\nThe paper's \"true cumulative reward over 200 steps\" is the D4RL locomotion return "
          "over the window, whose per-step reward is essentially forward progress: its analogue "
          "here is the progress made within the window (below). The summed progress level above "
          "is a shaped, robosuite-style reward that mostly says how far into the task a window "
          "lies.\n\n| window-summed reward vs | count | Pearson | Spearman |\n|---|---|---|---|\n";
    for (int h : {params.horizon, longWindow}) {
      std::vector<double> p, d;
      for (const WindowRow& r : rows)
        if (r.length == h) p.push_back(r.predicted), d.push_back(r.progressMade);
      md << correlationLine(("progress made in " + std::to_string(h) + "-step windows").c_str(), p,
                            d);
      if (h == longWindow && h == params.horizon) break;
    }
    // The raw score beside the model: whether the signal is missing in the data or lost in
    // the regression (docs/method.md §5).
    {
      std::vector<double> ssrr, level, made, parts[5];
      for (const WindowRow& r : rows) {
        if (!r.synergyPass) continue;
        ssrr.push_back(r.predicted);
        level.push_back(r.truth);
        made.push_back(r.progressMade);
        const double v[5] = {r.parts.xi, r.parts.lnZeta, r.parts.lnMeanStd,
                             r.parts.lnMeanStdPerStep, r.parts.xiPerStep};
        for (int k = 0; k < 5; ++k) parts[k].push_back(v[k]);
      }
      const char* names[5] = {"xi (the raw score, no model)", "ln zeta", "ln sigma (per variable)",
                              "ln sigma (per step, the paper's literal reading)",
                              "xi with sigma per step"};
      md << "\n"
         << params.horizon
         << "-step windows, the SSRR window sum beside the raw score's parts (Pearson; invalid "
            "windows left out):\n\n| per window | windows | vs progress made | vs summed "
            "progress |\n|---|---|---|---|\n";
      char line[256];
      std::snprintf(line, sizeof line, "| SSRR window sum | %zu | %.3f | %.3f |\n", ssrr.size(),
                    synil::pearson(ssrr, made), synil::pearson(ssrr, level));
      md << line;
      for (int k = 0; k < 5; ++k) {
        size_t pairs = 0;
        const double vsMade = synil::pearsonFinite(parts[k], made, &pairs);
        std::snprintf(line, sizeof line, "| %s | %zu | %.3f | %.3f |\n", names[k], pairs, vsMade,
                      synil::pearsonFinite(parts[k], level));
        md << line;
      }
      const synil::SsrrFit& fit = reward.info().fit;
      md << "\nSSRR fit of the window sums to xi (in xi's units; " << fit.epochsRun << " epochs, "
         << fit.steps << " steps, " << fit.stop << ", kept epoch " << fit.bestEpoch << ", "
         << fit.validationEpisodes << " validation and " << fit.testEpisodes
         << " test episodes; the test R² is the fit, read only with at least "
         << synil::kMinTestWindows
         << " test windows):\n\n| windows | count | Pearson "
            "| Spearman | R² | xi mean | xi std | sum mean | sum std |\n"
            "|---|---|---|---|---|---|---|---|---|\n";
      for (const auto& [what, f] :
           {std::pair<const char*, const synil::SsrrFitStats*>{"train", &fit.train},
            {"validation", &fit.validation},
            {"test", &fit.test}}) {
        if (f->windows == 0) continue;  // an empty split (the header counts its episodes)
        std::snprintf(line, sizeof line,
                      "| %s | %ld | %.3f | %.3f | %.3f | %.4g | %.3g | %.4g | %.3g |\n", what,
                      f->windows, f->pearson, f->spearman, f->r2, f->targetMean, f->targetStd,
                      f->predictedMean, f->predictedStd);
        md << line;
      }
    }
    {
      std::vector<double> p, t, pAll, idle;
      for (const EpisodeRow& r : episodeRows) {
        pAll.push_back(r.predicted);
        idle.push_back(r.idleFraction);
        if (r.stepsToSuccess >= 0) p.push_back(r.predicted), t.push_back(r.stepsToSuccess);
      }
      md << "\n| episode-summed reward vs | episodes | Pearson | Spearman |\n|---|---|---|---|\n"
         << correlationLine("time to success [steps] (successful episodes)", p, t)
         << correlationLine("idle fraction", pAll, idle);
    }
    md << "\n| tier | windows | mean synergy score | std |\n|---|---|---|---|\n";
    for (const auto& [tier, scores] : tierScores) {
      double mean = 0, sq = 0;
      for (double v : scores) mean += v;
      mean /= scores.size();
      for (double v : scores) sq += (v - mean) * (v - mean);
      char line[128];
      std::snprintf(line, sizeof(line), "| %s | %zu | %.4f | %.4f |\n", tier.c_str(), scores.size(),
                    mean, std::sqrt(sq / scores.size()));
      md << line;
    }
    std::ofstream(outDir + "/correlation.md") << md.str();
    std::fputs(md.str().c_str(), stdout);
    return 0;
  });
}
