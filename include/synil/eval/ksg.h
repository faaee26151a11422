// The Kraskov–Stögbauer–Grassberger mutual-information estimator (Kraskov, Stögbauer, Grassberger
// 2004, "Estimating mutual information", Phys. Rev. E 69, 066138; their estimator 1),
// with the per-sample contributions DemInf scores by (docs/peer_scorers.md).
//
// Distances: Euclidean within X and within Y, and in the joint space the larger of the two
// (KSG's max-norm over the pair; for one-dimensional X and Y this is L∞). The search is
// exact, O(n²): nanoflann (the k-d tree Debian ships) has L1, L2 and rotation metrics but no L∞,
// nor this maximum of two Euclidean norms; at DemInf's batches of 1024 an exact search is cheap.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "synil/core/dataset.h"

namespace synil {

// ψ(1), …, ψ(n) by ψ(m + 1) = ψ(m) + 1/m from ψ(1) = −γ: the only arguments KSG needs.
class IntegerDigamma {
 public:
  explicit IntegerDigamma(long maxArgument);
  double operator()(long m) const;  // m in [1, maxArgument]; throws std::out_of_range otherwise
  long maxArgument() const { return static_cast<long>(values_.size()) - 1; }

 private:
  std::vector<double> values_;  // values_[m] = ψ(m), values_[0] unused
};

// For each sample i of the n rows of x and y (the same n) and each k in ks: ε_i is the distance
// from i to its k-th nearest neighbour in the joint space (i itself excluded); n_x(i), n_y(i) the
// number of other samples strictly closer than ε_i to i in X, resp. Y. Row i of the result holds,
// per k (columns in the order of ks), the KSG contribution ψ(k) + ψ(n) − ψ(n_x + 1) − ψ(n_y + 1),
// whose mean over i is the estimate of I(X;Y) in nats. NaN where ε_i = 0 (k or more samples
// coincide with i in both spaces: the counts, and the estimator, are undefined there).
// Throws std::invalid_argument if the row counts differ, or a k is not in [1, n − 1].
RowMatrix ksgContributions(const RowMatrix& x, const RowMatrix& y, const std::vector<int>& ks);

// The KSG estimate of I(X;Y) in nats with one k: the mean contribution over the samples whose
// contribution is defined (NaN if none is).
double ksgMutualInformation(const RowMatrix& x, const RowMatrix& y, int k);

}  // namespace synil
