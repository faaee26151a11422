// synil_bench_deminf: the time DemInf's mutual_information scorer takes on a dataset (the issue's
// goal: the 300 arm demos in 60 s), phase by phase: the two VAEs' training, the encoding, the
// KSG neighbour counts with the aggregation. Each VAE trains exactly --vae-steps steps (no early
// stop) so that scripts/bench_deminf.py can give PyTorch the same work; --write-samples hands it
// the same samples and held-out split.
#include <cstdio>
#include <limits>
#include <string>

#include "dataset_load_args.h"
#include "synil/cli/command_line.h"
#include "synil/cli/run_tool.h"
#include "synil/core/atomic_file.h"
#include "synil/core/errors.h"
#include "synil/eval/deminf_scorer.h"

namespace {

const char* kUsage =
    R"(usage: synil_bench_deminf --input DATA [--vae-steps N] [--threads T] [--seed N]
                          [--write-samples FILE] [--format ..] [--obs-keys ..] [--topics ..]

Times DemInf's mutual_information scorer (docs/peer_scorers.md) on DATA: each VAE trains
exactly N steps (default 20000; the held-out check every 500 steps and the best weights kept
as the scorer does, but no early stop), then the encoder means and the KSG score (k = 5, 6, 7,
batches of 1024, 4 passes). Prints one JSON object on stdout: the sizes, and the wall and CPU
seconds of each phase.

  --input PATH          any dataset synil reads (as synil_peer_scores)
  --vae-steps N         training steps of each VAE (default 20000)
  --threads T           torch and OpenBLAS threads (default 1)
  --seed N              as synil_peer_scores --seed (default 0)
  --write-samples FILE  also write every sample as float64 little-endian rows
                        [episode, held_out (0/1), state.., action..] for bench_deminf.py
  -h, --help            this text
)";

void writeSamples(const std::string& path, const synil::Dataset& data,
                  const std::vector<int>& heldOut) {
  std::vector<char> held(data.episodes.size(), 0);
  for (int e : heldOut) held[e] = 1;
  synil::writeCFileAtomically(path, [&](std::FILE* out) {
    std::vector<double> row(2 + data.stateDim + data.actionDim);
    for (std::size_t e = 0; e < data.episodes.size(); ++e) {
      const synil::Episode& ep = data.episodes[e];
      for (long t = 0; t < ep.steps(); ++t) {
        row[0] = static_cast<double>(e);
        row[1] = held[e];
        for (int c = 0; c < data.stateDim; ++c) row[2 + c] = ep.states(t, c);
        for (int c = 0; c < data.actionDim; ++c) row[2 + data.stateDim + c] = ep.actions(t, c);
        std::fwrite(row.data(), sizeof(double), row.size(), out);
      }
    }
  });
}

void printPhase(const char* name, const synil::PhaseSeconds& s, bool last = false) {
  std::printf("\"%s\": {\"wall\": %.3f, \"cpu\": %.3f}%s", name, s.wall, s.cpu, last ? "" : ", ");
}

}  // namespace

int main(int argc, char** argv) {
  return synil::runTool([&]() -> int {
    std::string input, samplesPath;
    synil::DatasetLoadOptions load;
    synil::DemInfScorerParams params;
    params.vae.maxSteps = 20000;
    synil::CommandLine args(argc, argv, kUsage);
    while (args.next()) {
      if (args.is("--input"))
        input = args.value();
      else if (args.is("--vae-steps"))
        params.vae.maxSteps = args.integer(1);
      else if (args.is("--threads"))
        params.vae.threads = args.integer(1);
      else if (args.is("--seed"))
        params.vae.seed = params.ksg.seed = static_cast<std::uint32_t>(args.unsignedInteger());
      else if (args.is("--write-samples"))
        samplesPath = args.value();
      else if (!synil::parseDatasetLoadOption(args, load))
        args.unknown();
    }
    synil::requireOption(input, "--input");
    params.vae.patience = std::numeric_limits<int>::max();  // exactly maxSteps steps
    const synil::Dataset data = synil::loadDataset(input, load);
    if (data.episodes.empty()) throw synil::InputError(input + ": no episodes");
    const synil::DemInfScorerResult r = synil::demInfScoreDataset(data, params);
    if (!samplesPath.empty()) writeSamples(samplesPath, data, r.heldOutEpisodes);
    const synil::DemInfTimings& t = r.timings;
    std::printf(
        "{\"episodes\": %zu, \"samples\": %ld, \"state_dim\": %d, \"action_dim\": %d, "
        "\"held_out_episodes\": %zu, \"vae_steps\": [%ld, %ld], \"threads\": %d, "
        "\"ksg_batches\": %ld, \"batch_size\": %ld, ",
        data.episodes.size(), data.totalSteps(), data.stateDim, data.actionDim,
        r.heldOutEpisodes.size(), r.stateFit.steps, r.actionFit.steps, params.vae.threads,
        r.scores.batches, r.scores.batchSize);
    printPhase("state_vae", t.stateVae);
    printPhase("action_vae", t.actionVae);
    printPhase("encode", t.encode);
    printPhase("ksg", t.ksg, true);
    std::printf("}\n");
    return 0;
  });
}
