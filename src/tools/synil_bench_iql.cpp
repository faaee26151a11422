// synil_bench_iql: IQL gradient steps per second (batch 256, obs 23, act 7, 2 x 256 networks, as
// docs/method.md §6) at given torch thread counts, and the actor's per-action inference latency.
// scripts/bench_iql.py runs this and the same step in PyTorch and prints the ratio. It also
// prints the step's FLOPs and this machine's 1-thread SGEMM rate at the step's shapes: the floor
// a step cannot beat on 2 cores is 2 x that rate / FLOPs per step.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <torch/torch.h>
#include "learner_bench.h"
#include "synil/cli/run_tool.h"
#include "synil/core/normalizer.h"
#include "synil/learning/iql.h"

namespace {

constexpr int kStateDim = 23;  // the arm task's / Robomimic Can's low-dim observation
constexpr int kActionDim = 7;
constexpr long kTransitions = 20000;
constexpr long kInferenceCalls = 20000;
constexpr uint64_t kSeed = 1;
constexpr int kBatch = 256, kHidden = 256;

const char* kUsage =
    R"(usage: synil_bench_iql [--threads 1,2] [--steps N] [--warmup N] [--no-parallel]

Prints, per torch thread count, IQL gradient steps/s (batch 256, obs 23, act 7, twin Q + V +
actor, 2 x 256 ReLU) and BC steps/s (the same actor, weights 1), then the IQL step with its Q
update on a second thread (not with --no-parallel), then Policy::act latency p50/p99 over 20000
calls. Lines starting with 'RESULT' are machine-readable (scripts/bench_iql.py parses them);
'DIGEST' lines hash the trained weights (scripts/bench_ab.py compares two builds by them).
)";

synil::Dataset randomDataset(std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  synil::Dataset d;
  d.stateDim = kStateDim;
  d.actionDim = kActionDim;
  synil::Episode e;
  e.name = "random";
  e.states = synil::RowMatrix(kTransitions, kStateDim);
  e.actions = synil::RowMatrix(kTransitions, kActionDim);
  for (long i = 0; i < e.states.size(); ++i) e.states.data()[i] = normal(rng);
  for (long i = 0; i < e.actions.size(); ++i) e.actions.data()[i] = std::tanh(normal(rng));
  e.info.success = true;
  e.rewards = Eigen::VectorXd::Zero(kTransitions);
  d.episodes.push_back(e);
  return d;
}

double stepsPerSecond(const synil::Transitions& t, const synil::NormalizationStats& stats,
                      const std::string& algo, int threads, bool parallel, long steps, long warmup,
                      const std::string& digestName) {
  synil::IqlConfig config;
  config.threads = threads;
  config.parallelUpdates = parallel;
  config.steps = steps + warmup;
  synil::PolicyInfo info;
  info.stateDim = kStateDim;
  info.actionDim = kActionDim;
  info.algo = algo;
  synil::IqlLearner learner(t, stats, config, info, kSeed);
  for (long i = 0; i < warmup; ++i) learner.step();
  const synil::TimedLoop timed;
  for (long i = 0; i < steps; ++i) learner.step();
  const double seconds = timed.finish(digestName);
  synil::printWeightsDigest(digestName, learner.allWeights());
  return steps / seconds;
}

void inferenceLatency(synil::Policy& policy, const synil::Transitions& t) {
  std::vector<double> micros(kInferenceCalls);
  std::vector<double> action(kActionDim);
  for (long i = 0; i < kInferenceCalls; ++i) {
    const double* obs = t.states.row(i % t.size()).data();
    const auto start = std::chrono::steady_clock::now();
    policy.act(obs, action.data());
    micros[i] =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  }
  std::sort(micros.begin(), micros.end());
  const double p50 = micros[kInferenceCalls / 2], p99 = micros[kInferenceCalls * 99 / 100];
  std::printf("actor inference (Policy::act, one action): p50 %.1f us, p99 %.1f us, max %.1f us\n",
              p50, p99, micros.back());
  std::printf("RESULT inference_p50_us %.3f\nRESULT inference_p99_us %.3f\n", p50, p99);
}

