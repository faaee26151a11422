// synil_curate as a user runs it: a D4RL file (h5py-written, with the extras real ones carry)
// curated by the user's own scores and by duration both ways, its rows checked byte for byte with
// h5py; a robomimic file given a filter key that h5py reads with the right demos and that synil
// reads back (the input untouched; --in-place); a directory of bags whose kept bags are the same
// bytes; and every named error.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "synil/data/bag_io.h"
#include "synil/data/dataset_io.h"
#include "synil/io/hdf5_io.h"
#include "test_util.h"

namespace synil {
namespace {

namespace fs = std::filesystem;
using synil_test::RunResult;

const std::string kScript = std::string(SYNIL_SOURCE_DIR) + "/test/scripts/check_curated_hdf5.py";

std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

RunResult curate(const synil_test::TempDir& dir, const std::string& args) {
  return synil_test::runCapture(std::string(SYNIL_CURATE_BIN) + " " + args, dir.path());
}

RunResult python(const synil_test::TempDir& dir, const std::string& args) {
  return synil_test::runCapture(std::string(SYNIL_PYTHON) + " " + kScript + " " + args, dir.path());
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Episodes of 25 + 3 i steps with smooth motion, arm-free dimensions.
Dataset smallDataset(int episodes) {
  Dataset d;
  d.stateDim = 3;
  d.actionDim = 2;
  for (int i = 0; i < episodes; ++i) {
    Episode e;
    e.name = "run_" + std::to_string(i);
    const long T = 25 + 3 * ((i * 7) % episodes);
    e.states.resize(T, 3);
    e.actions.resize(T, 2);
    for (long t = 0; t < T; ++t) {
      for (int k = 0; k < 3; ++k) e.states(t, k) = std::sin(0.1 * (i + 1) * t + k) + 0.01 * k * t;
      for (int k = 0; k < 2; ++k) e.actions(t, k) = std::cos(0.2 * t + i * k);
    }
    e.finalState = e.states.row(T - 1).array() + 0.1;
    e.info.tier = i % 2 ? "better" : "worse";
    e.info.operatorId = i % 2 ? "better_operator_1" : "worse_operator_1";
    d.episodes.push_back(std::move(e));
  }
  return d;
}

TEST(SynilCurateCli, D4rlRowsAreTheSelectedEpisodesByteForByte) {
  const synil_test::TempDir dir("synil_curate_d4rl");
  const std::string in = dir.file("in.hdf5"), out = dir.file("out.hdf5");
  ASSERT_EQ(python(dir, "make-d4rl " + in).exitCode, 0);
  // Episodes of 6, 4, 5, 3 rows (rows 0-5, 6-9, 10-14, 15-17); the user's scores keep 0 and 2.
  synil_test::writeFile(dir.file("scores.csv"),
                        "episode,score\nepisode_0,3\nepisode_1,1\nepisode_2,2\nepisode_3,0\n");
  const RunResult r = curate(dir, "--input " + in + " --ranking file:" + dir.file("scores.csv") +
                                      " --keep-fraction 0.5 --output " + out);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "kept 2 of 4 episodes by file:")) << r.out;
  const RunResult check = python(dir, "d4rl " + in + " " + out + " 0:6,10:5");
  EXPECT_EQ(check.exitCode, 0) << check.out << check.err;
  EXPECT_TRUE(contains(check.out, "curated hdf5 check passed")) << check.out;
  // synil reads the kept episodes back as they were.
  const Dataset all = loadDataset(in), kept = loadDataset(out);
  ASSERT_EQ(kept.episodes.size(), 2u);
  Episode second = all.episodes[2];
  second.name = "episode_1";  // renumbered in the new file
  synil_test::expectSameEpisode(kept.episodes[0], all.episodes[0]);
  synil_test::expectSameEpisode(kept.episodes[1], second);
  // The list: every episode with value, rank and status.
  const auto rows = synil_test::readCsv(out + ".curation.csv");
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[1].at("episode"), "episode_1");
  EXPECT_EQ(rows[1].at("value"), "1");
  EXPECT_EQ(rows[1].at("rank"), "3");
  EXPECT_EQ(rows[1].at("status"), "dropped");
  EXPECT_EQ(rows[2].at("status"), "kept");
  // A second run never overwrites.
  const RunResult again =
      curate(dir, "--input " + in + " --ranking duration --drop 1 --output " + out);
  EXPECT_EQ(again.exitCode, 2);
  EXPECT_TRUE(contains(again.err, "exists; synil_curate never overwrites")) << again.err;
  // Duration (shorter first), drop 1: the longest (episode 0) goes; rows 6-17 stay.
  const std::string shorter = dir.file("shorter.hdf5");
  ASSERT_EQ(
      curate(dir, "--input " + in + " --ranking duration --drop 1 --output " + shorter).exitCode,
      0);
  EXPECT_EQ(python(dir, "d4rl " + in + " " + shorter + " 6:12").exitCode, 0);
  // Longer first, keep 0.5 (2 of 4): the 6- and 5-row episodes 0 and 2, rows 0-5 and 10-14; the
  // list's values are the steps.
  const std::string longer = dir.file("longer.hdf5");
  const RunResult l =
      curate(dir, "--input " + in +
                      " --ranking duration_longer_first --keep-fraction 0.5 --output " + longer);
  ASSERT_EQ(l.exitCode, 0) << l.err;
  EXPECT_TRUE(contains(l.out, "kept 2 of 4 episodes by duration_longer_first")) << l.out;
  EXPECT_EQ(python(dir, "d4rl " + in + " " + longer + " 0:6,10:5").exitCode, 0);
  const auto longerRows = synil_test::readCsv(longer + ".curation.csv");
  ASSERT_EQ(longerRows.size(), 4u);
  const std::vector<std::string> steps{"6", "4", "5", "3"}, ranks{"1", "3", "2", "4"};
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(longerRows[i].at("value"), steps[i]) << i;
    EXPECT_EQ(longerRows[i].at("rank"), ranks[i]) << i;
  }
}

