#include "synil/eval/validation_report.h"

#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include "synil/core/correlation.h"
#include "synil/core/version.h"

namespace synil {

void computeAgreement(ValidationResult& r) {
  std::vector<std::vector<double>> oriented;
  r.durationIndex = -1;
  for (std::size_t i = 0; i < r.rankings.size(); ++i) {
    oriented.push_back(r.rankings[i].oriented());
    if (r.rankings[i].name == "duration") r.durationIndex = static_cast<int>(i);
  }
  const auto units = resamplingUnits(r.labels.values.size(), r.labels.groups);
  r.units = static_cast<long>(units.size());
  r.agreement = bootstrapAgreement(oriented, r.labels.values, units, r.bootstrap, r.durationIndex);
}

WindowAgreement windowAgreement(const WindowSums& sums, bool hasModel) {
  WindowAgreement w;
  w.present = !sums.truth.empty();
  w.windows = static_cast<long>(sums.truth.size());
  if (!w.present) return w;
  std::size_t valid = 0;
  w.xiPearson = pearsonFinite(sums.xi, sums.truth, &valid);
  w.xiSpearman = spearmanFinite(sums.xi, sums.truth);
  w.validXiWindows = static_cast<long>(valid);
  w.hasModel = hasModel;
  if (hasModel) {
    w.ssrrPearson = pearson(sums.predicted, sums.truth);
    w.ssrrSpearman = spearman(sums.predicted, sums.truth);
  }
  return w;
}

namespace {

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

std::string fixed(double v, int digits = 2) {
  if (!std::isfinite(v)) return "n/a";
  char text[32];
  std::snprintf(text, sizeof text, "%+.*f", digits, v);
  return text;
}

std::string interval(const Interval& i) { return "[" + fixed(i.low) + ", " + fixed(i.high) + "]"; }

std::string beats(const ValidationResult& r, std::size_t i) {
  if (r.durationIndex < 0 || static_cast<int>(i) == r.durationIndex) return "-";
  const RankAgreement& a = r.agreement[i];
  const bool point = a.spearman > r.agreement[r.durationIndex].spearman;
  if (!std::isfinite(a.spearman) || !std::isfinite(a.beatsReferenceShare)) return "n/a";
  char text[48];
  std::snprintf(text, sizeof text, "%s (%.0f %%)", point ? "yes" : "no",
                100.0 * a.beatsReferenceShare);
  return text;
}

std::string unitName(const ValidationResult& r) {
  return r.labels.groups.empty() ? "episodes" : "groups";
}

}  // namespace

nlohmann::json validationJson(const ValidationResult& r) {
  nlohmann::json out;
  out["schema"] = "synil_validate";
  out["schema_version"] = kValidationSchemaVersion;
  out["synil_version"] = kSynilVersion;
  out["input"] = r.input;
  out["labels"] = r.labels.source;
  out["reward_model"] = r.rewardModel.empty() ? nlohmann::json() : nlohmann::json(r.rewardModel);
  out["statistics"] = r.statistics;
  out["synergy"] = {{"horizon", r.synergy.horizon},
                    {"stride", r.synergy.stride},
                    {"eta", r.synergy.eta},
                    {"source", r.paramsSource}};
  out["bootstrap"] = {{"resamples", r.bootstrap.resamples},
                      {"seed", r.bootstrap.seed},
                      {"level", r.bootstrap.level},
                      {"unit", r.labels.groups.empty() ? "episode" : "group"},
                      {"units", r.units}};
  out["episodes"] = r.episodes.size();
  nlohmann::json rankings = nlohmann::json::array();
  for (std::size_t i = 0; i < r.rankings.size(); ++i) {
    const RankAgreement& a = r.agreement[i];
    nlohmann::json row = {
        {"name", r.rankings[i].name},
        {"direction", r.rankings[i].direction()},
        {"spearman", number(a.spearman)},
        {"spearman_interval", {number(a.spearmanInterval.low), number(a.spearmanInterval.high)}},
        {"kendall_tau_b", number(a.kendall)},
        {"kendall_interval", {number(a.kendallInterval.low), number(a.kendallInterval.high)}},
        {"used_resamples", a.usedResamples},
        {"unscored_episodes", r.rankings[i].unscored()}};
    if (r.durationIndex >= 0 && static_cast<int>(i) != r.durationIndex) {
      row["beats_duration"] = a.spearman > r.agreement[r.durationIndex].spearman;
      row["beats_duration_share"] = number(a.beatsReferenceShare);
    }
    rankings.push_back(row);
  }
  out["rankings"] = rankings;
  if (r.window.present) {
    out["window_level"] = {
        {"windows", r.window.windows},
        {"valid_xi_windows", r.window.validXiWindows},
        {"xi",
         {{"pearson", number(r.window.xiPearson)}, {"spearman", number(r.window.xiSpearman)}}}};
    if (r.window.hasModel)
      out["window_level"]["ssrr_reward"] = {{"pearson", number(r.window.ssrrPearson)},
                                            {"spearman", number(r.window.ssrrSpearman)}};
  } else {
    out["window_level"] = nlohmann::json();
  }
  nlohmann::json episodes = nlohmann::json::array();
  for (std::size_t e = 0; e < r.episodes.size(); ++e) {
    nlohmann::json row = {{"name", r.episodes[e]}, {"label", r.labels.values[e]}};
    if (!r.labels.groups.empty()) row["group"] = r.labels.groups[e];
    for (const EpisodeRanking& k : r.rankings) row[k.name] = number(k.values[e]);
    episodes.push_back(row);
  }
  out["per_episode"] = episodes;
  return out;
}

std::string validationTable(const ValidationResult& r) {
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof line,
                "%s: %zu episodes, labels from %s; H %d, S %d, eta %g; %d resamples of %ld %s "
                "(seed %llu)\n",
                r.input.c_str(), r.episodes.size(), r.labels.source.c_str(), r.synergy.horizon,
                r.synergy.stride, r.synergy.eta, r.bootstrap.resamples, r.units,
                unitName(r).c_str(), static_cast<unsigned long long>(r.bootstrap.seed));
  out << line;
  std::snprintf(line, sizeof line, "%-18s %-15s %7s %-16s %7s %-16s %s\n", "ranking", "direction",
                "Spearman", "95% interval", "tau-b", "95% interval", "beats duration");
  out << line;
  for (std::size_t i = 0; i < r.rankings.size(); ++i) {
    const RankAgreement& a = r.agreement[i];
    std::snprintf(line, sizeof line, "%-18s %-15s %7s %-16s %7s %-16s %s\n",
                  r.rankings[i].name.c_str(), r.rankings[i].direction().c_str(),
                  fixed(a.spearman).c_str(), interval(a.spearmanInterval).c_str(),
                  fixed(a.kendall).c_str(), interval(a.kendallInterval).c_str(),
                  beats(r, i).c_str());
    out << line;
  }
  if (r.window.present) {
    std::snprintf(line, sizeof line,
                  "window level (%ld windows vs the true window reward): xi Pearson %s, "
                  "Spearman %s",
                  r.window.windows, fixed(r.window.xiPearson, 3).c_str(),
                  fixed(r.window.xiSpearman, 3).c_str());
    out << line;
    if (r.window.hasModel) {
      std::snprintf(line, sizeof line, "; SSRR reward Pearson %s, Spearman %s",
                    fixed(r.window.ssrrPearson, 3).c_str(),
                    fixed(r.window.ssrrSpearman, 3).c_str());
      out << line;
    }
    out << '\n';
  }
  return out.str();
}