// Floating-point operations of the matrix products of one IQL step (2 per multiply-add): the
// target-Q, V(s') forwards, then forward and backward of both Qs, V and the actor (backward: the
// weight gradients of every layer, the input gradients of every layer but the first).
double stepFlops() {
  const double b = kBatch, h = kHidden;
  auto forward = [&](double in, double out) { return 2 * b * (in * h + h * h + h * out); };
  auto backward = [&](double in, double out) {
    return forward(in, out) + 2 * b * (h * h + h * out);
  };
  const double q = forward(kStateDim + kActionDim, 1), v = forward(kStateDim, 1),
               actor = forward(kStateDim, kActionDim);
  return 2 * q + v + 2 * (q + backward(kStateDim + kActionDim, 1)) + v + backward(kStateDim, 1) +
         actor + backward(kStateDim, kActionDim);
}

// BC's step: the actor's forward and backward only.
double bcStepFlops() {
  const double b = kBatch, h = kHidden;
  const double forward = 2 * b * (kStateDim * h + h * h + h * kActionDim);
  return 2 * forward + 2 * b * (h * h + h * kActionDim);
}

}  // namespace

int main(int argc, char** argv) {
  return synil::runTool(
      [&]() -> int {
        const synil::LearnerBenchArgs a = synil::parseLearnerBenchArgs(argc, argv, kUsage);
        const long steps = a.steps, warmup = a.warmup;
        std::mt19937_64 rng(kSeed);
        const synil::Dataset data = randomDataset(rng);
        const synil::NormalizationStats stats = synil::computeStats(data);
        const synil::Transitions t = synil::buildTransitions(
            data,
            synil::episodeRewards(data, synil::RewardSource{synil::RewardKind::kSparse, ""}, ""));
        for (int n : a.threads) {
          const std::string suffix = "threads_" + std::to_string(n);
          const double rate =
              stepsPerSecond(t, stats, "iql", n, false, steps, warmup, "iql_" + suffix);
          std::printf("synil IQL step, %d thread(s): %.1f steps/s (%.2f ms/step)\n", n, rate,
                      1000.0 / rate);
          std::printf("RESULT synil_steps_per_s_threads_%d %.3f\n", n, rate);
          const double bc = stepsPerSecond(t, stats, "bc", n, false, steps, warmup, "bc_" + suffix);
          std::printf("synil BC step, %d thread(s): %.1f steps/s (%.2f ms/step)\n", n, bc,
                      1000.0 / bc);
          std::printf("RESULT synil_bc_steps_per_s_threads_%d %.3f\n", n, bc);
        }
        if (a.parallel) {
          // The Q update on its own thread beside V + actor, 1 intra-op thread each (2 in all).
          const double parallel =
              stepsPerSecond(t, stats, "iql", 1, true, steps, warmup, "iql_parallel");
          std::printf(
              "synil IQL step, parallel Q | V+actor updates (2 threads): %.1f steps/s (%.2f "
              "ms/step)\n",
              parallel, 1000.0 / parallel);
          std::printf("RESULT synil_steps_per_s_parallel %.3f\n", parallel);
        }
        const double sgemm = synil::sgemmRate(kBatch, kHidden);
        synil::printFloor("step", stepFlops(), sgemm);
        std::printf("BC step %.3f GFLOP: 1-thread floor %.1f steps/s\n", bcStepFlops() / 1e9,
                    sgemm / bcStepFlops());
        std::printf("RESULT bc_step_floor_steps_per_s_1_thread %.3f\n", sgemm / bcStepFlops());
        std::printf("parallel_updates: auto would choose %s now\n",
                    synil::iqlUseParallelUpdates() ? "true" : "false");
        synil::IqlConfig config;
        config.steps = 1;
        synil::PolicyInfo info;
        info.stateDim = kStateDim;
        info.actionDim = kActionDim;
        info.algo = "iql";
        info.rewardSource = "sparse";
        info.config = config;
        info.seed = kSeed;
        synil::IqlLearner learner(t, stats, config, info, kSeed);
        synil::Policy policy = learner.policy();
        inferenceLatency(policy, t);
        return 0;
      },
      {"error: ", "error: ", 2});
}
