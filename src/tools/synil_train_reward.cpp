// synil_train_reward: SSRR reward regression on synergy scores (docs/method.md §5).
//
// Exit codes: 0 ok; 2 bad input (the message names file and field/episode/step); 1 internal
// error. Progress (epoch, loss, windows/s, ETA) on stderr; the summary on stdout.
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "synil/cli/command_line.h"
#include "synil/cli/run_tool.h"
#include "synil/core/errors.h"
#include "synil/core/normalizer.h"
#include "synil/data/dataset_io.h"
#include "synil/data/training_input.h"
#include "synil/io/tuned_params.h"
#include "synil/learning/learning_config.h"
#include "synil/learning/reward_model.h"
#include "synil/learning/ssrr_trainer.h"
#include "training_runtime_args.h"

namespace {

using synil::kExitBadInput;
using synil::kExitInternal;
using synil::kExitOk;
constexpr int kCurvePoints = 10;  // loss values printed in the summary

const char* kUsage =
    R"(usage: synil_train_reward --input PATH --config FILE --out reward.pt
                          [--format auto|csv|bags|bag|robomimic|d4rl|lerobot] [--stats-in stats.yaml]
                          [--params tuned.yaml] [--seed N] [--quiet]
                          [--device cpu|cuda[:N]] [--world-size N --rank R --master HOST:PORT]

Trains the SSRR reward model r(s, a) (docs/method.md §5): the sum of its rewards over every window
of H steps (stride S) is regressed onto the window's synergy score xi.

