#include "synil/eval/validation_report.h"

#include <algorithm>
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
  const std::vector<std::vector<int>> draws = bootstrapDraws(units, r.bootstrap);
  r.curves.clear();
  r.length.clear();
  r.oracleCurve = keptLabelCurve(r.labels.values, r.labels.values);
  for (const std::vector<double>& values : oriented)
    r.curves.push_back(keptLabelBand(values, r.labels.values, draws, r.bootstrap.level));
  if (r.durationIndex < 0) return;
  const std::vector<double>& steps = r.rankings[r.durationIndex].values;
  r.durationBin = durationBins(steps);
  for (const std::vector<double>& values : oriented)
    r.length.push_back(lengthControl(values, r.labels.values, steps, draws, r.bootstrap.level));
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

// The curve's value where it keeps `fraction` of the episodes (keptCountForFraction).
double keptAt(const KeptLabelCurve& c, double fraction) {
  const long n = static_cast<long>(c.meanLabel.size());
  if (n == 0) return std::nan("");
  return c.meanLabel[n - keptCountForFraction(fraction, n)];
}

nlohmann::json numbers(const std::vector<double>& values) {
  nlohmann::json out = nlohmann::json::array();
  for (double v : values) out.push_back(number(v));
  return out;
}

bool hasLength(const ValidationResult& r, std::size_t i) {
  return i < r.length.size() && static_cast<int>(i) != r.durationIndex;
}

std::string binsText(const LengthControl& l) {
  std::string out;
  for (double v : l.binSpearman) out += (out.empty() ? "" : " / ") + fixed(v);
  return out;
}

