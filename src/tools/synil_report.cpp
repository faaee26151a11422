// synil_report: how well the SSRR reward tracks the ground truth on the built-in arm task, and the
// synergy score per operator tier (evaluation only: tiers and progress never train anything).
// Ground truth is the task's dense progress, recomputed by replaying each episode from its seed.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "synil/arm_dataset.h"
#include "synil/command_line.h"
#include "synil/correlation.h"
#include "synil/dataset_io.h"
#include "synil/errors.h"
#include "synil/package_paths.h"
#include "synil/reward_model.h"
#include "synil/synergy.h"

namespace {

const char* kUsage = R"(usage: synil_report --input DATA --reward-model reward.pt --out-dir DIR
                    [--long-window 200] [--model FILE.xml]

For every window of the reward model's horizon H (stride S) and of --long-window steps (stride
half of it), sums the predicted per-step reward and the true dense progress reward (replayed
from each episode's seed), and reports their Pearson and Spearman correlation; also the mean
synergy score per tier. Writes DIR/windows.csv and DIR/correlation.md.
)";

struct WindowRow {
  std::string episode, tier;
  long start = 0;
  int length = 0;
  double predicted = 0.0, truth = 0.0, score = std::nan("");
};

}  // namespace

int main(int argc, char** argv) {
  std::string input, rewardPath, outDir;
  std::string model = synil::defaultArmModelPath();
  int longWindow = 200;
  try {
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
    synil::ArmTask task(model);
    synil::SynergyScorer scorer(data.dims(), params.horizon, params.eta);

    std::vector<WindowRow> rows;
    std::map<std::string, std::vector<double>> tierScores;
    for (const synil::Episode& e : data.episodes) {
      const Eigen::VectorXd truth = synil::replayDenseProgress(task, e);
      const Eigen::VectorXd predicted = reward.predictEpisode(e);
      synil::RowMatrix normalized = synil::stateActionRows(e);
      reward.stats().normalizeRows(normalized);
      for (int pass = 0; pass < 2; ++pass) {
        const int h = pass == 0 ? params.horizon : longWindow;
        const int s = pass == 0 ? params.stride : std::max(1, longWindow / 2);
        for (long start : synil::windowStarts(e.steps(), h, s)) {
          WindowRow r{e.name,
                      e.info.tier,
                      start,
                      h,
                      predicted.segment(start, h).sum(),
                      truth.segment(start, h).sum()};
          if (pass == 0) {
            const synil::WindowScore w = scorer.scoreWindow(normalized.middleRows(start, h));
            if (w.valid) {
              r.score = w.score;
              tierScores[e.info.tier.empty() ? "unknown" : e.info.tier].push_back(w.score);
            }
          }
          rows.push_back(r);
        }
      }
    }
    std::ofstream csv(outDir + "/windows.csv");
    if (!csv)
      throw std::runtime_error(outDir + "/windows.csv: cannot write (does the directory exist?)");
    csv.precision(17);
    csv << "episode,tier,window_start,length,predicted_sum,true_sum,synergy_score\n";
    for (const WindowRow& r : rows)
      csv << r.episode << "," << r.tier << "," << r.start << "," << r.length << "," << r.predicted
          << "," << r.truth << "," << (std::isnan(r.score) ? "" : std::to_string(r.score)) << "\n";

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
  } catch (const synil::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "internal error: %s\n", e.what());
    return 1;
  }
}
