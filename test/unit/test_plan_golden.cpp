// The planned stages of the shipped profiles, frozen: every stage's id, description, command,
// outputs, deps, hooks, estimate and key text, dumped as canonical text and compared with
// test/data/plan_golden.txt. A change to the planners that moves a stage, a command word or a
// key (and so would re-run or skip a stage of an existing run) shows here as a diff.
//
// The dump does not depend on the bytes of synil's programs, libraries or config files: the plan
// is made against a stand-in source tree and bin directory whose files hold fixed text, and the
// key's code fingerprint (a hash that also mixes in the git commit) is replaced by the list of
// files it covers, found by changing each file and seeing which keys change.
//
// To regenerate after a change that is meant to alter the plan:
//   SYNIL_WRITE_PLAN_GOLDEN=test/data/plan_golden.txt test_plan_golden
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "../../src/pipeline/stage_key.h"
#include "synil/pipeline/d4rl_plan.h"
#include "synil/pipeline/pipeline_plan.h"
#include "synil/pipeline/pipeline_profile.h"
#include "synil/pipeline/pusht_plan.h"
#include "test_util.h"

namespace synil {
namespace {

namespace fs = std::filesystem;

const std::string kSrc = SYNIL_SOURCE_DIR;

// Programs a stage may start that are not on its command line (the ROS nodes of a launch).
const std::vector<std::string> kNodePrograms{
    "demonstrator",   "arm_bridge",          "recorder", "policy", "scoring",
    "reward_service", "state_action_pairing"};

struct GoldenCase {
  std::string name;
  std::string profile;  // relative to the source tree
  std::function<void(PipelineProfile&)> edit = nullptr;
};

const std::vector<GoldenCase>& goldenCases() {
  static const std::vector<GoldenCase> cases{
      {"quick", "config/quick.yaml"},
      {"quick_100k", "config/quick_100k.yaml"},
      {"quick_curation", "config/quick_curation.yaml"},
      {"paper_robomimic", "config/paper_robomimic.yaml"},
      {"quick_square", "config/quick.yaml", [](PipelineProfile& p) { p.task = "square"; }},
      {"tiny_in_process", "test/data/tiny_pipeline.yaml"},
      {"tiny_in_process_square", "test/data/tiny_pipeline.yaml",
       [](PipelineProfile& p) { p.task = "square"; }},
      {"tiny_tune_both", "test/data/tiny_pipeline.yaml",
       [](PipelineProfile& p) { p.learning.tuneHorizon = p.learning.tuneEta = true; }},
      {"tiny_tune_eta", "test/data/tiny_pipeline.yaml",
       [](PipelineProfile& p) { p.learning.tuneEta = true; }},
      {"d4rl_quick", "config/d4rl_quick.yaml"},
      {"d4rl_quick_100k", "config/d4rl_quick_100k.yaml"},
      {"d4rl_sac_quick", "config/d4rl_sac_quick.yaml"},
      {"d4rl_sac_quick_100k", "config/d4rl_sac_quick_100k.yaml"},
      {"tiny_d4rl", "test/data/tiny_d4rl.yaml"},
      {"pusht", "config/pusht.yaml"},
      {"pusht_curation", "config/pusht_curation.yaml"},
  };
  return cases;
}

void writeText(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

// A source tree holding the names the planners read (config/operators.yaml, config/mujoco/*,
// scripts/*, the SAC bundles' bundle.json, the Push-T human demos) with fixed stand-in text, and a
// bin directory (with a stand-in synil library beside it) holding every program a stage may run.
struct StandInTree {
  synil_test::TempDir root{"synil_plan_golden"};
  std::string src = root.file("src"), bin = root.file("lib/bin");
  std::vector<std::string> files;  // every stand-in file, for the code fingerprint's inputs

  StandInTree() {
    add(src + "/config/operators.yaml");
    for (const auto& e : fs::directory_iterator(kSrc + "/config/mujoco"))
      add(src + "/config/mujoco/" + e.path().filename().string());
    for (const auto& e : fs::directory_iterator(kSrc + "/scripts"))
      if (e.is_regular_file()) add(src + "/scripts/" + e.path().filename().string());
    for (const std::string& robot : d4rlRobotNames())
      add(src + "/data/d4rl_sac/" + robot + "/bundle.json");
    add(src + "/" + kPushTHumanDemos);
    add(root.file("lib/libsynil_stand_in.so"));
    for (const std::string& program : kNodePrograms) add(bin + "/" + program);
  }
  void add(const std::string& path) {
    if (std::find(files.begin(), files.end(), path) != files.end()) return;
    files.push_back(path);
    writeText(path, standInText(path));
  }
  std::string standInText(const std::string& path) const { return "<" + symbolic(path) + ">\n"; }
  std::string symbolic(std::string text) const {
    for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
             {src, "$SRC"}, {bin, "$BIN"}, {root.file("lib"), "$LIB"}}) {
      for (size_t at = text.find(from); at != std::string::npos; at = text.find(from, at))
        text.replace(at, from.size(), to);
    }
    return text;
  }
  PipelineLayout layout() const {
    PipelineLayout l;
    l.runDir = "/run";
    l.binDir = bin;
    l.sourceDir = src;
    l.rosPort = 11411;
    return l;
  }
};

PipelineProfile loadCase(const GoldenCase& c) {
  PipelineProfile p = loadPipelineProfile(kSrc + "/" + c.profile);
  if (c.edit) c.edit(p);
  return p;
}

std::vector<PipelineTask> planCase(const GoldenCase& c, const StandInTree& tree) {
  const PipelineProfile p = loadCase(c);
  if (p.benchmark == Benchmark::kD4rl) return planD4rlPipeline(p, tree.layout());
  if (p.benchmark == Benchmark::kPushT) return planPushTPipeline(p, tree.layout());
  return planPipeline(p, tree.layout());
}

std::string replaceAll(std::string text, const std::string& from, const std::string& to) {
  if (from.empty()) return text;
  for (size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

std::string escaped(const std::string& text) { return replaceAll(text, "\n", "\\n"); }

std::string joined(const std::vector<std::string>& words) {
  std::string out;
  for (const std::string& w : words) out += (out.empty() ? "" : " ") + w;
  return out;
}

std::string codeSuffix(const std::string& keyText) {
  const size_t at = keyText.rfind("\ncode ");
  return at == std::string::npos ? "" : keyText.substr(at);
}

std::string dumpCase(const GoldenCase& c, StandInTree& tree) {
  const PipelineProfile profile = loadCase(c);
  const std::vector<PipelineTask> tasks = planCase(c, tree);
  // Every program and script on a command line gets a stand-in too.
  for (const PipelineTask& t : tasks)
    for (const std::string& word : t.command)
      if (word.rfind(tree.bin + "/", 0) == 0 || word.rfind(tree.src + "/", 0) == 0) tree.add(word);
  const std::vector<PipelineTask> base = planCase(c, tree);

  // Which stand-in files each stage's code fingerprint covers.
  std::vector<std::vector<std::string>> covers(base.size());
  for (const std::string& file : tree.files) {
    writeText(file, tree.standInText(file) + "changed\n");
    const std::vector<PipelineTask> changed = planCase(c, tree);
    writeText(file, tree.standInText(file));
    for (size_t i = 0; i < base.size(); ++i)
      if (codeSuffix(changed.at(i).keyText) != codeSuffix(base[i].keyText))
        covers[i].push_back(tree.symbolic(file));
  }
  const CodeKey code(tree.layout());

  std::ostringstream out;
  out << "### " << c.name << " (" << c.profile << (c.edit ? ", edited" : "") << "): " << base.size()
      << " stages\n";
  out << "synergy section: " << escaped(profile.synergyText) << "\n";
  out << "reward section: " << escaped(profile.rewardText) << "\n";
  out << "policy section: " << escaped(profile.policyText) << "\n";
  for (size_t i = 0; i < base.size(); ++i) {
    const PipelineTask& t = base[i];
    std::string key = t.keyText;
    const std::string suffix = codeSuffix(key);
    key.resize(key.size() - suffix.size());
    // The fingerprint must be exactly the one of the command plus the extra programs found.
    std::vector<std::string> extra;
    for (const std::string& program : kNodePrograms)
      if (std::find(covers[i].begin(), covers[i].end(), "$BIN/" + program) != covers[i].end() &&
          std::find(t.command.begin(), t.command.end(), tree.bin + "/" + program) ==
              t.command.end())
        extra.push_back(program);
    const bool explained = !suffix.empty() && suffix == code(t.command, extra);
    // The profile's sections stand in every key they are part of: written once above.
    key = replaceAll(key, profile.synergyText, "<synergy section>");
    key = replaceAll(key, profile.rewardText, "<reward section>");
    key = replaceAll(key, profile.policyText, "<policy section>");
    char estimate[32];
    std::snprintf(estimate, sizeof estimate, "%.9g", t.estimatedSeconds);
    out << "stage " << t.id << "\n";
    out << "  description: " << tree.symbolic(t.description) << "\n";
    out << "  command: " << tree.symbolic(joined(t.command)) << "\n";
    out << "  outputs: " << tree.symbolic(joined(t.outputs)) << "\n";
    out << "  deps: " << joined(t.deps) << "\n";
    out << "  key: " << tree.symbolic(escaped(key)) << "\n";
    out << "  code: " << (explained ? "" : "UNEXPLAINED ") << joined(covers[i]) << "\n";
    out << "  hooks:" << (t.prepare ? " prepare" : "") << (t.finish ? " finish" : "")
        << (t.notApplicable ? " not_applicable" : "")
        << (t.acceptsNotApplicableDeps ? " accepts_not_applicable_deps" : "") << "\n";
    out << "  estimated_seconds: " << estimate << "\n";
  }
  return out.str();
}

std::string goldenDump() {
  StandInTree tree;
  std::string text;
  for (const GoldenCase& c : goldenCases()) text += dumpCase(c, tree);
  return text;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

TEST(PlanGolden, EveryPlannedStageIsAsCommitted) {
  const std::string dump = goldenDump();
  if (const char* path = std::getenv("SYNIL_WRITE_PLAN_GOLDEN")) {
    writeText(path, dump);
    GTEST_SKIP() << "wrote " << path;
  }
  const std::string goldenPath = kSrc + "/test/data/plan_golden.txt";
  const std::vector<std::string> want = lines(synil_test::readAll(goldenPath));
  const std::vector<std::string> got = lines(dump);
  ASSERT_FALSE(want.empty()) << goldenPath << ": missing or empty";
  int shown = 0;
  std::string stage;
  for (size_t i = 0; i < std::max(want.size(), got.size()) && shown < 20; ++i) {
    const std::string w = i < want.size() ? want[i] : "<end>",
                      g = i < got.size() ? got[i] : "<end>";
    if (g.rfind("### ", 0) == 0 || g.rfind("stage ", 0) == 0) stage = g;
    if (w == g) continue;
    ADD_FAILURE() << goldenPath << " line " << i + 1 << " (in " << stage << ")\n  want: " << w
                  << "\n  got:  " << g;
    ++shown;
  }
  EXPECT_EQ(want.size(), got.size());
}

// The dump can fail: a changed command word, dep or key shows as a difference, and every stage's
// code fingerprint is explained by the files it covers.
TEST(PlanGolden, TheDumpSeesAChangedStage) {
  StandInTree tree;
  const GoldenCase& quick = goldenCases().front();
  const std::string dump = dumpCase(quick, tree);
  EXPECT_EQ(dump.find("UNEXPLAINED"), std::string::npos);
  GoldenCase fewerEpisodes = quick;
  fewerEpisodes.edit = [](PipelineProfile& p) { p.evalEpisodes = 7; };
  const std::string changed = dumpCase(fewerEpisodes, tree);
  EXPECT_NE(changed, dump);
  EXPECT_NE(changed.find("key: 7"), std::string::npos);  // the evaluation stages' key
  // A training stage's code covers synil_train_policy and the libraries, not the plot scripts.
  const size_t at = dump.find("stage train_synil_seed0\n");
  ASSERT_NE(at, std::string::npos);
  const size_t codeAt = dump.find("  code: ", at);
  const std::string codeLine = dump.substr(codeAt, dump.find('\n', codeAt) - codeAt);
  EXPECT_NE(codeLine.find("$BIN/synil_train_policy"), std::string::npos) << codeLine;
  EXPECT_NE(codeLine.find("$LIB/libsynil_stand_in.so"), std::string::npos) << codeLine;
  EXPECT_EQ(codeLine.find(".py"), std::string::npos) << codeLine;
}

}  // namespace
}  // namespace synil
