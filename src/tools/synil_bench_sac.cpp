// synil_bench_sac: SAC update steps per second (docs/d4rl.md "SAC behaviour data": 2 x 256 ReLU
// networks, batch 256, hopper's obs 11 and act 3) at given torch thread counts.
// scripts/bench_sac.py runs this and a reference SAC update in PyTorch and prints the ratio. As
// synil_bench_iql, it prints the update's FLOPs and this machine's 1-thread SGEMM rate at the
// hidden layers' shape: the floor an update cannot beat on 2 cores is 2 x that rate / FLOPs.
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "learner_bench.h"
#include "synil/cli/run_tool.h"
#include "synil/learning/sac.h"

namespace {

constexpr int kStateDim = 11;  // hopper
constexpr int kActionDim = 3;
constexpr int kBatch = synil::kSacBatch, kHidden = synil::kSacHidden;
constexpr int kBatches = 64;  // distinct random batches, cycled (drawn before timing)

const char* kUsage =
    R"(usage: synil_bench_sac [--threads 1,2] [--steps N] [--warmup N]

Prints, per torch thread count, SAC update steps/s (batch 256, obs 11, act 3, twin Q with
targets, tanh-Gaussian actor, learned temperature, 2 x 256 ReLU; SacLearner::update on
pre-drawn batches, so the replay's sampling is not timed), then the update's FLOPs and the
1-thread SGEMM rate. Lines starting with 'RESULT' are machine-readable (scripts/bench_sac.py);
'DIGEST' lines hash the trained weights (scripts/bench_ab.py compares two builds by them).
)";

struct Draw {
  synil::SacBatch batch;
  synil::RowMatrix noise, nextNoise;
};

std::vector<Draw> randomDraws(std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  auto fill = [&](long rows, long cols, bool squash) {
    synil::RowMatrix x(rows, cols);
    for (long i = 0; i < x.size(); ++i) x.data()[i] = squash ? std::tanh(normal(rng)) : normal(rng);
    return x;
  };
  std::vector<Draw> draws(kBatches);
  for (Draw& d : draws) {
    d.batch.states = fill(kBatch, kStateDim, false);
    d.batch.nextStates = fill(kBatch, kStateDim, false);
    d.batch.actions = fill(kBatch, kActionDim, true);
    d.batch.rewards = fill(kBatch, 1, false).col(0);
    d.batch.terminals = Eigen::VectorXd::Zero(kBatch);
    d.noise = fill(kBatch, kActionDim, false);
    d.nextNoise = fill(kBatch, kActionDim, false);
  }
  return draws;
}

double stepsPerSecond(const std::vector<Draw>& draws, int threads, long steps, long warmup) {
  synil::SacConfig config;
  config.threads = threads;
  config.seed = 1;
  synil::SacLearner learner(kStateDim, kActionDim, config);
  for (long i = 0; i < warmup; ++i) {
    const Draw& d = draws[i % draws.size()];
    learner.update(d.batch, d.noise, d.nextNoise);
  }
  const synil::TimedLoop timed;
  for (long i = 0; i < steps; ++i) {
    const Draw& d = draws[i % draws.size()];
    learner.update(d.batch, d.noise, d.nextNoise);
  }
  const std::string name = "sac_threads_" + std::to_string(threads);
  const double seconds = timed.finish(name);
  synil::printWeightsDigest(name, learner.allWeights());
  return steps / seconds;
}

// Floating-point operations of the matrix products one SAC update cannot do without (2 per
// multiply-add): the actor at s' and both target Qs (the soft target); both Qs forward and
// backward on (s, a) (weight gradients of every layer, input gradients of all but the first);
// the actor at s, both Qs at (s, a~) and back through them to a~ (input gradients only: the
// critics' weight gradients of the actor loss are discarded), then the actor's backward.
double updateFlops() {
  const double b = kBatch, h = kHidden;
  auto forward = [&](double in, double out) { return 2 * b * (in * h + h * h + h * out); };
  auto weightAndHiddenInputGrads = [&](double in, double out) {
    return forward(in, out) + 2 * b * (h * h + h * out);
  };
  const double sa = kStateDim + kActionDim;
  const double q = forward(sa, 1), actor = forward(kStateDim, 2 * kActionDim);
  const double target = actor + 2 * q;
  const double critic = 2 * (q + weightAndHiddenInputGrads(sa, 1));
  const double actorUpdate =
      actor + 2 * (q + forward(sa, 1)) + weightAndHiddenInputGrads(kStateDim, 2 * kActionDim);
  return target + critic + actorUpdate;
}

}  // namespace

int main(int argc, char** argv) {
  return synil::runTool(
      [&]() -> int {
        const synil::LearnerBenchArgs a = synil::parseLearnerBenchArgs(argc, argv, kUsage);
        const long steps = a.steps, warmup = a.warmup;
        std::mt19937_64 rng(1);
        const std::vector<Draw> draws = randomDraws(rng);
        for (int n : a.threads) {
          const double rate = stepsPerSecond(draws, n, steps, warmup);
          std::printf("synil SAC update, %d thread(s): %.1f steps/s (%.2f ms/step)\n", n, rate,
                      1000.0 / rate);
          std::printf("RESULT synil_steps_per_s_threads_%d %.3f\n", n, rate);
        }
        synil::printFloor("update", updateFlops(), synil::sgemmRate(kBatch, kHidden));
        return 0;
      },
      {"error: ", "error: ", 2});
}
