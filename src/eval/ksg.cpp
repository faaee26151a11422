#include "synil/eval/ksg.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace synil {

namespace {

constexpr double kEulerGamma = 0.57721566490153286060651209008240243;

}  // namespace

IntegerDigamma::IntegerDigamma(long maxArgument) {
  if (maxArgument < 1) throw std::invalid_argument("IntegerDigamma: maxArgument must be >= 1");
  values_.assign(static_cast<std::size_t>(maxArgument) + 1, 0.0);
  values_[1] = -kEulerGamma;
  for (long m = 1; m < maxArgument; ++m) values_[m + 1] = values_[m] + 1.0 / static_cast<double>(m);
}

double IntegerDigamma::operator()(long m) const {
  if (m < 1 || m > maxArgument())
    throw std::out_of_range("IntegerDigamma: argument " + std::to_string(m) + " outside [1, " +
                            std::to_string(maxArgument()) + "]");
  return values_[static_cast<std::size_t>(m)];
}

RowMatrix ksgContributions(const RowMatrix& x, const RowMatrix& y, const std::vector<int>& ks) {
  const long n = x.rows();
  if (y.rows() != n)
    throw std::invalid_argument("ksgContributions: x has " + std::to_string(n) + " rows, y " +
                                std::to_string(y.rows()));
  if (ks.empty()) throw std::invalid_argument("ksgContributions: no k given");
  int kMax = 0;
  for (int k : ks) {
    if (k < 1 || k > n - 1)
      throw std::invalid_argument("ksgContributions: k = " + std::to_string(k) +
                                  " needs 1 <= k <= n - 1 (n = " + std::to_string(n) + ")");
    kMax = std::max(kMax, k);
  }
  const IntegerDigamma psi(n);
  const int nk = static_cast<int>(ks.size());
  RowMatrix out(n, nk);
  // Squared distances throughout: the comparisons are the same as on the distances.
  std::vector<double> dx2(n), dy2(n), nearest(n - 1);
  std::vector<double> eps2(nk);
  for (long i = 0; i < n; ++i) {
    long m = 0;
    for (long j = 0; j < n; ++j) {
      dx2[j] = (x.row(j) - x.row(i)).squaredNorm();
      dy2[j] = (y.row(j) - y.row(i)).squaredNorm();
      if (j != i) nearest[m++] = std::max(dx2[j], dy2[j]);
    }
    std::partial_sort(nearest.begin(), nearest.begin() + kMax, nearest.end());
    for (int c = 0; c < nk; ++c) eps2[c] = nearest[ks[c] - 1];
    for (int c = 0; c < nk; ++c) {
      if (!(eps2[c] > 0.0)) {
        out(i, c) = std::numeric_limits<double>::quiet_NaN();
        continue;
      }
      // Counts include i itself (distance 0 < ε): they are n_x + 1 and n_y + 1.
      long cx = 0, cy = 0;
      for (long j = 0; j < n; ++j) {
        cx += dx2[j] < eps2[c];
        cy += dy2[j] < eps2[c];
      }
      out(i, c) = psi(ks[c]) + psi(n) - psi(cx) - psi(cy);
    }
  }
  return out;
}

double ksgMutualInformation(const RowMatrix& x, const RowMatrix& y, int k) {
  const RowMatrix c = ksgContributions(x, y, {k});
  double sum = 0.0;
  long defined = 0;
  for (long i = 0; i < c.rows(); ++i)
    if (std::isfinite(c(i, 0))) sum += c(i, 0), ++defined;
  return defined == 0 ? std::numeric_limits<double>::quiet_NaN()
                      : sum / static_cast<double>(defined);
}

}  // namespace synil
