// synil_train_policy: offline RL with IQL, or BC as its beta = 0 case (SPEC §6).
//
// Exit codes: 0 ok; 2 bad input (the message names file and field/episode/step); 1 internal
// error. Progress (step, V/Q/actor losses, steps/s, ETA) on stderr; the summary on stdout.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include "synil/dataset_io.h"
#include "synil/errors.h"
#include "synil/iql.h"
#include "synil/learning_config.h"
#include "synil/normalizer.h"
#include "synil/policy_rollout.h"
#include "synil/stats_io.h"
#include "synil/transitions.h"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;
constexpr int kExitBadInput = 2;
// Learning-curve rollouts use their own scenes, disjoint from synil_evaluate's groups 0, 1, 2.
constexpr uint32_t kCurveEvaluationGroup = 900;

const char* kUsage =
    R"(usage: synil_train_policy --input PATH --algo iql|bc --reward SOURCE --config FILE
                          --seed N --out policy.pt [--export-torchscript FILE.pt]
                          [--format auto|csv|bags|bag|robomimic|d4rl] [--stats-in stats.yaml]
                          [--curve FILE.csv [--curve-episodes 10] [--model FILE.xml]]
                          [--quiet]

Trains an actor offline (SPEC section 6): IQL (twin Q, expectile V, advantage-weighted actor)
or BC (the same actor with beta = 0, every weight 1).

  --input PATH            the demonstrations (any format synil_score reads)
  --algo iql|bc           the learner
  --reward SOURCE         synergy:reward.pt  a synil_train_reward model (SynIL)
                          sparse             1 on the last step of a successful episode
                          dataset            the dataset's own per-step rewards (D4RL)
                          (not needed for bc)
  --config FILE           section policy: (steps, batch, hidden, lr, gamma, expectile, beta,
                          weight_clip, polyak, log_std_min/max, eval_every, checkpoint_every,
                          threads); see config/*.yaml
  --seed N                seed of initialisation and batch sampling
  --out FILE              the policy: actor weights, statistics, dims, hyperparameters, reward
                          source and synil version; FILE.ckpt holds periodic checkpoints
  --export-torchscript F  also write a TorchScript actor (raw obs in, mean action out)
  --stats-in FILE         normalise with saved statistics instead of this input's
  --curve FILE.csv        every policy.eval_every steps, roll the current policy out on the arm
                          task (--curve-episodes scenes of evaluation group 900, never a
                          demonstration or synil_evaluate seed) and append step, success rate,
                          mean length and the seconds the rollouts took (a learning curve)
  --model FILE.xml        the arm task's MJCF for --curve (default: the built-in one)
  --quiet                 no progress line
  -h, --help              this text

exit status: 0 ok, 2 bad input, 1 internal error
)";

struct Options {
  std::string input, algo, reward, config, out, torchscript, statsIn, curve;
  std::string model = std::string(SYNIL_SOURCE_DIR) + "/config/mujoco/arm_can.xml";
  int curveEpisodes = 10;
  synil::DatasetLoadOptions load;
  uint64_t seed = 0;
  bool seedGiven = false;
  bool quiet = false;
};

uint64_t parseSeed(const std::string& text) {
  size_t used = 0;
  unsigned long long value = 0;
  try {
    value = std::stoull(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (text.empty() || used != text.size() || text[0] == '-')
    throw synil::InputError("--seed: '" + text + "' is not a non-negative integer");
  return value;
}

Options parseOptions(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "-h" || flag == "--help") {
      std::cout << kUsage;
      std::exit(kExitOk);
    }
    if (flag == "--quiet") {
      o.quiet = true;
      continue;
    }
    if (i + 1 >= argc) throw synil::InputError(flag + ": needs a value (see --help)");
    const std::string value = argv[++i];
    if (flag == "--input")
      o.input = value;
    else if (flag == "--algo")
      o.algo = value;
    else if (flag == "--reward")
      o.reward = value;
    else if (flag == "--config")
      o.config = value;
    else if (flag == "--out")
      o.out = value;
    else if (flag == "--export-torchscript")
      o.torchscript = value;
    else if (flag == "--stats-in")
      o.statsIn = value;
    else if (flag == "--curve")
      o.curve = value;
    else if (flag == "--model")
      o.model = value;
    else if (flag == "--curve-episodes") {
      o.curveEpisodes = static_cast<int>(parseSeed(value));
      if (o.curveEpisodes < 1) throw synil::InputError("--curve-episodes must be >= 1");
    } else if (flag == "--format")
      o.load.format = synil::parseDatasetFormat(value);
    else if (flag == "--seed") {
      o.seed = parseSeed(value);
      o.seedGiven = true;
    } else
      throw synil::InputError("unknown option '" + flag + "' (see --help)");
  }
  for (const auto& [name, value] : {std::pair<const char*, const std::string&>{"--input", o.input},
                                    {"--algo", o.algo},
                                    {"--config", o.config},
                                    {"--out", o.out}})
    if (value.empty()) throw synil::InputError(std::string(name) + " is required (see --help)");
  if (!o.seedGiven) throw synil::InputError("--seed is required (see --help)");
  if (o.algo != "iql" && o.algo != "bc")
    throw synil::InputError("--algo: '" + o.algo + "' is not iql or bc");
  if (o.algo == "iql" && o.reward.empty())
    throw synil::InputError("--algo iql needs --reward synergy:PATH|sparse|dataset");
  if (o.reward.empty()) o.reward = "none";
  return o;
}

synil::Dataset acceptFinite(synil::Dataset data, const std::string& path, long& rejected) {
  synil::Dataset accepted = data;
  accepted.episodes.clear();
  for (synil::Episode& e : data.episodes) {
    const synil::NonFiniteValue bad = synil::findNonFinite(e);
    if (!bad.found) {
      accepted.episodes.push_back(std::move(e));
      continue;
    }
    ++rejected;
    std::fprintf(stderr, "error: %s: episode '%s' rejected: %g at step %ld, column %s\n",
                 path.c_str(), e.name.c_str(), bad.value, bad.step,
                 data.dimensionName(bad.dimension).c_str());
  }
  if (accepted.episodes.empty()) throw synil::InputError(path + ": no episode left to train on");
  return accepted;
}

int run(const Options& o) {
  const synil::LearningConfig config = synil::loadLearningConfig(o.config);
  const synil::RewardSource source = synil::parseRewardSource(o.reward);
  long rejected = 0;
  const synil::Dataset data = acceptFinite(synil::loadDataset(o.input, o.load), o.input, rejected);
  synil::NormalizationStats stats;
  if (!o.statsIn.empty()) {
    stats = synil::loadStats(o.statsIn);
    synil::checkStatsMatch(stats, data, o.statsIn, o.input);
  } else {
    stats = synil::computeStats(data);
  }
  const synil::Transitions transitions =
      synil::buildTransitions(data, synil::episodeRewards(data, source, o.input));
  std::printf(
      "synil_train_policy: %s: %zu episodes, %ld transitions, state dim %d, action dim %d\n",
      o.input.c_str(), data.episodes.size(), transitions.size(), data.stateDim, data.actionDim);
  std::printf("algo %s, reward %s: mean %.6g, min %.6g, max %.6g; %.0f terminal transitions\n",
              o.algo.c_str(), source.describe().c_str(), transitions.rewards.mean(),
              transitions.rewards.minCoeff(), transitions.rewards.maxCoeff(),
              transitions.dones.sum());
  const long outside = synil::actionsOutsideUnitRange(data);
  if (outside > 0)
    std::fprintf(stderr,
                 "warning: %ld action values lie outside [-1, 1]; the tanh actor cannot output "
                 "them (its log-likelihood still fits the mean as close as it can)\n",
                 outside);

  synil::PolicyInfo info;
  info.stateDim = data.stateDim;
  info.actionDim = data.actionDim;
  info.algo = o.algo;
  info.rewardSource = source.describe();
  info.trainedOn = o.input;
  synil::IqlLearner learner(transitions, stats, config.policy, info, o.seed);
  synil::IqlTrainOptions train;
  train.progress = !o.quiet;
  train.checkpointPath = o.out + ".ckpt";
  std::unique_ptr<synil::ArmTask> task;
  std::ofstream curve;
  if (!o.curve.empty()) {
    if (config.policy.evalEvery <= 0)
      throw synil::InputError(o.config + ": policy.eval_every must be > 0 for --curve");
    task = std::make_unique<synil::ArmTask>(o.model);
    curve.open(o.curve);
    if (!curve) throw synil::InputError(o.curve + ": cannot write the learning curve");
    curve << "step,success_rate,mean_length,episodes,eval_seconds\n";
    train.evaluate = [&](long step, synil::Policy& current) {
      const synil::EvaluationGroup g = synil::evaluatePolicy(*task, current, kCurveEvaluationGroup,
                                                             o.curveEpisodes, synil::kHorizon);
      curve << step << ',' << g.successRate << ',' << g.meanLength << ',' << o.curveEpisodes << ','
            << g.wallSeconds << '\n'
            << std::flush;
      char text[64];
      std::snprintf(text, sizeof text, "success %.2f", g.successRate);
      return std::string(text);
    };
  }
  const auto history = learner.train(train);

  synil::Policy policy = learner.policy();
  policy.save(o.out);
  if (!o.torchscript.empty()) policy.exportTorchScript(o.torchscript);
  if (!history.empty())
    std::printf("final losses (mean of the last %ld steps): V %.6g, Q %.6g, actor %.6g\n",
                synil::IqlLearner::kHistoryEvery, history.back().value, history.back().q,
                history.back().actor);
  std::printf("policy written to %s%s%s\n", o.out.c_str(),
              o.torchscript.empty() ? "" : ", TorchScript actor to ", o.torchscript.c_str());
  return rejected > 0 ? kExitBadInput : kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parseOptions(argc, argv));
  } catch (const synil::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "internal error: %s\n", e.what());
    return kExitInternal;
  }
}
