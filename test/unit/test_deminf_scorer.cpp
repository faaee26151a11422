// DemInf's scorer end to end on a constructed dataset: two small VAEs, one held-out episode
// share, every episode scored; episodes whose actions follow their states rank above those whose
// actions are noise; the same seed gives the same bits.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "synil/core/errors.h"
#include "synil/core/portable_random.h"
#include "synil/eval/deminf_scorer.h"

namespace synil {
namespace {

Dataset mixedDataset() {
  std::mt19937 g(31);
  Dataset d;
  d.stateDim = 3;
  d.actionDim = 2;
  for (int i = 0; i < 10; ++i) {
    Episode e;
    e.name = "e" + std::to_string(i);
    e.states.resize(60, 3);
    e.actions.resize(60, 2);
    for (long t = 0; t < 60; ++t) {
      const double a = detail::normal(g), b = detail::normal(g);
      e.states.row(t) << a, b, a * b;
      if (i < 5)
        e.actions.row(t) << std::tanh(a + b) + 0.05 * detail::normal(g),
            std::sin(a) - 0.5 * b + 0.05 * detail::normal(g);
      else
        e.actions.row(t) << 0.7 * detail::normal(g), 0.9 * detail::normal(g);
    }
    d.episodes.push_back(std::move(e));
  }
  return d;
}

DemInfScorerParams smallParams() {
  DemInfScorerParams p;
  p.vae.hidden = 64;
  p.vae.maxSteps = 1500;
  p.vae.evalEvery = 250;
  p.vae.patience = 2;
  p.vae.learningRate = 1e-3;
  p.vae.seed = 3;
  p.ksg.batchSize = 200;
  return p;
}

TEST(DemInfScorer, InformativeEpisodesRankFirstAndEveryEpisodeIsScored) {
  const DemInfScorerResult r = demInfScoreDataset(mixedDataset(), smallParams());
  ASSERT_EQ(r.scores.episodeScores.size(), 10);
  EXPECT_TRUE(r.scores.episodeScores.allFinite());
  EXPECT_EQ(r.heldOutEpisodes.size(), 1u);
  EXPECT_LT(r.stateFit.heldOutReconstruction, r.stateFit.heldOutMeanBaseline);
  EXPECT_LT(r.actionFit.heldOutReconstruction, r.actionFit.heldOutMeanBaseline);
  EXPECT_GT(r.scores.episodeScores.head(5).minCoeff(), r.scores.episodeScores.tail(5).maxCoeff())
      << r.scores.episodeScores.transpose();
}

// The phases synil_bench_deminf prints are timed, and only the VAEs train: their phases hold
// the training steps, so each takes longer than the encoding of the same rows.
TEST(DemInfScorer, TimesEachPhase) {
  const DemInfScorerResult r = demInfScoreDataset(mixedDataset(), smallParams());
  const DemInfTimings& t = r.timings;
  for (const PhaseSeconds* s : {&t.stateVae, &t.actionVae, &t.encode, &t.ksg}) {
    EXPECT_GT(s->wall, 0.0);
    EXPECT_GE(s->cpu, 0.0);
  }
  EXPECT_GT(t.stateVae.wall, t.encode.wall);
  EXPECT_GT(t.actionVae.wall, t.encode.wall);
}

TEST(DemInfScorer, SameSeedSameBits) {
  DemInfScorerParams p = smallParams();
  p.vae.maxSteps = 300;
  const Dataset d = mixedDataset();
  const DemInfScorerResult a = demInfScoreDataset(d, p), b = demInfScoreDataset(d, p);
  EXPECT_EQ((a.scores.episodeScores - b.scores.episodeScores).cwiseAbs().maxCoeff(), 0.0);
}

TEST(DemInfScorer, OneEpisodeIsAnInputError) {
  Dataset d = mixedDataset();
  d.episodes.resize(1);
  EXPECT_THROW(demInfScoreDataset(d, smallParams()), InputError);
}

}  // namespace
}  // namespace synil
