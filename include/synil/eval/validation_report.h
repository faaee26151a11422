// synil_validate's result and its three renderings: the terminal table, JSON (schema in
// docs/validate.md, versioned by kValidationSchemaVersion) and Markdown. No ROS.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "synil/core/synergy.h"
#include "synil/eval/episode_labels.h"
#include "synil/eval/episode_rankings.h"
#include "synil/eval/kept_label_curve.h"
#include "synil/eval/length_control.h"
#include "synil/eval/rank_agreement.h"

namespace synil {

// 2: the kept-label curves and the length-controlled statistics.
constexpr int kValidationSchemaVersion = 2;

struct WindowAgreement {
  bool present = false;  // the dataset has per-step rewards
  long windows = 0, validXiWindows = 0;
  double xiPearson = 0.0, xiSpearman = 0.0;
  bool hasModel = false;
  double ssrrPearson = 0.0, ssrrSpearman = 0.0;
};

struct ValidationResult {
  std::string input, rewardModel, statistics, paramsSource;
  std::vector<std::string> episodes;
  EpisodeLabels labels;
  SynergyParams synergy;
  BootstrapOptions bootstrap;
  long units = 0;  // resampled units: episodes, or groups when the labels have them
  std::vector<EpisodeRanking> rankings;
  std::vector<RankAgreement> agreement;  // one per ranking
  int durationIndex = -1;
  WindowAgreement window;
  std::vector<KeptLabelBand> curves;  // one per ranking
  KeptLabelCurve oracleCurve;         // the labels ranking themselves: the best any ranking can do
  std::vector<LengthControl> length;  // one per ranking (duration's own partial is NaN)
  std::vector<int> durationBin;       // per episode (durationBins of the steps)
};

// The agreement of every ranking, its kept-label curve and its length-controlled statistics
// (result.agreement, .curves, .oracleCurve, .length, .durationBin; units from the labels'
// groups), all on the same bootstrap draws.
void computeAgreement(ValidationResult& result);
// Pearson and Spearman of window sums against the true window sums (NaN-valid windows of xi
// left out, as synil_reward_correlation does).
WindowAgreement windowAgreement(const WindowSums& sums, bool hasModel);

nlohmann::json validationJson(const ValidationResult& result);
std::string validationTable(const ValidationResult& result);
// pngName, curvesPng: the figures beside it (empty: not drawn).
std::string validationMarkdown(const ValidationResult& result, const std::string& pngName,
                               const std::string& curvesPng = "");

}  // namespace synil
