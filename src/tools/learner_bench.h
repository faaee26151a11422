// What the learner benchmarks (synil_bench_iql, synil_bench_sac) share: their command line and
// the one-thread SGEMM rate at the hidden layers' shape, against which a step's FLOPs give the
// 2-core floor each quotes its rate against. Header-only, for the two tools.
#pragma once

#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <sstream>
#include <string>
#include <vector>

#include "synil/cli/command_line.h"
#include "synil/learning/compute_threads.h"

namespace synil {

struct LearnerBenchArgs {
  std::vector<int> threads = {1, 2};  // --threads 1,2: intra-op thread counts measured
  long steps = 300;                   // --steps: timed steps per measurement (>= 1)
  long warmup = 30;                   // --warmup: untimed steps before (>= 0)
  bool parallel = true;               // --no-parallel: skip IQL's parallel-updates run (profiling)
};

inline LearnerBenchArgs parseLearnerBenchArgs(int argc, char** argv, const char* usage) {
  LearnerBenchArgs a;
  CommandLine args(argc, argv, usage, {"--no-parallel"});
  while (args.next()) {
    if (args.is("--threads")) {
      a.threads.clear();
      std::stringstream list(args.value());
      for (std::string item; std::getline(list, item, ',');) a.threads.push_back(std::stoi(item));
    } else if (args.is("--steps")) {
      a.steps = args.integer(1);
    } else if (args.is("--warmup")) {
      a.warmup = args.integer(0);
    } else if (args.is("--no-parallel")) {
      a.parallel = false;
    } else {
      args.unknown();
    }
  }
  return a;
}

// The wall and the process CPU time of a timed loop. 'RESULT cpu_per_wall_<name>' is how many
// cores the process kept busy during it: under 1, other processes had the rest of its core; above
// 1, its own threads ran beside it (scripts/bench_side_by_side.py reads it).
class TimedLoop {
 public:
  TimedLoop() : wall_(std::chrono::steady_clock::now()), cpu_(processCpuSeconds()) {}
  // Wall seconds since construction; prints the RESULT line.
  double finish(const std::string& name) const {
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_).count();
    std::printf("RESULT cpu_per_wall_%s %.4f\n", name.c_str(), (processCpuSeconds() - cpu_) / wall);
    return wall;
  }

 private:
  static double processCpuSeconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
  }
  std::chrono::steady_clock::time_point wall_;
  double cpu_;
};

// FNV-1a of the weights' bytes after a measurement, printed as 'DIGEST <name> <hex>': two builds
// whose digests agree trained bit-identical networks (scripts/bench_ab.py compares them).
inline void printWeightsDigest(const std::string& name, const std::vector<float>& weights) {
  uint64_t hash = 14695981039346656037ull;
  for (const float w : weights) {
    uint32_t bits;
    std::memcpy(&bits, &w, sizeof bits);
    for (int byte = 0; byte < 4; ++byte) {
      hash ^= (bits >> (8 * byte)) & 0xffu;
      hash *= 1099511628211ull;
    }
  }
  std::printf("DIGEST %s %016llx\n", name.c_str(), static_cast<unsigned long long>(hash));
}

// FLOP/s of torch::mm on one thread at the hidden layers' shape (batch x h times h x h); the
// best of 5 rounds, the one least disturbed by other processes.
inline double sgemmRate(long batch, long hidden) {
  applyComputeThreads(1);
  const torch::Tensor x = torch::randn({batch, hidden}), w = torch::randn({hidden, hidden});
  torch::Tensor y = torch::empty({batch, hidden});
  for (int i = 0; i < 50; ++i) torch::mm_out(y, x, w);
  double best = 0.0;
  for (int round = 0; round < 5; ++round) {
    constexpr int kCalls = 200;
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < kCalls; ++i) torch::mm_out(y, x, w);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    best = std::max(best, kCalls * 2.0 * batch * hidden * hidden / seconds);
  }
  return best;
}

// The FLOPs line and its RESULT lines (step_gflop, sgemm_gflops_1_thread,
// floor_steps_per_s_2_cores) that scripts/bench_learner.py reads.
inline void printFloor(const char* what, double stepFlops, double sgemmFlopsPerSecond) {
  const double floor = 2 * sgemmFlopsPerSecond / stepFlops;
  std::printf("%s %.3f GFLOP; SGEMM %.1f GFLOP/s on 1 thread; 2-core floor %.1f steps/s\n", what,
              stepFlops / 1e9, sgemmFlopsPerSecond / 1e9, floor);
  std::printf("RESULT step_gflop %.4f\nRESULT sgemm_gflops_1_thread %.3f\n", stepFlops / 1e9,
              sgemmFlopsPerSecond / 1e9);
  std::printf("RESULT floor_steps_per_s_2_cores %.3f\n", floor);
  std::printf("RESULT %s_floor_steps_per_s_1_thread %.3f\n", what, floor / 2);
}

}  // namespace synil
