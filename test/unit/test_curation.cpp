// synil_curate's selection: the ranking names, the keep count (rounding) and every rule error,
// the tie rule, unscored episodes, the seeded random ranking, the user's scores file and each of
// its errors, and the per-episode list.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <set>

#include "synil/core/normalizer.h"
#include "synil/eval/curation.h"
#include "test_util.h"

namespace synil {
namespace {

using synil_test::inputErrorOf;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(RankingSpec, NamesAndErrors) {
  EXPECT_EQ(parseRankingSpec("mean_xi").kind, RankingSpec::kEpisode);
  EXPECT_EQ(parseRankingSpec("mean_squared_jerk").kind, RankingSpec::kEpisode);
  EXPECT_EQ(parseRankingSpec("doctor_score").kind, RankingSpec::kDoctor);
  EXPECT_EQ(parseRankingSpec("duration_longer_first").kind, RankingSpec::kDurationLongerFirst);
  EXPECT_TRUE(contains(knownRankingNames(), "duration_longer_first"));
  EXPECT_EQ(parseRankingSpec("ssrr_reward_sum").kind, RankingSpec::kReward);
  const RankingSpec random = parseRankingSpec("random:42");
  EXPECT_EQ(random.kind, RankingSpec::kRandom);
  EXPECT_EQ(random.seed, 42u);
  const RankingSpec file = parseRankingSpec("file:my scores.csv");
  EXPECT_EQ(file.kind, RankingSpec::kFile);
  EXPECT_EQ(file.path, "my scores.csv");
  const std::string unknown = inputErrorOf([] { parseRankingSpec("mean_chi"); });
  EXPECT_TRUE(contains(unknown, "unknown ranking 'mean_chi'")) << unknown;
  EXPECT_TRUE(contains(unknown, "random:SEED, file:CSV")) << unknown;
  for (const char* peer : {"mutual_information", "sparc", "compatibility", "bc_loss", "action_std"})
    EXPECT_EQ(parseRankingSpec(peer).kind, RankingSpec::kPeer) << peer;
  const std::string misspelt = inputErrorOf([] { parseRankingSpec("compatibilty"); });
  EXPECT_TRUE(contains(misspelt, "unknown ranking 'compatibilty'")) << misspelt;
  EXPECT_TRUE(contains(misspelt, "mutual_information, sparc, compatibility, bc_loss, action_std"))
      << misspelt;
  EXPECT_FALSE(isPeerRanking("mutual_information_raw"));  // synil_peer_scores only
  EXPECT_TRUE(contains(inputErrorOf([] { parseRankingSpec("random:x"); }), "non-negative integer"));
  EXPECT_TRUE(contains(inputErrorOf([] { parseRankingSpec("random:"); }), "non-negative integer"));
  EXPECT_TRUE(contains(inputErrorOf([] { parseRankingSpec("file:"); }), "needs a path"));
}

CurationRule fraction(double f) {
  CurationRule r;
  r.byFraction = true;
  r.keepFraction = f;
  return r;
}

CurationRule drop(long k) {
  CurationRule r;
  r.byDrop = true;
  r.drop = k;
  return r;
}

TEST(KeptCount, RulesAndTheirErrors) {
  EXPECT_EQ(keptCount(fraction(0.5), 3), 2);
  EXPECT_EQ(keptCount(fraction(1.0), 4), 4);
  EXPECT_EQ(keptCount(fraction(1e-9), 4), 1);
  EXPECT_EQ(keptCount(drop(0), 4), 4);
  EXPECT_EQ(keptCount(drop(3), 4), 1);
  EXPECT_TRUE(contains(inputErrorOf([] { keptCount(fraction(0.0), 4); }), "must be in (0, 1]"));
  EXPECT_TRUE(
      contains(inputErrorOf([] { keptCount(fraction(1.5), 4); }), "must be in (0, 1], got 1.5"));
  EXPECT_TRUE(contains(inputErrorOf([] { keptCount(fraction(-0.2), 4); }), "must be in (0, 1]"));
  const std::string all = inputErrorOf([] { keptCount(drop(4), 4); });
  EXPECT_TRUE(contains(all, "--drop 4: the dataset has only 4 episodes")) << all;
  EXPECT_TRUE(contains(inputErrorOf([] { keptCount(drop(-1), 4); }), "must be >= 0"));
  EXPECT_TRUE(contains(inputErrorOf([] { keptCount(CurationRule{}, 4); }), "exactly one"));
  CurationRule both = fraction(0.5);
  both.byDrop = true;
  EXPECT_TRUE(contains(inputErrorOf([&] { keptCount(both, 4); }), "exactly one"));
}

const std::vector<std::string> kNames{"a", "b", "c", "d", "e"};

TEST(SelectEpisodes, TiesKeepDatasetOrder) {
  // b, c, e tie at 5: they rank 1, 2, 3 in dataset order; a (2) 4th, d (1) 5th.
  const EpisodeRanking r{"score", true, {2, 5, 5, 1, 5}};
  const EpisodeSelection s = selectEpisodes(r, kNames, fraction(0.4));  // 2 of 5
  EXPECT_EQ(s.kept, 2);
  std::vector<long> ranks;
  for (const RankedEpisode& e : s.episodes) ranks.push_back(e.rank);
  EXPECT_EQ(ranks, (std::vector<long>{4, 1, 2, 5, 3}));
  EXPECT_EQ(s.keptIndices(), (std::vector<int>{1, 2}));
  EXPECT_EQ(s.episodes[0].name, "a");
  EXPECT_EQ(s.episodes[1].value, 5.0);
}

TEST(SelectEpisodes, LowerIsBetterAndUnscoredLast) {
  // Duration-like: lower = better; c has no value (no valid window) and ranks last.
  const EpisodeRanking r{"duration", false, {30, 10, std::nan(""), 20, 10}};
  const EpisodeSelection s = selectEpisodes(r, kNames, drop(2));
  EXPECT_EQ(s.kept, 3);
  std::vector<long> ranks;
  for (const RankedEpisode& e : s.episodes) ranks.push_back(e.rank);
  EXPECT_EQ(ranks, (std::vector<long>{4, 1, 5, 3, 2}));
  EXPECT_EQ(s.keptIndices(), (std::vector<int>{1, 3, 4}));
  const std::string csv = selectionCsv(s);
  EXPECT_EQ(csv,
            "episode,value,rank,status\na,30,4,dropped\nb,10,1,kept\nc,,5,dropped\n"
            "d,20,3,kept\ne,10,2,kept\n");
}

// Episodes of the given lengths (2 state columns, 1 action, seeded noise): only their steps
// matter to a length ranking.
Dataset episodesOfLengths(const std::vector<long>& lengths) {
  Dataset data;
  data.stateDim = 2;
  data.actionDim = 1;
  data.stateNames = {"s_0", "s_1"};
  data.actionNames = {"a_0"};
  std::mt19937 generator(7);
  std::normal_distribution<double> noise;
  for (std::size_t i = 0; i < lengths.size(); ++i) {
    Episode e;
    e.name = "ep" + std::to_string(i);
    e.states.resize(lengths[i], 2);
    e.actions.resize(lengths[i], 1);
    for (long t = 0; t < lengths[i]; ++t)
      e.states(t, 0) = noise(generator), e.states(t, 1) = noise(generator),
                  e.actions(t, 0) = noise(generator);
    data.episodes.push_back(e);
  }
  return data;
}

std::vector<std::string> namesOf(const Dataset& data) {
  std::vector<std::string> names;
  for (const Episode& e : data.episodes) names.push_back(e.name);
  return names;
}

TEST(DurationLongerFirst, HandWorkedSelectionWithTies) {
  // Lengths 30, 50, 10, 50, 20, 40, 10. Longer first: ep1 and ep3 tie at 50 (dataset order: ep1
  // first), then ep5 (40), ep0 (30), ep4 (20), and ep2, ep6 tie at 10 (ep2 first).
  const Dataset data = episodesOfLengths({30, 50, 10, 50, 20, 40, 10});
  const EpisodeRanking r = durationLongerFirstRanking(data);
  EXPECT_EQ(r.name, "duration_longer_first");
  EXPECT_TRUE(r.higherIsBetter);
  EXPECT_EQ(r.unscored(), 0);
  const std::vector<std::string> names = namesOf(data);
  std::vector<long> ranks;
  for (const RankedEpisode& e : selectEpisodes(r, names, fraction(0.5)).episodes)
    ranks.push_back(e.rank);
  EXPECT_EQ(ranks, (std::vector<long>{4, 1, 6, 2, 5, 3, 7}));
  // 0.5 x 7 = 3.5 rounds up to 4; 0.333 x 7 = 2.331 to 2; 0.667 x 7 = 4.669 to 5.
  EXPECT_EQ(selectEpisodes(r, names, fraction(0.5)).keptIndices(), (std::vector<int>{0, 1, 3, 5}));
  EXPECT_EQ(selectEpisodes(r, names, fraction(0.333)).keptIndices(), (std::vector<int>{1, 3}));
  EXPECT_EQ(selectEpisodes(r, names, fraction(0.667)).keptIndices(),
            (std::vector<int>{0, 1, 3, 4, 5}));
  // The tie at the cut: keeping 1 of the two 50-step episodes keeps the earlier one.
  EXPECT_EQ(selectEpisodes(r, names, drop(6)).keptIndices(), (std::vector<int>{1}));
  const std::string csv = selectionCsv(selectEpisodes(r, names, drop(6)));
  EXPECT_EQ(csv.rfind("episode,value,rank,status\nep0,30,4,dropped\nep1,50,1,kept\n", 0), 0u)
      << csv;
}

TEST(DurationLongerFirst, TheComplementOrderOfDurationWithoutTies) {
  // 40 distinct lengths in a seeded shuffled order; duration as synil_validate computes it.
  std::vector<long> lengths(40);
  std::iota(lengths.begin(), lengths.end(), 3);
  std::shuffle(lengths.begin(), lengths.end(), std::mt19937(11));
  const Dataset data = episodesOfLengths(lengths);
  const std::vector<std::string> names = namesOf(data);
  const std::vector<EpisodeRanking> all = episodeRankings(data, computeStats(data), {});
  const auto duration = std::find_if(all.begin(), all.end(),
                                     [](const EpisodeRanking& r) { return r.name == "duration"; });
  ASSERT_NE(duration, all.end());
  const EpisodeRanking longer = durationLongerFirstRanking(data);
  const long n = static_cast<long>(names.size());
  const EpisodeSelection shortSel = selectEpisodes(*duration, names, drop(0));
  const EpisodeSelection longSel = selectEpisodes(longer, names, drop(0));
  for (long i = 0; i < n; ++i)
    EXPECT_EQ(longSel.episodes[i].rank, n + 1 - shortSel.episodes[i].rank) << names[i];
  // For every k, the k kept longer first are exactly the k that shorter first drops.
  for (long k = 1; k < n; ++k) {
    const std::vector<int> keptLong = selectEpisodes(longer, names, drop(n - k)).keptIndices();
    const std::vector<int> keptShort = selectEpisodes(*duration, names, drop(k)).keptIndices();
    std::vector<int> complement;
    for (int i = 0; i < n; ++i)
      if (!std::binary_search(keptShort.begin(), keptShort.end(), i)) complement.push_back(i);
    EXPECT_EQ(keptLong, complement) << "k " << k;
  }
}

TEST(RandomRanking, SeededAndUniform) {
  const EpisodeRanking a = randomRanking(50, 3, "random:3");
  const EpisodeRanking b = randomRanking(50, 3, "random:3");
  const EpisodeRanking c = randomRanking(50, 4, "random:4");
  EXPECT_EQ(a.values, b.values);
  EXPECT_NE(a.values, c.values);
  EXPECT_EQ(a.name, "random:3");
  std::set<double> distinct(a.values.begin(), a.values.end());
  EXPECT_EQ(distinct.size(), 50u);
  for (double v : a.values) EXPECT_TRUE(v >= 0.0 && v < 1.0);
}

TEST(ScoresFile, ReadsAndNamesEveryProblem) {
  const synil_test::TempDir dir("synil_curation_scores");
  auto write = [&](const std::string& text) {
    synil_test::writeFile(dir.file("s.csv"), text);
    return dir.file("s.csv");
  };
  const std::vector<std::string> names{"a", "b", "c"};
  const EpisodeRanking r = rankingFromCsv(write("episode,score\nc,3\na,1.5\nb,-2\n"), names, "f");
  EXPECT_EQ(r.values, (std::vector<double>{1.5, -2, 3}));
  EXPECT_TRUE(r.higherIsBetter);
  const std::string missing =
      inputErrorOf([&] { rankingFromCsv(write("episode,score\nb,1\n"), names, "f"); });
  EXPECT_TRUE(contains(missing, "misses 2 of the dataset's 3 episodes (a, c)")) << missing;
  const std::string unknown =
      inputErrorOf([&] { rankingFromCsv(write("episode,score\nz,1\n"), names, "f"); });
  EXPECT_TRUE(contains(unknown, "s.csv:2: episode 'z' is not in the dataset")) << unknown;
  const std::string twice =
      inputErrorOf([&] { rankingFromCsv(write("episode,score\na,1\nb,2\na,3\n"), names, "f"); });
  EXPECT_TRUE(contains(twice, "s.csv:4: episode 'a' already has a score (line 2)")) << twice;
  const std::string bad =
      inputErrorOf([&] { rankingFromCsv(write("episode,score\na,nan\n"), names, "f"); });
  EXPECT_TRUE(contains(bad, "score 'nan' of episode 'a' is not a finite number")) << bad;
  EXPECT_TRUE(
      contains(inputErrorOf([&] { rankingFromCsv(write("name,value\na,1\n"), names, "f"); }),
               "expected the header 'episode,score'"));
  EXPECT_TRUE(
      contains(inputErrorOf([&] { rankingFromCsv(write("episode,score\na,1,2\n"), names, "f"); }),
               "3 fields"));
  EXPECT_TRUE(contains(inputErrorOf([&] { rankingFromCsv(dir.file("none.csv"), names, "f"); }),
                       "cannot open"));
}

}  // namespace
}  // namespace synil