TEST(SynilCurateCli, RobomimicFilterKeyThatH5pyAndSynilRead) {
  const synil_test::TempDir dir("synil_curate_robomimic");
  const std::string in = dir.file("in.hdf5"), out = dir.file("out.hdf5");
  const Dataset d = smallDataset(12);  // demo_10, demo_11: numeric order matters
  writeRobomimicHdf5(in, d);
  const std::string before = readBytes(in);
  // Duration keep 0.25 of 12 = 3: the three shortest (ties in dataset order).
  std::vector<std::pair<long, int>> bySteps;
  for (int i = 0; i < 12; ++i) bySteps.push_back({d.episodes[i].steps(), i});
  std::stable_sort(bySteps.begin(), bySteps.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<int> keep{bySteps[0].second, bySteps[1].second, bySteps[2].second};
  std::sort(keep.begin(), keep.end());
  std::string demos;
  for (int i : keep) demos += (demos.empty() ? "" : ",") + std::string("demo_") + std::to_string(i);
  const RunResult r =
      curate(dir, "--input " + in + " --ranking duration --keep-fraction 0.25 --output " + out +
                      " --mask-name short3");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "filter key mask/short3")) << r.out;
  const RunResult check = python(dir, "robomimic " + in + " " + out + " short3 " + demos);
  EXPECT_EQ(check.exitCode, 0) << check.out << check.err;
  EXPECT_EQ(readBytes(in), before);  // the input is never touched without --in-place
  DatasetLoadOptions load;
  load.filterKey = "short3";
  const Dataset kept = loadDataset(out, load);
  ASSERT_EQ(kept.episodes.size(), 3u);
  for (int j = 0; j < 3; ++j) synil_test::expectSameEpisode(kept.episodes[j], d.episodes[keep[j]]);
  // In place: the key is added to the file given; the same key again is a named error.
  const std::string copy = dir.file("copy.hdf5");
  fs::copy_file(in, copy);
  const RunResult inPlace =
      curate(dir, "--input " + copy +
                      " --ranking duration --keep-fraction 0.25 --in-place --mask-name "
                      "short3");
  ASSERT_EQ(inPlace.exitCode, 0) << inPlace.err;
  EXPECT_EQ(python(dir, "robomimic " + in + " " + copy + " short3 " + demos).exitCode, 0);
  EXPECT_TRUE(synil_test::exists(copy + ".short3.curation.csv"));
  const RunResult twice =
      curate(dir, "--input " + copy + " --ranking duration --drop 2 --in-place --mask-name short3");
  EXPECT_EQ(twice.exitCode, 2);
  EXPECT_TRUE(contains(twice.err, "mask/short3 exists already")) << twice.err;
}

