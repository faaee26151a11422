#include "synil/eval/deminf_score.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>

#include "synil/core/portable_random.h"
#include "synil/eval/ksg.h"

namespace synil {

namespace {

// Fisher–Yates with the portable draws, so a seed gives the same batches on any standard library.
std::vector<long> shuffled(long n, std::mt19937& g) {
  std::vector<long> order(n);
  std::iota(order.begin(), order.end(), 0L);
  for (long i = n - 1; i > 0; --i)
    std::swap(order[i], order[detail::uniformInt(g, 0, static_cast<int>(i))]);
  return order;
}

RowMatrix gatherRows(const RowMatrix& m, const std::vector<long>& rows) {
  RowMatrix out(static_cast<long>(rows.size()), m.cols());
  for (std::size_t r = 0; r < rows.size(); ++r) out.row(static_cast<long>(r)) = m.row(rows[r]);
  return out;
}

}  // namespace

double linearPercentile(std::vector<double> values, double p) {
  if (values.empty()) throw std::invalid_argument("linearPercentile: no values");
  std::sort(values.begin(), values.end());
  const double position = p / 100.0 * static_cast<double>(values.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(position));
  if (lo + 1 >= values.size()) return values.back();
  const double fraction = position - static_cast<double>(lo);
  return values[lo] + fraction * (values[lo + 1] - values[lo]);
}

RowMatrix standardizedColumns(const RowMatrix& m) {
  RowMatrix out = m;
  for (long c = 0; c < m.cols(); ++c) {
    const double mean = m.col(c).mean();
    const double sd = std::sqrt((m.col(c).array() - mean).square().mean());
    if (sd > 0.0)
      out.col(c) = (m.col(c).array() - mean) / sd;
    else
      out.col(c).setZero();
  }
  return out;
}

DemInfResult demInfEpisodeScores(const RowMatrix& zs, const RowMatrix& za,
                                 const std::vector<int>& episodeOf, int episodes,
                                 const DemInfParams& params) {
  const long n = zs.rows();
  if (za.rows() != n || static_cast<long>(episodeOf.size()) != n)
    throw std::invalid_argument("demInfEpisodeScores: " + std::to_string(n) + " state rows, " +
                                std::to_string(za.rows()) + " action rows, " +
                                std::to_string(episodeOf.size()) + " episode indices");
  if (params.ks.empty() || params.repeats < 1 || params.batchSize < 2)
    throw std::invalid_argument("demInfEpisodeScores: needs ks, repeats >= 1, batch size >= 2");
  const int kMax = *std::max_element(params.ks.begin(), params.ks.end());
  if (n < kMax + 1)
    throw std::invalid_argument("demInfEpisodeScores: " + std::to_string(n) +
                                " samples; k = " + std::to_string(kMax) + " needs at least " +
                                std::to_string(kMax + 1));
  for (int e : episodeOf)
    if (e < 0 || e >= episodes)
      throw std::invalid_argument("demInfEpisodeScores: episode index " + std::to_string(e) +
                                  " outside [0, " + std::to_string(episodes) + ")");

  DemInfResult result;
  result.batchSize = std::min(params.batchSize, n);
  const long batchSize = result.batchSize;
  // The reference streams `repeats` shuffled passes back to back and cuts the stream into full
  // batches (drop_remainder), so a batch may straddle two passes.
  std::mt19937 g(params.seed);
  std::vector<long> stream;
  stream.reserve(static_cast<std::size_t>(n) * params.repeats);
  for (int r = 0; r < params.repeats; ++r) {
    const std::vector<long> pass = shuffled(n, g);
    stream.insert(stream.end(), pass.begin(), pass.end());
  }
  result.batches = static_cast<long>(stream.size()) / batchSize;

  const IntegerDigamma psi(std::max<long>(batchSize, kMax));
  double constant = 0.0;  // mean over k of ψ(k), plus ψ(B)
  for (int k : params.ks) constant += psi(k);
  constant = constant / static_cast<double>(params.ks.size()) + psi(batchSize);

  std::vector<double> scores;
  std::vector<int> scoreEpisode;
  for (long b = 0; b < result.batches; ++b) {
    const std::vector<long> rows(stream.begin() + b * batchSize,
                                 stream.begin() + (b + 1) * batchSize);
    const RowMatrix c = ksgContributions(gatherRows(zs, rows), gatherRows(za, rows), params.ks);
    for (long i = 0; i < batchSize; ++i) {
      const double mean = c.row(i).mean();
      if (!std::isfinite(mean)) {
        ++result.undefinedScores;
        continue;
      }
      scores.push_back(mean - constant);
      scoreEpisode.push_back(episodeOf[rows[i]]);
    }
  }
  result.scores = static_cast<long>(scores.size());
  result.episodeScores = Eigen::VectorXd::Constant(episodes, std::nan(""));
  if (scores.empty()) return result;

  const double lo = linearPercentile(scores, params.clipLowPercentile);
  const double hi = linearPercentile(scores, params.clipHighPercentile);
  for (double& s : scores) s = std::clamp(s, lo, hi);
  const double mean = std::accumulate(scores.begin(), scores.end(), 0.0) / scores.size();
  double var = 0.0;
  for (double s : scores) var += (s - mean) * (s - mean);
  const double sd = std::sqrt(var / scores.size());
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(episodes), count = Eigen::VectorXd::Zero(episodes);
  for (std::size_t i = 0; i < scores.size(); ++i) {
    sum[scoreEpisode[i]] += sd > 0.0 ? (scores[i] - mean) / sd : 0.0;
    count[scoreEpisode[i]] += 1.0;
  }
  for (int e = 0; e < episodes; ++e)
    if (count[e] > 0) result.episodeScores[e] = sum[e] / count[e];
  return result;
}

}  // namespace synil
