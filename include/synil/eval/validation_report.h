// synil_validate's result and its three renderings: the terminal table, JSON (schema in
// docs/validate.md, versioned by kValidationSchemaVersion) and Markdown. No ROS.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "synil/core/synergy.h"
#include "synil/eval/episode_labels.h"
#include "synil/eval/episode_rankings.h"
#include "synil/eval/rank_agreement.h"

namespace synil {

constexpr int kValidationSchemaVersion = 1;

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
};

// The agreement of every ranking (computes result.agreement; units from the labels' groups).
void computeAgreement(ValidationResult& result);
// Pearson and Spearman of window sums against the true window sums (NaN-valid windows of xi
// left out, as synil_reward_correlation does).
WindowAgreement windowAgreement(const WindowSums& sums, bool hasModel);

nlohmann::json validationJson(const ValidationResult& result);
std::string validationTable(const ValidationResult& result);
std::string validationMarkdown(const ValidationResult& result, const std::string& pngName);

}  // namespace synil