TEST(SynilCurateCli, BagsAreCopiedByteForByte) {
  const synil_test::TempDir dir("synil_curate_bags");
  const std::string d4rl = dir.file("d.hdf5"), bags = dir.file("bags"), out = dir.file("kept");
  writeD4rlHdf5(d4rl, smallDataset(6));
  ASSERT_EQ(synil_test::runCapture(std::string(SYNIL_CONVERT_BIN) + " --input " + d4rl +
                                       " --output " + bags + " --to bags",
                                   dir.path())
                .exitCode,
            0);
  const Dataset all = loadDataset(bags);
  ASSERT_EQ(all.episodes.size(), 6u);
  synil_test::writeFile(dir.file("scores.csv"), [&] {
    std::string text = "episode,score\n";
    for (std::size_t i = 0; i < all.episodes.size(); ++i)
      text += all.episodes[i].name + "," + std::to_string(i % 3) + "\n";  // ties: 0 1 2 0 1 2
    return text;
  }());
  // Drop 2: the two scored 0 (episodes 0 and 3) go; of the rest nothing ties at the cut.
  const RunResult r = curate(dir, "--input " + bags + " --ranking file:" + dir.file("scores.csv") +
                                      " --drop 2 --output " + out);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  std::vector<std::string> copied;
  for (const auto& entry : fs::directory_iterator(out))
    if (entry.path().extension() == ".bag") copied.push_back(entry.path().filename().string());
  std::sort(copied.begin(), copied.end());
  std::vector<std::string> expected;
  for (int i : {1, 2, 4, 5}) expected.push_back(all.episodes[i].name + ".bag");
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(copied, expected);
  for (const std::string& name : copied)
    EXPECT_EQ(readBytes(out + "/" + name), readBytes(bags + "/" + name)) << name;
  const auto rows = synil_test::readCsv(out + "/curation.csv");
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_EQ(rows[3].at("status"), "dropped");
  EXPECT_EQ(loadDataset(out).episodes.size(), 4u);  // the kept directory is a dataset
}

// The oracle ranking: the dataset's own tiers (better 3 > okay 2 > worse 1), as synil_validate's
// --label-from tier reads them. Episodes 1, 3, 5 are the better ones; 1/2 of 6 keeps them.
TEST(SynilCurateCli, LabelTierKeepsTheBetterTier) {
  const synil_test::TempDir dir("synil_curate_label");
  const std::string bags = dir.file("bags"), out = dir.file("kept");
  const Dataset all = smallDataset(6);
  writeSynilBags(bags, all);
  const RunResult r = curate(
      dir, "--input " + bags + " --ranking label:tier --keep-fraction 0.5 " + "--output " + out);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const Dataset kept = loadDataset(out);
  ASSERT_EQ(kept.episodes.size(), 3u);
  for (const Episode& e : kept.episodes) EXPECT_EQ(e.info.tier, "better") << e.name;
  // Without tiers the label cannot be read: a D4RL file has none.
  writeD4rlHdf5(dir.file("d.hdf5"), smallDataset(4));
  const RunResult none =
      curate(dir, "--input " + dir.file("d.hdf5") + " --ranking label:tier --drop 1 --list " +
                      dir.file("l.csv"));
  EXPECT_EQ(none.exitCode, 2) << none.err;
  EXPECT_TRUE(contains(none.err, "tier")) << none.err;
  const RunResult unknown = curate(
      dir, "--input " + bags + " --ranking label:grade --drop 1 --list " + dir.file("l2.csv"));
  EXPECT_EQ(unknown.exitCode, 2);
  EXPECT_TRUE(contains(unknown.err, "label:grade")) << unknown.err;
}

