// table.md of a D4RL run (d4rl_plan.h's writeD4rlTable).
#include <algorithm>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "curation_stages.h"
#include "synil/learning/policy.h"
#include "synil/learning/reward_model.h"
#include "synil/pipeline/d4rl_plan.h"
#include "table_text.h"

namespace synil {
namespace {

nlohmann::json readJson(const std::string& path, const char* what) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": missing (" + what + ")");
  try {
    return nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": not a " + what + ": " + e.what());
  }
}

double number(const nlohmann::json& json, const char* field, const std::string& path) {
  if (!json.contains(field) || !json[field].is_number())
    throw std::runtime_error(path + ": field '" + field + "' missing or not a number");
  return json[field].get<double>();
}

// The number at `keys` (nested), NaN when it is absent or null (an older result, no variance).
double optional(const nlohmann::json& json, std::initializer_list<const char*> keys) {
  const nlohmann::json* node = &json;
  for (const char* key : keys) {
    if (!node->is_object() || !node->contains(key)) return NAN;
    node = &(*node)[key];
  }
  return node->is_number() ? node->get<double>() : NAN;
}

std::string cell(const char* pattern, double v);

// Mean ± population std of a row's normalised return over the profile's seeds.
std::string returnCell(const PipelineProfile& profile, const D4rlPaths& paths,
                       const std::string& name, const std::string& method) {
  std::vector<double> scores;
  for (uint64_t seed : profile.seeds) {
    const std::string path = paths.evaluation(name, method, seed);
    scores.push_back(number(readJson(path, "synil_evaluate result"), "normalized_mean", path));
  }
  const MeanStd s = meanStd(scores);
  return format("%.1f ± %.1f", s.mean, s.std);
}

// The curation rows (pipeline.curation): one line per dataset and keep fraction, one column per
// ranking, BC on every episode beside them; then the gap tables and where the curves are.
std::string curationSection(const PipelineProfile& profile, const PipelineLayout& layout) {
  const std::vector<D4rlMethod> rows = d4rlCurationMethods(profile);
  if (rows.empty()) return "";
  const D4rlPaths paths(layout);
  const CurationProfile& c = profile.curation;
  std::ostringstream md;
  md << "## Curation: BC on the kept episodes (normalised return, mean ± population std over "
        "seeds)\n\n"
        "Each curation row trains BC (the BC row's budget, seeds and evaluation starts) on the "
        "episodes `synil_curate` keeps of the dataset by its ranking "
        "(`curated/<dataset>/<row>.hdf5`, the list beside it); the normalisation statistics "
        "stay the full dataset's, so only the episodes differ from BC's. The oracle ranks by "
        "the episode return. Gaps: the row's mean minus the other's, Welch 95 % interval over "
        "the seeds, Holm-adjusted p over each table (`scripts/method_gaps.py`).\n\n"
     << "| dataset | kept | BC (all) |";
  for (const std::string& ranking : c.rankings) md << " " << curationRankingLabel(ranking) << " |";
  md << "\n|---|---|---|";
  for (size_t i = 0; i < c.rankings.size(); ++i) md << "---|";
  md << "\n";
  for (const std::string& robot : profile.d4rl.robots)
    for (const std::string& kind : profile.d4rl.datasets) {
      const std::string name = d4rlDatasetName(robot, kind);
      for (double fraction : c.fractions) {
        md << "| " << name << " | " << keepFractionText(fraction) << " | "
           << returnCell(profile, paths, name, "bc") << " |";
        for (const D4rlMethod& m : rows)
          if (m.keepFraction == fraction)
            md << " " << returnCell(profile, paths, name, m.id) << " |";
        md << "\n";
      }
    }
  md << "\n"
     << curationGapSection(profile, layout)
     << "Kept-return curves and length-controlled statistics of every ranking (synil_validate): "
        "`curation/<dataset>/validate.md`, `curation/<dataset>/kept_label_curves.png`.\n\n";
  return md.str();
}

