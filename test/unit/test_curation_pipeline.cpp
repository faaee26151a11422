// The curation rows end to end: synil_pipeline on a tiny arm profile (12 demos in-process, BC
// only, 2 seeds of 100 steps) with pipeline.curation, run for real through the planner and the
// scheduler. Each curated row (mean xi, duration shorter and longer first, sparc at the rate the
// stage passes, action_std from the plan's synil_peer_scores stage, the oracle) must have
// trained on exactly the episodes synil_curate listed as kept (checked against the demos
// themselves: the kept bags, the training's own count of episodes and transitions, the oracle's
// and both durations' choices; action_std's against its scores and against synil_curate
// --ranking action_std run by hand with the same seed and ensemble), and the gap tables must
// name every row of their fraction; with no IQL row there is no advantage-weight plot.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "synil/data/bag_io.h"
#include "synil/learning/policy.h"
#include "test_util.h"

namespace synil {
namespace {

namespace fs = std::filesystem;
using synil_test::readAll;

constexpr int kDemos = 12;
const std::vector<int> kSeeds{0, 1};
// fraction percent -> kept count, round-half-up(F n): 0.333 * 12 = 3.996 -> 4, 0.667 * 12 -> 8.
const std::map<std::string, size_t> kKept{{"33", 4}, {"67", 8}};
const std::vector<std::string> kRankings{"mean_xi", "duration",   "duration_longer_first",
                                         "sparc",   "action_std", "oracle_tier"};

// The BC ensemble kept tiny (2 folds of 20 steps): the row's plumbing is tested, not its quality.
// action_std, since at 20 steps every member's std is above compatibility's 0.05, so
// compatibility ties on every demo and would keep the first ones whatever the scores.
const char* kCuration = R"(
  curation:
    fractions: [0.333, 0.667]
    rankings: [mean_xi, duration, duration_longer_first, sparc, action_std, "label:tier"]
    peer_seed: 3
    peer_folds: 2
    peer_bc_steps: 20
)";
const char* kPeerArgs = " --peer-seed 3 --peer-folds 2 --peer-bc-steps 20";

struct ListRow {
  std::string episode;
  std::string value;
  bool kept = false;
};

// synil_curate's list: episode,value,rank,status.
std::vector<ListRow> readList(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::vector<ListRow> rows;
  if (!std::getline(in, line) || line != "episode,value,rank,status") return rows;
  while (std::getline(in, line)) {
    std::stringstream cells(line);
    std::string episode, value, rank, status;
    std::getline(cells, episode, ',');
    std::getline(cells, value, ',');
    std::getline(cells, rank, ',');
    std::getline(cells, status, ',');
    rows.push_back({episode, value, status == "kept"});
  }
  return rows;
}

class CurationPipelineTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<synil_test::TempDir>("synil_curation_pipeline_test");
    const std::string root = dir_->path();
    // The tiny profile, shortened further (no learning-curve rollouts beyond one point).
    std::string text = readAll(std::string(SYNIL_SOURCE_DIR) + "/test/data/tiny_pipeline.yaml");
    for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
             {"steps: 200", "steps: 100"},
             {"eval_episodes: 3", "eval_episodes: 2"},
             {"curve_episodes: 2", "curve_episodes: 1"}}) {
      const size_t at = text.find(from);
      ASSERT_NE(at, std::string::npos) << from;
      text.replace(at, from.size(), to);
    }
    const std::string profile = root + "/tiny_curation.yaml";
    synil_test::writeFile(profile, text + kCuration);
    const std::string log = root + "/pipeline.log";
    const std::string command = std::string(SYNIL_PIPELINE_BIN) + " --profile " + profile +
                                " --results " + root + " --run-id run --methods bc >" + log +
                                " 2>&1";
    const int status = std::system(command.c_str());
    exitCode_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    out_ = readAll(log);
  }
  static void TearDownTestSuite() { dir_.reset(); }
  static std::string run() { return dir_->path() + "/run"; }

  static std::unique_ptr<synil_test::TempDir> dir_;
  static int exitCode_;
  static std::string out_;
};
std::unique_ptr<synil_test::TempDir> CurationPipelineTest::dir_;
int CurationPipelineTest::exitCode_ = -1;
std::string CurationPipelineTest::out_;

