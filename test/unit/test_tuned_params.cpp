// synil_tune's output file: round trip, clear errors, and the tools that read it (synil_tune
// writes it, synil_score --params uses it and refuses data of other dimensions).
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "synil/core/errors.h"
#include "synil/io/tuned_params.h"
#include "test_util.h"

namespace {

using synil_test::readAll;
using synil_test::RunResult;
using synil_test::writeFile;

const synil_test::TempDir& workDir() {
  static const synil_test::TempDir dir("synil_tuned");
  return dir;
}
std::string tempPath(const std::string& name) { return workDir().file(name); }
RunResult run(const std::string& command) {
  return synil_test::runCapture(command, workDir().path());
}

synil::TunedParams example() {
  synil::TunedParams p;
  p.synergy = {50, 25, 0.1 + 1e-16 * 3};  // a value that needs all 17 digits
  p.stateDim = 23;
  p.actionDim = 7;
  p.input = "build/demos";
  p.criterion = "paired_auc";
  p.criterionValue = 0.8123456789012345;
  p.candidates = 40;
  p.episodes = 300;
  p.seed = 18446744073709551615ULL;
  p.degradations = {"idle_bout", "shuffle"};
  return p;
}

TEST(TunedParams, RoundTripIsExact) {
  const std::string path = tempPath("tuned.yaml");
  const synil::TunedParams p = example();
  synil::saveTunedParams(path, p);
  const synil::TunedParams q = synil::loadTunedParams(path);
  EXPECT_EQ(q.synergy.horizon, 50);
  EXPECT_EQ(q.synergy.stride, 25);
  EXPECT_EQ(q.synergy.eta, p.synergy.eta);
  EXPECT_EQ(q.stateDim, 23);
  EXPECT_EQ(q.actionDim, 7);
  EXPECT_EQ(q.input, p.input);
  EXPECT_EQ(q.criterion, p.criterion);
  EXPECT_EQ(q.criterionValue, p.criterionValue);
  EXPECT_EQ(q.candidates, 40);
  EXPECT_EQ(q.episodes, 300);
  EXPECT_EQ(q.seed, p.seed);
  EXPECT_EQ(q.degradations, p.degradations);
  EXPECT_NE(readAll(path).find("synil_version"), std::string::npos);
}

std::string loadError(const std::string& text) {
  const std::string path = tempPath("bad.yaml");
  writeFile(path, text);
  try {
    synil::loadTunedParams(path);
  } catch (const synil::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(TunedParams, BadFilesNameTheField) {
  synil::saveTunedParams(tempPath("good.yaml"), example());
  const std::string good = readAll(tempPath("good.yaml"));
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    const size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return t.replace(at, from.size(), to);
  };
  EXPECT_NE(loadError(replaced("eta: ", "etta: ")).find("missing field 'synergy.eta'"),
            std::string::npos);
  EXPECT_NE(loadError(replaced("horizon: 50", "horizon: 1")).find("'synergy.horizon' must be >= 2"),
            std::string::npos);
  EXPECT_NE(loadError(replaced("state_dim: 23", "state_dim: many")).find("'data.state_dim'"),
            std::string::npos);
  EXPECT_NE(loadError("horizon: 20\n").find("not a synil_tune output"), std::string::npos);
  EXPECT_NE(loadError(replaced("synil_tuned_format: 1", "synil_tuned_format: 9")).find("format 9"),
            std::string::npos);
  try {
    synil::loadTunedParams(tempPath("missing.yaml"));
    FAIL();
  } catch (const synil::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.yaml: cannot open"), std::string::npos);
  }
}

TEST(TunedParams, MismatchedDimensionsAreAnError) {
  const synil::TunedParams p = example();
  EXPECT_NO_THROW(synil::checkTunedParamsMatch(p, 23, 7, "tuned.yaml", "data"));
  try {
    synil::checkTunedParamsMatch(p, 23, 6, "tuned.yaml", "other.csv");
    FAIL();
  } catch (const synil::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("tuned.yaml: chosen on data with state dim 23 and action "
                                         "dim 7, but other.csv has 23 and 6"),
              std::string::npos);
  }
}

// Six smooth episodes of 3 state + 2 action columns.
std::string demoCsv(int actions = 2) {
  std::ostringstream csv;
  csv << "episode,s_0,s_1,s_2,a_0" << (actions == 2 ? ",a_1" : "") << "\n";
  for (int e = 0; e < 6; ++e)
    for (int t = 0; t < 80; ++t) {
      const double u = std::sin(0.1 * t + e), v = std::cos(0.03 * t * (e + 1));
      csv << "ep" << e << "," << u << "," << 2 * u + 0.1 * v << "," << v << "," << u - v;
      if (actions == 2) csv << "," << 0.01 * t * t;
      csv << "\n";
    }
  return csv.str();
}

TEST(TunedParams, SynilTuneWritesWhatSynilScoreUses) {
  const std::string input = tempPath("demo.csv"), tuned = tempPath("tuned.yaml");
  writeFile(input, demoCsv());
  RunResult r = run(std::string(SYNIL_TUNE_BIN) + " --input " + input + " --out " + tuned +
                    " --horizons 8,16 --etas 0,0.1,1 --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const synil::TunedParams p = synil::loadTunedParams(tuned);
  EXPECT_EQ(p.stateDim, 3);
  EXPECT_EQ(p.actionDim, 2);
  EXPECT_EQ(p.candidates, 6);
  EXPECT_EQ(p.synergy.stride, p.synergy.horizon / 2);
  // Every candidate is in the CSV beside it, one line each after the header.
  const std::string csv = readAll(tempPath("tuned.csv"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 7);
  EXPECT_EQ(csv.rfind("horizon,stride,eta,in_grid,pairs,auc,auc_idle_bout", 0), 0u);

  r = run(std::string(SYNIL_SCORE_BIN) + " --input " + input + " --output " +
          tempPath("scores.csv") + " --params " + tuned + " --quiet");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const std::string meta = readAll(tempPath("scores.csv.meta.yaml"));
  EXPECT_NE(meta.find("horizon: " + std::to_string(p.synergy.horizon)), std::string::npos) << meta;
  EXPECT_NE(meta.find("stride: " + std::to_string(p.synergy.stride)), std::string::npos) << meta;

  r = run(std::string(SYNIL_SCORE_BIN) + " --input " + input + " --output " +
          tempPath("scores.csv") + " --params " + tuned + " --eta 0.3");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("--params excludes --horizon, --stride and --eta"), std::string::npos)
      << r.err;

  writeFile(tempPath("one_action.csv"), demoCsv(1));
  r = run(std::string(SYNIL_SCORE_BIN) + " --input " + tempPath("one_action.csv") + " --output " +
          tempPath("scores.csv") + " --params " + tuned);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("action dim 2, but"), std::string::npos) << r.err;
}

TEST(TunedParams, SynilTuneRejectsBadCandidates) {
  RunResult r = run(std::string(SYNIL_TUNE_BIN) + " --input x.csv --out t.yaml --etas 0,-1");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("--etas: '-1'"), std::string::npos) << r.err;
  r = run(std::string(SYNIL_TUNE_BIN) + " --input x.csv --out t.yaml --degradations slow");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("unknown degradation 'slow'"), std::string::npos) << r.err;
  r = run(std::string(SYNIL_TUNE_BIN) + " --help");
  EXPECT_EQ(r.exitCode, 0);
  EXPECT_NE(r.out.find("usage: synil_tune"), std::string::npos);
}

}  // namespace
