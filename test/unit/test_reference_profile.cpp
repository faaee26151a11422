// config/reference.yaml against the loaders' key lists (pipelineProfileSections(): every section
// and key loadPipelineProfile and loadLearningConfig read): the two must hold the same keys,
// reference.yaml must load as a profile with its optional keys at the loaders' defaults, and an
// unknown section or key in any section is an InputError naming the file, the key and the
// nearest known key.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "synil/core/config_keys.h"
#include "synil/core/errors.h"
#include "synil/pipeline/d4rl_plan.h"
#include "synil/pipeline/pipeline_profile.h"
#include "test_util.h"

namespace synil {
namespace {

using synil_test::inputErrorOf;
using synil_test::ProfileWithLine;
using synil_test::TempDir;

const std::string kReference = std::string(SYNIL_SOURCE_DIR) + "/config/reference.yaml";

std::set<std::string> keysOf(const YAML::Node& map) {
  std::set<std::string> keys;
  for (const auto& entry : map) keys.insert(entry.first.as<std::string>());
  return keys;
}

TEST(ReferenceProfile, HoldsExactlyTheKeysTheLoadersKnow) {
  const YAML::Node root = YAML::LoadFile(kReference);
  std::set<std::string> codeSections;
  for (const ConfigSection& section : pipelineProfileSections()) {
    codeSections.insert(section.name);
    ASSERT_TRUE(root[section.name] && root[section.name].IsMap())
        << "config/reference.yaml has no section '" << section.name << ":'";
    const std::set<std::string> inFile = keysOf(root[section.name]);
    const std::set<std::string> inCode(section.keys.begin(), section.keys.end());
    EXPECT_EQ(inCode.size(), section.keys.size()) << section.name << ": a key listed twice";
    for (const std::string& key : inCode)
      EXPECT_TRUE(inFile.count(key)) << "the loader reads '" << section.name << "." << key
                                     << "' but config/reference.yaml does not describe it";
    for (const std::string& key : inFile)
      EXPECT_TRUE(inCode.count(key)) << "config/reference.yaml holds '" << section.name << "."
                                     << key << "', which no loader reads";
  }
  for (const std::string& section : keysOf(root))
    EXPECT_TRUE(codeSections.count(section))
        << "config/reference.yaml holds section '" << section << ":', which no loader reads";
}

// The values of the optional keys are the defaults the loaders use when the key is left out.
TEST(ReferenceProfile, LoadsWithTheDefaultsOfTheOptionalKeys) {
  const PipelineProfile p = loadPipelineProfile(kReference);
  const PipelineProfile d;
  const SynergyParams synergy;
  const SsrrConfig reward;
  const IqlConfig policy;
  EXPECT_EQ(p.learning.synergy.horizon, synergy.horizon);
  EXPECT_EQ(p.learning.synergy.stride, synergy.stride);
  EXPECT_EQ(p.learning.synergy.eta, synergy.eta);
  EXPECT_EQ(p.learning.synergy.meanStd, synergy.meanStd);
  EXPECT_EQ(p.learning.reward.targetScaling, reward.targetScaling);
  EXPECT_EQ(p.learning.reward.validationFraction, reward.validationFraction);
  EXPECT_EQ(p.learning.reward.testFraction, reward.testFraction);
  EXPECT_EQ(p.learning.reward.patience, reward.patience);
  EXPECT_TRUE(p.learning.policy.parallelUpdatesAuto);
  EXPECT_EQ(p.learning.policy.rewardNormalization, policy.rewardNormalization);
  EXPECT_EQ(p.learning.policy.rewardOffset, policy.rewardOffset);
  EXPECT_EQ(p.learning.policy.inputNormalization, policy.inputNormalization);
  // The required ones hold the structs' (the paper's) values too.
  EXPECT_EQ(p.learning.reward.hidden, reward.hidden);
  EXPECT_EQ(p.learning.reward.epochs, reward.epochs);
  EXPECT_EQ(p.learning.policy.steps, policy.steps);
  EXPECT_EQ(p.learning.policy.checkpointEvery, policy.checkpointEvery);
  EXPECT_EQ(p.benchmark, d.benchmark);
  EXPECT_EQ(p.task, d.task);
  EXPECT_EQ(p.collect, d.collect);
  EXPECT_EQ(p.demosPerOperator, d.demosPerOperator);
  EXPECT_EQ(p.seeds, d.seeds);
  EXPECT_EQ(p.evalEpisodes, d.evalEpisodes);
  EXPECT_EQ(p.curveEpisodes, d.curveEpisodes);
  EXPECT_EQ(p.jobs, d.jobs);
  EXPECT_TRUE(p.curation.fractions.empty() && p.curation.rankings.empty());
  // methods lists every row, as leaving it out does.
  std::vector<std::string> all;
  for (const PipelineMethod& m : pipelineMethods()) all.push_back(m.id);
  EXPECT_EQ(p.methods, all);
}

// pipeline.curation is ~ in config/reference.yaml (no rows by default); its comment holds the map
// with every key: the same keys as curationProfileKeys(), and it loads with the optional ones at
// the loader's defaults.
TEST(ReferenceProfile, ItsCurationCommentHoldsEveryCurationKey) {
  const std::string text = synil_test::readAll(kReference);
  const std::string head = "  #   curation:\n";
  const size_t start = text.find(head);
  ASSERT_NE(start, std::string::npos) << "no commented 'curation:' map in config/reference.yaml";
  std::string block = "curation:\n";
  size_t at = start + head.size();
  while (text.compare(at, 6, "  #   ") == 0) {
    const size_t end = text.find('\n', at);
    block += text.substr(at + 6, end - at - 6) + "\n";
    at = end + 1;
  }
  const YAML::Node curation = YAML::Load(block)["curation"];
  ASSERT_TRUE(curation && curation.IsMap()) << block;
  const std::vector<std::string>& code = curationProfileKeys();
  EXPECT_EQ(keysOf(curation), std::set<std::string>(code.begin(), code.end())) << block;

  TempDir dir;
  const std::string path =
      ProfileWithLine(dir, kReference, "  curation: ~").with("  curation:\n" + [&] {
        std::string indented;
        std::istringstream lines(block.substr(block.find('\n') + 1));
        for (std::string line; std::getline(lines, line);) indented += "  " + line + "\n";
        return indented;
      }());
  const PipelineProfile p = loadPipelineProfile(path);
  const CurationProfile d;
  EXPECT_EQ(p.curation.rankings.size(), 3u);
  EXPECT_EQ(p.curation.peerSeed, d.peerSeed);
  EXPECT_EQ(p.curation.peerFolds, d.peerFolds);
  EXPECT_EQ(p.curation.peerBcSteps, d.peerBcSteps);
}

TEST(ReferenceProfile, ItsD4rlSectionLoadsWithTheDefaults) {
  TempDir dir;
  const std::string benchmark =
      ProfileWithLine(dir, kReference, "  benchmark: arm").with("  benchmark: d4rl");
  // The methods line names arm rows; a D4RL profile leaves it out (every D4RL row).
  const std::string path = ProfileWithLine(dir, benchmark, "  methods: [").with("  unused: [");
  const std::string text = synil_test::readAll(path);
  const size_t at = text.find("  unused: [");
  synil_test::writeFile(path, text.substr(0, at) + text.substr(text.find('\n', at) + 1));
  const PipelineProfile p = loadPipelineProfile(path);
  const D4rlProfile d;
  ASSERT_EQ(p.benchmark, Benchmark::kD4rl);
  EXPECT_EQ(p.d4rl.robots, d4rlRobotNames());
  EXPECT_EQ(p.d4rl.datasets, d4rlDatasetKinds());
  EXPECT_EQ(p.d4rl.transitions, d.transitions);
  EXPECT_EQ(p.d4rl.replayTransitions, d.replayTransitions);
  EXPECT_EQ(p.d4rl.behaviour, d.behaviour);
  EXPECT_EQ(p.d4rl.bundleDir, d.bundleDir);
  EXPECT_EQ(p.d4rl.arsEvalEvery, d.arsEvalEvery);
  EXPECT_EQ(p.d4rl.arsIterations.size(), d4rlRobotNames().size());
}

// A misspelt key in each section, an unknown section and an unknown robot: each is named, with
// the file and the nearest known name.
TEST(ReferenceProfile, AnUnknownKeyIsANamedError) {
  TempDir dir;
  struct Case {
    std::string line, replacement, expected;
  };
  const std::vector<Case> cases{
      {"  eta: 0.05", "  etta: 0.05", "unknown key 'synergy.etta' (did you mean 'synergy.eta'?"},
      {"  patience: 0", "  patienc: 0",
       "unknown key 'reward.patienc' (did you mean 'reward.patience'?"},
      {"  beta: 3.0", "  bta: 3.0", "unknown key 'policy.bta' (did you mean 'policy.beta'?"},
      {"  jobs: 2", "  job: 2", "unknown key 'pipeline.job' (did you mean 'pipeline.jobs'?"},
      {"  transitions: 100000", "  transition: 100000",
       "unknown key 'd4rl.transition' (did you mean 'd4rl.transitions'?"},
      {"  ars_eval_every: 10", "  ars_eval_every: 10\n  zzz: 1", "unknown key 'd4rl.zzz' (known:"},
      {"{hopper: 1000,", "{hoper: 1000,",
       "unknown key 'd4rl.ars_iterations.hoper' (did you mean 'd4rl.ars_iterations.hopper'?"},
      // A key that is not a scalar is named as written, not an exception of the YAML library.
      {"  jobs: 2", "  [jobs, 2]: 2", "unknown key 'pipeline.[jobs, 2]' (known:"},
      {"pipeline:\n", "pipelines:\n  jobs: 1\npipeline:\n",
       "unknown section 'pipelines:' (did you mean 'pipeline:'?"},
  };
  for (const Case& c : cases) {
    const std::string path = ProfileWithLine(dir, kReference, c.line).with(c.replacement);
    const std::string message = inputErrorOf([&] { loadPipelineProfile(path); });
    EXPECT_NE(message.find(path + ": "), std::string::npos) << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << c.line << " -> " << message;
  }
  // loadLearningConfig alone (synil_train_reward / synil_train_policy --config) checks its three.
  const std::string path = ProfileWithLine(dir, kReference, "  lr: 1.0e-3").with("  lrr: 1.0e-3");
  EXPECT_NE(inputErrorOf([&] {
              loadLearningConfig(path);
            }).find("unknown key 'reward.lrr' (did you mean 'reward.lr'?"),
            std::string::npos);
}

TEST(NearestName, IsTheClosestAndOnlyWhenClose) {
  const std::vector<std::string> known{"eval_episodes", "curve_episodes", "jobs", "seeds"};
  EXPECT_EQ(nearestName("eval_episode", known), "eval_episodes");
  EXPECT_EQ(nearestName("curve_epsiodes", known), "curve_episodes");  // two letters swapped
  EXPECT_EQ(nearestName("seed", known), "seeds");
  EXPECT_EQ(nearestName("threads", known), "");  // nothing alike
  EXPECT_EQ(nearestName("x", {}), "");
}

}  // namespace
}  // namespace synil