  --input PATH       the demonstrations (any format synil_score reads)
  --format F         force the input format (default: by content)
  --config FILE      sections synergy: (horizon, stride, eta[, mean_std]) and reward: (hidden,
                     epochs, batch_windows, lr, weight_decay, threads[, target_scaling,
                     validation_fraction, test_fraction, patience]); see config/*.yaml

The episodes are split three ways, seeded: validation (reward.validation_fraction, default 0.1)
picks the early-stopping epoch (with reward.patience > 0 training stops after that many epochs
without a better validation loss and keeps the best epoch), test (reward.test_fraction, default
0) is seen by neither training nor stopping, the rest trains. The fit of the window sums to xi
(Pearson, Spearman, R2, means and stds) is printed for each split and stored in the model. The
quality gate is the test R2: below 0.8 prints "warning: poor SSRR fit"; with fewer than 30 test
windows it says there are too few for an R2, and without a test split that the fit is only a
validation score (biased upward: it chose the epoch).
  --params FILE      H, S and eta from a synil_tune output instead of the config's synergy:
                     section (needed when it says auto)
  --out FILE         the reward model: weights, normalisation statistics, dims,
                     hyperparameters, synergy parameters and synil version in one file
  --stats-in FILE    normalise with saved statistics (synil_score --stats-out) instead of
                     statistics of this input
  --seed N           seed of initialisation and shuffling (default 0)
  --quiet            no progress bar
  -h, --help         this text
%s
Every rank reads the same input, config and seed (checked at the start); rank 0 alone writes
--out.

exit status: 0 ok, 2 bad input, 1 internal error
)";

struct Options {
  std::string input, config, out, statsIn, params;
  synil::DatasetLoadOptions load;
  uint64_t seed = 0;
  bool quiet = false;
  synil::TrainingRuntimeArgs runtime;
};

Options parseOptions(int argc, char** argv) {
  Options o;
  static const std::string usage = synil::trainingToolUsage(kUsage);
  synil::CommandLine args(argc, argv, usage.c_str(), {"--quiet"});
  while (args.next()) {
    if (o.runtime.parse(args))
      continue;
    else if (args.is("--quiet"))
      o.quiet = true;
    else if (args.is("--input"))
      o.input = args.value();
    else if (args.is("--config"))
      o.config = args.value();
    else if (args.is("--out"))
      o.out = args.value();
    else if (args.is("--stats-in"))
      o.statsIn = args.value();
    else if (args.is("--params"))
      o.params = args.value();
    else if (args.is("--format"))
      o.load.format = synil::parseDatasetFormat(args.value());
    else if (args.is("--seed"))
      o.seed = args.unsignedInteger();
    else
      args.unknown();
  }
  synil::requireOption(o.input, "--input");
  synil::requireOption(o.config, "--config");
  synil::requireOption(o.out, "--out");
  o.runtime.check();
  return o;
}

int run(const Options& o) {
  synil::LearningConfig config = synil::loadLearningConfig(o.config);
  if (!o.params.empty()) {
    const synil::TunedParams tuned = synil::loadTunedParams(o.params);
    config.synergy = tuned.synergy;
    config.tuneHorizon = config.tuneEta = false;
  } else if (config.tuneHorizon || config.tuneEta) {
    throw synil::InputError(o.config +
                            ": synergy parameters are 'auto': pass --params with a "
                            "synil_tune output");
  }
  const synil::TrainingInput input = synil::loadTrainingInput(o.input, o.load, o.statsIn);
  const synil::Dataset& data = input.data;
  const synil::NormalizationStats& stats = input.stats;
  if (!o.params.empty())
    synil::checkTunedParamsMatch(synil::loadTunedParams(o.params), data.stateDim, data.actionDim,
                                 o.params, o.input);
  std::string constant;
  for (int d : stats.constantDimensions)
    constant += (constant.empty() ? "" : ", ") + stats.names[d];
  std::printf("synil_train_reward: %s: %zu episodes, %ld steps, state dim %d, action dim %d\n",
              o.input.c_str(), data.episodes.size(), data.totalSteps(), data.stateDim,
              data.actionDim);
  std::printf("constant dimensions (centred, not scaled): %s\n",
              constant.empty() ? "none" : constant.c_str());

  const synil::SynergyParams& sp = config.synergy;
  const synil::SsrrWindows windows = synil::synergyWindows(data, stats, sp);
  std::printf("windows: H %d, stride %d, eta %g: %zu valid, %ld invalid (no movement, excluded)\n",
              sp.horizon, sp.stride, sp.eta, windows.windows.size(), windows.invalid);
  if (!windows.shortEpisodes.empty()) {
    std::string list;
    for (const std::string& s : windows.shortEpisodes) list += (list.empty() ? "" : ", ") + s;
    std::printf("episodes shorter than H = %d (no window): %s\n", sp.horizon, list.c_str());
  }
  if (windows.windows.empty())
    throw synil::InputError(o.input + ": no valid window of " + std::to_string(sp.horizon) +
                            " steps to train on");

  synil::RewardModelInfo info;
  info.synergy = sp;
  info.training = config.reward;
  info.seed = o.seed;
  info.trainedOn = o.input;
  synil::RewardModel model(stats, info);
  synil::SsrrOptions train{o.seed, !o.quiet, {}};
  const std::unique_ptr<synil::DataParallelGroup> group = o.runtime.start(train.runtime);
  train.progress = train.progress && train.runtime.leader();
  const synil::SsrrResult result =
      synil::trainSsrr(model, data, windows.windows, sp.horizon, config.reward, train);
  if (!train.runtime.leader()) {
    std::printf("rank %d of %d: %ld steps done; rank 0 writes the reward model\n", group->rank(),
                group->worldSize(), result.steps);
    return kExitOk;
  }
  model.save(o.out);

  const synil::SsrrFit& fit = result.fit;
  std::printf(
      "trained %ld steps (%d of at most %d epochs x batches of %d windows, %s; kept epoch "
      "%d) in %.1f s\n",
      result.steps, fit.epochsRun, config.reward.epochs, config.reward.batchWindows,
      fit.stop.c_str(), fit.bestEpoch, result.seconds);
  std::printf("targets %s (output scale %.6g, offset %.6g per step)\n",
              synil::targetScalingName(config.reward.targetScaling), model.info().outputScale,
              model.info().outputOffset);
  const auto printCurve = [](const char* what, const std::vector<double>& curve) {
    if (curve.empty()) return;
    std::printf("%s:", what);
    for (int k = 0; k <= kCurvePoints; ++k) {
      const size_t e = std::min(curve.size() - 1, k * (curve.size() - 1) / kCurvePoints);
      std::printf(" %zu:%.5g", e + 1, curve[e]);
    }
    std::printf("\n");
  };
  printCurve("loss by epoch", result.lossHistory);
  printCurve("validation loss by epoch", result.heldOutLossHistory);
  std::printf("fit of the window sums to xi (in xi's units):\n");
  for (const auto& [what, f] :
       {std::pair<const char*, const synil::SsrrFitStats*>{"train", &fit.train},
        {"validation", &fit.validation},
        {"test", &fit.test}}) {
    if (f->windows == 0) {
      std::printf("  %-10s  no window (an empty split)\n", what);
      continue;
    }
    std::printf(
        "  %-10s  %ld windows: Pearson %.4f  Spearman %.4f  R2 %.4f  xi mean %.5g std %.5g"
        "  sums mean %.5g std %.5g\n",
        what, f->windows, f->pearson, f->spearman, f->r2, f->targetMean, f->targetStd,
        f->predictedMean, f->predictedStd);
  }
  if (fit.test.windows == 0)
    std::printf(
        "note: no test split (reward.test_fraction %g): the validation R2 %.3f chose the "
        "stopping epoch and is biased upward; the fit is not checked on unseen episodes\n",
        config.reward.testFraction, fit.validation.r2);
  else if (fit.test.windows < synil::kMinTestWindows)
    std::printf(
        "warning: the test split has %ld windows (%ld episodes), too few for its R2 to mean "
        "anything (%ld needed); the fit is unchecked\n",
        fit.test.windows, fit.testEpisodes, synil::kMinTestWindows);
  else if (!(fit.test.r2 >= synil::kSsrrFitWarningR2))
    std::printf(
        "warning: poor SSRR fit: test R2 %.3f < %.1f: the reward does not reproduce "
        "the synergy scores, so what it is compared with measures the regression "
        "(docs/method.md §5)\n",
        fit.test.r2, synil::kSsrrFitWarningR2);
  std::printf("reward model written to %s\n", o.out.c_str());
  return input.rejected > 0 ? kExitBadInput : kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  return synil::runTool([&]() -> int { return run(parseOptions(argc, argv)); });
}