TEST_F(CurationPipelineTest, EveryRowTrainsOnExactlyTheEpisodesItsListKeeps) {
  ASSERT_EQ(exitCode_, 0) << out_;
  EXPECT_NE(out_.find("0 failed or not run"), std::string::npos) << out_;
  const Dataset demos = readSynilBagDirectory(run() + "/demos");
  ASSERT_EQ(static_cast<int>(demos.episodes.size()), kDemos);
  std::map<std::string, const Episode*> byName;
  for (const Episode& e : demos.episodes) byName[e.name] = &e;

  const std::regex loaded(R"(: (\d+) episodes, (\d+) transitions \((\d+) timeout steps)");
  for (const auto& [percent, count] : kKept)
    for (const std::string& ranking : kRankings) {
      const std::string row = "bc_kept" + percent + "_" + ranking;
      SCOPED_TRACE(row);
      // The list names every demo once; `count` of them kept.
      const std::vector<ListRow> list = readList(run() + "/curated/" + row + ".csv");
      ASSERT_EQ(list.size(), byName.size());
      std::set<std::string> kept, dropped;
      for (const ListRow& r : list) {
        ASSERT_TRUE(byName.count(r.episode)) << r.episode;
        (r.kept ? kept : dropped).insert(r.episode);
      }
      ASSERT_EQ(kept.size(), count);
      ASSERT_EQ(kept.size() + dropped.size(), byName.size());

      // The row's training data is the kept bags, byte for byte, and nothing else.
      const std::string keptDir = run() + "/curated/" + row;
      std::set<std::string> bags;
      for (const auto& entry : fs::directory_iterator(keptDir))
        if (entry.path().extension() == ".bag") {
          bags.insert(entry.path().stem().string());
          EXPECT_EQ(readAll(entry.path().string()),
                    readAll(run() + "/demos/" + entry.path().filename().string()));
        }
      EXPECT_EQ(bags, kept);
      const Dataset curated = readSynilBagDirectory(keptDir);
      long keptSteps = 0;
      for (const std::string& name : kept) keptSteps += byName.at(name)->steps();

      for (int seed : kSeeds) {
        const std::string id = row + "_seed" + std::to_string(seed);
        const Policy policy = Policy::load(run() + "/policies/" + id + ".pt");
        EXPECT_EQ(policy.info().trainedOn, keptDir);
        EXPECT_EQ(policy.info().algo, "bc");
        // What the training itself read: the kept episodes and their transitions.
        const std::string log = readAll(run() + "/logs/train_" + id + ".log");
        std::smatch m;
        ASSERT_TRUE(std::regex_search(log, m, loaded)) << log;
        EXPECT_EQ(std::stoul(m[1]), kept.size());
        long curatedSteps = 0;
        for (const Episode& e : curated.episodes) curatedSteps += e.steps();
        // Transitions plus the timeout steps without a next state: every step of the kept ones.
        EXPECT_EQ(std::stol(m[2]) + std::stol(m[3]), curatedSteps);
        EXPECT_EQ(curatedSteps, keptSteps);
        EXPECT_TRUE(fs::exists(run() + "/eval/" + id + ".json"));
      }

      // Two rankings whose choice can be told from the demos themselves.
      if (ranking == "oracle_tier") {
        // 4 demos per tier: the top 1/3 are the better ones, the top 2/3 add the okay ones.
        for (const std::string& name : kept) {
          const std::string tier = byName.at(name)->info.tier;
          EXPECT_TRUE(tier == "better" || (count == 8 && tier == "okay")) << name << " " << tier;
        }
      }
      long longestKept = 0, shortestKept = 1L << 40, longestDropped = 0, shortestDropped = 1L << 40;
      for (const std::string& name : kept) {
        longestKept = std::max(longestKept, byName.at(name)->steps());
        shortestKept = std::min(shortestKept, byName.at(name)->steps());
      }
      for (const std::string& name : dropped) {
        longestDropped = std::max(longestDropped, byName.at(name)->steps());
        shortestDropped = std::min(shortestDropped, byName.at(name)->steps());
      }
      if (ranking == "duration") {
        EXPECT_LE(longestKept, shortestDropped);
      }
      if (ranking == "duration_longer_first") {
        EXPECT_GE(shortestKept, longestDropped);
      }
      if (ranking == "action_std") {
        // The plan's one scoring run wrote every ensemble score; the row kept the `count` best
        // of action_std's (ties: dataset order), with the values of its CSV.
        const std::string dir = run() + "/curated/peer_scores/";
        for (const char* scorer : {"compatibility", "bc_loss", "action_std"})
          EXPECT_TRUE(fs::exists(dir + scorer + ".csv")) << scorer;
        std::vector<std::pair<std::string, double>> scores;
        std::set<double> distinct;
        for (const auto& line : synil_test::readCsv(dir + "action_std.csv")) {
          scores.emplace_back(line.at("episode"), std::stod(line.at("score")));
          distinct.insert(scores.back().second);
        }
        ASSERT_EQ(scores.size(), byName.size());
        EXPECT_GT(distinct.size(), count) << "the scores tie: any selection would pass";
        std::stable_sort(scores.begin(), scores.end(),
                         [](const auto& a, const auto& b) { return a.second > b.second; });
        std::set<std::string> best;
        for (size_t i = 0; i < count; ++i) best.insert(scores[i].first);
        EXPECT_EQ(best, kept);
        for (const ListRow& r : list) {
          const auto it = std::find_if(scores.begin(), scores.end(),
                                       [&](const auto& s) { return s.first == r.episode; });
          EXPECT_EQ(std::stod(r.value), it->second) << r.episode;
        }
        // synil_curate ranking by the peer itself, with the same seed and ensemble: the same
        // list, episode for episode.
        const std::string byHand = dir_->file("by_hand_" + row + ".csv");
        const std::string command =
            fs::path(SYNIL_PIPELINE_BIN).parent_path().string() + "/synil_curate --input " + run() +
            "/demos --ranking action_std" + kPeerArgs + " --keep-fraction " +
            (percent == "33" ? "0.333" : "0.667") + " --list " + byHand + " > /dev/null 2>&1";
        ASSERT_EQ(std::system(command.c_str()), 0) << command;
        const std::vector<ListRow> direct = readList(byHand);
        ASSERT_EQ(direct.size(), list.size());
        for (size_t i = 0; i < list.size(); ++i) {
          EXPECT_EQ(direct[i].episode, list[i].episode);
          EXPECT_EQ(direct[i].kept, list[i].kept) << list[i].episode;
          EXPECT_EQ(std::stod(direct[i].value), std::stod(list[i].value)) << list[i].episode;
        }
        // Both fractions' rows read the one scoring run.
        const std::string curateLog = readAll(run() + "/logs/curate_" + row + ".log");
        EXPECT_NE(curateLog.find("--ranking file:" + dir + "action_std.csv"), std::string::npos)
            << curateLog;
      }
      if (ranking == "sparc") {
        // SPARC of every demo (the arm's 20 Hz passed by the stage): a finite arc length <= 0.
        for (const ListRow& r : list) {
          ASSERT_FALSE(r.value.empty()) << r.episode;
          EXPECT_LE(std::stod(r.value), 0.0) << r.episode;
        }
        const std::string log = readAll(run() + "/logs/curate_" + row + ".log");
        EXPECT_NE(log.find("--ranking sparc"), std::string::npos) << log;
        const std::string command = log.substr(0, log.find('\n') + 1);
        EXPECT_TRUE(command.find("--rate 20 ") != std::string::npos ||
                    command.find("--rate 20\n") != std::string::npos)
            << command;
      }
    }
}

