#include "synil/core/correlation.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace synil {

double pearson(const std::vector<double>& x, const std::vector<double>& y) {
  const size_t n = std::min(x.size(), y.size());
  if (n < 2) return std::nan("");
  const double mx = std::accumulate(x.begin(), x.begin() + n, 0.0) / n;
  const double my = std::accumulate(y.begin(), y.begin() + n, 0.0) / n;
  double sxy = 0, sxx = 0, syy = 0;
  for (size_t i = 0; i < n; ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  if (!(sxx > 0) || !(syy > 0)) return std::nan("");
  return sxy / std::sqrt(sxx * syy);
}

std::vector<double> averageRanks(const std::vector<double>& values) {
  std::vector<size_t> order(values.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return values[a] < values[b]; });
  std::vector<double> ranks(values.size());
  for (size_t i = 0; i < order.size();) {
    size_t j = i;
    while (j + 1 < order.size() && values[order[j + 1]] == values[order[i]]) ++j;
    const double rank = 0.5 * (i + j) + 1.0;  // 1-based average rank of the tie group
    for (size_t k = i; k <= j; ++k) ranks[order[k]] = rank;
    i = j + 1;
  }
  return ranks;
}

double spearman(const std::vector<double>& x, const std::vector<double>& y) {
  return pearson(averageRanks(x), averageRanks(y));
}

namespace {
void finitePairs(const std::vector<double>& x, const std::vector<double>& y,
                 std::vector<double>& fx, std::vector<double>& fy) {
  for (size_t i = 0; i < std::min(x.size(), y.size()); ++i)
    if (std::isfinite(x[i]) && std::isfinite(y[i])) fx.push_back(x[i]), fy.push_back(y[i]);
}
}  // namespace

double pearsonFinite(const std::vector<double>& x, const std::vector<double>& y, size_t* pairs) {
  std::vector<double> fx, fy;
  finitePairs(x, y, fx, fy);
  if (pairs) *pairs = fx.size();
  return pearson(fx, fy);
}

double spearmanFinite(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<double> fx, fy;
  finitePairs(x, y, fx, fy);
  return spearman(fx, fy);
}

}  // namespace synil