std::string verdictText(const ValidationResult& r, std::size_t i) {
  return hasLength(r, i) ? r.length[i].verdict : "-";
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
    if (i < r.curves.size()) {
      const KeptLabelBand& c = r.curves[i];
      row["kept_label_curve"] = {
          {"area", number(c.curve.area)},
          {"area_interval", {number(c.areaInterval.low), number(c.areaInterval.high)}},
          {"keep_two_thirds", number(keptAt(c.curve, 2.0 / 3.0))},
          {"keep_one_third", number(keptAt(c.curve, 1.0 / 3.0))},
          {"mean_label", numbers(c.curve.meanLabel)},
          {"band_low", numbers(c.low)},
          {"band_high", numbers(c.high)}};
    }
    if (hasLength(r, i)) {
      const LengthControl& l = r.length[i];
      row["length_control"] = {
          {"partial_spearman", number(l.partial)},
          {"partial_interval", {number(l.partialInterval.low), number(l.partialInterval.high)}},
          {"used_resamples", l.usedResamples},
          {"tercile_spearman", numbers(l.binSpearman)},
          {"verdict", l.verdict}};
    } else if (i < r.length.size()) {
      row["length_control"] = nlohmann::json();
    }
    rankings.push_back(row);
  }
  out["rankings"] = rankings;
  const std::size_t n = r.episodes.size();
  nlohmann::json kept = nlohmann::json::array();
  for (std::size_t k = 0; k < n; ++k) kept.push_back(n - k);
  out["kept_label_curve"] = {
      {"kept", kept},
      {"mean_label",
       number(r.oracleCurve.meanLabel.empty() ? std::nan("") : r.oracleCurve.meanLabel[0])},
      {"oracle",
       {{"area", number(r.oracleCurve.area)},
        {"keep_two_thirds", number(keptAt(r.oracleCurve, 2.0 / 3.0))},
        {"keep_one_third", number(keptAt(r.oracleCurve, 1.0 / 3.0))},
        {"mean_label", numbers(r.oracleCurve.meanLabel)}}}};
  if (!r.durationBin.empty()) {
    nlohmann::json bins = nlohmann::json::array();
    const std::vector<double>& steps = r.rankings[r.durationIndex].values;
    for (int b = 0; b < kDurationBins; ++b) {
      long count = 0;
      double low = INFINITY, high = -INFINITY;
      for (std::size_t e = 0; e < r.durationBin.size(); ++e)
        if (r.durationBin[e] == b)
          ++count, low = std::min(low, steps[e]), high = std::max(high, steps[e]);
      bins.push_back(
          {{"episodes", count}, {"min_steps", number(low)}, {"max_steps", number(high)}});
    }
    out["length_control"] = {{"duration", "steps"}, {"terciles", bins}};
  } else {
    out["length_control"] = nlohmann::json();
  }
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
    if (e < r.durationBin.size()) row["duration_tercile"] = r.durationBin[e];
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
  if (!r.curves.empty()) {
    std::snprintf(
        line, sizeof line,
        "kept-label curve (mean label %s; the labels themselves: area %s) and length "
        "control (given duration)\n",
        fixed(r.oracleCurve.meanLabel.empty() ? std::nan("") : r.oracleCurve.meanLabel[0]).c_str(),
        fixed(r.oracleCurve.area).c_str());
    out << line;
    std::snprintf(line, sizeof line, "%-18s %7s %-16s %8s %8s %8s %-16s %-22s %s\n", "ranking",
                  "area", "95% interval", "keep 2/3", "keep 1/3", "partial", "95% interval",
                  "terciles s/m/l", "beyond length");
    out << line;
    for (std::size_t i = 0; i < r.rankings.size(); ++i) {
      const KeptLabelBand& c = r.curves[i];
      const bool length = hasLength(r, i);
      std::snprintf(line, sizeof line, "%-18s %7s %-16s %8s %8s %8s %-16s %-22s %s\n",
                    r.rankings[i].name.c_str(), fixed(c.curve.area).c_str(),
                    interval(c.areaInterval).c_str(), fixed(keptAt(c.curve, 2.0 / 3.0)).c_str(),
                    fixed(keptAt(c.curve, 1.0 / 3.0)).c_str(),
                    length ? fixed(r.length[i].partial).c_str() : "-",
                    length ? interval(r.length[i].partialInterval).c_str() : "-",
                    length ? binsText(r.length[i]).c_str() : "-", verdictText(r, i).c_str());
      out << line;
    }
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

std::string validationMarkdown(const ValidationResult& r, const std::string& pngName,
                               const std::string& curvesPng) {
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
  if (!r.curves.empty()) {
    out << "\n## Kept-label curve and length control\n\n"
        << "Mean label of the kept episodes as the worst-ranked are removed one at a time (all "
           "kept: "
        << fixed(r.oracleCurve.meanLabel.empty() ? std::nan("") : r.oracleCurve.meanLabel[0])
        << "). Area: the mean over removal steps of (curve - mean label); random ranking 0, the "
           "labels themselves "
        << fixed(r.oracleCurve.area) << " (keep 2/3 " << fixed(keptAt(r.oracleCurve, 2.0 / 3.0))
        << ", keep 1/3 " << fixed(keptAt(r.oracleCurve, 1.0 / 3.0))
        << "). Partial Spearman: ranking and label rank-residualised on duration; terciles: "
           "Spearman within the short / middle / long third by duration.\n\n";
    out << "| ranking | curve area | 95 % interval | keep 2/3 | keep 1/3 | partial Spearman given "
           "duration | 95 % interval | Spearman in duration terciles (short / middle / long) | "
           "beyond length |\n|---|---|---|---|---|---|---|---|---|\n";
    for (std::size_t i = 0; i < r.rankings.size(); ++i) {
      const KeptLabelBand& c = r.curves[i];
      const bool length = hasLength(r, i);
      out << "| " << r.rankings[i].name << " | " << fixed(c.curve.area) << " | "
          << interval(c.areaInterval) << " | " << fixed(keptAt(c.curve, 2.0 / 3.0)) << " | "
          << fixed(keptAt(c.curve, 1.0 / 3.0)) << " | "
          << (length ? fixed(r.length[i].partial) : "—") << " | "
          << (length ? interval(r.length[i].partialInterval) : "—") << " | "
          << (length ? binsText(r.length[i]) : "—") << " | " << (length ? r.length[i].verdict : "—")
          << " |\n";
    }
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
  if (!curvesPng.empty())
    out << "\n![Kept-label curves with 95 % bootstrap bands](" << curvesPng << ")\n";
  return out.str();
}

}  // namespace synil
