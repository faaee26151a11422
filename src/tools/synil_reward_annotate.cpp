// synil_reward_annotate: r(s, a) of every transition of a dataset by a synil_train_reward model,
// as CSV (episode,step,reward). What `synil_score --reward-model` did, in a tool of its own so
// that synil_score links no LibTorch.
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "dataset_load_args.h"
#include "synil/cli/command_line.h"
#include "synil/cli/run_tool.h"
#include "synil/core/atomic_file.h"
#include "synil/core/errors.h"
#include "synil/data/dataset_io.h"
#include "synil/learning/reward_model.h"

namespace {

const char* kUsage =
    R"(usage: synil_reward_annotate --input FILE.csv|DIR_OF_BAGS|FILE.bag|FILE.hdf5
                             --reward-model reward.pt --output rewards.csv
                             [--format auto|csv|bags|bag|robomimic|d4rl|lerobot] [--obs-keys K1,K2,..]
                             [--filter-key KEY] [--topics topics.yaml]

Writes the reward r(s, a) of every transition, by a synil_train_reward model, to a CSV with
header 'episode,step,reward'. An episode with NaN/Inf is rejected by name (exit 2) and the
others are written.

  --input PATH         any dataset synil_score reads (same --format, --obs-keys, --filter-key,
                       --topics)
  --reward-model FILE  a model from synil_train_reward (dimensions must match the data)
  --output FILE.csv    the rewards (written beside it as FILE.csv.partial.XXXXXX, renamed when complete)
  -h, --help           this text

exit status: 0 ok, 2 bad input, 1 internal error
)";

struct Options {
  std::string input, output, rewardModel;
  synil::DatasetLoadOptions load;
};

Options parseOptions(int argc, char** argv) {
  Options o;
  synil::CommandLine args(argc, argv, kUsage);
  while (args.next()) {
    if (args.is("--input"))
      o.input = args.value();
    else if (args.is("--output"))
      o.output = args.value();
    else if (args.is("--reward-model"))
      o.rewardModel = args.value();
    else if (synil::parseDatasetLoadOption(args, o.load))
      continue;
    else
      args.unknown();
  }
  synil::requireOption(o.input, "--input");
  synil::requireOption(o.rewardModel, "--reward-model");
  synil::requireOption(o.output, "--output");
  return o;
}

int run(const Options& o) {
  synil::Dataset data = synil::loadDataset(o.input, o.load);
  const synil::RewardModel model = synil::RewardModel::load(o.rewardModel);
  std::vector<synil::Episode> accepted;
  long rejected = 0;
  for (synil::Episode& e : data.episodes) {
    const synil::NonFiniteValue bad = synil::findNonFinite(e);
    if (bad.found) {
      ++rejected;
      std::fprintf(stderr, "error: %s:%ld: episode '%s' rejected: %g at step %ld, column %s\n",
                   o.input.c_str(), static_cast<long>(e.firstLine + bad.step), e.name.c_str(),
                   bad.value, static_cast<long>(bad.step),
                   data.dimensionName(bad.dimension).c_str());
    } else {
      accepted.push_back(std::move(e));
    }
  }
  data.episodes = std::move(accepted);
  if (data.episodes.empty()) throw synil::InputError(o.input + ": no episode left to annotate");
  model.checkCompatible(data, o.input);
  long transitions = 0;
  synil::writeFileAtomically(o.output, [&](std::ostream& out) {
    out.precision(17);
    out << "episode,step,reward\n";
    for (const synil::Episode& e : data.episodes) {
      const Eigen::VectorXd r = model.predictEpisode(e);
      for (long t = 0; t < r.size(); ++t) out << e.name << "," << t << "," << r[t] << "\n";
      transitions += r.size();
    }
  });
  std::printf("%ld transitions of %zu episodes annotated to %s\n", transitions,
              data.episodes.size(), o.output.c_str());
  if (rejected > 0) {
    std::fprintf(stderr, "error: %ld episode(s) rejected for non-finite values (listed above)\n",
                 rejected);
    return synil::kExitBadInput;
  }
  return synil::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  return synil::runTool([&]() -> int { return run(parseOptions(argc, argv)); });
}
