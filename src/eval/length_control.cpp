#include "synil/eval/length_control.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "synil/core/correlation.h"

namespace synil {

const char* const kBeyondLength = "carries information beyond length";
const char* const kNoEvidenceBeyondLength = "no evidence beyond length";

std::vector<double> residualsOn(const std::vector<double>& y, const std::vector<double>& z) {
  const std::size_t n = std::min(y.size(), z.size());
  std::vector<double> out(n);
  if (n == 0) return out;
  const double my = std::accumulate(y.begin(), y.begin() + n, 0.0) / n;
  const double mz = std::accumulate(z.begin(), z.begin() + n, 0.0) / n;
  double szy = 0.0, szz = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    szy += (z[i] - mz) * (y[i] - my);
    szz += (z[i] - mz) * (z[i] - mz);
  }
  const double slope = szz > 0.0 ? szy / szz : 0.0;
  for (std::size_t i = 0; i < n; ++i) out[i] = (y[i] - my) - slope * (z[i] - mz);
  return out;
}

namespace {

double sumOfSquares(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x * x;
  return s;
}

// Sum of squared deviations from the mean.
double spread(const std::vector<double>& v) {
  if (v.empty()) return 0.0;
  const double mean = std::accumulate(v.begin(), v.end(), 0.0) / v.size();
  double s = 0.0;
  for (double x : v) s += (x - mean) * (x - mean);
  return s;
}

}  // namespace

double partialSpearman(const std::vector<double>& x, const std::vector<double>& y,
                       const std::vector<double>& z) {
  const std::vector<double> rx = averageRanks(x), ry = averageRanks(y), rz = averageRanks(z);
  const std::vector<double> ex = residualsOn(rx, rz), ey = residualsOn(ry, rz);
  // A residual that is rounding noise (x or y a linear function of z's ranks) has no variance
  // left to correlate: relative to the ranks' own spread, not absolutely.
  const double nanValue = std::numeric_limits<double>::quiet_NaN();
  const double tiny = 1e-12;
  if (!(sumOfSquares(ex) > tiny * spread(rx)) || !(sumOfSquares(ey) > tiny * spread(ry)))
    return nanValue;
  return pearson(ex, ey);
}

std::vector<int> durationBins(const std::vector<double>& durations) {
  const std::size_t n = durations.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return durations[a] < durations[b]; });
  std::vector<int> bin(n, 0);
  for (std::size_t p = 0; p < n; ++p) bin[order[p]] = static_cast<int>((kDurationBins * p) / n);
  return bin;
}

LengthControl lengthControl(const std::vector<double>& oriented, const std::vector<double>& labels,
                            const std::vector<double>& durations,
                            const std::vector<std::vector<int>>& draws, double level) {
  LengthControl out;
  out.partial = partialSpearman(oriented, labels, durations);
  std::vector<double> partials, x, y, d;
  for (const std::vector<int>& drawn : draws) {
    x.clear(), y.clear(), d.clear();
    for (int i : drawn) x.push_back(oriented[i]), y.push_back(labels[i]), d.push_back(durations[i]);
    const double p = partialSpearman(x, y, d);
    if (std::isfinite(p)) partials.push_back(p);
  }
  out.usedResamples = static_cast<long>(partials.size());
  const double tail = (1.0 - level) / 2.0;
  out.partialInterval = {percentileOf(partials, tail), percentileOf(partials, 1.0 - tail)};
  const std::vector<int> bins = durationBins(durations);
  for (int b = 0; b < kDurationBins; ++b) {
    std::vector<double> bx, by;
    for (std::size_t i = 0; i < bins.size(); ++i)
      if (bins[i] == b) bx.push_back(oriented[i]), by.push_back(labels[i]);
    out.binSpearman.push_back(spearman(bx, by));
  }
  out.verdict = out.partialInterval.low > 0.0 ? kBeyondLength : kNoEvidenceBeyondLength;
  return out;
}

}  // namespace synil