TEST(SynilCurateCli, NamedErrors) {
  const synil_test::TempDir dir("synil_curate_errors");
  const std::string in = dir.file("in.hdf5");
  writeD4rlHdf5(in, smallDataset(4));
  auto error = [&](const std::string& args) {
    const RunResult r = curate(dir, args);
    EXPECT_EQ(r.exitCode, 2) << args << "\n" << r.err;
    return r.err;
  };
  const std::string base = "--input " + in + " --output " + dir.file("o.hdf5") + " ";
  EXPECT_TRUE(contains(error(base + "--ranking mean_chi --drop 1"), "unknown ranking 'mean_chi'"));
  EXPECT_TRUE(contains(error(base + "--ranking mean_xi --keep-fraction 0"), "must be in (0, 1]"));
  EXPECT_TRUE(
      contains(error(base + "--ranking mean_xi --keep-fraction 1.01"), "must be in (0, 1]"));
  EXPECT_TRUE(contains(error(base + "--ranking duration --drop 4"),
                       "--drop 4: the dataset has only 4 episodes"));
  EXPECT_TRUE(contains(error(base + "--ranking duration"), "exactly one of --keep-fraction"));
  synil_test::writeFile(dir.file("s.csv"), "episode,score\nepisode_0,1\nepisode_2,2\n");
  EXPECT_TRUE(contains(error(base + "--ranking file:" + dir.file("s.csv") + " --drop 1"),
                       "misses 2 of the dataset's 4 episodes (episode_1, episode_3)"));
  EXPECT_TRUE(contains(error(base + "--ranking ssrr_reward_sum --drop 1"), "needs --reward-model"));
  EXPECT_TRUE(contains(error(base + "--ranking bc_losss --drop 1"), "unknown ranking 'bc_losss'"));
  EXPECT_TRUE(contains(error(base + "--ranking sparc --drop 1"), "sparc needs --rate HZ"));
  EXPECT_TRUE(contains(error(base + "--ranking sparc --rate 20 --sparc-dims s_9 --drop 1"),
                       "--sparc-dims: 's_9' is not a state column"));
  // Unreadable inputs: no such file, a damaged HDF5 file, an unfinished bag.
  EXPECT_TRUE(contains(error("--input " + dir.file("none.hdf5") +
                             " --ranking duration --drop 1 "
                             "--list " +
                             dir.file("l.csv")),
                       "none.hdf5"));
  const std::string bytes = readBytes(in);
  std::ofstream(dir.file("cut.hdf5"), std::ios::binary) << bytes.substr(0, bytes.size() / 3);
  EXPECT_TRUE(contains(error("--input " + dir.file("cut.hdf5") +
                             " --ranking duration --drop 1 "
                             "--output " +
                             dir.file("o2.hdf5")),
                       "cut.hdf5"));
  fs::create_directories(dir.file("bags"));
  synil_test::writeFile(dir.file("bags/x.bag.active"), "not finished");
  EXPECT_TRUE(contains(error("--input " + dir.file("bags") +
                             " --ranking duration --drop 1 "
                             "--output " +
                             dir.file("kept")),
                       "x.bag.active"));
  EXPECT_FALSE(synil_test::exists(dir.file("o.hdf5")));  // no error left an output behind
  EXPECT_FALSE(synil_test::exists(dir.file("o2.hdf5")));
}

TEST(SynilCurateCli, Help) {
  const synil_test::TempDir dir("synil_curate_help");
  const RunResult r = curate(dir, "--help");
  EXPECT_EQ(r.exitCode, 0);
  EXPECT_TRUE(contains(r.out, "usage: synil_curate"));
}

}  // namespace
}  // namespace synil
