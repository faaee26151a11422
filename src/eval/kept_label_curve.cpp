#include "synil/eval/kept_label_curve.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace synil {

long keptCountForFraction(double fraction, long n) {
  const long kept = static_cast<long>(std::floor(fraction * static_cast<double>(n) + 0.5));
  return std::min(n, std::max(1L, kept));
}

KeptLabelCurve keptLabelCurve(const std::vector<double>& oriented,
                              const std::vector<double>& labels) {
  const std::size_t n = std::min(oriented.size(), labels.size());
  KeptLabelCurve out;
  out.meanLabel.assign(n, 0.0);
  if (n == 0) {
    out.area = std::numeric_limits<double>::quiet_NaN();
    return out;
  }
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return oriented[a] > oriented[b]; });
  // Walk the tie groups best first; kept count m inside a group [start, end) holds the groups
  // before it whole and (m - start) of its episodes at the group's mean label.
  double sumBefore = 0.0;
  for (std::size_t start = 0; start < n;) {
    std::size_t end = start + 1;
    while (end < n && oriented[order[end]] == oriented[order[start]]) ++end;
    double groupSum = 0.0;
    for (std::size_t p = start; p < end; ++p) groupSum += labels[order[p]];
    const double groupMean = groupSum / static_cast<double>(end - start);
    for (std::size_t m = start + 1; m <= end; ++m)
      out.meanLabel[n - m] = (sumBefore + static_cast<double>(m - start) * groupMean) / m;
    sumBefore += groupSum;
    start = end;
  }
  if (n < 2) {
    out.area = std::numeric_limits<double>::quiet_NaN();
    return out;
  }
  double area = 0.0;
  for (std::size_t k = 1; k < n; ++k) area += out.meanLabel[k] - out.meanLabel[0];
  out.area = area / static_cast<double>(n - 1);
  return out;
}

KeptLabelBand keptLabelBand(const std::vector<double>& oriented, const std::vector<double>& labels,
                            const std::vector<std::vector<int>>& draws, double level) {
  KeptLabelBand out;
  out.curve = keptLabelCurve(oriented, labels);
  const long n = static_cast<long>(out.curve.meanLabel.size());
  std::vector<std::vector<double>> atStep(n);
  std::vector<double> areas;
  std::vector<double> x, y;
  for (const std::vector<int>& drawn : draws) {
    x.clear(), y.clear();
    for (int i : drawn) x.push_back(oriented[i]), y.push_back(labels[i]);
    const KeptLabelCurve c = keptLabelCurve(x, y);
    const long m = static_cast<long>(c.meanLabel.size());
    if (m == 0) continue;
    for (long k = 0; k < n; ++k) {
      const long kept = keptCountForFraction(static_cast<double>(n - k) / n, m);
      atStep[k].push_back(c.meanLabel[m - kept]);
    }
    if (std::isfinite(c.area)) areas.push_back(c.area);
  }
  const double tail = (1.0 - level) / 2.0;
  for (long k = 0; k < n; ++k) {
    out.low.push_back(percentileOf(atStep[k], tail));
    out.high.push_back(percentileOf(atStep[k], 1.0 - tail));
  }
  out.areaInterval = {percentileOf(areas, tail), percentileOf(areas, 1.0 - tail)};
  return out;
}

}  // namespace synil