TEST_F(CurationPipelineTest, GapTablesNameEveryRowOfTheirFraction) {
  ASSERT_EQ(exitCode_, 0) << out_;
  const std::string table = readAll(run() + "/table.md");
  for (const auto& [percent, count] : kKept) {
    const std::string gaps = readAll(run() + "/curation/gaps_kept" + percent + ".md");
    SCOPED_TRACE(percent);
    const std::string other = percent == "33" ? "bc_kept67" : "bc_kept33";
    EXPECT_NE(gaps.find("− bc_kept" + percent + "_duration [95 %]"), std::string::npos) << gaps;
    for (const std::string& ranking : kRankings) {
      const std::string row = "| bc_kept" + percent + "_" + ranking + " | ";
      EXPECT_NE(gaps.find(row), std::string::npos) << row << "\n" << gaps;
      EXPECT_NE(table.find(row), std::string::npos) << row;
    }
    EXPECT_EQ(gaps.find(other), std::string::npos) << gaps;
    // Each row against BC and duration: 6 rows x 2 columns less duration against itself.
    EXPECT_NE(gaps.find("11 comparisons in this table"), std::string::npos) << gaps;
  }
  EXPECT_TRUE(fs::exists(run() + "/curation/validate.md"));
  // One synil_peer_scores stage for the ensemble, none for a scorer the profile does not name.
  EXPECT_TRUE(fs::exists(run() + "/stages/peer_scores_bc_ensemble.done"));
  EXPECT_FALSE(fs::exists(run() + "/stages/peer_scores_mutual_information.done"));
  // BC rows only: the advantage-weight plot is not planned, so it neither runs nor fails.
  EXPECT_FALSE(fs::exists(run() + "/stages/plot_weights.done"));
  EXPECT_FALSE(fs::exists(run() + "/weight_distributions.png"));
}

}  // namespace
}  // namespace synil
