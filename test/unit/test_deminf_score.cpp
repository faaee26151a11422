// DemInf's per-episode score over KSG contributions: numpy's percentile, the batch arithmetic,
// the standardisation, episodes whose actions carry no information about their states ranked
// below those whose actions do, undefined samples dropped, and the same seed giving the same bits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "synil/core/portable_random.h"
#include "synil/eval/deminf_score.h"
#include "synil/eval/ksg.h"

namespace synil {
namespace {

// `informative` episodes act a = tanh(W s) + small noise; the others draw a independently of s
// with about the same spread. 2-D states, 2-D actions.
struct Samples {
  RowMatrix s, a;
  std::vector<int> episodeOf;
  int episodes = 0;
};

Samples mixedEpisodes(int informative, int noisy, long steps, std::uint32_t seed) {
  std::mt19937 g(seed);
  Samples out;
  out.episodes = informative + noisy;
  const long n = out.episodes * steps;
  out.s.resize(n, 2);
  out.a.resize(n, 2);
  long row = 0;
  for (int e = 0; e < out.episodes; ++e)
    for (long t = 0; t < steps; ++t, ++row) {
      const double s0 = detail::normal(g), s1 = detail::normal(g);
      out.s.row(row) << s0, s1;
      if (e < informative)
        out.a.row(row) << std::tanh(s0 + 0.5 * s1) + 0.05 * detail::normal(g),
            std::tanh(s1 - 0.3 * s0) + 0.05 * detail::normal(g);
      else
        out.a.row(row) << 0.6 * detail::normal(g), 0.6 * detail::normal(g);
      out.episodeOf.push_back(e);
    }
  return out;
}

TEST(LinearPercentile, MatchesNumpysDefault) {
  // numpy.percentile([4, 1, 3, 2], q) for q = 0, 1, 50, 99, 100
  const std::vector<double> v{4, 1, 3, 2};
  EXPECT_DOUBLE_EQ(linearPercentile(v, 0), 1.0);
  EXPECT_DOUBLE_EQ(linearPercentile(v, 1), 1.03);
  EXPECT_DOUBLE_EQ(linearPercentile(v, 50), 2.5);
  EXPECT_DOUBLE_EQ(linearPercentile(v, 99), 3.97);
  EXPECT_DOUBLE_EQ(linearPercentile(v, 100), 4.0);
}

TEST(StandardizedColumns, MeanZeroUnitVarianceConstantToZero) {
  RowMatrix m(4, 2);
  m << 1, 5, 2, 5, 3, 5, 6, 5;
  const RowMatrix z = standardizedColumns(m);
  EXPECT_NEAR(z.col(0).mean(), 0.0, 1e-15);
  EXPECT_NEAR(z.col(0).squaredNorm() / 4.0, 1.0, 1e-14);
  EXPECT_EQ(z.col(1).cwiseAbs().maxCoeff(), 0.0);
}

// One batch holding every sample once: each score is the sample's mean KSG contribution less
// the constant mean ψ(k) + ψ(n), clipped at numpy's 1st/99th percentiles, standardised, and
// averaged per episode, here recomputed from ksgContributions.
TEST(DemInf, OneFullBatchIsTheClippedStandardisedContribution) {
  const Samples d = mixedEpisodes(3, 3, 40, 2);
  DemInfParams params;
  params.repeats = 1;
  const DemInfResult r = demInfEpisodeScores(d.s, d.a, d.episodeOf, d.episodes, params);
  ASSERT_EQ(r.batchSize, 240);
  ASSERT_EQ(r.batches, 1);
  ASSERT_EQ(r.scores, 240);
  EXPECT_EQ(r.undefinedScores, 0);

  const RowMatrix c = ksgContributions(d.s, d.a, {5, 6, 7});
  const IntegerDigamma psi(240);
  const double constant = (psi(5) + psi(6) + psi(7)) / 3.0 + psi(240);
  std::vector<double> scores;
  for (long i = 0; i < c.rows(); ++i) scores.push_back(c.row(i).mean() - constant);
  const double lo = linearPercentile(scores, 1), hi = linearPercentile(scores, 99);
  double mean = 0.0, var = 0.0;
  for (double& s : scores) s = std::clamp(s, lo, hi), mean += s / 240.0;
  for (double s : scores) var += (s - mean) * (s - mean) / 240.0;
  for (int e = 0; e < d.episodes; ++e) {
    double sum = 0.0;
    for (long t = 0; t < 40; ++t) sum += (scores[e * 40 + t] - mean) / std::sqrt(var);
    EXPECT_NEAR(r.episodeScores[e], sum / 40.0, 1e-12) << e;
  }
  // Standardised: the episodes (equal lengths here) average to 0.
  EXPECT_NEAR(r.episodeScores.mean(), 0.0, 1e-12);
}

// What DemInf is for: an episode whose actions follow its states shares more information than
// one whose actions are noise, in batches smaller than the data, over repeated passes.
TEST(DemInf, InformativeEpisodesOutrankNoisyOnes) {
  const Samples d = mixedEpisodes(6, 6, 60, 4);
  DemInfParams params;
  params.batchSize = 256;
  params.seed = 9;
  const DemInfResult r = demInfEpisodeScores(d.s, d.a, d.episodeOf, d.episodes, params);
  EXPECT_EQ(r.batchSize, 256);
  EXPECT_EQ(r.batches, 4 * 720 / 256);  // the stream's remainder is dropped
  EXPECT_EQ(r.scores + r.undefinedScores, r.batches * 256);
  const double worstInformative = r.episodeScores.head(6).minCoeff();
  const double bestNoisy = r.episodeScores.tail(6).maxCoeff();
  EXPECT_GT(worstInformative, bestNoisy) << r.episodeScores.transpose();
}

TEST(DemInf, SameSeedSameBitsOtherSeedOtherBatches) {
  const Samples d = mixedEpisodes(3, 3, 50, 6);
  DemInfParams params;
  params.batchSize = 64;
  params.seed = 123;
  const DemInfResult a = demInfEpisodeScores(d.s, d.a, d.episodeOf, d.episodes, params);
  const DemInfResult b = demInfEpisodeScores(d.s, d.a, d.episodeOf, d.episodes, params);
  for (int e = 0; e < d.episodes; ++e) EXPECT_EQ(a.episodeScores[e], b.episodeScores[e]);
  params.seed = 124;
  const DemInfResult c = demInfEpisodeScores(d.s, d.a, d.episodeOf, d.episodes, params);
  EXPECT_NE((a.episodeScores - c.episodeScores).cwiseAbs().maxCoeff(), 0.0);
}

// An idle stretch (the same state and action many times) has ε = 0: its scores are dropped
// and counted, the episode is still scored from what remains.
TEST(DemInf, CoincidentSamplesAreDroppedAndCounted) {
  Samples d = mixedEpisodes(2, 2, 30, 8);
  for (long t = 0; t < 12; ++t) d.s.row(t).setZero(), d.a.row(t).setZero();
  DemInfParams params;
  params.repeats = 1;
  const DemInfResult r = demInfEpisodeScores(d.s, d.a, d.episodeOf, d.episodes, params);
  EXPECT_EQ(r.undefinedScores, 12);
  EXPECT_EQ(r.scores, 120 - 12);
  EXPECT_TRUE(r.episodeScores.allFinite());
}

TEST(DemInf, BadArgumentsThrow) {
  const Samples d = mixedEpisodes(1, 1, 3, 1);
  EXPECT_THROW(demInfEpisodeScores(d.s, d.a, d.episodeOf, d.episodes), std::invalid_argument);
  const Samples ok = mixedEpisodes(1, 1, 20, 1);
  std::vector<int> wrong = ok.episodeOf;
  wrong[0] = 5;
  EXPECT_THROW(demInfEpisodeScores(ok.s, ok.a, wrong, ok.episodes), std::invalid_argument);
  EXPECT_THROW(demInfEpisodeScores(ok.s, ok.a.topRows(10), ok.episodeOf, ok.episodes),
               std::invalid_argument);
}

}  // namespace
}  // namespace synil
