// Pearson and Spearman correlation (evaluation of the reward model against ground truth).
#pragma once

#include <cstddef>
#include <vector>

namespace synil {

// NaN when fewer than 2 values or a side has zero variance.
double pearson(const std::vector<double>& x, const std::vector<double>& y);
// Pearson of the ranks; ties get their average rank.
double spearman(const std::vector<double>& x, const std::vector<double>& y);
std::vector<double> averageRanks(const std::vector<double>& values);
// The same over the pairs where both values are finite (an invalid window's NaN score is left
// out, not ranked); `pairs`, when given, receives how many were used.
double pearsonFinite(const std::vector<double>& x, const std::vector<double>& y,
                     std::size_t* pairs = nullptr);
double spearmanFinite(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace synil
