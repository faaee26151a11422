// The SAC datasets' infos/action_log_probs (D4RL's per-step log density of the behaviour's
// action): on a tiny run, each stored value of medium and expert equals the tanh-Gaussian log
// density of the stored action under the snapshot that recorded it, recomputed here from the
// snapshot's layers by inverting tanh (not the sampler's stable form); medium-replay's random
// phase holds the uniform density; the random dataset and files without the column read as
// before (no log densities).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <string>

#include "synil/core/errors.h"
#include "synil/d4rl/d4rl_sac.h"
#include "synil/io/hdf5_io.h"
#include "test_util.h"

namespace synil {
namespace {

using synil_test::freshTempDir;
using synil_test::runCapture;
using synil_test::RunResult;

constexpr long kRandomSteps = 200;

// log pi(a|s) of a = tanh(u), u ~ N(mean, std), from the layers and a itself (float64).
double logDensityOfAction(const SacPolicy& policy, const Eigen::VectorXd& s,
                          const Eigen::VectorXd& a) {
  Eigen::VectorXd x = s;
  const auto& layers = policy.layers();
  for (size_t i = 0; i < layers.size(); ++i) {
    x = layers[i].weight * x + layers[i].bias;
    if (i + 1 < layers.size()) x = x.cwiseMax(0.0);
  }
  const long m = a.size();
  double lp = 0.0;
  for (long i = 0; i < m; ++i) {
    const double mean = x(i), logStd = std::min(2.0, std::max(-20.0, x(m + i)));
    const double u = std::atanh(a(i)), z = (u - mean) / std::exp(logStd);
    lp += -0.5 * z * z - logStd - 0.5 * std::log(2.0 * M_PI) - std::log(1.0 - a(i) * a(i));
  }
  return lp;
}

SacSnapshot snapshotAt(const std::string& out, long envSteps) {
  char name[64];
  std::snprintf(name, sizeof name, "/policies/sac_%09ld.json", envSteps);
  return loadSacSnapshot(out + name, "hopper");
}

TEST(SacDatasetLogProbs, StoredLogProbsAreTheSnapshotsDensityOfTheStoredActions) {
  const std::string dir = freshTempDir("synil_d4rl_sac_logp");
  const std::string out = dir + "/out";
  const RunResult r = runCapture(
      std::string(SYNIL_MAKE_D4RL_BIN) + " --robot hopper --behaviour sac --out-dir " + out +
          " --env-steps 400 --random-steps " + std::to_string(kRandomSteps) +
          " --eval-every-steps 200 --checkpoint-every 400 --eval-episodes 1 --transitions 300"
          " --quiet",
      dir);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const YAML::Node ref = YAML::LoadFile(out + "/reference_returns.json");
  for (const char* kind : {"medium", "expert"}) {
    const SacSnapshot snap =
        snapshotAt(out, ref[std::string(kind) + "_snapshot"]["env_steps"].as<long>());
    const Dataset d = readD4rlHdf5(out + "/hopper-" + kind + ".hdf5");
    long checked = 0;
    for (const Episode& e : d.episodes) {
      ASSERT_EQ(e.actionLogProbs.size(), e.steps()) << kind << " " << e.name;
      for (long t = 0; t < e.steps(); ++t) {
        const Eigen::VectorXd a = e.actions.row(t).transpose();
        // atanh loses digits as |a| nears 1: those steps are left out, and counted.
        if (a.cwiseAbs().maxCoeff() > 0.999) continue;
        const double expected = logDensityOfAction(snap.policy, e.states.row(t).transpose(), a);
        ASSERT_NEAR(e.actionLogProbs(t), expected, 1e-6 * (1.0 + std::abs(expected)))
            << kind << " " << e.name << " step " << t;
        ++checked;
      }
    }
    EXPECT_GT(checked, d.totalSteps() / 2) << kind;
  }
  // medium-expert is medium then expert, log densities included.
  const Dataset me = readD4rlHdf5(out + "/hopper-medium-expert.hdf5");
  for (const Episode& e : me.episodes) ASSERT_EQ(e.actionLogProbs.size(), e.steps()) << e.name;

  // medium-replay: the learner's own log densities; uniform actions first (density 2^-3).
  const Dataset replay = readD4rlHdf5(out + "/hopper-medium-replay.hdf5");
  long row = 0;
  for (const Episode& e : replay.episodes) {
    ASSERT_EQ(e.actionLogProbs.size(), e.steps()) << e.name;
    for (long t = 0; t < e.steps(); ++t, ++row) {
      if (row < kRandomSteps)
        ASSERT_NEAR(e.actionLogProbs(t), -3.0 * std::log(2.0), 1e-12) << e.name << " " << t;
      else
        ASSERT_TRUE(std::isfinite(e.actionLogProbs(t))) << e.name << " " << t;
    }
  }
  // The uniform random behaviour records no densities; the file reads as any D4RL file.
  const Dataset random = readD4rlHdf5(out + "/hopper-random.hdf5");
  for (const Episode& e : random.episodes) EXPECT_EQ(e.actionLogProbs.size(), 0) << e.name;
}

TEST(SacDatasetLogProbs, RoundTripAndAMismatchedColumnIsNamed) {
  const std::string dir = freshTempDir("synil_d4rl_sac_logp");
  Dataset d;
  d.stateDim = 2;
  d.actionDim = 1;
  for (int i = 0; i < 2; ++i) {
    Episode e;
    e.name = "e" + std::to_string(i);
    e.states = RowMatrix::Random(3 + i, 2);
    e.actions = RowMatrix::Random(3 + i, 1);
    e.rewards = Eigen::VectorXd::Random(3 + i);
    e.actionLogProbs = Eigen::VectorXd::Random(3 + i);
    e.info.success = i == 0;
    d.episodes.push_back(e);
  }
  writeD4rlHdf5(dir + "/a.hdf5", d);
  const Dataset back = readD4rlHdf5(dir + "/a.hdf5");
  ASSERT_EQ(back.episodes.size(), 2u);
  for (int i = 0; i < 2; ++i)
    EXPECT_EQ(back.episodes[i].actionLogProbs, d.episodes[i].actionLogProbs) << i;
  // One episode without densities: the column is not written (a partial column means nothing).
  d.episodes[1].actionLogProbs.resize(0);
  writeD4rlHdf5(dir + "/b.hdf5", d);
  for (const Episode& e : readD4rlHdf5(dir + "/b.hdf5").episodes)
    EXPECT_EQ(e.actionLogProbs.size(), 0) << e.name;
  // A column of the wrong length, written by hand with h5py, is an error naming it.
  const std::string script = dir + "/bad.py";
  {
    std::ofstream py(script);
    py << "import h5py, numpy as np\n"
          "with h5py.File('"
       << dir << "/a.hdf5', 'r+') as f:\n"
       << "    del f['infos/action_log_probs']\n"
          "    f['infos/action_log_probs'] = np.zeros(2)\n";
  }
  ASSERT_EQ(runCapture("/usr/bin/python3 " + script, dir).exitCode, 0);
  try {
    readD4rlHdf5(dir + "/a.hdf5");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("infos/action_log_probs"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace synil
