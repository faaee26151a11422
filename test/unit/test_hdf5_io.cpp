// Robomimic and D4RL HDF5: round trips (bit-exact), bag → HDF5 → bag, files written / read by
// Debian's h5py, bad input, and format detection in loadDataset.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "synil/core/errors.h"
#include "synil/data/bag_io.h"
#include "synil/data/dataset_io.h"
#include "synil/io/hdf5_io.h"
#include "test_util.h"

namespace synil {
namespace {

const std::string kSource = SYNIL_SOURCE_DIR;
const std::string kPython = SYNIL_PYTHON;

using synil_test::exists;

// A fresh directory, removed with everything in it when the test program ends.
std::string tempDir() { return synil_test::freshTempDir("synil_hdf5_test"); }

using synil_test::inputErrorOf;

int run(const std::string& command) { return std::system(command.c_str()); }

// Runs a python snippet with Debian's python3 (h5py, numpy).
int python(const std::string& code) {
  const std::string dir = tempDir();
  std::ofstream(dir + "/s.py") << "import h5py, numpy as np, sys\n" << code << "\n";
  return run(kPython + " " + dir + "/s.py");
}

// 12 demos, 23-dim arm observations, 6 operators in 3 tiers; some with rewards or no final state.
Dataset armDataset() {
  Dataset d;
  d.stateDim = 23;
  d.actionDim = 7;
  const char* tiers[] = {"better", "okay", "worse"};
  for (int i = 0; i < 12; ++i) {
    Episode e;
    e.name = "episode_" + std::to_string(100 + i);
    const long T = 15 + i;
    e.states.resize(T, 23);
    e.actions.resize(T, 7);
    for (long t = 0; t < T; ++t) {
      for (int k = 0; k < 23; ++k) e.states(t, k) = std::sin(0.1 * t + k + i) / 3.0 + 1e-17 * k;
      for (int k = 0; k < 7; ++k) e.actions(t, k) = std::cos(0.2 * t * k + i) * 0.999;
    }
    e.finalState = e.states.row(T - 1).array() + 0.1;
    if (i == 3) e.finalState.resize(0);
    if (i == 5) e.rewards = Eigen::VectorXd::LinSpaced(T, 0.0, 1.0);
    const int op = i % 6;
    e.info.tier = tiers[op / 2];
    e.info.operatorId = e.info.tier + "_operator_" + std::to_string(op % 2 + 1);
    e.info.task = "arm_can";
    e.info.seed = 7000u + static_cast<uint32_t>(i);
    e.info.success = i != 4;
    e.info.dropped = i == 7 ? 3 : 0;
    d.episodes.push_back(std::move(e));
  }
  return d;
}

using synil_test::expectSameEpisode;

std::vector<std::string> names(const Dataset& d) {
  std::vector<std::string> out;
  for (const Episode& e : d.episodes) out.push_back(e.name);
  return out;
}

TEST(Robomimic, RoundTripIsBitExactWithInfoAndFilterKeys) {
  const std::string path = tempDir() + "/mh.hdf5";
  const Dataset d = armDataset();
  writeRobomimicHdf5(path, d);
  EXPECT_FALSE(exists(path + ".partial"));
  const Dataset back = readRobomimicHdf5(path);
  EXPECT_EQ(back.stateDim, 23);
  EXPECT_EQ(back.actionDim, 7);
  ASSERT_EQ(back.episodes.size(), d.episodes.size());
  for (size_t i = 0; i < d.episodes.size(); ++i) expectSameEpisode(d.episodes[i], back.episodes[i]);
  EXPECT_EQ(back.stateNames[0], "robot0_eef_pos_0");
  EXPECT_EQ(back.stateNames[9], "object_0");

  EXPECT_EQ(names(readRobomimicHdf5(path, {{}, "better"})),
            (std::vector<std::string>{"episode_100", "episode_101", "episode_106", "episode_107"}));
  EXPECT_EQ(names(readRobomimicHdf5(path, {{}, "worse_operator_2"})),
            (std::vector<std::string>{"episode_105", "episode_111"}));
  const auto train = readRobomimicHdf5(path, {{}, "train"}).episodes.size();
  const auto valid = readRobomimicHdf5(path, {{}, "valid"}).episodes.size();
  EXPECT_EQ(train + valid, 12u);
  EXPECT_EQ(valid, 1u);  // < 10 demos per operator: the last demo is the one valid demo

  const std::string m = inputErrorOf([&] { readRobomimicHdf5(path, {{}, "expert"}); });
  EXPECT_NE(m.find("no filter key 'expert'"), std::string::npos) << m;
  EXPECT_NE(m.find("better, better_operator_1, better_operator_2, okay"), std::string::npos) << m;
}

TEST(Robomimic, ObsKeysSelectAndOrderTheState) {
  const std::string path = tempDir() + "/mh.hdf5";
  const Dataset d = armDataset();
  writeRobomimicHdf5(path, d);
  const Dataset sub = readRobomimicHdf5(path, {{"object", "robot0_eef_pos"}, ""});
  EXPECT_EQ(sub.stateDim, 17);
  const Episode& e = sub.episodes[2];
  for (int k = 0; k < 14; ++k) EXPECT_EQ(e.states(4, k), d.episodes[2].states(4, 9 + k));
  for (int k = 0; k < 3; ++k) EXPECT_EQ(e.states(4, 14 + k), d.episodes[2].states(4, k));
  const std::string m = inputErrorOf([&] { readRobomimicHdf5(path, {{"robot0_joint_pos"}, ""}); });
  EXPECT_NE(m.find("missing dataset 'data/demo_0/obs/robot0_joint_pos'"), std::string::npos) << m;
  EXPECT_NE(m.find("object, robot0_eef_pos"), std::string::npos) << m;
}

TEST(Robomimic, OtherDimensionsUseOneStateKey) {
  const std::string path = tempDir() + "/small.hdf5";
  Dataset d = armDataset();
  for (Episode& e : d.episodes) {
    e.states = e.states.leftCols(5).eval();
    if (e.finalState.size()) e.finalState = e.finalState.head(5).eval();
  }
  d.stateDim = 5;
  writeRobomimicHdf5(path, d);
  EXPECT_EQ(robomimicObsKeys(path), (std::vector<std::string>{"state (5)"}));
  const Dataset back = readRobomimicHdf5(path);
  for (size_t i = 0; i < d.episodes.size(); ++i) expectSameEpisode(d.episodes[i], back.episodes[i]);
}

TEST(Robomimic, BagToHdf5ToBagIsLossless) {
  const std::string dir = tempDir();
  const Dataset original = armDataset();
  Dataset noRewards = original;  // bags carry no rewards
  for (Episode& e : noRewards.episodes) e.rewards.resize(0);
  writeSynilBags(dir + "/bags", noRewards);
  const Dataset fromBags = readSynilBagDirectory(dir + "/bags");
  writeRobomimicHdf5(dir + "/mh.hdf5", fromBags);
  const Dataset fromHdf5 = loadDataset(dir + "/mh.hdf5");
  writeSynilBags(dir + "/bags2", fromHdf5);
  const Dataset again = loadDataset(dir + "/bags2");
  ASSERT_EQ(again.episodes.size(), noRewards.episodes.size());
  for (size_t i = 0; i < noRewards.episodes.size(); ++i) {
    expectSameEpisode(noRewards.episodes[i], fromBags.episodes[i]);
    expectSameEpisode(fromBags.episodes[i], again.episodes[i]);
  }
}

// JSON expectation for check_robomimic_h5py.py.
void appendRows(std::ostream& out, const RowMatrix& m, long c0, long n) {
  out << "[";
  for (long t = 0; t < m.rows(); ++t) {
    out << (t ? "," : "") << "[";
    for (long k = 0; k < n; ++k) out << (k ? "," : "") << m(t, c0 + k);
    out << "]";
  }
  out << "]";
}

TEST(Robomimic, H5pyReadsTheSameArraysAttrsAndFilterKeys) {
  const std::string dir = tempDir();
  const Dataset d = armDataset();
  writeRobomimicHdf5(dir + "/mh.hdf5", d);
  std::ofstream out(dir + "/expected.json");
  out.precision(17);
  out << "{\"total\": " << d.totalSteps() << ", \"env_name\": \"arm_can\", \"demos\": {";
  for (size_t i = 0; i < d.episodes.size(); ++i) {
    const Episode& e = d.episodes[i];
    const long T = e.steps();
    out << (i ? "," : "") << "\"demo_" << i << "\": {\"num_samples\": " << T
        << ", \"state_dim\": 23, \"obs\": {";
    const std::pair<const char*, std::pair<int, int>> keys[] = {{"robot0_eef_pos", {0, 3}},
                                                                {"robot0_eef_quat", {3, 4}},
                                                                {"robot0_gripper_qpos", {7, 2}},
                                                                {"object", {9, 14}}};
    for (size_t k = 0; k < 4; ++k) {
      out << (k ? "," : "") << "\"" << keys[k].first << "\": ";
      appendRows(out, e.states, keys[k].second.first, keys[k].second.second);
    }
    out << "}, \"actions\": ";
    appendRows(out, e.actions, 0, 7);
    out << ", \"rewards\": [";
    for (long t = 0; t < T; ++t)
      out << (t ? "," : "")
          << (e.rewards.size() ? e.rewards(t) : (t == T - 1 && e.info.success ? 1.0 : 0.0));
    out << "], \"dones\": [";
    for (long t = 0; t < T; ++t) out << (t ? "," : "") << (t == T - 1 && e.info.success ? 1 : 0);
    out << "], \"attrs\": {\"synil_operator_id\": \"" << e.info.operatorId
        << "\", \"synil_tier\": \"" << e.info.tier << "\", \"synil_seed\": " << e.info.seed
        << ", \"synil_name\": \"" << e.name << "\"}}";
  }
  out << "}, \"masks\": {";
  const std::vector<FilterKey> keys = robomimicFilterKeys(d);
  EXPECT_EQ(keys.size(), 11u);  // 3 tiers + 6 operators + train + valid
  for (size_t k = 0; k < keys.size(); ++k) {
    out << (k ? "," : "") << "\"" << keys[k].name << "\": [";
    for (size_t j = 0; j < keys[k].demos.size(); ++j)
      out << (j ? "," : "") << "\"" << keys[k].demos[j] << "\"";
    out << "]";
  }
  out << "}}\n";
  out.close();
  EXPECT_EQ(run(kPython + " " + kSource + "/test/scripts/check_robomimic_h5py.py " + dir +
                "/mh.hdf5 " + dir + "/expected.json"),
            0);
}

// A file laid out like robomimic's own MH datasets (written by h5py, no synil attributes):
// demo order is numeric, obs keys default to sorted order, labels come from the masks.
TEST(Robomimic, ReadsAFileRobomimicStyle) {
  const std::string dir = tempDir();
  ASSERT_EQ(python("import json\n"
                   "f = h5py.File('" +
                   dir +
                   "/mh.hdf5', 'w')\n"
                   "d = f.create_group('data')\n"
                   "d.attrs['total'] = 9\n"
                   "d.attrs['env_args'] = json.dumps({'env_name': 'PickPlaceCan', 'type': 1})\n"
                   "for i, (name, T) in enumerate([('demo_10', 4), ('demo_2', 5)]):\n"
                   "    g = d.create_group(name); g.attrs['num_samples'] = T\n"
                   "    for grp in ['obs', 'next_obs']:\n"
                   "        off = 1.0 if grp == 'next_obs' else 0.0\n"
                   "        g[grp + '/robot0_eef_pos'] = (np.arange(T * 3).reshape(T, 3) + off + "
                   "100 * i).astype(np.float32)\n"
                   "        g[grp + '/object'] = (np.arange(T * 2).reshape(T, 2) * 0.5 + "
                   "off).astype(np.float64)\n"
                   "    g['actions'] = np.ones((T, 7)) * i\n"
                   "    g['rewards'] = np.arange(T, dtype=np.float64)\n"
                   "    g['dones'] = np.array([0] * (T - 1) + [i], dtype=np.int64)\n"
                   "    g['states'] = np.zeros((T, 32))\n"
                   "m = f.create_group('mask')\n"
                   "m['better'] = np.array(['demo_2'], dtype='S')\n"
                   "m['worse'] = np.array(['demo_10'], dtype='S')\n"
                   "m['better_operator_1'] = np.array(['demo_2'], dtype='S')\n"
                   "m['worse_operator_2'] = np.array(['demo_10'], dtype='S')\n"),
            0);
  const Dataset d = loadDataset(dir + "/mh.hdf5");
  ASSERT_EQ(d.episodes.size(), 2u);
  EXPECT_EQ(d.stateDim, 5);  // object (2) then robot0_eef_pos (3): sorted key order
  EXPECT_EQ(d.stateNames[0], "object_0");
  const Episode& a = d.episodes[0];
  EXPECT_EQ(a.name, "demo_2");  // numeric order: demo_2 before demo_10
  EXPECT_EQ(a.steps(), 5);
  EXPECT_EQ(a.info.tier, "better");
  EXPECT_EQ(a.info.operatorId, "better_operator_1");
  EXPECT_TRUE(a.info.success);  // dones[T-1] = 1
  EXPECT_EQ(a.states(1, 1), 1.5);
  EXPECT_EQ(a.states(1, 2), 103.0);
  ASSERT_EQ(a.finalState.size(), 5);
  EXPECT_EQ(a.finalState(4), 100.0 + 14.0 + 1.0);
  ASSERT_EQ(a.rewards.size(), 5);
  EXPECT_EQ(a.rewards(4), 4.0);
  const Episode& b = d.episodes[1];
  EXPECT_EQ(b.info.operatorId, "worse_operator_2");
  EXPECT_FALSE(b.info.success);
  EXPECT_EQ(names(readRobomimicHdf5(dir + "/mh.hdf5", {{"robot0_eef_pos"}, "worse"})),
            std::vector<std::string>{"demo_10"});
}

// robosuite's own collection layout (what robomimic's converter starts from): per demo the
// flattened simulator state and the actions, the model XML as an attribute, no obs group.
TEST(Robosuite, ReadsARawCollectionFileConvertsAndScores) {
  const std::string dir = tempDir();
  ASSERT_EQ(python("f = h5py.File('" + dir +
                   "/demo.hdf5', 'w')\n"
                   "d = f.create_group('data')\n"
                   "d.attrs['env'] = 'PickPlaceCan'; d.attrs['repository_version'] = '1.4.1'\n"
                   "for i, T in [(1, 30), (2, 26)]:\n"
                   "    g = d.create_group('demo_%d' % i)\n"
                   "    g.attrs['model_file'] = '<mujoco model=\"m%d\"><worldbody/></mujoco>' % i\n"
                   "    t = np.arange(T)[:, None]\n"
                   "    g['states'] = np.sin(0.1 * t * np.arange(1, 13) + i)\n"
                   "    g['actions'] = np.cos(0.2 * t * np.arange(1, 8) - i)\n"),
            0);
  const Dataset d = loadDataset(dir + "/demo.hdf5");
  ASSERT_EQ(d.episodes.size(), 2u);
  EXPECT_EQ(d.stateDim, 12);
  EXPECT_EQ(d.actionDim, 7);
  const Episode& second = d.episodes[1];
  EXPECT_EQ(second.name, "demo_2");
  ASSERT_EQ(second.steps(), 26);
  EXPECT_DOUBLE_EQ(second.states(3, 4), std::sin(0.1 * 3 * 5 + 2));
  EXPECT_DOUBLE_EQ(second.actions(5, 6), std::cos(0.2 * 5 * 7 - 2));
  EXPECT_EQ(second.modelXml, "<mujoco model=\"m2\"><worldbody/></mujoco>");
  EXPECT_NE(inputErrorOf([&] {
              readRobomimicHdf5(dir + "/demo.hdf5", {{"robot0_eef_pos"}, ""});
            }).find("--obs-keys does not apply to a robosuite collection file"),
            std::string::npos);

  // The model XML survives a robomimic round trip; bags and synil_score take the file as it is.
  writeRobomimicHdf5(dir + "/copy.hdf5", d);
  EXPECT_EQ(loadDataset(dir + "/copy.hdf5").episodes[1].modelXml, second.modelXml);
  ASSERT_EQ(run(std::string(SYNIL_CONVERT_BIN) + " --input " + dir + "/demo.hdf5 --output " + dir +
                "/bags --to bags > /dev/null"),
            0);
  EXPECT_EQ(readSynilBagDirectory(dir + "/bags").episodes[0].states, d.episodes[0].states);
  ASSERT_EQ(run(std::string(SYNIL_SCORE_BIN) + " --input " + dir + "/bags --output " + dir +
                "/scores.csv --horizon 10 --stride 5 > /dev/null 2>&1"),
            0);
  EXPECT_TRUE(exists(dir + "/scores.csv"));
}

TEST(D4rl, ImportsAFileWrittenByH5py) {
  const std::string dir = tempDir();
  ASSERT_EQ(run(kPython + " " + kSource + "/test/scripts/write_d4rl_h5py.py " + dir +
                "/hopper.hdf5 " + dir + "/expected.json"),
            0);
  const Dataset d = loadDataset(dir + "/hopper.hdf5");                 // D4RL detected by content
  const YAML::Node expected = YAML::LoadFile(dir + "/expected.json");  // JSON is YAML
  EXPECT_EQ(d.stateDim, expected["state_dim"].as<int>());
  EXPECT_EQ(d.actionDim, expected["action_dim"].as<int>());
  ASSERT_EQ(d.episodes.size(), expected["episodes"].size());
  for (size_t i = 0; i < d.episodes.size(); ++i) {
    const Episode& e = d.episodes[i];
    const YAML::Node x = expected["episodes"][i];
    ASSERT_EQ(e.steps(), x["steps"].as<long>());
    EXPECT_EQ(e.info.success, x["success"].as<bool>());
    for (long t = 0; t < e.steps(); ++t) {
      for (int k = 0; k < d.stateDim; ++k)
        EXPECT_EQ(e.states(t, k), x["states"][t][k].as<double>());
      for (int k = 0; k < d.actionDim; ++k)
        EXPECT_EQ(e.actions(t, k), x["actions"][t][k].as<double>());
      EXPECT_EQ(e.rewards(t), x["rewards"][t].as<double>());
    }
    for (int k = 0; k < d.stateDim; ++k)
      EXPECT_EQ(e.finalState(k), x["final_state"][k].as<double>());
  }
}

TEST(D4rl, WriteReadRoundTrip) {
  const std::string path = tempDir() + "/d.hdf5";
  const Dataset d = armDataset();
  writeD4rlHdf5(path, d);
  const Dataset back = readD4rlHdf5(path);
  ASSERT_EQ(back.episodes.size(), d.episodes.size());
  for (size_t i = 0; i < d.episodes.size(); ++i) {
    const Episode& a = d.episodes[i];
    const Episode& b = back.episodes[i];
    EXPECT_TRUE((a.states.array() == b.states.array()).all());
    EXPECT_TRUE((a.actions.array() == b.actions.array()).all());
    EXPECT_EQ(a.info.success, b.info.success);
    EXPECT_TRUE((b.finalState.array() == a.nextState(a.steps() - 1).array()).all());
  }
}

TEST(BadInput, HDF5MissingKeysAndMismatchedLengthsNameDatasetAndLengths) {
  const std::string dir = tempDir();
  ASSERT_EQ(python("f = h5py.File('" + dir +
                   "/nots.hdf5', 'w')\n"
                   "for k in ['observations', 'actions', 'rewards', 'terminals']:\n"
                   "    f[k] = np.zeros((10, 2))\n"),
            0);
  std::string m = inputErrorOf([&] { loadDataset(dir + "/nots.hdf5"); });
  EXPECT_NE(m.find(dir + "/nots.hdf5: missing dataset 'timeouts'"), std::string::npos) << m;

  ASSERT_EQ(python("f = h5py.File('" + dir +
                   "/short.hdf5', 'w')\n"
                   "f['observations'] = np.zeros((10, 2)); f['actions'] = np.zeros((10, 1))\n"
                   "f['rewards'] = np.zeros(9); f['terminals'] = np.zeros(10, bool)\n"
                   "f['timeouts'] = np.zeros(10, bool)\n"),
            0);
  m = inputErrorOf([&] { loadDataset(dir + "/short.hdf5"); });
  EXPECT_NE(m.find("dataset 'rewards' has 9 rows but 'observations' has 10"), std::string::npos)
      << m;

  writeRobomimicHdf5(dir + "/mh.hdf5", armDataset());
  ASSERT_EQ(python("f = h5py.File('" + dir +
                   "/mh.hdf5', 'a')\n"
                   "del f['data/demo_2/obs/object']\n"
                   "f['data/demo_2/obs/object'] = np.zeros((3, 14))\n"
                   "del f['data/demo_4/actions']\n"),
            0);
  m = inputErrorOf([&] { loadDataset(dir + "/mh.hdf5"); });
  EXPECT_NE(m.find("'data/demo_2/actions' has 17 rows but 'data/demo_2/obs/object' has 3"),
            std::string::npos)
      << m;
  m = inputErrorOf([&] { loadDataset(dir + "/mh.hdf5", {DatasetFormat::kAuto, {}, "worse", ""}); });
  EXPECT_NE(m.find("missing dataset 'data/demo_4/actions'"), std::string::npos) << m;

  ASSERT_EQ(python("f = h5py.File('" + dir + "/other.hdf5', 'w'); f['x'] = np.zeros(3)\n"), 0);
  m = inputErrorOf([&] { loadDataset(dir + "/other.hdf5"); });
  EXPECT_NE(m.find("neither a 'data' group (robomimic) nor an 'observations'"), std::string::npos)
      << m;
}

TEST(BadInput, FailedWriteLeavesNothingThatLooksComplete) {
  const std::string dir = tempDir();
  Dataset d = armDataset();
  d.episodes[6].actions.resize(3, 2);  // inconsistent: the writer throws midway
  EXPECT_THROW(writeRobomimicHdf5(dir + "/bad.hdf5", d), std::exception);
  EXPECT_FALSE(exists(dir + "/bad.hdf5"));
  EXPECT_FALSE(exists(dir + "/bad.hdf5.partial"));
}

TEST(LoadDataset, DetectsEveryFormatByContent) {
  const std::string dir = tempDir();
  const Dataset d = armDataset();
  writeRobomimicHdf5(dir + "/a.data", d);  // names say nothing: content decides
  writeD4rlHdf5(dir + "/b.data", d);
  writeSynilBags(dir + "/bags", d);
  std::ofstream(dir + "/c.data") << "episode,s_0,a_0\nx,1,2\nx,3,4\n";
  EXPECT_EQ(loadDataset(dir + "/a.data").episodes[1].name, "episode_101");
  EXPECT_EQ(loadDataset(dir + "/b.data").episodes[1].name, "episode_1");
  EXPECT_EQ(loadDataset(dir + "/bags").episodes.size(), 12u);
  EXPECT_EQ(loadDataset(dir + "/bags/episode_103.bag").episodes[0].info.seed, 7003u);
  EXPECT_EQ(loadDataset(dir + "/c.data").totalSteps(), 2);
  const std::string m = inputErrorOf([&] {
    loadDataset(dir + "/b.data", {DatasetFormat::kAuto, {}, "better", ""});
  });
  EXPECT_NE(m.find("--filter-key applies to robomimic HDF5 only"), std::string::npos) << m;
  const std::string k = inputErrorOf([&] {
    loadDataset(dir + "/b.data", {DatasetFormat::kAuto, {"object"}, "", ""});
  });
  EXPECT_NE(k.find("--obs-keys applies to robomimic HDF5 and LeRobot only"), std::string::npos)
      << k;
}

}  // namespace
}  // namespace synil
