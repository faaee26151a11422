#include "synil/eval/rank_agreement.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>

#include "synil/core/correlation.h"
#include "synil/core/portable_random.h"

namespace synil {

double kendallTauB(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = std::min(x.size(), y.size());
  // O(n^2) pair count: the episode counts here are small, and the formula is then plain to check.
  double concordant = 0.0, discordant = 0.0, tiesX = 0.0, tiesY = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double dx = x[i] - x[j], dy = y[i] - y[j];
      if (dx == 0.0 && dy == 0.0) continue;  // tied on both: in neither denominator term
      if (dx == 0.0)
        tiesX += 1.0;
      else if (dy == 0.0)
        tiesY += 1.0;
      else if ((dx > 0.0) == (dy > 0.0))
        concordant += 1.0;
      else
        discordant += 1.0;
    }
  const double denominator =
      std::sqrt((concordant + discordant + tiesX) * (concordant + discordant + tiesY));
  if (n < 2 || denominator == 0.0) return std::numeric_limits<double>::quiet_NaN();
  return (concordant - discordant) / denominator;
}

std::vector<std::vector<int>> resamplingUnits(std::size_t episodes,
                                              const std::vector<std::string>& groups) {
  std::vector<std::vector<int>> units;
  if (groups.empty()) {
    for (std::size_t i = 0; i < episodes; ++i) units.push_back({static_cast<int>(i)});
    return units;
  }
  std::map<std::string, std::size_t> unitOf;
  for (std::size_t i = 0; i < episodes && i < groups.size(); ++i) {
    auto [it, added] = unitOf.emplace(groups[i], units.size());
    if (added) units.emplace_back();
    units[it->second].push_back(static_cast<int>(i));
  }
  return units;
}

double percentileOf(std::vector<double> values, double q) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double position = q * static_cast<double>(values.size() - 1);
  const std::size_t below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  return values[below] + (position - below) * (values[above] - values[below]);
}

std::vector<std::vector<int>> bootstrapDraws(const std::vector<std::vector<int>>& units,
                                             const BootstrapOptions& options) {
  std::mt19937 generator(static_cast<std::mt19937::result_type>(options.seed));
  const int unitCount = static_cast<int>(units.size());
  std::vector<std::vector<int>> draws(std::max(options.resamples, 0));
  for (std::vector<int>& drawn : draws)
    for (int u = 0; u < unitCount; ++u) {
      const std::vector<int>& unit = units[detail::uniformInt(generator, 0, unitCount - 1)];
      drawn.insert(drawn.end(), unit.begin(), unit.end());
    }
  return draws;
}

namespace {

std::vector<double> pick(const std::vector<double>& values, const std::vector<int>& indices) {
  std::vector<double> out;
  out.reserve(indices.size());
  for (int i : indices) out.push_back(values[i]);
  return out;
}

}  // namespace

std::vector<RankAgreement> bootstrapAgreement(const std::vector<std::vector<double>>& rankings,
                                              const std::vector<double>& labels,
                                              const std::vector<std::vector<int>>& units,
                                              const BootstrapOptions& options, int reference) {
  const std::size_t k = rankings.size();
  std::vector<RankAgreement> out(k);
  for (std::size_t r = 0; r < k; ++r) {
    out[r].spearman = spearman(rankings[r], labels);
    out[r].kendall = kendallTauB(rankings[r], labels);
  }
  std::vector<std::vector<double>> rho(k), tau(k);
  std::vector<long> beats(k, 0), compared(k, 0);
  std::vector<double> drawnRho(k);
  for (const std::vector<int>& drawn : bootstrapDraws(units, options)) {
    const std::vector<double> y = pick(labels, drawn);
    for (std::size_t r = 0; r < k; ++r) {
      const std::vector<double> x = pick(rankings[r], drawn);
      drawnRho[r] = spearman(x, y);
      const double t = kendallTauB(x, y);
      if (std::isfinite(drawnRho[r])) rho[r].push_back(drawnRho[r]);
      if (std::isfinite(t)) tau[r].push_back(t);
    }
    if (reference < 0) continue;
    for (std::size_t r = 0; r < k; ++r)
      if (std::isfinite(drawnRho[r]) && std::isfinite(drawnRho[reference])) {
        ++compared[r];
        beats[r] += drawnRho[r] > drawnRho[reference];
      }
  }
  const double tail = (1.0 - options.level) / 2.0;
  for (std::size_t r = 0; r < k; ++r) {
    out[r].usedResamples = static_cast<long>(rho[r].size());
    out[r].spearmanInterval = {percentileOf(rho[r], tail), percentileOf(rho[r], 1.0 - tail)};
    out[r].kendallInterval = {percentileOf(tau[r], tail), percentileOf(tau[r], 1.0 - tail)};
    out[r].beatsReferenceShare = compared[r] > 0 ? static_cast<double>(beats[r]) / compared[r]
                                                 : std::numeric_limits<double>::quiet_NaN();
  }
  return out;
}

}  // namespace synil
