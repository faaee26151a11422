// The options every training tool shares: --device and data-parallel --world-size, --rank,
// --master (defaults from torchrun's or Slurm's environment variables).
#pragma once

#include <cstdio>
#include <memory>
#include <string>

#include "synil/cli/command_line.h"
#include "synil/core/errors.h"
#include "synil/learning/training_runtime.h"

namespace synil {

constexpr const char* kTrainingRuntimeUsage =
    R"(  --device DEV            torch device: cpu (default), cuda, cuda:N (needs a CUDA LibTorch)
  --world-size N          data-parallel training over N processes (default 1, or WORLD_SIZE /
                          SLURM_NTASKS); each takes a slice of every batch, gradients are
                          averaged per step (torch c10d, Gloo); only rank 0 writes files
  --rank R                this process's rank, 0..N-1 (or RANK / SLURM_PROCID)
  --master HOST:PORT      where rank 0 serves the rendezvous (or MASTER_ADDR, MASTER_PORT;
                          default 127.0.0.1:29500)
  --dist-timeout SECONDS  rendezvous and per-step timeout (default 300)
)";

// A training tool's usage: `format` with one %s where kTrainingRuntimeUsage goes.
inline std::string trainingToolUsage(const char* format) {
  char text[8192];
  std::snprintf(text, sizeof text, format, kTrainingRuntimeUsage);
  return text;
}

struct TrainingRuntimeArgs {
  std::string device = "cpu";
  DataParallelConfig parallel;
  TrainingRuntimeArgs() { dataParallelFromEnvironment(parallel); }

  // True when `args` is at one of these options (and takes it).
  bool parse(CommandLine& args) {
    if (args.is("--device"))
      device = args.value();
    else if (args.is("--world-size"))
      parallel.worldSize = args.integer(1);
    else if (args.is("--rank"))
      parallel.rank = args.integer(0);
    else if (args.is("--master"))
      parseMaster(args.value(), parallel, "--master");
    else if (args.is("--dist-timeout")) {
      parallel.timeoutSeconds = args.number();
      if (!(parallel.timeoutSeconds > 0)) throw InputError("--dist-timeout must be > 0");
    } else
      return false;
    return true;
  }
  void check() const {
    checkDataParallelConfig(parallel);
    checkDevice(device);
  }
  // Joins the group (null for one process) and fills `runtime`.
  std::unique_ptr<DataParallelGroup> start(TrainingRuntime& runtime) const {
    std::unique_ptr<DataParallelGroup> group;
    if (parallel.enabled()) group = std::make_unique<DataParallelGroup>(parallel);
    runtime.device = device;
    runtime.group = group.get();
    return group;
  }
};

}  // namespace synil
