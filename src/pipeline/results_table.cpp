#include "synil/pipeline/results_table.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "curation_stages.h"
#include "synil/learning/iql.h"
#include "synil/learning/policy.h"
#include "synil/pipeline/pipeline_plan.h"
#include "synil/pipeline/task_scheduler.h"
#include "synil/sim/arm_task.h"
#include "table_text.h"

namespace synil {
namespace {

constexpr double kControlPeriodSeconds = 0.05;  // 20 Hz, as Robomimic

struct Evaluation {
  double success = 0.0, meanLength = 0.0, wallSeconds = 0.0;
};

Evaluation readEvaluation(const std::string& path) {
  try {
    const YAML::Node json = YAML::LoadFile(path);  // JSON is YAML
    Evaluation e;
    e.success = json["success_mean"].as<double>();
    e.meanLength = json["mean_length"].as<double>();
    e.wallSeconds = json["wall_seconds"].as<double>();
    if (!(e.success >= 0.0 && e.success <= 1.0))
      throw std::runtime_error("success_mean outside [0, 1]");
    return e;
  } catch (const std::exception& error) {
    throw std::runtime_error(path + ": not a synil_evaluate result: " + error.what());
  }
}

// Seconds the learning-curve rollouts took inside a training run (not training time).
double curveSeconds(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read the learning curve");
  std::string line;
  std::getline(in, line);  // header
  double seconds = 0.0;
  while (std::getline(in, line)) {
    const size_t comma = line.rfind(',');
    if (comma != std::string::npos) seconds += std::atof(line.c_str() + comma + 1);
  }
  return seconds;
}

std::string orDash(const std::string& text) { return text.empty() ? "—" : text; }

// The final advantage-weight diagnostics of one method over its seeds (from the policy files).
std::string weightRow(const PipelineMethod& m, const PipelineProfile& profile,
                      const PipelineLayout& layout) {
  std::vector<double> ess, near, clipped, advMean, advStd, scale;
  std::string normalisation;
  for (uint64_t seed : profile.seeds) {
    const Policy policy = Policy::load(layout.policy(m.id, seed));
    const PolicyInfo& info = policy.info();
    if (!info.hasDiagnostics) return "";
    ess.push_back(info.diagnostics.effectiveSampleSize);
    near.push_back(info.diagnostics.shareNearOne);
    clipped.push_back(info.diagnostics.shareClipped);
    advMean.push_back(info.diagnostics.advantageMean);
    advStd.push_back(info.diagnostics.advantageStd);
    scale.push_back(info.rewardScaling.scale);
    normalisation = rewardNormalizationName(info.rewardScaling.method);
    if (info.rewardScaling.degenerate) normalisation += " (degenerate: scale 1)";
  }
  const MeanStd e = meanStd(ess), n = meanStd(near), c = meanStd(clipped), a = meanStd(advMean),
                sd = meanStd(advStd), f = meanStd(scale);
  return "| " + m.label + " | " + normalisation + format(", × %.4g (± %.2g)", f.mean, f.std) +
         " | " + format("%.3f ± %.3f", e.mean, e.std) + " | " +
         format("%.2f ± %.2f", n.mean, n.std) + " | " + format("%.3f ± %.3f", c.mean, c.std) +
         " | " + format("%.3g ± %.2g", a.mean, a.std) + " | " +
         format("%.3g ± %.2g", sd.mean, sd.std) + " |\n";
}

std::string fileText(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

void writeResultsTable(const PipelineProfile& profile, const PipelineLayout& layout,
                       const std::vector<std::string>& stageIds) {
  std::ostringstream md;
  std::string seeds;
  for (uint64_t s : profile.seeds) seeds += (seeds.empty() ? "" : ", ") + std::to_string(s);
  md << "# SynIL pipeline results\n\n"
     << "- profile: `" << profile.path << "`; " << 6 * profile.demosPerOperator
     << " kept demonstrations (6 operators x " << profile.demosPerOperator << ", collected "
     << (profile.collect == CollectMode::kRecorder ? "through the recorder node" : "in-process")
     << "); " << profile.learning.policy.steps << " training steps per policy\n"
     << (profile.task == "can" ? ""
                               : "- task: " + profile.task + " (config/mujoco/arm_" + profile.task +
                                     ".xml), Robomimic Square-MH's stand-in\n")
     << "- seeds " << seeds << "; " << profile.evalEpisodes << " rollouts per seed, horizon "
     << kHorizon << " steps, the same evaluation scenes for every method\n"
     << "- " << utcNow() << "; " << machineDescription() << "\n\n";

  const bool square = profile.task == "square";
  md << "## Success rate (%, mean ± population std (ddof 0) over seeds)\n\n"
     << "| method | success % | per seed | paper, Robomimic " << (square ? "Square-MH" : "Can-MH")
     << " |\n|---|---|---|---|\n";
  std::ostringstream times;
  times << "## Time\n\n"
        << "Execution time: mean rollout length x " << kControlPeriodSeconds
        << " s (failed rollouts count the full horizon), the quantity of the paper's time "
           "table. Training wall time excludes the learning-curve rollouts; runs shared the 2 "
           "cores with one other stage.\n\n"
        << "| method | execution time s | paper " << (square ? "Square-MH" : "Can-MH")
        << " s | training wall s | evaluation wall s |\n"
        << "|---|---|---|---|---|\n";
  for (const PipelineMethod& m : selectedMethods(profile)) {
    std::vector<double> success, execution, train, eval;
    std::string perSeed;
    for (uint64_t seed : profile.seeds) {
      const Evaluation e = readEvaluation(layout.evaluation(m.id, seed));
      success.push_back(100.0 * e.success);
      execution.push_back(e.meanLength * kControlPeriodSeconds);
      eval.push_back(e.wallSeconds);
      train.push_back(stampSeconds(layout.stampDir(), trainTaskId(m.id, seed)) -
                      curveSeconds(layout.curve(m.id, seed)));
      char one[16];
      std::snprintf(one, sizeof one, "%.0f", 100.0 * e.success);
      perSeed += (perSeed.empty() ? "" : ", ") + std::string(one);
    }
    const MeanStd s = meanStd(success), x = meanStd(execution), t = meanStd(train),
                  v = meanStd(eval);
    // Rows are named by task off the default (can) task, so tables of two tasks do not mix.
    const std::string label = square ? m.label + ", Square" : m.label;
    md << "| " << label << " | " << format("%.1f ± %.1f", s.mean, s.std) << " | " << perSeed
       << " | " << orDash(square ? m.paperSquareMh : m.paperCanMh) << " |\n";
    times << "| " << label << " | " << format("%.2f ± %.2f", x.mean, x.std) << " | "
          << orDash(square ? "" : m.paperExecutionSeconds) << " | "
          << format("%.0f ± %.0f", t.mean, t.std) << " | " << format("%.1f ± %.1f", v.mean, v.std)
          << " |\n";
  }
  md << "\n" << controlsSection(selectedMethods(profile)) << times.str() << "\n";
  md << curationTableSection(profile, layout, kArmOracleLabel);

  md << "## Advantage weights at the end of training (IQL methods, mean ± population std over "
        "seeds)\n\n"
     << "w = min(exp(beta A), clip) on up to " << IqlLearner::kDiagnosticBatch
     << " evenly spaced training transitions, A = min(Q1, Q2)(s, a) - V(s). ESS: effective "
        "sample size (sum w)^2 / (n sum w^2) as a fraction of n (1: every weight equal, i.e. "
        "BC; BC itself has no row). Reward: the normalisation and factor the training reward "
        "was run through (docs/reward_scale.md).\n\n"
     << "| method | reward normalisation | ESS / n | share w in [0.9, 1.1] | share clipped | "
        "mean A | std A |\n|---|---|---|---|---|---|---|\n";
  for (const PipelineMethod& m : selectedMethods(profile))
    if (m.algo == "iql") md << weightRow(m, profile, layout);
  md << "\nDistributions: `weight_distributions.png`.\n\n";

  md << "## Reward model vs the true dense progress; synergy per tier\n\n"
     << "Window sums of the SSRR reward against the task's dense progress reward (replayed from "
        "each demonstration's seed; never used for training). Full data: `report/windows.csv`; "
        "plots: `report/reward_scatter.png`, `report/tier_scores.png`, "
        "`learning_curves.png`.\n\n"
     << fileText(layout.reportDir() + "/correlation.md") << "\n";

  md << stagesSection(layout.stampDir(), stageIds, profile.jobs);
  writeTableFile(layout.runDir, md.str());
}

}  // namespace synil