// The SSRR fit column: the test R², or what stands in for it (see the table's text).
std::string fitCell(const nlohmann::json& correlation) {
  const double testWindows = optional(correlation, {"fit", "test_windows"});
  if (!(testWindows > 0))
    return cell("%.3f", optional(correlation, {"fit", "validation_r2"})) + " (val.)";
  if (testWindows < kMinTestWindows)
    return "too few test windows (" + cell("%.0f", testWindows) + ")";
  return cell("%.3f", optional(correlation, {"fit", "test_r2"}));
}

std::string cell(const char* pattern, double v) {
  if (std::isnan(v)) return "—";
  char text[32];
  std::snprintf(text, sizeof text, pattern, v);
  return text;
}

}  // namespace

void writeD4rlTable(const PipelineProfile& profile, const PipelineLayout& layout,
                    const std::vector<std::string>& stageIds) {
  const D4rlProfile& d = profile.d4rl;
  const D4rlPaths paths(layout);
  const SynergyParams& syn = profile.learning.synergy;
  std::string seeds;
  for (uint64_t s : profile.seeds) seeds += (seeds.empty() ? "" : ", ") + std::to_string(s);
  std::ostringstream md;
  md << "# SynIL D4RL results\n\n"
     << "- profile: `" << profile.path << "`; " << d.transitions
     << " transitions per random / medium / expert dataset"
     << (d.behaviour == "sac_bundle"
             ? std::string(", medium-replay as the SAC bundle holds it (its bundle.json says how "
                           "far it is thinned)")
         : d.replayTransitions > 0
             ? ", medium-replay thinned to about " + std::to_string(d.replayTransitions)
             : std::string(", medium-replay whole"))
     << "; " << profile.learning.policy.steps << " training steps per policy\n"
     << "- synergy windows H " << syn.horizon << ", S " << syn.stride << ", eta " << syn.eta
     << "; seeds " << seeds << "; " << profile.evalEpisodes
     << " evaluation episodes per seed (the same starts for every method)\n"
     << "- " << utcNow() << "; " << machineDescription() << "\n\n";

  // The bundle columns are the SAC run's steps and the rebuild's seconds, not a training's.
  const bool sac = d.behaviour == "sac_bundle";
  md << (sac ? "## Behaviour data (synil_make_d4rl --from-bundle: SAC snapshots, sampled actions)"
             : "## Behaviour data (synil_make_d4rl: ARS, linear policies)")
     << "\n\n| robot | random return | medium return | expert return | expert / D4RL expert | "
     << (sac ? "SAC env steps | rebuild wall s" : "ARS env steps | ARS wall s")
     << " |\n|---|---|---|---|---|---|---|\n";
  for (const std::string& robot : d.robots) {
    const std::string path = paths.reference(robot);
    const nlohmann::json ref = readJson(path, "synil_make_d4rl reference_returns.json");
    const double expert = number(ref, "expert_return", path);
    const double published = ref.at("d4rl_published").at("expert_return").get<double>();
    md << "| " << robot << " | " << cell("%.1f", number(ref, "random_return", path)) << " | "
       << cell("%.1f", number(ref, "medium_return", path)) << " | " << cell("%.1f", expert) << " | "
       << cell("%.0f %%", 100.0 * expert / published) << " of " << published << " | "
       << cell("%.0f", number(ref, "training_env_steps", path)) << " | "
       << cell("%.0f", number(ref, "training_seconds", path)) << " |\n";
  }

  md << "\n## SSRR reward vs the true reward, summed over " << syn.horizon
     << "-step windows (stride " << syn.stride << ")\n\n"
     << "Pearson correlation over every window of the dataset (the paper's table and figure); "
        "scatter plots: `report/correlation_scatter.png`, `report/<dataset>/scatter.png`.\n\n"
     << "Beside the SSRR reward, the raw synergy score itself (no model; the upper bound of what "
        "the regression can keep) and its parts: ln σ̄ per variable (synil's reading) and per "
        "step (the paper's literal one, docs/method.md §4). Fit R²: the SSRR window sums "
        "against ξ on the test episodes, which neither training nor early stopping saw (below "
     << cell("%.1f", kSsrrFitWarningR2)
     << ": the reward does not reproduce its own targets, and its column measures the "
        "regression); without a test split (reward.test_fraction 0) the validation R², which "
        "picked the stopping epoch and reads high, marked (val.); with fewer than "
     << kMinTestWindows << " test windows, too few to mean anything: the count.\n\n"
     << "| dataset | windows | SSRR Pearson | SSRR Spearman | ξ | ln ζ | ln σ̄ | ln σ̄ per step | "
        "SSRR fit R² (test) | paper (D4RL v2 dataset) |\n"
     << "|---|---|---|---|---|---|---|---|---|---|\n";
  std::vector<std::string> noWindow;  // datasets whose every episode is shorter than H
  for (const std::string& robot : d.robots)
    for (const std::string& kind : d.datasets) {
      const std::string name = d4rlDatasetName(robot, kind);
      const D4rlPaperRow* paper = d4rlPaperRow(robot, kind);
      const std::string paperCell =
          paper ? cell("%.4f", paper->correlation) + " (" + paper->d4rlName + ")" : "—";
      if (validScoredWindows(paths.scores(name)) == 0) {
        md << "| " << name << " | 0 | n/a | n/a | n/a | n/a | n/a | n/a | n/a | " << paperCell
           << " |\n";
        noWindow.push_back(name);
        continue;
      }
      const std::string path = paths.reportDir(name) + "/correlation.json";
      const nlohmann::json c = readJson(path, "synil_reward_correlation result");
      md << "| " << name << " | " << cell("%.0f", number(c, "windows", path)) << " | "
         << cell("%.4f", optional(c, {"pearson"})) << " | "
         << cell("%.4f", optional(c, {"spearman"})) << " | ";
      for (const char* part : {"xi", "ln_zeta", "ln_mean_std", "ln_mean_std_per_step"})
        md << cell("%.3f", optional(c, {"raw_score", part, "pearson"})) << " | ";
      md << fitCell(c) << " | " << paperCell << " |\n";
    }

  // The paper's column order (BC, SynIL, IQL), whatever order the stages ran in.
  std::vector<D4rlMethod> methods = selectedD4rlMethods(profile);
  const auto column = [](const D4rlMethod& m) {
    return m.id == "bc" ? 0 : m.id == "synil" ? 1 : m.id == "iql_true" ? 2 : 3;
  };
  const auto inPaper = [&](const D4rlMethod& m) { return column(m) < 3; };
  std::stable_sort(methods.begin(), methods.end(),
                   [&](const D4rlMethod& a, const D4rlMethod& b) { return column(a) < column(b); });
  md << "\n## Normalised return 100 (R − R_random) / (R_expert − R_random), mean ± population "
        "std (ddof 0) over seeds\n\nR_random and R_expert: this run's own reference returns "
        "(above), not D4RL's.\n\n"
     << "| dataset |";
  for (const D4rlMethod& m : methods) md << " " << m.label << " |";
  size_t columns = methods.size();
  for (const D4rlMethod& m : methods)
    if (inPaper(m)) md << " paper " << m.label << " |", ++columns;
  md << "\n|---|";
  for (size_t i = 0; i < columns; ++i) md << "---|";
  md << "\n";
  for (const std::string& robot : d.robots)
    for (const std::string& kind : d.datasets) {
      const std::string name = d4rlDatasetName(robot, kind);
      const D4rlPaperRow* paper = d4rlPaperRow(robot, kind);
      md << "| " << name << " |";
      const bool windows = std::find(noWindow.begin(), noWindow.end(), name) == noWindow.end();
      for (const D4rlMethod& m : methods) {
        if (m.usesRewardModel() && !windows) {
          md << " n/a |";
          continue;
        }
        std::vector<double> scores;
        for (uint64_t seed : profile.seeds) {
          const std::string path = paths.evaluation(name, m.id, seed);
          scores.push_back(
              number(readJson(path, "synil_evaluate result"), "normalized_mean", path));
        }
        const MeanStd s = meanStd(scores);
        md << " " << format("%.1f ± %.1f", s.mean, s.std) << " |";
      }
      for (const D4rlMethod& m : methods) {
        if (!inPaper(m)) continue;
        const std::string text = !paper            ? "—"
                                 : m.id == "bc"    ? paper->bc
                                 : m.id == "synil" ? paper->synil
                                                   : paper->iqlTrue;
        md << " " << text << " |";
      }
      md << "\n";
    }
  if (const std::string controls = controlsSection(methods); !controls.empty())
    md << "\n" << controls;

  // Advantage weights of every IQL row, as the arm table has them (docs/reward_scale.md).
  md << "\n## Advantage weights at the end of training (IQL rows, mean ± population std over "
        "seeds)\n\n"
        "ESS / n of w = min(exp(beta A), clip) (1: every weight equal, i.e. BC), the share "
        "clipped, and the reward's normalisation factor.\n\n| dataset | method | reward "
        "normalisation | ESS / n | share clipped | mean A | std A "
        "|\n|---|---|---|---|---|---|---|\n";
  for (const std::string& robot : d.robots)
    for (const std::string& kind : d.datasets) {
      const std::string name = d4rlDatasetName(robot, kind);
      const bool windows = std::find(noWindow.begin(), noWindow.end(), name) == noWindow.end();
      for (const D4rlMethod& m : methods) {
        if (m.algo != "iql" || (m.usesRewardModel() && !windows)) continue;
        std::vector<double> ess, clipped, mean, std, scale;
        std::string how;
        for (uint64_t seed : profile.seeds) {
          const Policy policy = Policy::load(paths.policy(name, m.id, seed));
          const PolicyInfo& info = policy.info();
          if (!info.hasDiagnostics) continue;
          ess.push_back(info.diagnostics.effectiveSampleSize);
          clipped.push_back(info.diagnostics.shareClipped);
          mean.push_back(info.diagnostics.advantageMean);
          std.push_back(info.diagnostics.advantageStd);
          scale.push_back(info.rewardScaling.scale);
          how = std::string(rewardNormalizationName(info.rewardScaling.method)) +
                (info.rewardScaling.offsetMode == RewardOffset::kNone ? "" : ", shifted");
        }
        if (ess.empty()) continue;
        const MeanStd e = meanStd(ess), c = meanStd(clipped), a = meanStd(mean), sd = meanStd(std),
                      f = meanStd(scale);
        md << "| " << name << " | " << m.label << " | " << how
           << format(", × %.4g (± %.2g)", f.mean, f.std) << " | "
           << format("%.3f ± %.3f", e.mean, e.std) << " | " << format("%.3f ± %.3f", c.mean, c.std)
           << " | " << format("%.3g ± %.2g", a.mean, a.std) << " | "
           << format("%.3g ± %.2g", sd.mean, sd.std) << " |\n";
      }
    }

  md << "\n" << curationSection(profile, layout);

  if (!noWindow.empty()) {
    std::string list;
    for (const std::string& n : noWindow) list += (list.empty() ? "" : ", ") + n;
    md << "\nn/a: every episode of " << list << " ends (the robot falls) before " << syn.horizon
       << " steps, so it has no synergy window: no SSRR reward model, no correlation and no "
          "SynIL policy can be made from it.\n";
  }

  md << "\n";
  md << stagesSection(layout.stampDir(), stageIds, profile.jobs);
  writeTableFile(layout.runDir, md.str());
}

}  // namespace synil