std::string validationMarkdown(const ValidationResult& r, const std::string& pngName) {
  std::ostringstream out;
  out << "# synil_validate: " << r.input << "\n\n";
  out << "- labels: " << r.labels.source << " (" << r.episodes.size() << " episodes)\n";
  out << "- synergy: H " << r.synergy.horizon << ", S " << r.synergy.stride << ", eta "
      << r.synergy.eta << " (" << r.paramsSource << ")\n";
  out << "- bootstrap: " << r.bootstrap.resamples << " resamples of " << r.units << ' '
      << unitName(r) << ", seed " << r.bootstrap.seed << ", percentile "
      << 100.0 * r.bootstrap.level << " % intervals\n";
  if (!r.rewardModel.empty()) out << "- reward model: " << r.rewardModel << "\n";
  out << "- synil " << kSynilVersion << "\n\n";
  out << "| ranking | direction | Spearman | 95 % interval | Kendall tau-b | 95 % interval | "
         "beats duration (share of resamples) |\n|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < r.rankings.size(); ++i) {
    const RankAgreement& a = r.agreement[i];
    out << "| " << r.rankings[i].name << " | " << r.rankings[i].direction() << " | "
        << fixed(a.spearman) << " | " << interval(a.spearmanInterval) << " | " << fixed(a.kendall)
        << " | " << interval(a.kendallInterval) << " | " << beats(r, i) << " |\n";
  }
  if (r.window.present) {
    out << "\nWindow level (" << r.window.windows << " windows, summed true reward): xi Pearson "
        << fixed(r.window.xiPearson, 3) << ", Spearman " << fixed(r.window.xiSpearman, 3);
    if (r.window.hasModel)
      out << "; SSRR reward Pearson " << fixed(r.window.ssrrPearson, 3) << ", Spearman "
          << fixed(r.window.ssrrSpearman, 3);
    out << ".\n";
  }
  if (!pngName.empty()) out << "\n![Spearman with 95 % intervals](" << pngName << ")\n";
  return out.str();
}

}  // namespace synil
